#include "calibration/calibrate/calibration_file.h"

#include <cmath>
#include <limits>

#include "seedbed/core/version.h"
#include "seedbed/io/h5.h"

namespace seedbed::calibration {

namespace {

constexpr const char* kFormat = "seedbed-calibration/1";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> RowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> v(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) v[r * m.cols() + c] = m(r, c);
  }
  return v;
}

void WriteMatrix(io::Group& g, const std::string& name, const Eigen::MatrixXd& m) {
  g.WriteMatrix(name, RowMajor(m), static_cast<std::size_t>(m.rows()),
                static_cast<std::size_t>(m.cols()));
}

void WriteVector(io::Group& g, const std::string& name, const Eigen::VectorXd& v) {
  g.WriteVector(name, std::vector<double>(v.data(), v.data() + v.size()));
}

Eigen::MatrixXd ReadMatrix(const io::Group& g, const std::string& name) {
  const io::Matrix<double> m = g.ReadMatrix<double>(name);
  Eigen::MatrixXd out(m.rows, m.cols);
  for (std::size_t r = 0; r < m.rows; ++r) {
    for (std::size_t c = 0; c < m.cols; ++c) out(r, c) = m(r, c);
  }
  return out;
}

std::vector<std::string> Keys(const Problem& p) {
  std::vector<std::string> keys;
  for (const auto& pa : p.params) {
    std::string k;
    for (const auto& s : pa.keys) k += (k.empty() ? "" : ";") + s;
    keys.push_back(k);
  }
  return keys;
}

std::vector<std::string> Names(const Problem& p) {
  std::vector<std::string> names;
  for (const auto& pa : p.params) names.push_back(pa.name);
  return names;
}

// The cross-validation of each observation's surrogate, one row per observation (nothing when
// there are none).
void WriteSurrogates(io::Group& parent, const std::string& name,
                     const std::vector<SurrogateSummary>& surrogates) {
  if (surrogates.empty()) return;
  io::Group s = parent.CreateGroup(name);
  std::vector<std::string> kind, description;
  std::vector<double> rmse, q2, max_abs, noise;
  for (const auto& m : surrogates) {
    kind.push_back(m.kind);
    description.push_back(m.description);
    rmse.push_back(m.loo_rmse);
    q2.push_back(m.loo_q2);
    max_abs.push_back(m.loo_max_abs);
    noise.push_back(m.noise_std);
  }
  s.WriteStrings("kind", kind);
  s.WriteStrings("description", description);
  s.WriteVector("loo_rmse", rmse);
  s.WriteVector("loo_q2", q2);
  s.WriteVector("loo_max_abs", max_abs);
  s.WriteVector("noise_std", noise);
}

void WriteProblem(io::H5File& f, const Problem& p) {
  io::Group config = f.CreateGroup("config");
  config.WriteString("calibrate", p.resolved_config);
  config.WriteString("scenario", p.resolved_scenario);
  config.SetAttribute("calibrate_file", p.config_path);
  config.SetAttribute("scenario_file", p.scenario_path);
  io::Group prob = f.CreateGroup("problem");
  prob.SetAttribute("budget", static_cast<std::int64_t>(p.budget));
  prob.SetAttribute("initial_points", static_cast<std::int64_t>(p.design.initial_points));
  prob.SetAttribute("design_seed", static_cast<std::int64_t>(p.design.seed));
  prob.SetAttribute("exchanges", static_cast<std::int64_t>(p.design.exchanges));
  io::Group par = prob.CreateGroup("parameters");
  std::vector<double> lower, upper;
  std::vector<std::string> scale, unit;
  for (const auto& pa : p.params) {
    lower.push_back(pa.lower);
    upper.push_back(pa.upper);
    scale.push_back(pa.scale == ParameterScale::kLog ? "log" : "linear");
    unit.push_back(pa.unit);
  }
  par.WriteStrings("name", Names(p));
  par.WriteStrings("keys", Keys(p));
  par.WriteVector("lower", lower);
  par.WriteVector("upper", upper);
  par.WriteStrings("scale", scale);
  par.WriteStrings("unit", unit);
  io::Group obs = prob.CreateGroup("observations");
  std::vector<std::string> quantity, label, where;
  std::vector<double> speed, depth, force, value, sd, given;
  const Measurements& m = p.measurements;
  for (const auto& o : m.observations) {
    const Condition& c = m.conditions[o.condition];
    quantity.push_back(QuantityName(o.quantity));
    label.push_back(m.Label(o));
    where.push_back(o.where);
    speed.push_back(c.speed_mps);
    depth.push_back(c.setpoint ? kNaN : c.depth_mm);
    force.push_back(c.setpoint ? c.force_setpoint_N : kNaN);
    value.push_back(o.value);
    sd.push_back(o.std);
    given.push_back(o.std_given ? 1 : 0);
  }
  obs.WriteStrings("quantity", quantity);
  obs.WriteStrings("label", label);
  obs.WriteStrings("where", where);
  obs.WriteVector("speed_mps", speed);
  obs.WriteVector("depth_mm", depth);
  obs.WriteVector("force_setpoint_N", force);
  obs.WriteVector("value", value);
  obs.WriteVector("std", sd);
  obs.WriteVector("std_given", given);
  obs.SetAttribute("sc_definition",
                   m.sc == ScDefinition::kMeanOfMax ? "mean_of_max" : "max_of_mean");
  io::Group passes = prob.CreateGroup("passes");
  std::vector<double> pv, ph;
  for (const auto& c : m.Passes()) pv.push_back(c.speed_mps), ph.push_back(c.depth_mm);
  passes.WriteVector("speed_mps", pv);
  passes.WriteVector("depth_mm", ph);
}

