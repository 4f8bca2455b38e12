#include "seedbed/scenario/bin.h"

#include "seedbed/core/error.h"
#include "seedbed/scenario/scene.h"

namespace seedbed::scenario {

BinOptions BinOptions::FromConfig(const Config& bed) {
  BinOptions b;
  b.length = bed.Positive("length_m", b.length);
  b.width = bed.Positive("width_m", b.width);
  b.depth = bed.Positive("depth_m", b.depth);
  b.periodic = bed.Get<bool>("periodic", b.periodic);
  b.wall_material = bed.Get<std::string>("wall_material", b.wall_material);
  return b;
}

void BinOptions::SetDomain(const Config& root) const {
  const double margin = 0.02;
  const double top = 4 * depth + 0.3;
  root.SetDefault(
      "domain", StrCat("{min: [", -margin, ", ", periodic ? 0.0 : -margin, ", ", -margin,
                       "], max: [", length + margin, ", ", periodic ? width : width + margin, ", ",
                       top, "], periodic: ", periodic ? "y" : "none", "}"));
}

int BinOptions::AddWalls(Scene& scene) const {
  dynamics::World& world = scene.world();
  const int material = scene.table().MaterialIndex(wall_material);
  auto wall = [&](const std::string& name, const Vec3& point, const Vec3& inward) {
    geometry::Geometry g;
    g.name = name;
    g.shape = geometry::Shape::Plane();
    g.orientation = OrientationFromAxis(inward);
    g.motion = geometry::Motion(point);
    g.material = material;
    return world.AddGeometry(std::move(g));
  };
  const int floor = wall("bin/floor", Vec3(0.5 * length, 0.5 * width, 0), Vec3::UnitZ());
  wall("bin/start", Vec3(0, 0.5 * width, 0), Vec3::UnitX());
  wall("bin/end", Vec3(length, 0.5 * width, 0), -Vec3::UnitX());
  if (!periodic) {
    wall("bin/side_lo", Vec3(0.5 * length, 0, 0), Vec3::UnitY());
    wall("bin/side_hi", Vec3(0.5 * length, width, 0), -Vec3::UnitY());
  }
  return floor;
}

}  // namespace seedbed::scenario
