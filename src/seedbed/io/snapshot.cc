#include "seedbed/io/snapshot.h"

#include <algorithm>
#include <cmath>

#include "seedbed/core/error.h"
#include "seedbed/io/xdmf.h"

namespace seedbed::io {

struct SnapshotWriter::Segment {
  std::string spheres;  // group paths
  std::string clumps;
  std::size_t num_spheres = 0;
  std::size_t num_clumps = 0;
  TimeElement<double> sphere_position, sphere_velocity, sphere_speed;
  TimeElement<double> clump_position, clump_orientation, clump_velocity, clump_omega;
};

namespace {

std::string Suffix(std::size_t k) { return k == 0 ? std::string() : StrCat("_", k); }

}  // namespace

SnapshotWriter::SnapshotWriter(H5File& file, std::string xdmf_base, bool resume,
                               std::int64_t resume_step)
    : file_(file), xdmf_base_(std::move(xdmf_base)) {
  if (!resume) return;
  for (std::size_t k = 0;; ++k) {
    const std::string spheres = "particles/spheres" + Suffix(k);
    const std::string clumps = "particles/clumps" + Suffix(k);
    if (!file_.Exists(spheres + "/position")) break;
    Group sg = file_.OpenGroup(spheres);
    Group cg = file_.OpenGroup(clumps);
    auto seg = std::unique_ptr<Segment>(new Segment{
        spheres, clumps, 0, 0, TimeElement<double>::Open(sg, "position"),
        TimeElement<double>::Open(sg, "velocity"), TimeElement<double>::Open(sg, "speed"),
        TimeElement<double>::Open(cg, "position"), TimeElement<double>::Open(cg, "orientation"),
        TimeElement<double>::Open(cg, "velocity"),
        TimeElement<double>::Open(cg, "angular_velocity")});
    seg->num_spheres = seg->sphere_position.FrameShape().at(0);
    seg->num_clumps = seg->clump_position.FrameShape().at(0);
    for (auto* e :
         {&seg->sphere_position, &seg->sphere_velocity, &seg->sphere_speed, &seg->clump_position,
          &seg->clump_orientation, &seg->clump_velocity, &seg->clump_omega}) {
      e->TruncateAfterStep(resume_step);
    }
    frames_ += seg->sphere_position.Frames();
    segments_.push_back(std::move(seg));
  }
}

SnapshotWriter::~SnapshotWriter() = default;

void SnapshotWriter::StartSegment(const dynamics::World& world) {
  const auto& s = world.store();
  const std::size_t k = segments_.size();
  const std::string spheres = "particles/spheres" + Suffix(k);
  const std::string clumps = "particles/clumps" + Suffix(k);
  Group sg = file_.RequireGroup(spheres);
  Group cg = file_.RequireGroup(clumps);
  const std::size_t m = s.NumSpheres(), n = s.NumClumps();
  auto options = [](std::string unit) {
    TimeElement<double>::Options o;
    o.gzip_level = 1;
    o.unit = std::move(unit);
    return o;
  };
  auto sp = TimeElement<double>::Create(sg, "position", {m, 3}, options("m"));
  auto sv = TimeElement<double>::Create(sg, "velocity", {m, 3}, options("m s-1"));
  auto ss = TimeElement<double>::Create(sg, "speed", {m}, options("m s-1"));
  auto cp = TimeElement<double>::Create(cg, "position", {n, 3}, options("m"));
  auto co = TimeElement<double>::Create(cg, "orientation", {n, 4}, options(""));
  auto cv = TimeElement<double>::Create(cg, "velocity", {n, 3}, options("m s-1"));
  auto cw = TimeElement<double>::Create(cg, "angular_velocity", {n, 3}, options("rad s-1"));
  sg.WriteVector("radius", s.sphere_radius).SetAttribute("unit", "m");
  std::vector<std::int32_t> type(m);
  std::vector<std::int64_t> id(m);
  for (std::size_t i = 0; i < m; ++i) {
    type[i] = s.type[s.sphere_clump[i]];
    id[i] = static_cast<std::int64_t>(s.id[s.sphere_clump[i]]);
  }
  sg.WriteVector("clump_type", type);
  sg.WriteVector("clump_id", id);
  std::vector<std::int64_t> cid(s.id.begin(), s.id.end());
  cg.WriteVector("id", cid);
  cg.WriteVector("type", s.type);
  cg.WriteVector("scale", s.scale);
  cg.WriteVector("material", s.material);
  const auto& d = world.options().domain;
  std::vector<double> edges{d.hi.x() - d.lo.x(), d.hi.y() - d.lo.y(), d.hi.z() - d.lo.z()};
  std::vector<std::string> boundary(3, "none");
  if (world.options().periodic.Enabled()) boundary[world.options().periodic.axis] = "periodic";
  WriteH5mdBox(sg, edges, boundary);
  segments_.push_back(std::unique_ptr<Segment>(
      new Segment{spheres, clumps, m, n, std::move(sp), std::move(sv), std::move(ss), std::move(cp),
                  std::move(co), std::move(cv), std::move(cw)}));
}

bool SnapshotWriter::Write(const dynamics::World& world) {
  const auto& s = world.store();
  if (s.NumSpheres() == 0) return false;
  if (segments_.empty() || segments_.back()->num_spheres != s.NumSpheres() ||
      segments_.back()->num_clumps != s.NumClumps()) {
    StartSegment(world);
  }
  Segment& seg = *segments_.back();
  const std::int64_t step = world.step();
  const double t = world.time();
  const std::size_t m = s.NumSpheres(), n = s.NumClumps();
  const auto& per = world.options().periodic;
  // One field at a time through one buffer (the largest field is 4 doubles per clump), so a
  // frame costs no more memory than that while it is written.
  std::vector<double> buf;
  buf.reserve(std::max(3 * m, 4 * n));
  auto sphere_field = [&](int width, auto&& fill) {
    buf.resize(width * m);
    for (std::size_t i = 0; i < m; ++i) fill(i, buf.data() + width * i);
  };
  auto velocity_of = [&](std::size_t i) {
    const int c = s.sphere_clump[i];
    return Vec3(s.velocity[c] +
                s.angular_velocity[c].cross(s.sphere_world[i].centre - s.position[c]));
  };
  sphere_field(3, [&](std::size_t i, double* out) {
    Vec3 x = s.sphere_world[i].centre;
    if (per.Enabled()) {
      const double L = per.Length();
      x[per.axis] -= L * std::floor((x[per.axis] - per.lo) / L);
    }
    for (int k = 0; k < 3; ++k) out[k] = x[k];
  });
  seg.sphere_position.Append(step, t, buf);
  sphere_field(3, [&](std::size_t i, double* out) {
    const Vec3 v = velocity_of(i);
    for (int k = 0; k < 3; ++k) out[k] = v[k];
  });
  seg.sphere_velocity.Append(step, t, buf);
  sphere_field(1, [&](std::size_t i, double* out) { out[0] = velocity_of(i).norm(); });
  seg.sphere_speed.Append(step, t, buf);
  auto clump_vectors = [&](const std::vector<Vec3>& v, auto& series) {
    buf.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) buf[3 * i + k] = v[i][k];
    }
    series.Append(step, t, buf);
  };
  clump_vectors(s.position, seg.clump_position);
  buf.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Quat& q = s.orientation[i];
    buf[4 * i] = q.w(), buf[4 * i + 1] = q.x(), buf[4 * i + 2] = q.y(), buf[4 * i + 3] = q.z();
  }
  seg.clump_orientation.Append(step, t, buf);
  clump_vectors(s.velocity, seg.clump_velocity);
  clump_vectors(s.angular_velocity, seg.clump_omega);
  ++frames_;
  return true;
}

void SnapshotWriter::WriteSidecars() {
  std::vector<XdmfParticles> specs;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const Segment& seg = *segments_[k];
    if (seg.sphere_position.Frames() == 0) continue;
    XdmfParticles spec;
    spec.grid_name = "spheres" + Suffix(k);
    spec.position = "/" + seg.spheres + "/position";
    spec.attributes = {{"radius", "/" + seg.spheres + "/radius"},
                       {"clump_type", "/" + seg.spheres + "/clump_type"},
                       {"velocity", "/" + seg.spheres + "/velocity"},
                       {"speed", "/" + seg.spheres + "/speed"}};
    specs.push_back(std::move(spec));
  }
  if (specs.empty()) return;
  specs.front().grid_name = "spheres";
  file_.Flush();
  WriteXdmf(xdmf_base_ + ".xdmf", file_, specs);
}

}  // namespace seedbed::io