void WritePoints(io::H5File& f, const Problem& p, const std::vector<PointRecord>& points) {
  if (points.empty()) return;
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  const int np = p.NumParams(), no = p.NumObservations();
  const int npass = static_cast<int>(p.measurements.Passes().size());
  io::Group g = f.CreateGroup("points");
  Eigen::MatrixXd u(n, np), theta(n, np), obs(n, no), depth(n, no);
  Eigen::MatrixXd fn0(n, npass), fn0_std(n, npass), sc(n, npass), sc_mean(n, npass),
      sc_std(n, npass), pass_wall(n, npass);
  std::vector<std::int64_t> round, clumps;
  std::vector<std::string> role, status, message;
  std::vector<double> wall, surface, solid, bed_wall;
  for (Eigen::Index i = 0; i < n; ++i) {
    const PointRecord& q = points[i];
    u.row(i) = q.u.transpose();
    theta.row(i) = q.theta.transpose();
    const bool has_obs = q.observations.size() == no;
    for (int k = 0; k < no; ++k) {
      obs(i, k) = has_obs ? q.observations(k) : kNaN;
      depth(i, k) = has_obs ? q.setpoint_depth_mm(k) : kNaN;
    }
    for (int j = 0; j < npass; ++j) {
      const bool has = static_cast<int>(q.passes.size()) == npass && q.status != "pending";
      const PassRecord r = has ? q.passes[j] : PassRecord{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
      fn0(i, j) = r.Fn0_N;
      fn0_std(i, j) = r.Fn0_std_N;
      sc(i, j) = r.SC_kPa;
      sc_mean(i, j) = r.SC_mean_kPa;
      sc_std(i, j) = r.SC_std_kPa;
      pass_wall(i, j) = r.wall_s;
    }
    round.push_back(q.round);
    clumps.push_back(q.clumps);
    role.push_back(q.role);
    status.push_back(q.status);
    message.push_back(q.message);
    wall.push_back(q.wall_s);
    surface.push_back(q.bed_surface_mm);
    solid.push_back(q.bed_solid_fraction);
    bed_wall.push_back(q.bed_wall_s);
  }
  WriteMatrix(g, "u", u);
  WriteMatrix(g, "theta", theta);
  WriteMatrix(g, "observations", obs);
  WriteMatrix(g, "setpoint_depth_mm", depth);
  g.WriteVector("round", round);
  g.WriteVector("clumps", clumps);
  g.WriteStrings("role", role);
  g.WriteStrings("status", status);
  g.WriteStrings("message", message);
  g.WriteVector("wall_s", wall);
  g.WriteVector("bed_surface_mm", surface);
  g.WriteVector("bed_solid_fraction", solid);
  g.WriteVector("bed_wall_s", bed_wall);
  io::Group pg = g.CreateGroup("passes");
  WriteMatrix(pg, "Fn0_N", fn0);
  WriteMatrix(pg, "Fn0_std_N", fn0_std);
  WriteMatrix(pg, "SC_kPa", sc);
  WriteMatrix(pg, "SC_mean_kPa", sc_mean);
  WriteMatrix(pg, "SC_std_kPa", sc_std);
  WriteMatrix(pg, "wall_s", pass_wall);
}

void WriteRounds(io::H5File& f, const std::vector<RoundRecord>& rounds) {
  io::Group all = f.CreateGroup("rounds");
  for (const auto& r : rounds) {
    io::Group g = all.CreateGroup(std::to_string(r.index));
    WriteVector(g, "box_lower", r.box_lower);
    WriteVector(g, "box_upper", r.box_upper);
    std::vector<std::int64_t> design(r.design_points.begin(), r.design_points.end());
    g.WriteVector("design_points", design);
    g.SetAttribute("fitted_points", static_cast<std::int64_t>(r.fitted_points));
    if (r.optimum_u.size()) {
      WriteVector(g, "sigma", r.sigma);
      WriteVector(g, "optimum_u", r.optimum_u);
      WriteVector(g, "optimum_theta", r.optimum_theta);
      WriteVector(g, "predicted", r.predicted);
    }
    g.SetAttribute("chi2_surrogate", r.chi2_surrogate);
    g.SetAttribute("confirm_point", static_cast<std::int64_t>(r.confirm_point));
    g.SetAttribute("chi2_confirmed", r.chi2_confirmed);
    g.SetAttribute("note", r.note);
    WriteSurrogates(g, "surrogate", r.surrogates);
  }
}

void WriteResult(io::H5File& f, const CalibrationResult& r) {
  io::Group g = f.CreateGroup("result");
  const Identifiability& id = r.identifiability;
  WriteVector(g, "theta", r.theta);
  WriteVector(g, "std", id.std);
  WriteVector(g, "std_unit", id.std_unit);
  if (id.covariance.size()) {
    WriteMatrix(g, "covariance", id.covariance);
    WriteMatrix(g, "correlation", id.correlation);
  }
  WriteVector(g, "fisher_eigenvalues", id.fisher_eigenvalues);
  WriteMatrix(g, "fisher_eigenvectors", id.fisher_eigenvectors);
  g.WriteStrings("verdict", id.verdict);
  g.WriteString("report", id.report);
  WriteVector(g, "measured", r.measured);
  WriteVector(g, "sigma", r.sigma);
  WriteVector(g, "simulated", r.simulated);
  WriteVector(g, "surrogate", r.surrogate);
  g.SetAttribute("chi2", r.chi2);
  g.SetAttribute("rms_relative", r.rms_relative);
  g.SetAttribute("covariance_scale", r.covariance_scale);
  g.SetAttribute("chosen_round", static_cast<std::int64_t>(r.chosen_round));
  g.SetAttribute("chosen_point", static_cast<std::int64_t>(r.chosen_point));
  g.WriteString("material_yaml", r.material_yaml);
  WriteSurrogates(g, "surrogates", r.surrogates);
}

}  // namespace

