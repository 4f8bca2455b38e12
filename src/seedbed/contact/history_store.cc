#include "seedbed/contact/history_store.h"

#include <algorithm>

#include "seedbed/core/error.h"

namespace seedbed::contact {

namespace {
// Entries are handled in chunks of this many, which the threads share; no result depends on
// the cut.
constexpr std::size_t kChunk = 8192;
// Places beyond what a pass can need, so that a buffer is not remade for every few contacts.
constexpr std::size_t kSpare = 4096;
}  // namespace

HistoryStore::HistoryStore(const HistoryStore& other)
    : stride_(other.stride_), slot_(other.slot_), pending_(other.pending_) {
  PackActive(other.values_, NumActive(), slot_.size());
}

HistoryStore& HistoryStore::operator=(const HistoryStore& other) {
  if (this == &other) return *this;
  HistoryStore copy(other);
  stride_ = copy.stride_;
  slot_ = std::move(copy.slot_);
  values_ = std::move(copy.values_);
  capacity_ = copy.capacity_;
  used_ = copy.used_.load();
  active_ = copy.active_.load();
  pending_ = std::move(copy.pending_);
  return *this;
}

void HistoryStore::SetStride(int stride) {
  if (stride == stride_) return;
  if (!slot_.empty() || !pending_.keys.empty()) {
    throw InternalError("HistoryStore::SetStride on a non-empty store");
  }
  stride_ = stride;
}

void HistoryStore::Reserve(std::size_t places) {
  LazyArray<double> fresh;
  fresh.Reserve(places * static_cast<std::size_t>(stride_));
  values_ = std::move(fresh);
  capacity_ = places;
}

void HistoryStore::Detach(const collision::KeyView& keys) {
  const std::size_t n = slot_.size();
  if (n == 0) return;
  if (keys.size() != n) {
    throw InternalError("HistoryStore::Detach: the keys are not those of the store");
  }
  const std::size_t stride = static_cast<std::size_t>(stride_);
  const auto n_chunks = static_cast<std::int64_t>((n + kChunk - 1) / kChunk);
  // The active entries of each chunk are counted, then copied to their places in order.
  std::vector<std::size_t> start(n_chunks + 1, 0);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(n, lo + kChunk);
    start[c + 1] = static_cast<std::size_t>(
        std::count_if(slot_.begin() + lo, slot_.begin() + hi, [](auto s) { return s != kNone; }));
  }
  for (std::int64_t c = 0; c < n_chunks; ++c) start[c + 1] += start[c];
  Entries aside;
  aside.keys.resize(start[n_chunks]);
  aside.values.resize(start[n_chunks] * stride);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(n, lo + kChunk);
    std::size_t to = start[c];
    for (std::size_t i = lo; i < hi; ++i) {
      if (slot_[i] == kNone) continue;
      aside.keys[to] = keys[i];
      std::copy_n(Slots(i), stride, aside.values.data() + to * stride);
      ++to;
    }
  }
  std::vector<std::uint32_t>().swap(slot_);
  values_ = LazyArray<double>();
  capacity_ = 0;
  used_ = 0;
  active_ = 0;
  if (pending_.keys.empty()) {
    pending_ = std::move(aside);
    return;
  }
  // Entries restored while the store mirrored a list: merged in, and they win over an entry of
  // the same key.
  Entries merged;
  merged.keys.reserve(aside.keys.size() + pending_.keys.size());
  merged.values.reserve(merged.keys.capacity() * stride);
  std::size_t a = 0, r = 0;
  auto take = [&](const Entries& from, std::size_t i) {
    merged.keys.push_back(from.keys[i]);
    merged.values.insert(merged.values.end(), from.values.begin() + i * stride,
                         from.values.begin() + (i + 1) * stride);
  };
  while (a < aside.keys.size() || r < pending_.keys.size()) {
    if (r == pending_.keys.size() || (a < aside.keys.size() && aside.keys[a] < pending_.keys[r])) {
      take(aside, a++);
    } else {
      if (a < aside.keys.size() && aside.keys[a] == pending_.keys[r]) ++a;
      take(pending_, r++);
    }
  }
  pending_ = std::move(merged);
}

