// Mass properties of the UNION of a clump's spheres (overlaps counted once), per unit density:
// volume [m^3], centroid [m], inertia tensor about the centroid [m^5] and its principal frame.
// Multiply by the solid density [kg/m^3] for mass [kg] and inertia [kg m^2].
//
// Method (exact in two directions, bounded in the third):
//   Let S_i be the spheres and D_i(x) the disk in which S_i cuts the plane at abscissa x. For any
//   weight w >= 0, the integral over the union is
//       int_union w = sum_i int_{S_i} w  -  int O_w(x) dx,
//       O_w(x) = sum_i int_{D_i(x)} w  -  int_{union_i D_i(x)} w   >= 0.
//   The sphere integrals are closed forms. O_w(x) is computed exactly for each x: the area
//   moments of a union of disks follow from Green's theorem over the boundary arcs of the union
//   (circle-circle intersections, arcs covered by no other disk), integrated in closed form.
//   O_w vanishes where no two spheres overlap, so only the x-ranges of overlapping pairs are
//   integrated, split into slabs at every sphere's x_i - r_i, x_i, x_i + r_i.
//
// Error bound (guaranteed, up to floating-point rounding, for which an allowance is added):
//   Moments are taken about p0, the volume-weighted centre of the spheres. For a weight
//   w >= 0, O_w is non-decreasing in every disk radius (growing a disk adds at least as much to
//   the sum as to the union). In a slab [a, b] each disk radius rho_i(x) = sqrt(r_i^2 -
//   (x - x_i)^2) is monotone, so with rho_lo / rho_hi the smaller / larger end values
//       int_a^b O_w(rho_lo; x) dx  <=  int_a^b O_w(rho(x); x) dx  <=  int_a^b O_w(rho_hi; x) dx,
//   both sides exact (the x-dependence of w is polynomial). Squares (1, X^2, Y^2, Z^2) use this
//   directly; a product u v (X, Y, Z, XY, XZ, YZ) is written as
//   ((c u + v/c)^2 - (c u - v/c)^2) / 4 with the c > 0 that makes the enclosure narrowest.
//   The value reported for each slab is 2-point Gauss-Legendre on exact cross-sections; its
//   distance to the far end of the enclosure is the slab's error bound (the true error is
//   usually many orders of magnitude smaller). Slabs with the largest bounds are bisected until
//   the propagated bounds meet MassPropertiesOptions::rel_tol. Moment bounds are propagated by
//   interval arithmetic to the centroid and to each element of the central inertia tensor, and,
//   by Weyl's inequality, to the principal moments (Frobenius norm of the element bounds). The
//   principal axes are not bounded: they are ill-defined when two principal moments coincide.
//   A clump whose spheres do not overlap is exact (bound 0, no slabs).
//
// Cost: the bound falls like 1/(number of slabs), so the work grows like 1/rel_tol. At the
// default 1e-4, the five default templates take 0-90 ms each on one core (the 5-sphere
// "compact" one is the slowest); docs/particles.md lists the measurements.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "seedbed/core/types.h"
#include "seedbed/particles/clump_template.h"

namespace seedbed::particles {

struct MassPropertiesOptions {
  // Requested bounds: volume <= rel_tol * V, centroid <= rel_tol * (equivalent radius),
  // principal moments <= rel_tol * (largest principal moment). Must be in (0, 0.1].
  double rel_tol = 1e-4;
  // Work limit; if it is reached the result carries the (larger) bound actually achieved.
  std::size_t max_slabs = std::size_t{1} << 20;
};

// Guaranteed absolute bounds on |computed - exact|.
struct MassErrorBound {
  double volume = 0;             // [m^3]
  double centroid = 0;           // per component [m]
  double inertia = 0;            // per tensor element [m^5]
  double principal_moments = 0;  // per principal moment [m^5]
};

struct MassProperties {
  double volume = 0;                      // [m^3]
  Vec3 centroid = Vec3::Zero();           // [m], template frame
  Mat3 inertia = Mat3::Zero();            // about the centroid, template axes [m^5]
  Vec3 principal_moments = Vec3::Zero();  // ascending [m^5]
  // Columns are the principal axes in template coordinates, in the order of principal_moments,
  // forming a right-handed rotation: x_template = principal_axes * x_principal + centroid. The
  // first two axes have their largest-magnitude component positive (deterministic signs).
  Mat3 principal_axes = Mat3::Identity();
  Quat orientation = Quat::Identity();  // the same rotation
  MassErrorBound error;
  std::size_t slabs = 0;  // slabs integrated (0 when no spheres overlap)
};

// Throws Error if `spheres` is empty or a radius is not finite and > 0, or if the options are
// out of range.
MassProperties ComputeMassProperties(std::span<const Sphere> spheres,
                                     const MassPropertiesOptions& options = {});

// A template ready for the engine: re-expressed in its principal frame (centroid at the
// origin, axes along the principal axes), with its volume and principal moments.
struct PreparedTemplate {
  std::string name;
  std::vector<Sphere> spheres;            // principal frame [m]
  double volume = 0;                      // [m^3]
  Vec3 principal_moments = Vec3::Zero();  // per unit density, ascending [m^5]
  double bounding_radius = 0;             // max over spheres of |center| + radius [m]
  double scale = 1;                       // factor applied to the original template
  // Pose of the principal frame in the original template's coordinates (scaled).
  Vec3 template_centroid = Vec3::Zero();
  Quat template_orientation = Quat::Identity();
  MassErrorBound error;
};

PreparedTemplate PrepareTemplate(const ClumpTemplate& clump,
                                 const MassPropertiesOptions& options = {});
std::vector<PreparedTemplate> PrepareTemplates(const std::vector<ClumpTemplate>& templates,
                                               const MassPropertiesOptions& options = {});
// Scales lengths by s > 0: centres, radii and bounding radius x s, volume x s^3, principal
// moments x s^5 (error bounds likewise). Exact: no re-integration.
PreparedTemplate Scaled(const PreparedTemplate& prepared, double s);

// Diameter of the sphere of the same volume [m].
double EquivalentDiameter(double volume);

}  // namespace seedbed::particles
