// Stable identity of a contact between two spheres, or a sphere and a geometry element, used to
// carry contact history across neighbour-list rebuilds and checkpoints.
//
// A sphere is named by its clump's id (not its index, which changes when clumps are removed) and
// its index within the clump. Keys sort by the interaction class first (the material pair, which
// selects the contact model) so that each class occupies one contiguous range of the lists.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace seedbed::collision {

inline constexpr std::uint64_t kGeometryKeyBit = std::uint64_t{1} << 63;

constexpr std::uint64_t SphereKey(std::uint64_t clump_id, std::uint32_t local) {
  return (clump_id << 8) | local;
}
constexpr std::uint64_t GeometryKey(std::uint32_t geometry_index) {
  return kGeometryKeyBit | (std::uint64_t{geometry_index} << 8);
}

// 16 bytes: the class and side a share one word (the class in its top 16 bits, side a's key in
// the lower 48, so clump ids below 2^40), and keys compare as (pair_class, a, b).
class PairKey {
 public:
  static constexpr int kClassShift = 48;
  static constexpr std::uint64_t kSideMask = (std::uint64_t{1} << kClassShift) - 1;

  constexpr PairKey() = default;
  constexpr PairKey(std::uint32_t pair_class, std::uint64_t a, std::uint64_t b)
      : class_and_a_((std::uint64_t{pair_class} << kClassShift) | (a & kSideMask)), b_(b) {}

  // Interaction class (material pair).
  constexpr std::uint32_t pair_class() const {
    return static_cast<std::uint32_t>(class_and_a_ >> kClassShift);
  }
  // SphereKey of the sphere on side a (the lower clump id).
  constexpr std::uint64_t a() const { return class_and_a_ & kSideMask; }
  // SphereKey of side b, or GeometryKey.
  constexpr std::uint64_t b() const { return b_; }
  auto operator<=>(const PairKey&) const = default;

 private:
  std::uint64_t class_and_a_ = 0;
  std::uint64_t b_ = 0;
};
static_assert(sizeof(PairKey) == 16);

// The keys of a list, by index: stored ones, or computed from the pairs on demand (the sphere
// pairs' keys are not stored: 16 bytes per pair). Holds pointers only; what it was made from
// must outlive it.
class KeyView {
 public:
  using Fn = PairKey (*)(const void* a, const void* b, std::size_t i);
  KeyView(std::span<const PairKey> keys)  // NOLINT: implicit, like a span
      : size_(keys.size()), a_(keys.data()), fn_(&Stored) {}
  KeyView(const std::vector<PairKey>& keys)  // NOLINT
      : KeyView(std::span<const PairKey>(keys)) {}
  KeyView(std::size_t size, const void* a, const void* b, Fn fn)
      : size_(size), a_(a), b_(b), fn_(fn) {}

  std::size_t size() const { return size_; }
  PairKey operator[](std::size_t i) const { return fn_(a_, b_, i); }
  std::vector<PairKey> ToVector() const {
    std::vector<PairKey> out(size_);
    for (std::size_t i = 0; i < size_; ++i) out[i] = (*this)[i];
    return out;
  }

 private:
  static PairKey Stored(const void* a, const void*, std::size_t i) {
    return static_cast<const PairKey*>(a)[i];
  }
  std::size_t size_;
  const void* a_;
  const void* b_ = nullptr;
  Fn fn_;
};

// An array kept entry for entry beside the sphere pair list (the contact history), taken along
// as NeighborList::BuildPartial rearranges the list in place, so it need not be set aside and
// looked up again by key. The calls come in this order: Dropped for every old pair that is not
// kept (ascending k, so ascending keys), and SetAside with the key of each one Dropped asked
// for; Move for each kept pair moved to the front (to < from, ascending); Resize to the new
// size; then from the back, Move for kept pairs (to > from) and Fresh for the new pairs
// (descending keys); Done last.
class PairFollower {
 public:
  virtual ~PairFollower() = default;
  // Old pair k is dropped; true asks for its key (SetAside follows).
  virtual bool Dropped(std::size_t k) = 0;
  virtual void SetAside(const PairKey& key) = 0;
  virtual void Move(std::size_t from, std::size_t to) = 0;
  virtual void Resize(std::size_t n) = 0;
  // Entry `to` is the new pair of `key`, which may be one Dropped (its clumps moved).
  virtual void Fresh(std::size_t to, const PairKey& key) = 0;
  virtual void Done() = 0;
};

}  // namespace seedbed::collision
