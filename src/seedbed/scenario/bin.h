// The soil bin of the compaction scenario (SPEC section 4): x is the travel direction, y the
// roller axis (periodic: a representative slice of the 1100 mm roller), z up from the floor.
//
//   bed:
//     length_m: 0.8        # along the travel direction
//     width_m: 0.06        # periodic slice across the roller axis
//     depth_m: 0.15        # fill height of the settled bed
//     wall_material: steel
//     periodic: true       # false: walls at y = 0 and y = width (the paper's full bin)
//
// The bin derives the `domain` (unless given) and adds its walls (floor, the two end walls, and
// the side walls when not periodic) to the world after any geometry of the config.
#pragma once

#include <string>

#include "seedbed/core/config.h"
#include "seedbed/dynamics/world.h"

namespace seedbed::scenario {

class Scene;

struct BinOptions {
  double length = 0.8;  // [m]
  double width = 0.06;  // [m]
  double depth = 0.15;  // [m]
  bool periodic = true;
  std::string wall_material = "steel";
  static BinOptions FromConfig(const Config& bed);
  // Writes the domain into `root` if it has none: the bin with room above for the rain of clods.
  void SetDomain(const Config& root) const;
  // Adds the walls to the scene's world; returns the index of the floor.
  int AddWalls(Scene& scene) const;
};

}  // namespace seedbed::scenario
