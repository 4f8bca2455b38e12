// Per-contact history (DESIGN decision 4), keyed by the sphere-pair key, kept for the touching
// pairs only.
//
// The store mirrors a sorted key list (the neighbour list's, through a KeyView: the sphere
// pairs' keys are computed from the pairs, not stored) without a copy of it: entry i belongs to
// keys[i]. An entry is active while its contact touches; only then does it hold `stride`
// doubles, at a place of a lazily mapped buffer (a third of a settled bed's pairs touch, so the
// other two thirds cost 4 bytes each). The force pass activates an entry when its contact
// starts (its slots start at zero) and deactivates it as soon as the contact separates, so a
// contact that ends and starts again begins afresh. Places are taken on the threads as contacts
// start, so where an entry lies depends on the schedule; its values never do, and every reader
// goes by entry index.
//
// Before the list is rebuilt, Detach(keys) sets the active entries aside with their keys and
// frees the rest; after it, Remap(new keys) places them by a merge of the two sorted lists, so
// the history of a contact survives neighbour-list rebuilds. Places left behind by contacts
// that ended are given up at the next rebuild, or by Prepare() when they outnumber the active
// entries.
//
// A partial rebuild, which rearranges the list in place, takes the store along instead
// (Follower): the entries move with their pairs, only the active entries of the pairs it drops
// are set aside (their places and keys) for the new pairs to find, and the values stay where
// they are.
//
// Checkpoints carry only active entries (ActiveEntries()); Restore() hands them back, Detach()
// sets them aside with the active ones, and the next Remap() places them.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "seedbed/collision/contact_key.h"
#include "seedbed/core/lazy_array.h"

namespace seedbed::contact {

class HistoryStore {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  explicit HistoryStore(int stride = 0) : stride_(stride) {}
  HistoryStore(const HistoryStore& other);
  HistoryStore& operator=(const HistoryStore& other);

  void SetStride(int stride);
  int stride() const { return stride_; }
  std::size_t size() const { return slot_.size(); }

  // Sets the active entries aside with their keys (`keys` is the list the store mirrors, of
  // size()), with any restored entries (which win over an entry of the same key), and frees the
  // buffers: size() becomes 0 until the next Remap. Nothing to do when the store is already
  // empty (restored entries stay set aside).
  void Detach(const collision::KeyView& keys);
  // Mirrors `keys` (strictly increasing) from an empty store: the entries set aside go to their
  // keys; those whose key is absent from `keys` are dropped (they were separated by more than
  // the skin, so they cannot be touching).
  void Remap(const collision::KeyView& keys);

  // Whether a Follower can take the store along a rebuild of its list of `list_size` pairs:
  // it mirrors that list and has no restored entries waiting.
  bool CanFollow(std::size_t list_size) const {
    return pending_.keys.empty() && slot_.size() == list_size;
  }
  class Follower;

  // Before a force pass (one thread): room for every entry to start a contact in the pass, and
  // the places of ended contacts given up when they outnumber the active entries.
  void Prepare();
  bool Active(std::size_t i) const { return slot_[i] != kNone; }
  // The slots of an active entry.
  double* Slots(std::size_t i) { return values_.data() + std::size_t{slot_[i]} * stride_; }
  const double* Slots(std::size_t i) const {
    return values_.data() + std::size_t{slot_[i]} * stride_;
  }
  // Makes entry i active (its slots zero when it was not) and returns its slots. Safe on the
  // threads for distinct i, after Prepare().
  double* Activate(std::size_t i);
  // Deactivates entry i (its contact ended): the next Activate starts it at zero.
  void Reset(std::size_t i);
  std::size_t NumActive() const;
  // Places handed out in the buffer since it was last made (active entries and ended ones).
  std::size_t PlacesUsed() const { return used_.load(); }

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
  // Places the active entries (slot_ into `from`, `active` of them) at the front of a fresh
  // buffer with room for `room` more, and renumbers slot_.
  void PackActive(const LazyArray<double>& from, std::size_t active, std::size_t room);
  void Reserve(std::size_t entries);

  int stride_;
  std::vector<std::uint32_t> slot_;      // per entry of the list: its place, or kNone
  LazyArray<double> values_;             // places x stride
  std::size_t capacity_ = 0;             // places values_ has room for
  std::atomic<std::uint32_t> used_{0};   // places handed out
  std::atomic<std::int64_t> active_{0};  // active entries
  Entries pending_;                      // set aside by Detach or Restore, placed by Remap
};

// Takes a store (CanFollow) along NeighborList::BuildPartial. The active entries of dropped
// pairs whose key is not among the new pairs end; their places are given up by Prepare().
class HistoryStore::Follower final : public collision::PairFollower {
 public:
  explicit Follower(HistoryStore& store) : h_(store) {}
  bool Dropped(std::size_t k) override;
  void SetAside(const collision::PairKey& key) override { aside_keys_.push_back(key); }
  void Move(std::size_t from, std::size_t to) override { h_.slot_[to] = h_.slot_[from]; }
  void Resize(std::size_t n) override;
  void Fresh(std::size_t to, const collision::PairKey& key) override;
  void Done() override;

 private:
  HistoryStore& h_;
  std::vector<collision::PairKey> aside_keys_;  // of the dropped active entries, ascending
  std::vector<std::uint32_t> aside_places_;
  std::size_t next_ = 0;  // aside entries below next_ may still be found
  std::size_t matched_ = 0;
};

}  // namespace seedbed::contact