void WriteCalibrationFile(const std::string& path, const Problem& problem,
                          const std::vector<PointRecord>& points,
                          const std::vector<RoundRecord>& rounds, const CalibrationResult& result,
                          const std::string& status) {
  io::WriteH5Atomically(path, [&](io::H5File& f) {
    f.SetAttribute("format", kFormat);
    f.SetAttribute("seedbed_version", kVersion);
    f.SetAttribute("status", status);
    f.SetAttribute("dem_runs", static_cast<std::int64_t>(result.dem_runs));
    f.SetAttribute("dem_wall_s", result.dem_wall_s);
    f.SetAttribute("wall_s", result.wall_s);
    WriteProblem(f, problem);
    WritePoints(f, problem, points);
    WriteRounds(f, rounds);
    if (result.complete) WriteResult(f, result);
  });
}

void CheckCalibrationFile(const std::string& path, const Problem& p) {
  const io::H5File f = io::H5File::OpenRead(path);
  if (!f.HasAttribute("format") || f.Attribute<std::string>("format") != kFormat) {
    Fail(path, ": not a calibration file (no format attribute '", kFormat, "')");
  }
  auto differs = [&](const std::string& what) {
    Fail(path, " holds a calibration of another problem (", what,
         " differ); give another --out, or remove the file to start again");
  };
  if (f.ReadString("config/scenario") != p.resolved_scenario) differs("the scenario configs");
  const io::Group par = f.OpenGroup("problem/parameters");
  if (par.ReadStrings("name") != Names(p) || par.ReadStrings("keys") != Keys(p)) {
    differs("the free parameters");
  }
  const auto lower = par.ReadVector<double>("lower"), upper = par.ReadVector<double>("upper");
  const auto scale = par.ReadStrings("scale");
  for (int i = 0; i < p.NumParams(); ++i) {
    if (lower[i] != p.params[i].lower || upper[i] != p.params[i].upper ||
        scale[i] != (p.params[i].scale == ParameterScale::kLog ? "log" : "linear")) {
      differs(StrCat("the bounds or scale of ", p.params[i].name));
    }
  }
  const io::Group passes = f.OpenGroup("problem/passes");
  const auto pv = passes.ReadVector<double>("speed_mps"),
             ph = passes.ReadVector<double>("depth_mm");
  const auto now = p.measurements.Passes();
  bool same = pv.size() == now.size();
  for (std::size_t j = 0; same && j < now.size(); ++j) {
    same = pv[j] == now[j].speed_mps && ph[j] == now[j].depth_mm;
  }
  if (!same) differs("the compaction passes (measurement conditions)");
  const io::Group prob = f.OpenGroup("problem");
  if (prob.Attribute<std::int64_t>("initial_points") != p.design.initial_points ||
      prob.Attribute<std::int64_t>("design_seed") != static_cast<std::int64_t>(p.design.seed) ||
      prob.Attribute<std::int64_t>("exchanges") != p.design.exchanges) {
    differs("the initial designs");
  }
}

