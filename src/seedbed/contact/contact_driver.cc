#include "seedbed/contact/contact_driver.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "seedbed/dynamics/rolling_resistance.h"
#include "seedbed/io/csv.h"

extern char** environ;

namespace seedbed::contact {

namespace {

DriverBody ReadBody(const Config& bodies, std::string_view key, const InteractionTable& table,
                    bool plane_allowed) {
  const Config b = bodies.Child(key);
  DriverBody body;
  const std::string shape = b.OneOf("shape", "sphere", {"sphere", "plane"});
  body.plane = shape == "plane";
  if (body.plane && !plane_allowed) {
    Fail(b.Origin(), ": ", b.KeyPath("shape"),
         " = plane: only body b may be a plane (a surface is always body b of a contact)");
  }
  const std::string material = b.Require<std::string>("material");
  const std::optional<int> index = table.FindMaterial(material);
  if (!index) {
    Fail(b.Origin(), ": ", b.KeyPath("material"), " = ", material, ": unknown material");
  }
  body.material = *index;
  if (!body.plane) {
    body.radius = b.RequirePositive("radius");
    const double rho = table.GetMaterial(body.material).density;
    body.mass = b.Positive("mass", rho * 4.0 / 3.0 * kPi * std::pow(body.radius, 3));
  }
  return body;
}

std::string BranchName(const ContactModel& model, int branch) {
  const auto names = model.BranchNames();
  if (names.empty()) return "contact";
  if (branch < 0 || static_cast<std::size_t>(branch) >= names.size()) {
    throw InternalError(StrCat("model '", model.Name(), "' reported branch ", branch));
  }
  return std::string(names[static_cast<std::size_t>(branch)]);
}

// The one contact of the driver, its history and the common parts of its ContactState.
class Contact {
 public:
  explicit Contact(const SingleContact& s)
      : setup_(s), history_(static_cast<std::size_t>(s.model->HistorySize()), 0.0) {}

  ContactState State(double overlap, const Vec3& normal, double dt) {
    ContactState c{};
    c.overlap = overlap;
    c.normal = normal;
    c.v_rel = Vec3::Zero();
    c.omega_a = Vec3::Zero();
    c.omega_b = Vec3::Zero();
    c.radius_a = setup_.a.radius;
    c.radius_b = setup_.b.plane ? 0.0 : setup_.b.radius;
    c.arm_a = setup_.a.radius - overlap / 2;
    c.arm_b = setup_.b.plane ? 0.0 : setup_.b.radius - overlap / 2;
    c.r_eff = setup_.r_eff;
    c.m_eff = setup_.m_eff;
    c.dt = dt;
    c.history = history_.data();
    return c;
  }
  ContactResult Evaluate(const ContactState& c) const {
    ContactResult r{};
    setup_.model->Evaluate({&c, 1}, {&r, 1});
    return r;
  }
  void Separate() { std::fill(history_.begin(), history_.end(), 0.0); }

