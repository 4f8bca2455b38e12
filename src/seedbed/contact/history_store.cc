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
  std::vector<double> values(keys.size() * stride_, 0.0);
  std::vector<std::uint8_t> active(keys.size(), 0);
  // Merge of the old (sorted) keys and the pending restored entries into the new list.
  auto place = [&](const std::vector<collision::PairKey>& from, auto get_values, auto is_active) {
    std::size_t j = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
      if (!is_active(i)) continue;
      while (j < keys.size() && keys[j] < from[i]) ++j;
      if (j == keys.size()) break;
      if (keys[j] == from[i]) {
        std::copy_n(get_values(i), stride_, values.data() + j * stride_);
        active[j] = 1;
      }
    }
  };
  place(
      keys_, [&](std::size_t i) { return values_.data() + i * stride_; },
      [&](std::size_t i) { return active_[i] != 0; });
  if (!pending_.keys.empty()) {
    place(
        pending_.keys, [&](std::size_t i) { return pending_.values.data() + i * stride_; },
        [](std::size_t) { return true; });
    pending_ = {};
  }
  keys_.assign(keys.begin(), keys.end());
  values_ = std::move(values);
  active_ = std::move(active);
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
