// Prescribed motion of a kinematic body: piecewise-constant translational velocity (exact
// positions, no integration error) and a constant spin about the body's symmetry axis.
//
// A schedule is a list of segments, each starting at a time with a velocity that holds until
// the next segment. Commanded motion (a controller driving the roller, a probe started on
// demand) appends a segment at the current time with SetVelocityFrom(), which discards any
// later segments. Positions are evaluated as sums of whole segments, so they are reproducible to
// the bit for the same schedule.
#pragma once

#include <vector>

#include "seedbed/core/types.h"

namespace seedbed::geometry {

class Motion {
 public:
  struct Segment {
    double start_time;  // [s]
    Vec3 velocity;      // [m/s]
  };

  Motion() = default;
  explicit Motion(const Vec3& start_position, double start_time = 0);

  // Appends a segment; start times must not decrease (throws seedbed::Error).
  void AddSegment(double start_time, const Vec3& velocity);
  // Velocity `v` from time t on; later segments are dropped.
  void SetVelocityFrom(double t, const Vec3& v);

  Vec3 PositionAt(double t) const;
  Vec3 VelocityAt(double t) const;
  const std::vector<Segment>& segments() const { return segments_; }
  const Vec3& start_position() const { return start_position_; }
  double start_time() const { return start_time_; }

  // Spin [rad/s], world frame; must be parallel to the shape's symmetry axis.
  Vec3 spin = Vec3::Zero();

 private:
  Vec3 start_position_ = Vec3::Zero();
  double start_time_ = 0;
  std::vector<Segment> segments_;
};

}  // namespace seedbed::geometry
