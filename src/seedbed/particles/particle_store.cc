#include "seedbed/particles/particle_store.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"

namespace seedbed::particles {

namespace {
bool Finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
}  // namespace

void ParticleStore::Reserve(std::size_t clumps, std::size_t spheres) {
  id.reserve(clumps);
  position.reserve(clumps);
  orientation.reserve(clumps);
  velocity.reserve(clumps);
  angular_momentum.reserve(clumps);
  angular_velocity.reserve(clumps);
  force.reserve(clumps);
  torque.reserve(clumps);
  rolling.reserve(clumps);
  mass.reserve(clumps);
  inv_mass.reserve(clumps);
  inertia.reserve(clumps);
  inv_inertia.reserve(clumps);
  bounding_radius.reserve(clumps);
  type.reserve(clumps);
  material.reserve(clumps);
  scale.reserve(clumps);
  first_sphere.reserve(clumps + 1);
  sphere_offset.reserve(spheres);
  sphere_radius.reserve(spheres);
  sphere_clump.reserve(spheres);
  sphere_local.reserve(spheres);
  sphere_world.reserve(spheres);
}

int ParticleStore::AddClump(const ClumpSpec& s) {
  const std::size_t index = NumClumps();
  auto fail = [&](const auto&... what) { Fail("clump ", index, ": ", what...); };
  if (s.sphere_centres.empty()) fail("has no spheres");
  if (s.sphere_centres.size() != s.sphere_radii.size()) fail("centre and radius counts differ");
  if (s.sphere_centres.size() > 255) fail("has more than 255 spheres");
  for (std::size_t k = 0; k < s.sphere_radii.size(); ++k) {
    if (!(s.sphere_radii[k] > 0) || !std::isfinite(s.sphere_radii[k])) {
      fail("sphere ", k, " radius = ", s.sphere_radii[k], ": must be finite and > 0");
    }
    if (!Finite(s.sphere_centres[k])) fail("sphere ", k, " centre is not finite");
  }
  if (!(s.mass > 0) || !std::isfinite(s.mass)) fail("mass = ", s.mass, ": must be finite and > 0");
  if (!(s.inertia.minCoeff() > 0) || !Finite(s.inertia)) fail("principal moments must be > 0");
  if (!Finite(s.position) || !Finite(s.velocity) || !Finite(s.angular_velocity)) {
    fail("position or velocity is not finite");
  }
  if (first_sphere.empty()) first_sphere.push_back(0);

  Quat q = s.orientation.normalized();
  id.push_back(next_id_++);
  position.push_back(s.position);
  orientation.push_back(q);
  velocity.push_back(s.velocity);
  Mat3 r = q.toRotationMatrix();
  Vec3 l_body = s.inertia.cwiseProduct(r.transpose() * s.angular_velocity);
  angular_momentum.push_back(r * l_body);
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  rolling.push_back(0.0);
  mass.push_back(s.mass);
  inv_mass.push_back(1.0 / s.mass);
  inertia.push_back(s.inertia);
  inv_inertia.push_back(s.inertia.cwiseInverse());
  type.push_back(s.type);
  material.push_back(s.material);
  scale.push_back(s.scale);
  double bound = 0;
  for (std::size_t k = 0; k < s.sphere_radii.size(); ++k) {
    sphere_offset.push_back(s.sphere_centres[k]);
    sphere_radius.push_back(s.sphere_radii[k]);
    sphere_clump.push_back(static_cast<std::int32_t>(index));
    sphere_local.push_back(static_cast<std::uint8_t>(k));
    sphere_world.push_back({s.position + r * s.sphere_centres[k], s.sphere_radii[k]});
    bound = std::max(bound, s.sphere_centres[k].norm() + s.sphere_radii[k]);
  }
  bounding_radius.push_back(bound);
  first_sphere.push_back(static_cast<std::int32_t>(sphere_radius.size()));
  angular_velocity[index] = AngularVelocityOf(static_cast<int>(index));
  return static_cast<int>(index);
}

std::vector<int> ParticleStore::RemoveIf(const std::function<bool(int)>& remove) {
  const int n = static_cast<int>(NumClumps());
  std::vector<int> map(n, -1);
  int out = 0;
  int sphere_out = 0;
  for (int i = 0; i < n; ++i) {
    if (remove(i)) continue;
    map[i] = out;
    const int s0 = first_sphere[i], s1 = first_sphere[i + 1];
    if (out != i) {
      id[out] = id[i];
      position[out] = position[i];
      orientation[out] = orientation[i];
      velocity[out] = velocity[i];
      angular_momentum[out] = angular_momentum[i];
      angular_velocity[out] = angular_velocity[i];
      force[out] = force[i];
      torque[out] = torque[i];
      rolling[out] = rolling[i];
      mass[out] = mass[i];
      inv_mass[out] = inv_mass[i];
      inertia[out] = inertia[i];
      inv_inertia[out] = inv_inertia[i];
      bounding_radius[out] = bounding_radius[i];
      type[out] = type[i];
      material[out] = material[i];
      scale[out] = scale[i];
    }
    first_sphere[out] = sphere_out;
    for (int s = s0; s < s1; ++s, ++sphere_out) {
      sphere_offset[sphere_out] = sphere_offset[s];
      sphere_radius[sphere_out] = sphere_radius[s];
      sphere_clump[sphere_out] = out;
      sphere_local[sphere_out] = sphere_local[s];
      sphere_world[sphere_out] = sphere_world[s];
    }
    ++out;
  }
  auto shrink = [](auto& v, std::size_t size) { v.resize(size); };
  for (auto* v : {&position, &velocity, &angular_momentum, &angular_velocity, &force, &torque,
                  &inertia, &inv_inertia}) {
    shrink(*v, out);
  }
  shrink(id, out);
  shrink(orientation, out);
  shrink(rolling, out);
  shrink(mass, out);
  shrink(inv_mass, out);
  shrink(bounding_radius, out);
  shrink(type, out);
  shrink(material, out);
  shrink(scale, out);
  first_sphere.resize(out + 1);
  first_sphere[out] = sphere_out;
  shrink(sphere_offset, sphere_out);
  shrink(sphere_radius, sphere_out);
  shrink(sphere_clump, sphere_out);
  shrink(sphere_local, sphere_out);
  shrink(sphere_world, sphere_out);
  return map;
}

void ParticleStore::UpdateSphereWorld() {
  const int n = static_cast<int>(NumClumps());
#pragma omp parallel for schedule(static) if (n > 2000)
  for (int i = 0; i < n; ++i) UpdateClumpSpheres(i);
}

void ParticleStore::CheckFinite() const {
  for (std::size_t i = 0; i < NumClumps(); ++i) {
    if (!Finite(position[i]) || !Finite(velocity[i]) || !Finite(angular_momentum[i])) {
      Fail("clump id ", id[i], " has a non-finite state (position ", position[i].transpose(),
           "): the simulation became unstable; reduce the time step");
    }
  }
}

double ParticleStore::MaxSphereRadius() const {
  return sphere_radius.empty() ? 0 : *std::max_element(sphere_radius.begin(), sphere_radius.end());
}
double ParticleStore::MinSphereRadius() const {
  return sphere_radius.empty() ? 0 : *std::min_element(sphere_radius.begin(), sphere_radius.end());
}
double ParticleStore::MaxBoundingRadius() const {
  return bounding_radius.empty()
             ? 0
             : *std::max_element(bounding_radius.begin(), bounding_radius.end());
}

}  // namespace seedbed::particles
