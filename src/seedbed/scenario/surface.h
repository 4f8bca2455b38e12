// The soil surface, defined the way a profilometer with a finite footprint sees it.
//
// At a point (x, y) the surface height is the height of the bottom of a ball of radius `ball`
// (default 5 mm, half the primary clod size) lowered vertically onto the packing until it
// touches a sphere: for every sphere i within reach, the ball centre comes to rest at
// z_i + sqrt((ball + r_i)^2 - d_i^2), d_i the horizontal distance. Sampling this on a grid gives
// the surface map; its median over a region is the surface height of that region — robust to
// the odd clod sticking out and to the pits between clods, unlike the highest or mean sphere top.
// The compaction depth h = 0 is the median surface height of the bed before the pass.
#pragma once

#include <vector>

#include "seedbed/particles/particle_store.h"

namespace seedbed::scenario {

struct SurfaceMap {
  double x0 = 0, y0 = 0;  // centre of cell (0, 0) [m]
  double dx = 0, dy = 0;  // [m]
  int nx = 0, ny = 0;
  std::vector<double> height;  // [m], row-major (iy * nx + ix); floor height where empty
  double At(int ix, int iy) const { return height[iy * nx + ix]; }
  // Median over the cells whose centre lies in [x_lo, x_hi] (all cells if x_lo >= x_hi).
  double Median(double x_lo = 0, double x_hi = 0) const;
  double Percentile(double p, double x_lo = 0, double x_hi = 0) const;
};

struct SurfaceOptions {
  double ball_radius = 0.005;  // [m]
  double spacing = 0.005;      // grid spacing [m]
  double floor = 0;            // height returned where no sphere is in reach [m]
  int periodic_axis = -1;      // 1 for y periodic
  double period = 0;           // [m]
  // If not empty, one entry per clump: only the clumps with a nonzero entry make the surface
  // (World::SupportedClumps leaves out clods in the air).
  std::vector<char> include_clump;
};

// Surface height at each grid point over [x_lo, x_hi] x [y_lo, y_hi].
SurfaceMap MeasureSurface(const particles::ParticleStore& store, double x_lo, double x_hi,
                          double y_lo, double y_hi, const SurfaceOptions& options);
// Surface height under one point.
double SurfaceHeightAt(const particles::ParticleStore& store, double x, double y,
                       const SurfaceOptions& options);

}  // namespace seedbed::scenario
