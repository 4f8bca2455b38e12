// ParticleStore: every clump and every child sphere of the simulation, as structure-of-arrays.
//
// A clump is a rigid body made of overlapping spheres. Its state is kept in its principal frame:
// `position` is the centre of mass, `orientation` rotates body (principal) coordinates to world
// coordinates, `inertia` holds the principal moments. Child spheres are stored contiguously per
// clump (CSR: spheres of clump i are first_sphere[i] .. first_sphere[i+1]-1) with their centres in
// body coordinates; `sphere_world` is refreshed from the clump state every step.
//
// Index vs id: an index is a position in the arrays and changes when clumps are removed; `id` is a
// clump's stable identity, used in contact keys, output and checkpoints.
//
// Units: SI (m, kg, s). Invariants are checked by Validate(), which reports the offending clump.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "seedbed/core/types.h"

namespace seedbed::particles {

// A sphere's world centre and radius, packed for the narrowphase loop (32 bytes).
struct SpherePose {
  Vec3 centre;
  double radius;
};

// What is needed to add one clump. Sphere centres are in the body (principal) frame.
struct ClumpSpec {
  std::vector<Vec3> sphere_centres;  // [m], body frame, centre of mass at the origin
  std::vector<double> sphere_radii;  // [m], > 0
  double mass = 0;                   // [kg], > 0
  Vec3 inertia = Vec3::Zero();       // principal moments [kg m^2], > 0
  int type = 0;                      // template index (for output and colouring)
  int material = 0;                  // index into the interaction table's materials
  double scale = 1;                  // template scale factor (for output)
  Vec3 position = Vec3::Zero();      // centre of mass [m]
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();          // [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // world frame [rad/s]
};

class ParticleStore {
 public:
  // Appends a clump and returns its index. Throws seedbed::Error on invalid input (no spheres,
  // radius <= 0, non-finite values, mass or inertia <= 0), naming the clump.
  int AddClump(const ClumpSpec& spec);
  // Removes the clumps for which `remove(index)` is true, keeping the order of the others.
  // Returns, for every old index, its new index or -1.
  std::vector<int> RemoveIf(const std::function<bool(int)>& remove);
  void Reserve(std::size_t clumps, std::size_t spheres);

  std::size_t NumClumps() const { return position.size(); }
  std::size_t NumSpheres() const { return sphere_radius.size(); }
  std::uint64_t NextId() const { return next_id_; }
  void SetNextId(std::uint64_t next) { next_id_ = next; }

  // sphere_world[s] from the clump states, parallel over clumps.
  void UpdateSphereWorld();
  // The same for the spheres of clump i.
  void UpdateClumpSpheres(int i) {
    if (SingleCentredSphere(i)) {
      sphere_world[first_sphere[i]].centre = position[i];
      return;
    }
    PlaceSpheres(i, orientation[i].toRotationMatrix());
  }
  // World-frame angular velocity from angular momentum: w = R I^-1 R^T L.
  Vec3 AngularVelocityOf(int i) const {
    if (Isotropic(i)) return angular_momentum[i] * inv_inertia[i].x();
    return AngularVelocityOf(i, orientation[i].toRotationMatrix());
  }
  // Both after clump i moved: angular_velocity[i] = AngularVelocityOf(i) and the centres of
  // UpdateClumpSpheres(i), the same bits, with one rotation matrix for the two.
  void UpdateClumpDerived(int i) {
    if (SingleCentredSphere(i)) {
      angular_velocity[i] = AngularVelocityOf(i);
      sphere_world[first_sphere[i]].centre = position[i];
      return;
    }
    const Mat3 r = orientation[i].toRotationMatrix();
    angular_velocity[i] = AngularVelocityOf(i, r);
    PlaceSpheres(i, r);
  }
  // Throws seedbed::Error naming the first clump with a non-finite state.
  void CheckFinite() const;

  double MaxSphereRadius() const;
  double MinSphereRadius() const;
  double MaxBoundingRadius() const;

  // Clump arrays.
  std::vector<std::uint64_t> id;
  std::vector<Vec3> position;
  std::vector<Quat> orientation;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_momentum;  // world frame [kg m^2/s]
  std::vector<Vec3> angular_velocity;  // world frame [rad/s], derived from angular_momentum
  std::vector<Vec3> force;             // contact force accumulated this step [N]
  std::vector<Vec3> torque;            // contact torque about the centre of mass [N m]
  std::vector<double> rolling;         // sum of the contacts' rolling resistance [N m]
  std::vector<double> mass;
  std::vector<double> inv_mass;
  std::vector<Vec3> inertia;            // principal moments [kg m^2]
  std::vector<Vec3> inv_inertia;        // their inverses
  std::vector<double> bounding_radius;  // max over spheres of |offset| + radius [m]
  std::vector<std::int32_t> type;
  std::vector<std::int32_t> material;
  std::vector<double> scale;
  std::vector<std::int32_t> first_sphere;  // NumClumps() + 1 entries

  // Sphere arrays.
  std::vector<Vec3> sphere_offset;  // body frame [m]
  std::vector<double> sphere_radius;
  std::vector<std::int32_t> sphere_clump;
  std::vector<std::uint8_t> sphere_local;  // index within its clump
  std::vector<SpherePose> sphere_world;

 private:
  bool Isotropic(int i) const {
    const Vec3& inv = inv_inertia[i];
    return inv.x() == inv.y() && inv.y() == inv.z();
  }
  bool SingleCentredSphere(int i) const {
    const int s0 = first_sphere[i];
    return first_sphere[i + 1] - s0 == 1 && sphere_offset[s0].isZero(0.0);
  }
  // w = R I^-1 R^T L with the rotation matrix r of the clump's orientation.
  Vec3 AngularVelocityOf(int i, const Mat3& r) const {
    if (Isotropic(i)) return angular_momentum[i] * inv_inertia[i].x();
    return r * inv_inertia[i].cwiseProduct(r.transpose() * angular_momentum[i]);
  }
  void PlaceSpheres(int i, const Mat3& r) {
    for (int s = first_sphere[i]; s < first_sphere[i + 1]; ++s) {
      sphere_world[s].centre = position[i] + r * sphere_offset[s];
    }
  }
  std::uint64_t next_id_ = 0;
};

}  // namespace seedbed::particles
