#include "seedbed/dynamics/integrator.h"

#include <cmath>

namespace seedbed::dynamics {

void AccumulatePairForces(const collision::Incidence& incidence,
                          const contact::PairForces& sphere_forces,
                          const contact::PairForces& geometry_forces,
                          particles::ParticleStore& store) {
  const int n = static_cast<int>(store.NumClumps());
#pragma omp parallel for schedule(static) if (n > 2000)
  for (int i = 0; i < n; ++i) {
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    for (int e = incidence.offsets[i]; e < incidence.offsets[i + 1]; ++e) {
      const std::uint32_t entry = incidence.entries[e];
      const std::uint32_t k = entry >> 2;
      switch (entry & 3u) {
        case 0:
          f -= sphere_forces.force[k];
          t += sphere_forces.torque_a[k];
          break;
        case 1:
          f += sphere_forces.force[k];
          t += sphere_forces.torque_b[k];
          break;
        default:
          f -= geometry_forces.force[k];
          t += geometry_forces.torque_a[k];
          break;
      }
    }
    store.force[i] = f;
    store.torque[i] = t;
  }
}

namespace {

// Rotation about body axis k by angle phi as a quaternion.
Quat AxisRotation(int k, double phi) {
  const double s = std::sin(0.5 * phi), c = std::cos(0.5 * phi);
  Quat q(c, 0, 0, 0);
  q.vec()[k] = s;
  return q;
}

}  // namespace

void RotateFree(Quat& q, const Vec3& inertia, const Vec3& angular_momentum, double dt) {
  if (inertia.x() == inertia.y() && inertia.y() == inertia.z()) {
    const Vec3 w = angular_momentum / inertia.x();
    const double angle = w.norm() * dt;
    if (angle > 0) q = Quat(Eigen::AngleAxisd(angle, w / w.norm())) * q;
    q.normalize();
    return;
  }
  // Body-frame angular momentum; each sub-step rotates the body about principal axis k by
  // phi = pi_k h / I_k, which rotates pi (seen from the body) by -phi about the same axis.
  Vec3 pi = q.conjugate() * angular_momentum;
  static constexpr int kAxis[5] = {0, 1, 2, 1, 0};
  static constexpr double kFraction[5] = {0.5, 0.5, 1.0, 0.5, 0.5};
  for (int s = 0; s < 5; ++s) {
    const int k = kAxis[s];
    const double phi = pi[k] / inertia[k] * dt * kFraction[s];
    const Quat r = AxisRotation(k, phi);
    q = q * r;
    pi = r.conjugate() * pi;
  }
  q.normalize();
}

void Integrate(particles::ParticleStore& store, const Vec3& gravity, double dt) {
  const int n = static_cast<int>(store.NumClumps());
#pragma omp parallel for schedule(static) if (n > 1000)
  for (int i = 0; i < n; ++i) {
    store.velocity[i] += (store.force[i] * store.inv_mass[i] + gravity) * dt;
    store.position[i] += store.velocity[i] * dt;
    store.angular_momentum[i] += store.torque[i] * dt;
    RotateFree(store.orientation[i], store.inertia[i], store.angular_momentum[i], dt);
    store.angular_velocity[i] = store.AngularVelocityOf(static_cast<int>(i));
  }
}

}  // namespace seedbed::dynamics
