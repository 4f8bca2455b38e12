// Rigid-clump time integration.
//
// Translation: symplectic (semi-implicit) Euler, v += (F/m + g) dt, x += v dt, with the forces
// of the current positions and velocities. It is the position-Verlet/leapfrog family: second
// order in positions, symplectic, and it needs nothing but the state (x, v) to restart.
//
// Rotation: angular momentum L (world frame) is kicked by the torque, L += tau dt, then by the
// rolling resistance, applied against the spin L gives and never reversing it
// (dynamics/rolling_resistance.h); then the clump rotates freely for dt with the symmetric
// splitting of the free rigid body into rotations about its principal axes, R1(dt/2) R2(dt/2)
// R3(dt) R2(dt/2) R1(dt/2) (Dullweber, Leimkuhler and McLachlan 1997, the NO_SQUISH scheme of
// Miller et al. 2002). Each sub-rotation is exact, so L is conserved to rounding without torque and
// the kinetic energy error stays bounded (O(dt^2), no drift). The gyroscopic term is contained in
// the free rotation. Spheres (equal moments) rotate exactly about w = L / I. Angular velocity is
// always derived, w = R I^-1 R^T L.
//
// Everything is per clump with no shared writes, so results do not depend on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "seedbed/collision/neighbor_list.h"
#include "seedbed/contact/force_pass.h"
#include "seedbed/particles/particle_store.h"

namespace seedbed::dynamics {

// What the step after this one needs to know about the new positions.
struct AdvanceChecks {
  const std::vector<Vec3>* sphere_reference = nullptr;  // sphere centres at the last full build
  double limit2 = 0;                                    // (half the skin)^2 [m^2]
  collision::Aabb domain;                               // clumps must stay inside (COM)
  int periodic_axis = -1;                               // not checked along this axis
};
struct AdvanceFlags {
  bool moved = false;   // some sphere moved more than half the skin since the last build
  bool exited = false;  // some clump left the domain
};

// Which sphere pairs each thread of AdvanceClumps visits: the runs [begin, end) of pair indices
// with a clump of the thread's block on either side, found by each thread once per neighbour
// list (the pair results' generation) and thread count, so that a thread does not step through
// the pairs of the other threads' clumps at every step.
struct PairRuns {
  std::int64_t generation = -1;      // of the pair results the runs were found for
  std::vector<std::int32_t> bounds;  // the threads' first clumps the runs were found for
  std::vector<std::vector<std::array<std::int32_t, 2>>> of_thread;
};

// The dynamics stage in one pass over the clumps (one parallel region per step): the pair
// results of each clump summed in pair order into store.force / store.torque / store.rolling,
// the integration, the new sphere centres, and the checks the next step needs. With `runs`
// (kept by the caller from step to step) each thread visits only the pairs of its clumps; the
// sums are the same bits either way. With `shares` (those the force pass used), the threads take
// the clumps by them and report their time to them; without, even shares. The clumps with
// frozen[i] != 0 (per clump; null: none) stay where they are, at rest.
AdvanceFlags AdvanceClumps(std::span<const collision::SpherePair> pairs,
                           std::span<const collision::GeometryPair> gpairs,
                           const contact::SphereForces& sphere_forces,
                           const contact::GeometryForces& geometry_forces, const Vec3& gravity,
                           double dt, const AdvanceChecks& checks, particles::ParticleStore& store,
                           PairRuns* runs = nullptr, contact::ClumpShares* shares = nullptr,
                           const std::uint8_t* frozen = nullptr);

// Free rotation of one body for dt: updates q (body -> world) with L fixed; inv_inertia holds the
// inverse principal moments. Exposed for tests.
void RotateFree(Quat& q, const Vec3& inv_inertia, const Vec3& angular_momentum, double dt);

}  // namespace seedbed::dynamics
