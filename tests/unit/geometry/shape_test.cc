#include "seedbed/geometry/shape.h"

#include <gtest/gtest.h>

#include <cmath>

#include "seedbed/core/error.h"
#include "seedbed/geometry/motion.h"

namespace seedbed::geometry {
namespace {

TEST(Shape, PlaneIsTheLowerHalfSpace) {
  Shape p = Shape::Plane();
  auto d = p.Distance(Vec3(1, 2, 0.3));
  EXPECT_DOUBLE_EQ(d.distance, 0.3);
  EXPECT_EQ(d.normal, Vec3::UnitZ());
  EXPECT_DOUBLE_EQ(p.Distance(Vec3(0, 0, -0.2)).distance, -0.2);
}

TEST(Shape, InfiniteCylinderRadialDistance) {
  Shape c = Shape::InfiniteCylinder(0.115);
  auto d = c.Distance(Vec3(0.0, -0.2, 5.0));
  EXPECT_NEAR(d.distance, 0.2 - 0.115, 1e-15);
  EXPECT_NEAR((d.normal - Vec3(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(c.Distance(Vec3(0.1, 0, 0)).distance, -0.015, 1e-15);
}

TEST(Shape, FiniteCylinderSidesCapsAndEdges) {
  Shape c = Shape::Cylinder(0.1, 0.4);
  // Side.
  auto side = c.Distance(Vec3(0.15, 0, 0.05));
  EXPECT_NEAR(side.distance, 0.05, 1e-14);
  EXPECT_NEAR((side.normal - Vec3::UnitX()).norm(), 0, 1e-14);
  // Cap.
  auto cap = c.Distance(Vec3(0.02, 0.03, 0.25));
  EXPECT_NEAR(cap.distance, 0.05, 1e-14);
  EXPECT_NEAR((cap.normal - Vec3::UnitZ()).norm(), 0, 1e-14);
  // Rim: closest point is the edge circle.
  auto rim = c.Distance(Vec3(0.13, 0, 0.24));
  EXPECT_NEAR(rim.distance, std::hypot(0.03, 0.04), 1e-14);
  EXPECT_NEAR((rim.normal - Vec3(0.6, 0, 0.8)).norm(), 0, 1e-12);
  // Inside: nearest face.
  auto in = c.Distance(Vec3(0.0, 0.09, 0.0));
  EXPECT_NEAR(in.distance, -0.01, 1e-14);
  EXPECT_NEAR((in.normal - Vec3::UnitY()).norm(), 0, 1e-14);
}

TEST(Shape, ConeProbeTipAndShaft) {
  const double r = 0.006, angle = 30.0 * kPi / 180;
  Shape p = Shape::ConeProbe(r, angle, 0.3);
  const double h = r / std::tan(angle / 2);  // cone height
  // A point on the axis below the apex is at its distance from the apex.
  auto below = p.Distance(Vec3(0, 0, -0.01));
  EXPECT_NEAR(below.distance, 0.01, 1e-14);
  EXPECT_NEAR((below.normal - Vec3(0, 0, -1)).norm(), 0, 1e-12);
  // A point off the cone flank: distance along the flank normal.
  const double half = angle / 2;
  const Vec3 flank_normal(std::cos(half), 0, -std::sin(half));
  const Vec3 on_flank(0.5 * r, 0, 0.5 * h);
  auto flank = p.Distance(on_flank + 0.002 * flank_normal);
  EXPECT_NEAR(flank.distance, 0.002, 1e-13);
  EXPECT_NEAR((flank.normal - flank_normal).norm(), 0, 1e-12);
  // Shaft.
  EXPECT_NEAR(p.Distance(Vec3(0, 0.01, 0.1)).distance, 0.004, 1e-14);
}

TEST(Shape, RejectsNonConvexAndBadInput) {
  EXPECT_THROW(Shape::Revolved({{0, 0}, {1, 1}, {0.2, 1.5}, {1, 2}, {0, 2}}), Error);
  EXPECT_THROW(Shape::Revolved({{0, 0}, {-1, 1}, {0, 2}}), Error);
  EXPECT_THROW(Shape::Cylinder(-1, 1), Error);
  EXPECT_THROW(Shape::ConeProbe(0.006, 4.0, 0.3), Error);
  EXPECT_THROW(Shape::ConeProbe(0.006, 0.5, 0.001), Error);
}

TEST(Motion, PiecewiseVelocityIsExact) {
  Motion m(Vec3(1, 0, 0));
  m.AddSegment(0.0, Vec3(0, 0, -0.1));
  m.AddSegment(1.0, Vec3(1, 0, 0));
  EXPECT_NEAR((m.PositionAt(0.5) - Vec3(1, 0, -0.05)).norm(), 0, 1e-15);
  EXPECT_NEAR((m.PositionAt(3.0) - Vec3(3, 0, -0.1)).norm(), 0, 1e-15);
  EXPECT_EQ(m.VelocityAt(2.0), Vec3(1, 0, 0));
  m.SetVelocityFrom(2.0, Vec3::Zero());
  EXPECT_NEAR((m.PositionAt(10.0) - Vec3(2, 0, -0.1)).norm(), 0, 1e-15);
  EXPECT_THROW(m.AddSegment(1.5, Vec3::Zero()), Error);
}

}  // namespace
}  // namespace seedbed::geometry
