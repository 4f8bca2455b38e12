#include "seedbed/geometry/motion.h"

#include "seedbed/core/error.h"

namespace seedbed::geometry {

Motion::Motion(const Vec3& start_position, double start_time)
    : start_position_(start_position), start_time_(start_time) {}

void Motion::AddSegment(double start_time, const Vec3& velocity) {
  double last = segments_.empty() ? start_time_ : segments_.back().start_time;
  if (start_time < last) {
    Fail("motion segment at t = ", start_time, " s starts before the previous one (t = ", last,
         " s)");
  }
  segments_.push_back({start_time, velocity});
}

void Motion::SetVelocityFrom(double t, const Vec3& v) {
  while (!segments_.empty() && segments_.back().start_time > t) segments_.pop_back();
  if (!segments_.empty() && segments_.back().start_time == t) {
    segments_.back().velocity = v;
    return;
  }
  AddSegment(std::max(t, start_time_), v);
}

Vec3 Motion::PositionAt(double t) const {
  Vec3 x = start_position_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const double t0 = segments_[i].start_time;
    if (t <= t0) break;
    const double t1 = i + 1 < segments_.size() ? std::min(t, segments_[i + 1].start_time) : t;
    x += segments_[i].velocity * (t1 - t0);
  }
  return x;
}

Vec3 Motion::VelocityAt(double t) const {
  Vec3 v = Vec3::Zero();
  for (const auto& s : segments_) {
    if (s.start_time > t) break;
    v = s.velocity;
  }
  return v;
}

}  // namespace seedbed::geometry
