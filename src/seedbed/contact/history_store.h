// Per-contact history in one flat buffer (DESIGN decision 4), keyed by the sphere-pair key.
//
// The store mirrors a sorted key list (the neighbour list's, through a KeyView: the sphere
// pairs' keys are computed from the pairs, not stored) without a copy of it: entry i belongs to
// keys[i] and has `stride` doubles plus an "active" flag. Before the list is rebuilt,
// Detach(keys) sets the active entries aside with their keys (a third of the entries of a
// settled bed) and frees the rest; after it, Remap(new keys) places them by a merge of the two
// sorted lists, so the history of a contact survives neighbour-list rebuilds; entries of new
// keys start inactive and zeroed. The force pass zeroes and deactivates an entry as soon as its
// contact separates, so a contact that ends and starts again begins afresh.
//
// Checkpoints carry only active entries (ActiveEntries()); Restore() hands them back, Detach()
// sets them aside with the active ones, and the next Remap() places them.
#pragma once

#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <utility>
#include <vector>

#include "seedbed/collision/contact_key.h"

namespace seedbed::contact {

// An allocator whose vectors leave new elements of trivial types uninitialized (every element
// is written before it is read): Remap fills a fresh buffer on the threads, with no serial
// zeroing first.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  using std::allocator<T>::allocator;
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

class HistoryStore {
 public:
  explicit HistoryStore(int stride = 0) : stride_(stride) {}

  void SetStride(int stride);
  int stride() const { return stride_; }
  std::size_t size() const { return size_; }

  // Sets the active entries aside with their keys (`keys` is the list the store mirrors, of
  // size()), with any restored entries (which win over an entry of the same key), and frees the
  // buffers: size() becomes 0 until the next Remap. Nothing to do when the store is already
  // empty (restored entries stay set aside).
  void Detach(const collision::KeyView& keys);
  // Mirrors `keys` (strictly increasing) from an empty store: the entries set aside go to their
  // keys; those whose key is absent from `keys` are dropped (they were separated by more than
  // the skin, so they cannot be touching).
  void Remap(const collision::KeyView& keys);

  double* Slots(std::size_t i) { return values_.data() + i * stride_; }
  const double* Slots(std::size_t i) const { return values_.data() + i * stride_; }
  bool Active(std::size_t i) const { return active_[i] != 0; }
  void SetActive(std::size_t i) { active_[i] = 1; }
  // Zeroes the slots and clears the flag.
  void Reset(std::size_t i);
  std::size_t NumActive() const;

  struct Entries {
    std::vector<collision::PairKey> keys;
    std::vector<double> values;  // keys.size() * stride
  };
  // The active entries (`keys` as for Detach), and those set aside and not yet placed.
  Entries ActiveEntries(const collision::KeyView& keys) const;
  // Entries to place at the next Remap (after loading a checkpoint); until then the store keeps
  // mirroring its list. Throws seedbed::Error if the value count does not match keys x stride or
  // the keys are not sorted.
  void Restore(Entries entries);

 private:
  int stride_;
  std::size_t size_ = 0;
  std::vector<double, UninitializedAllocator<double>> values_;
  std::vector<std::uint8_t, UninitializedAllocator<std::uint8_t>> active_;
  Entries pending_;  // set aside by Detach or Restore, placed by Remap
};

}  // namespace seedbed::contact