 private:
  const SingleContact& setup_;
  std::vector<double> history_;
};

}  // namespace

SingleContact ReadSingleContact(const Config& root) {
  SingleContact s;
  s.table = InteractionTable::FromConfig(root);
  const Config bodies = root.Child("bodies");
  s.a = ReadBody(bodies, "a", s.table, false);
  s.b = ReadBody(bodies, "b", s.table, true);
  s.model = &s.table.Require(s.a.material, s.b.material);
  if (s.b.plane) {
    s.r_eff = s.a.radius;
    s.m_eff = s.a.mass;
  } else {
    s.r_eff = s.a.radius * s.b.radius / (s.a.radius + s.b.radius);
    s.m_eff = s.a.mass * s.b.mass / (s.a.mass + s.b.mass);
  }
  if (const std::optional<std::string> motion = root.Optional<std::string>("motion")) {
    namespace fs = std::filesystem;
    fs::path p(*motion);
    std::error_code ec;
    const fs::path origin(root.Origin());
    if (p.is_relative() && fs::is_regular_file(origin, ec)) p = origin.parent_path() / p;
    s.motion_path = p.string();
  }
  const Config impact = root.ChildOrEmpty("impact");
  s.steps_per_contact = impact.Get<int>("steps_per_contact", 4000);
  if (s.steps_per_contact < 100) {
    Fail(impact.Origin(), ": ", impact.KeyPath("steps_per_contact"), " = ", s.steps_per_contact,
         ": must be >= 100");
  }
  s.max_contact_durations = impact.InRange("max_contact_durations", 50, 2, 1e6);
  return s;
}

std::vector<MotionSample> ReadMotion(const std::string& path) {
  io::CsvOptions options;
  options.required = {"time_s", "overlap_m"};
  const io::CsvTable t = io::ReadCsv(path, options);
  const std::vector<double>& time = t.Numbers("time_s");
  const std::vector<double>& overlap = t.Numbers("overlap_m");
  const bool has_t = t.Has("tangential_displacement_m");
  if (t.Rows() < 2) Fail(path, ": needs at least two rows of motion, has ", t.Rows());
  std::vector<MotionSample> motion(t.Rows());
  for (std::size_t i = 0; i < t.Rows(); ++i) {
    motion[i] = {time[i], overlap[i], has_t ? t.Numbers("tangential_displacement_m")[i] : 0.0};
    if (i > 0 && !(time[i] > time[i - 1])) {
      Fail(path, ":", t.LineOf(i), ": time_s = ", time[i],
           ": times must increase strictly (previous row: ", time[i - 1], ")");
    }
  }
  return motion;
}

std::vector<ForceSample> RunPrescribed(const SingleContact& setup,
                                       const std::vector<MotionSample>& motion) {
  SEEDBED_ASSERT(motion.size() >= 2);
  Contact contact(setup);
  const Vec3 n = Vec3::UnitZ(), t = Vec3::UnitX();
  std::vector<ForceSample> out;
  out.reserve(motion.size());
  for (std::size_t i = 0; i < motion.size(); ++i) {
    const MotionSample& m = motion[i];
    ForceSample f{m.time, m.overlap, 0, 0, "separated"};
    if (!(m.overlap > 0)) {
      contact.Separate();
      out.push_back(f);
      continue;
    }
    const std::size_t prev = i > 0 ? i - 1 : 0;
    const double dt = i > 0 ? m.time - motion[prev].time : motion[1].time - motion[0].time;
    ContactState c = contact.State(m.overlap, n, dt);
    if (i > 0) {
      // b relative to a: the overlap grows when b moves towards a (against n).
      c.v_rel = (-(m.overlap - std::max(motion[prev].overlap, 0.0)) * n +
                 (m.tangential - motion[prev].tangential) * t) /
                dt;
    }
    const ContactResult r = contact.Evaluate(c);
    f.normal_force = r.force.dot(n);
    f.tangential_force = r.force.dot(t);
    f.branch = BranchName(*setup.model, r.branch);
    out.push_back(f);
  }
  return out;
}

ImpactResult RunImpact(const SingleContact& setup, double speed, double angle_deg) {
  if (!(speed > 0) || !std::isfinite(speed)) Fail("impact speed = ", speed, ": must be > 0");
  if (!(angle_deg >= 0 && angle_deg < 90)) {
    Fail("impact angle = ", angle_deg, " deg: must be in [0, 90)");
  }
  ImpactResult res;
  res.speed = speed;
  res.angle_deg = angle_deg;
  res.estimated_duration = setup.model->ContactDuration(setup.r_eff, setup.m_eff, speed);
  const double dt = res.estimated_duration / setup.steps_per_contact;
  res.time_step = dt;
  const auto max_steps = static_cast<long>(setup.max_contact_durations * setup.steps_per_contact);

  struct Body {
    Vec3 x, v, w;
    double m, inertia;
  };
  const double ra = setup.a.radius, rb = setup.b.radius;
  const bool plane = setup.b.plane;
  const double angle = angle_deg * kPi / 180;
  // Relative velocity of b with respect to a at first touch: towards a along n, sideways along x.
  const Vec3 n0 = plane ? Vec3(-Vec3::UnitZ()) : Vec3(Vec3::UnitZ());
  const Vec3 u = speed * (std::sin(angle) * Vec3::UnitX() - std::cos(angle) * n0);
  // Spheres: a at the origin, b above it. Plane: the sphere a above the plane z = 0 (b at the
  // origin stands for the plane), n pointing down from a to the plane.
  Body a{plane ? Vec3(ra * Vec3::UnitZ()) : Vec3(Vec3::Zero()), Vec3::Zero(), Vec3::Zero(),
         setup.a.mass, 0.4 * setup.a.mass * ra * ra};
  Body b{plane ? Vec3(Vec3::Zero()) : Vec3((ra + rb) * Vec3::UnitZ()), Vec3::Zero(), Vec3::Zero(),
         setup.b.mass, 0.4 * setup.b.mass * rb * rb};
  if (plane) {
    a.v = -u;
  } else {
    a.v = -setup.b.mass / (setup.a.mass + setup.b.mass) * u;
    b.v = setup.a.mass / (setup.a.mass + setup.b.mass) * u;
  }

  Contact contact(setup);
  const auto geometry = [&](double& overlap, Vec3& n) {
    if (plane) {
      n = n0;
      overlap = ra - a.x.z();
    } else {
      const Vec3 d = b.x - a.x;
      const double dist = d.norm();
      n = d / dist;
      overlap = ra + rb - dist;
    }
  };
  const auto contact_velocity = [&](const Vec3& n, double overlap, Vec3& point) {
    point = a.x + (ra - overlap / 2) * n;
    return Vec3(b.v + b.w.cross(point - b.x) - (a.v + a.w.cross(point - a.x)));  // plane: b at rest
  };

  double t = 0, prev_overlap = 0;
  Vec3 n = n0, point;
  const Vec3 t_dir = Vec3::UnitX();
  const Vec3 v_start = contact_velocity(n0, 0.0, point);
  const double vt_start = v_start.dot(t_dir);
  // The torques kick the spin; then the rolling resistance acts against it, as in a step
  // of the engine (dynamics/rolling_resistance.h).
  const auto spin = [dt](Body& body, const Vec3& torque, double rolling) {
    body.w += torque / body.inertia * dt;
    if (!(rolling > 0)) return;
    Vec3 l = body.inertia * body.w;
    dynamics::ApplyRollingResistance(rolling, Quat::Identity(), Vec3::Constant(1 / body.inertia),
                                     dt, l);
    body.w = l / body.inertia;
  };
  for (long step = 0; step < max_steps; ++step) {
    double overlap;
    geometry(overlap, n);
    if (step > 0 && !(overlap > 0)) {
      const double frac = prev_overlap / (prev_overlap - overlap);
      res.separated = true;
      res.contact_time = t - dt + frac * dt;
      const Vec3 v_end = contact_velocity(n, 0.0, point);
      res.restitution = v_end.dot(n) / (speed * std::cos(angle));
      res.tangential_restitution = vt_start != 0 ? -v_end.dot(t_dir) / vt_start : 0.0;
      res.series.push_back({res.contact_time, 0, 0, 0, "separated"});
      break;
    }
    ContactState c = contact.State(std::max(overlap, 0.0), n, dt);
    c.v_rel = contact_velocity(n, c.overlap, point);
    c.omega_a = a.w;
    c.omega_b = b.w;
    ForceSample sample{t, c.overlap, 0, 0, "separated"};
    if (c.overlap > 0) {
      const ContactResult r = contact.Evaluate(c);
      sample.normal_force = r.force.dot(n);
      sample.tangential_force = r.force.dot(t_dir);
      sample.branch = BranchName(*setup.model, r.branch);
      a.v -= r.force / a.m * dt;
      spin(a, (point - a.x).cross(-r.force) + r.torque_a, r.rolling_a);
      if (!plane) {
        b.v += r.force / b.m * dt;
        spin(b, (point - b.x).cross(r.force) + r.torque_b, r.rolling_b);
      }
      res.peak_force = std::max(res.peak_force, sample.normal_force);
      res.max_overlap = std::max(res.max_overlap, c.overlap);
    }
    res.series.push_back(sample);
    a.x += a.v * dt;
    b.x += b.v * dt;
    prev_overlap = overlap;
    t += dt;
  }
  if (!res.separated) res.contact_time = t;
  return res;
}

void WriteForces(std::ostream& out, const std::vector<ForceSample>& samples) {
  out << "time_s,overlap_m,normal_force_N,tangential_force_N,branch\n";
  for (const ForceSample& s : samples) {
    out << io::FormatDouble(s.time) << ',' << io::FormatDouble(s.overlap) << ','
        << io::FormatDouble(s.normal_force) << ',' << io::FormatDouble(s.tangential_force) << ','
        << s.branch << '\n';
  }
}

void WriteForcesFile(const std::string& path, const std::vector<ForceSample>& samples) {
  io::CsvWriter w(path, {"time_s", "overlap_m", "normal_force_N", "tangential_force_N", "branch"});
  for (const ForceSample& s : samples) {
    w.TextRow({io::FormatDouble(s.time), io::FormatDouble(s.overlap),
               io::FormatDouble(s.normal_force), io::FormatDouble(s.tangential_force), s.branch});
  }
  w.Close();
}

void PlotForces(const std::string& csv_path, const std::string& png_path,
                const std::string& title) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // Installed: <prefix>/bin/seedbed and <prefix>/share/seedbed/scripts; build tree: the sources.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share/seedbed/scripts");
  candidates.push_back(fs::path(SEEDBED_SOURCE_DIR) / "scripts");
  std::string script;
  for (const fs::path& dir : candidates) {
    if (fs::is_regular_file(dir / "plot_contact.py", ec)) {
      script = (dir / "plot_contact.py").string();
      break;
    }
  }
  if (script.empty())
    Fail("--plot: cannot find plot_contact.py (looked in the install and source trees)");
  const char* env_python = std::getenv("SEEDBED_PYTHON");
  const std::string python = env_python != nullptr ? env_python : "/usr/bin/python3";

  std::vector<std::string> args{python, script, csv_path, png_path, "--title", title};
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    Fail("--plot: cannot run ", python);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    Fail("--plot: ", python, " ", script, " failed (it needs matplotlib)");
  }
}

}  // namespace seedbed::contact
