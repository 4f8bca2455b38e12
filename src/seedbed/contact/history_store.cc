#include "seedbed/contact/history_store.h"

#include <algorithm>

#include "seedbed/core/error.h"

namespace seedbed::contact {

void HistoryStore::SetStride(int stride) {
  if (stride == stride_) return;
  if (size_ != 0 || !pending_.keys.empty()) {
    throw InternalError("HistoryStore::SetStride on a non-empty store");
  }
  stride_ = stride;
}

namespace {
// Entries are handled in chunks of this many, which the threads share; no result depends on
// the cut.
constexpr std::size_t kChunk = 8192;
}  // namespace

void HistoryStore::Detach(const collision::KeyView& keys) {
  if (size_ == 0) return;
  if (keys.size() != size_) {
    throw InternalError("HistoryStore::Detach: the keys are not those of the store");
  }
  const std::size_t stride = static_cast<std::size_t>(stride_);
  const auto n_chunks = static_cast<std::int64_t>((size_ + kChunk - 1) / kChunk);
  // The active entries of each chunk are counted, then copied to their places in order.
  std::vector<std::size_t> start(n_chunks + 1, 0);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(size_, lo + kChunk);
    start[c + 1] =
        static_cast<std::size_t>(std::count(active_.begin() + lo, active_.begin() + hi, 1));
  }
  for (std::int64_t c = 0; c < n_chunks; ++c) start[c + 1] += start[c];
  Entries aside;
  aside.keys.resize(start[n_chunks]);
  aside.values.resize(start[n_chunks] * stride);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(size_, lo + kChunk);
    std::size_t to = start[c];
    for (std::size_t i = lo; i < hi; ++i) {
      if (!active_[i]) continue;
      aside.keys[to] = keys[i];
      std::copy_n(values_.data() + i * stride, stride, aside.values.data() + to * stride);
      ++to;
    }
  }
  decltype(values_)().swap(values_);
  decltype(active_)().swap(active_);
  size_ = 0;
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
  if (size_ != 0) throw InternalError("HistoryStore::Remap: Detach first");
  const std::size_t n = keys.size();
  const std::size_t stride = static_cast<std::size_t>(stride_);
  const std::vector<collision::PairKey>& old = pending_.keys;
  // Fresh buffers, filled on the threads (no serial zeroing first).
  values_.resize(n * stride);
  active_.resize(n);
  // Each new key looks for itself among the entries set aside (sorted): a merge, cut into chunks
  // of the new list that start with a binary search among them.
  const auto n_chunks = static_cast<std::int64_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(n, lo + kChunk);
    std::size_t i =
        static_cast<std::size_t>(std::lower_bound(old.begin(), old.end(), keys[lo]) - old.begin());
    for (std::size_t j = lo; j < hi; ++j) {
      const collision::PairKey key = keys[j];
      while (i < old.size() && old[i] < key) ++i;
      double* to = values_.data() + j * stride;
      if (i < old.size() && old[i] == key) {
        std::copy_n(pending_.values.data() + i * stride, stride, to);
        active_[j] = 1;
      } else {
        std::fill_n(to, stride, 0.0);
        active_[j] = 0;
      }
    }
  }
  size_ = n;
  pending_ = {};
}

void HistoryStore::Reset(std::size_t i) {
  std::fill_n(values_.data() + i * stride_, stride_, 0.0);
  active_[i] = 0;
}

std::size_t HistoryStore::NumActive() const {
  return static_cast<std::size_t>(std::count(active_.begin(), active_.end(), 1));
}

HistoryStore::Entries HistoryStore::ActiveEntries(const collision::KeyView& keys) const {
  if (size_ == 0) return pending_;
  if (keys.size() != size_) {
    throw InternalError("HistoryStore::ActiveEntries: the keys are not those of the store");
  }
  Entries e;
  for (std::size_t i = 0; i < size_; ++i) {
    if (!active_[i]) continue;
    e.keys.push_back(keys[i]);
    e.values.insert(e.values.end(), values_.begin() + i * stride_,
                    values_.begin() + (i + 1) * stride_);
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

}  // namespace seedbed::contact