void HistoryStore::Remap(const collision::KeyView& keys) {
  if (!slot_.empty()) throw InternalError("HistoryStore::Remap: Detach first");
  const std::size_t n = keys.size();
  const std::vector<collision::PairKey>& old = pending_.keys;
  // The entries set aside keep their order as places 0, 1, ...; those whose key is not listed
  // any more leave a place behind until the next rebuild.
  Reserve(old.size() + n + kSpare);
  std::copy(pending_.values.begin(), pending_.values.end(), values_.data());
  slot_.resize(n);
  // Each new key looks for itself among the entries set aside (sorted): a merge, cut into chunks
  // of the new list that start with a binary search among them.
  const auto n_chunks = static_cast<std::int64_t>((n + kChunk - 1) / kChunk);
  std::int64_t matched = 0;
#pragma omp parallel for schedule(static) reduction(+ : matched) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(n, lo + kChunk);
    std::size_t i =
        static_cast<std::size_t>(std::lower_bound(old.begin(), old.end(), keys[lo]) - old.begin());
    for (std::size_t j = lo; j < hi; ++j) {
      const collision::PairKey key = keys[j];
      while (i < old.size() && old[i] < key) ++i;
      if (i < old.size() && old[i] == key) {
        slot_[j] = static_cast<std::uint32_t>(i);
        ++matched;
      } else {
        slot_[j] = kNone;
      }
    }
  }
  used_ = static_cast<std::uint32_t>(old.size());
  active_ = matched;
  pending_ = {};
}

void HistoryStore::Prepare() {
  const std::size_t n = slot_.size();
  if (n == 0) return;
  const std::size_t used = used_.load(std::memory_order_relaxed);
  const auto active = static_cast<std::size_t>(active_.load(std::memory_order_relaxed));
  if (used + n > capacity_ || used > 2 * active + kSpare) {
    const LazyArray<double> old = std::move(values_);
    PackActive(old, active, n);
  }
}

void HistoryStore::PackActive(const LazyArray<double>& from, std::size_t active, std::size_t room) {
  const std::size_t stride = static_cast<std::size_t>(stride_);
  Reserve(active + room + kSpare);
  std::uint32_t p = 0;
  for (std::uint32_t& s : slot_) {
    if (s == kNone) continue;
    std::copy_n(from.data() + std::size_t{s} * stride, stride,
                values_.data() + std::size_t{p} * stride);
    s = p++;
  }
  used_ = p;
  active_ = p;
}

double* HistoryStore::Activate(std::size_t i) {
  if (slot_[i] == kNone) {
    const std::uint32_t p = used_.fetch_add(1, std::memory_order_relaxed);
    slot_[i] = p;
    std::fill_n(values_.data() + std::size_t{p} * stride_, stride_, 0.0);
    active_.fetch_add(1, std::memory_order_relaxed);
  }
  return Slots(i);
}

void HistoryStore::Reset(std::size_t i) {
  if (slot_[i] == kNone) return;
  slot_[i] = kNone;
  active_.fetch_sub(1, std::memory_order_relaxed);
}

std::size_t HistoryStore::NumActive() const {
  return static_cast<std::size_t>(
      std::count_if(slot_.begin(), slot_.end(), [](auto s) { return s != kNone; }));
}

HistoryStore::Entries HistoryStore::ActiveEntries(const collision::KeyView& keys) const {
  if (slot_.empty()) return pending_;
  if (keys.size() != slot_.size()) {
    throw InternalError("HistoryStore::ActiveEntries: the keys are not those of the store");
  }
  Entries e;
  for (std::size_t i = 0; i < slot_.size(); ++i) {
    if (slot_[i] == kNone) continue;
    e.keys.push_back(keys[i]);
    e.values.insert(e.values.end(), Slots(i), Slots(i) + stride_);
  }
  return e;
}

void HistoryStore::Restore(Entries entries) {
  if (entries.values.size() != entries.keys.size() * static_cast<std::size_t>(stride_)) {
    Fail("contact history: ", entries.values.size(), " values for ", entries.keys.size(),
         " contacts of ", stride_, " slots each");
  }
  if (!std::is_sorted(entries.keys.begin(), entries.keys.end())) {
    Fail("contact history: keys are not sorted");
  }
  pending_ = std::move(entries);
}

bool HistoryStore::Follower::Dropped(std::size_t k) {
  const std::uint32_t place = h_.slot_[k];
  if (place == kNone) return false;
  aside_places_.push_back(place);
  return true;
}

void HistoryStore::Follower::Resize(std::size_t n) {
  if (n > h_.slot_.capacity()) h_.slot_.reserve(n + n / 8);  // as the list grows
  h_.slot_.resize(n);
  next_ = aside_keys_.size();
}

void HistoryStore::Follower::Fresh(std::size_t to, const collision::PairKey& key) {
  // The new pairs come in descending key order: the entries set aside are walked from the back,
  // and those with larger keys than this one have no pair any more.
  while (next_ > 0 && key < aside_keys_[next_ - 1]) --next_;
  if (next_ > 0 && aside_keys_[next_ - 1] == key) {
    h_.slot_[to] = aside_places_[--next_];
    ++matched_;
  } else {
    h_.slot_[to] = kNone;
  }
}

void HistoryStore::Follower::Done() {
  if (aside_keys_.size() != aside_places_.size()) {
    throw InternalError("HistoryStore::Follower: a dropped entry's key is missing");
  }
  h_.active_ -= static_cast<std::int64_t>(aside_keys_.size() - matched_);
}

}  // namespace seedbed::contact