std::vector<PointRecord> ReadCalibrationPoints(const std::string& path, const Problem& p) {
  const io::H5File f = io::H5File::OpenRead(path);
  std::vector<PointRecord> out;
  if (!f.Exists("points")) return out;
  const io::Group g = f.OpenGroup("points");
  const Eigen::MatrixXd u = ReadMatrix(g, "u"), theta = ReadMatrix(g, "theta");
  const Eigen::MatrixXd obs = ReadMatrix(g, "observations");
  const Eigen::MatrixXd depth = ReadMatrix(g, "setpoint_depth_mm");
  const auto round = g.ReadVector<std::int64_t>("round");
  const auto clumps = g.ReadVector<std::int64_t>("clumps");
  const auto role = g.ReadStrings("role"), status = g.ReadStrings("status");
  const auto message = g.ReadStrings("message");
  const auto wall = g.ReadVector<double>("wall_s"),
             surface = g.ReadVector<double>("bed_surface_mm");
  const auto solid = g.ReadVector<double>("bed_solid_fraction");
  const auto bed_wall = g.ReadVector<double>("bed_wall_s");
  const io::Group pg = g.OpenGroup("passes");
  const Eigen::MatrixXd fn0 = ReadMatrix(pg, "Fn0_N"), fn0_std = ReadMatrix(pg, "Fn0_std_N");
  const Eigen::MatrixXd sc = ReadMatrix(pg, "SC_kPa"), sc_mean = ReadMatrix(pg, "SC_mean_kPa");
  const Eigen::MatrixXd sc_std = ReadMatrix(pg, "SC_std_kPa"), pw = ReadMatrix(pg, "wall_s");
  if (u.cols() != p.NumParams() || obs.cols() != p.NumObservations()) {
    Fail(path, ": /points: ", u.cols(), " parameters and ", obs.cols(), " observations, expected ",
         p.NumParams(), " and ", p.NumObservations());
  }
  for (Eigen::Index i = 0; i < u.rows(); ++i) {
    if (status[i] == "pending") continue;
    PointRecord q;
    q.round = static_cast<int>(round[i]);
    q.role = role[i];
    q.status = status[i];
    q.message = message[i];
    q.u = u.row(i).transpose();
    q.theta = theta.row(i).transpose();
    q.observations = obs.row(i).transpose();
    q.setpoint_depth_mm = depth.row(i).transpose();
    q.wall_s = wall[i];
    q.bed_surface_mm = surface[i];
    q.bed_solid_fraction = solid[i];
    q.bed_wall_s = bed_wall[i];
    q.clumps = static_cast<int>(clumps[i]);
    for (Eigen::Index j = 0; j < fn0.cols(); ++j) {
      q.passes.push_back(
          {fn0(i, j), fn0_std(i, j), sc(i, j), sc_mean(i, j), sc_std(i, j), pw(i, j)});
    }
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace seedbed::calibration
