#include "seedbed/contact/history_store.h"

#include <algorithm>

#include "seedbed/core/error.h"

namespace seedbed::contact {

void HistoryStore::SetStride(int stride) {
  if (stride == stride_) return;
  if (!keys_.empty()) throw InternalError("HistoryStore::SetStride on a non-empty store");
  stride_ = stride;
}

void HistoryStore::Remap(std::span<const collision::PairKey> keys) {
  const std::size_t n = keys.size();
  const std::size_t stride = static_cast<std::size_t>(stride_);
  // Fresh buffers, filled below (the old ones are freed at the end: keeping them for the next
  // remap would add their size to the peak memory of everything else).
  decltype(values_) values(n * stride);
  decltype(active_) active(n);
  // Each new key looks for itself in the old (sorted) list: a merge, cut into chunks of the new
  // list that start with a binary search in the old one, so the threads share it. The result
  // does not depend on the cut.
  constexpr std::size_t kChunk = 8192;
  const auto n_chunks = static_cast<std::int64_t>((n + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    const std::size_t hi = std::min(n, lo + kChunk);
    std::size_t i = static_cast<std::size_t>(
        std::lower_bound(keys_.begin(), keys_.end(), keys[lo]) - keys_.begin());
    for (std::size_t j = lo; j < hi; ++j) {
      while (i < keys_.size() && keys_[i] < keys[j]) ++i;
      double* to = values.data() + j * stride;
      if (i < keys_.size() && keys_[i] == keys[j] && active_[i]) {
        std::copy_n(values_.data() + i * stride, stride, to);
        active[j] = 1;
      } else {
        std::fill_n(to, stride, 0.0);
        active[j] = 0;
      }
    }
  }
  values_.swap(values);
  active_.swap(active);
  keys_.resize(n);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t c = 0; c < n_chunks; ++c) {
    const std::size_t lo = static_cast<std::size_t>(c) * kChunk;
    std::copy(keys.begin() + lo, keys.begin() + std::min(n, lo + kChunk), keys_.begin() + lo);
  }
  // Restored entries (after a checkpoint) go to their keys.
  if (!pending_.keys.empty()) {
    std::size_t j = 0;
    for (std::size_t i = 0; i < pending_.keys.size(); ++i) {
      while (j < n && keys_[j] < pending_.keys[i]) ++j;
      if (j == n) break;
      if (keys_[j] == pending_.keys[i]) {
        std::copy_n(pending_.values.data() + i * stride, stride, values_.data() + j * stride);
        active_[j] = 1;
      }
    }
    pending_ = {};
  }
}

void HistoryStore::Reset(std::size_t i) {
  std::fill_n(values_.data() + i * stride_, stride_, 0.0);
  active_[i] = 0;
}

std::size_t HistoryStore::NumActive() const {
  return static_cast<std::size_t>(std::count(active_.begin(), active_.end(), 1));
}

HistoryStore::Entries HistoryStore::ActiveEntries() const {
  Entries e;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (!active_[i]) continue;
    e.keys.push_back(keys_[i]);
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
