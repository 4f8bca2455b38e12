// Stable identity of a contact between two spheres, or a sphere and a geometry element, used to
// carry contact history across neighbour-list rebuilds and checkpoints.
//
// A sphere is named by its clump's id (not its index, which changes when clumps are removed) and
// its index within the clump. Keys sort by the interaction class first (the material pair, which
// selects the contact model) so that each class occupies one contiguous range of the lists.
#pragma once

#include <compare>
#include <cstdint>

namespace seedbed::collision {

inline constexpr std::uint64_t kGeometryKeyBit = std::uint64_t{1} << 63;

constexpr std::uint64_t SphereKey(std::uint64_t clump_id, std::uint32_t local) {
  return (clump_id << 8) | local;
}
constexpr std::uint64_t GeometryKey(std::uint32_t geometry_index) {
  return kGeometryKeyBit | (std::uint64_t{geometry_index} << 8);
}

struct PairKey {
  std::uint32_t pair_class;  // interaction class (material pair)
  std::uint64_t a;           // SphereKey of the sphere on side a (the lower clump id)
  std::uint64_t b;           // SphereKey of side b, or GeometryKey
  auto operator<=>(const PairKey&) const = default;
};

}  // namespace seedbed::collision
