#include "experiments/control/table2.h"

#include <ceres/ceres.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "experiments/control/experiment.h"
#include "seedbed/core/error.h"
#include "seedbed/core/log.h"

namespace seedbed::experiments {

namespace {

std::string Num(double x, int digits = 17) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

std::string Fixed(double x, int decimals) {
  if (std::isnan(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

struct Setup {
  std::string base_text;
  std::string origin;
  int replicates = 12;
  std::uint64_t seed = 2020;
};

std::vector<std::string> Overrides(const std::vector<FitParameter>& parameters,
                                   const std::vector<double>& values) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    out.push_back(parameters[i].key + "=" + Num(values[i]));
  }
  return out;
}

Config RowConfig(const Setup& setup, const Table2Row& row, int replicate,
                 const std::vector<std::string>& parameter_overrides) {
  std::vector<std::string> ov = parameter_overrides;
  ov.push_back("run.name=" + row.Name());
  ov.push_back("run.speed_mps=" + Num(row.speed_mps));
  ov.push_back("run.seed=" + std::to_string(setup.seed + static_cast<std::uint64_t>(replicate)));
  if (row.force_control) {
    ov.push_back("run.setpoint_N=" + Num(row.setpoint_N));
  } else {
    ov.push_back("controller.type=constant");
    ov.push_back("run.initial_rod_mm=" + Num(row.rod_mm));
  }
  return Config::FromString(setup.base_text, ov, setup.origin + " (" + row.Name() + ")");
}

Table2RowResult EvaluateRow(const Setup& setup, const Table2Row& row,
                            const std::vector<std::string>& parameter_overrides) {
  // Replicates run in parallel (OpenMP); results are combined in replicate order, so the sums and
  // therefore the fit do not depend on the thread count.
  const int n_rep = setup.replicates;
  std::vector<Metrics> metrics(static_cast<std::size_t>(n_rep));
  std::vector<std::string> errors(static_cast<std::size_t>(n_rep));
  bool constant_controller = false;
#pragma omp parallel for schedule(static) reduction(|| : constant_controller)
  for (int r = 0; r < n_rep; ++r) {
    try {
      Config c = RowConfig(setup, row, r, parameter_overrides);
      const ExperimentResult ex = RunExperiment(c);
      metrics[static_cast<std::size_t>(r)] = ex.result.metrics;
      constant_controller = constant_controller || ex.result.controller == "constant";
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(r)] = e.what();
    }
  }
  for (const auto& e : errors) {
    if (!e.empty()) throw Error(e);
  }
  if (row.force_control && constant_controller) {
    Fail(setup.origin, ": table2: force-control rows need a controller other than 'constant'");
  }
  Table2RowResult out;
  out.row = row;
  double mean_sum = 0, var_sum = 0, band_sum = 0, moves_sum = 0;
  out.std_min_kPa = INFINITY;
  out.std_max_kPa = -INFINITY;
  for (const Metrics& m : metrics) {
    mean_sum += m.sc_mean_kPa;
    var_sum += m.sc_std_kPa * m.sc_std_kPa;
    out.std_min_kPa = std::min(out.std_min_kPa, m.sc_std_kPa);
    out.std_max_kPa = std::max(out.std_max_kPa, m.sc_std_kPa);
    band_sum += std::isnan(m.within_band_fraction) ? 0.0 : m.within_band_fraction;
    moves_sum += m.moves;
  }
  const double n = n_rep;
  out.mean_kPa = mean_sum / n;
  out.std_kPa = std::sqrt(var_sum / n);
  out.cv_percent = 100 * out.std_kPa / out.mean_kPa;
  out.within_band = row.force_control ? band_sum / n : kNaN;
  out.moves = moves_sum / n;
  return out;
}

class ConstantRowsCost {
 public:
  ConstantRowsCost(const Setup& setup, std::vector<Table2Row> rows,
                   const std::vector<FitParameter>& parameters)
      : setup_(setup), rows_(std::move(rows)), parameters_(parameters) {}

  bool operator()(double const* const* p, double* residuals) const {
    std::vector<double> values(parameters_.size());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = p[i][0];
    try {
      const auto ov = Overrides(parameters_, values);
      for (std::size_t i = 0; i < rows_.size(); ++i) {
        const auto r = EvaluateRow(setup_, rows_[i], ov);
        residuals[2 * i] = (r.mean_kPa - rows_[i].paper_mean_kPa) / rows_[i].paper_mean_kPa;
        residuals[2 * i + 1] = (r.std_kPa - rows_[i].paper_std_kPa) / rows_[i].paper_std_kPa;
        if (!std::isfinite(residuals[2 * i]) || !std::isfinite(residuals[2 * i + 1])) return false;
      }
    } catch (const Error&) {
      return false;  // a parameter set the model rejects: Ceres shrinks its step
    }
    return true;
  }

 private:
  const Setup& setup_;
  std::vector<Table2Row> rows_;
  const std::vector<FitParameter>& parameters_;
};

// The value at a dotted key path of a YAML document (NaN when absent or not a number).
double ValueAt(const YAML::Node& root, const std::string& key) {
  YAML::Node node = YAML::Clone(root);
  std::istringstream in(key);
  for (std::string part; std::getline(in, part, '.');) {
    if (!node.IsMap() || !node[part]) return kNaN;
    node = node[part];
  }
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return kNaN;
  }
}

}  // namespace

std::string Table2Row::Name() const {
  std::ostringstream out;
  out << (force_control ? "fc" : "cd") << "_v" << speed_mps;
  if (force_control) {
    out << "_F" << setpoint_N;
  } else {
    out << "_z" << rod_mm;
  }
  return out.str();
}

std::vector<Table2Row> PaperTable2() {
  auto fc = [](double v, double f0, double m, double s, double cv) {
    Table2Row r;
    r.force_control = true;
    r.speed_mps = v;
    r.setpoint_N = f0;
    r.rod_mm = kNaN;
    r.paper_mean_kPa = m;
    r.paper_std_kPa = s;
    r.paper_cv_percent = cv;
    return r;
  };
  auto cd = [](double v, double z, double m, double s, double cv) {
    Table2Row r;
    r.speed_mps = v;
    r.rod_mm = z;
    r.setpoint_N = kNaN;
    r.paper_mean_kPa = m;
    r.paper_std_kPa = s;
    r.paper_cv_percent = cv;
    return r;
  };
  return {fc(0.75, 1600, 435, 28.5, 6.55), fc(0.95, 1000, 271, 25.6, 9.44),
          fc(0.95, 1600, 396, 31.0, 7.82), fc(0.95, 2200, 475, 35.6, 7.49),
          fc(1.30, 2200, 328, 41.3, 12.6), cd(0.75, 285, 485, 86.9, 17.9),
          cd(0.95, 310, 280, 62.6, 22.3),  cd(0.95, 285, 427, 75.7, 17.7),
          cd(0.95, 260, 503, 95.6, 19.0),  cd(1.30, 285, 372, 98.8, 26.5)};
}

Table2Result RunTable2(const Config& root) {
  if (!root.Has("table2")) Fail(root.Origin(), ": a table2: section is required");
  // The table2 section is read on its own so that its unknown keys are reported; the rest of the
  // document is the base of every row and is checked by each row's run.
  const Config t =
      Config::FromString(YAML::Dump(root.Node()["table2"]), {}, root.Origin() + " (table2)");
  root.MarkUsed();
  Setup setup;
  setup.origin = root.Origin();
  const int replicates = t.Get<int>("replicates", 12);
  if (replicates < 1) Fail(t.Origin(), ": replicates = ", replicates, ": must be >= 1");
  setup.replicates = replicates;
  const long seed = t.Get<long>("seed", 2020);
  if (seed < 0) Fail(t.Origin(), ": seed = ", seed, ": must be >= 0");
  setup.seed = static_cast<std::uint64_t>(seed);
  Config fit = t.ChildOrEmpty("fit");
  const bool fit_enabled = fit.Get<bool>("enabled", true);
  const int max_iterations = fit.Get<int>("max_iterations", 50);
  const double relative_step = fit.Positive("relative_step", 1e-4);
  Config plist = fit.ListOrEmpty("parameters");

  YAML::Node base = YAML::Clone(root.Node());
  base.remove("table2");
  setup.base_text = YAML::Dump(base);

  // Resolved base (defaults filled in), for the starting values of the fitted parameters.
  const auto rows = PaperTable2();
  Config probe = RowConfig(setup, rows.back(), 0, {});
  BuildExperiment(probe);
  const YAML::Node resolved = YAML::Load(probe.Dump());

  Table2Result result;
  result.replicates = setup.replicates;
  result.seed = setup.seed;
  std::vector<FitParameter> parameters;
  for (std::size_t i = 0; i < plist.Size(); ++i) {
    Config p = plist.Element(i);
    FitParameter fp;
    fp.key = p.Require<std::string>("key");
    fp.lower = p.Require<double>("lower");
    fp.upper = p.Require<double>("upper");
    const double current = ValueAt(resolved, fp.key);
    if (std::isnan(current) && !p.Has("start")) {
      Fail(t.Origin(), ": fit.parameters.", i, ": key '", fp.key,
           "' is not a number in the resolved config (give `start`)");
    }
    // Without a fit the parameters only report the configured values.
    fp.initial = fit_enabled ? p.Get<double>("start", current) : current;
    if (!fit_enabled) p.MarkUsed();
    if (fit_enabled && (!(fp.lower < fp.upper) || fp.initial < fp.lower || fp.initial > fp.upper)) {
      Fail(t.Origin(), ": fit.parameters.", i, " (", fp.key,
           "): need lower < upper and start = ", fp.initial, " within [", fp.lower, ", ", fp.upper,
           "]");
    }
    fp.fitted = fp.initial;
    parameters.push_back(fp);
  }
  t.CheckAllUsed();
  if (fit_enabled && parameters.empty()) {
    Fail(t.Origin(), ": fit.enabled is true but fit.parameters is empty");
  }

  std::vector<Table2Row> constant_rows;
  for (const auto& r : rows) {
    if (!r.force_control) constant_rows.push_back(r);
  }

  if (fit_enabled) {
    std::vector<double> values;
    for (const auto& p : parameters) values.push_back(p.initial);
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = relative_step;
    auto* cost = new ceres::DynamicNumericDiffCostFunction<ConstantRowsCost, ceres::CENTRAL>(
        new ConstantRowsCost(setup, constant_rows, parameters), ceres::TAKE_OWNERSHIP, nd);
    for (std::size_t i = 0; i < parameters.size(); ++i) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(2 * constant_rows.size()));
    ceres::Problem problem;
    std::vector<double*> blocks;
    for (auto& v : values) blocks.push_back(&v);
    problem.AddResidualBlock(cost, nullptr, blocks);
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      problem.SetParameterLowerBound(blocks[i], 0, parameters[i].lower);
      problem.SetParameterUpperBound(blocks[i], 0, parameters[i].upper);
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = max_iterations;
    options.function_tolerance = 1e-8;
    options.parameter_tolerance = 1e-8;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    log::Info("table2: fitting ", parameters.size(), " parameters to the ", constant_rows.size(),
              " constant-depth rows (", setup.replicates, " fields per row)");
    ceres::Solve(options, &problem, &summary);
    log::Info("table2: ", summary.BriefReport());
    if (!summary.IsSolutionUsable()) Fail("table2: the fit failed: ", summary.BriefReport());
    for (std::size_t i = 0; i < parameters.size(); ++i) parameters[i].fitted = values[i];
    result.fitted = true;
    result.fit_report = summary.BriefReport();
    result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
  }
  result.parameters = parameters;

  std::vector<double> fitted;
  for (const auto& p : parameters) fitted.push_back(p.fitted);
  const auto ov = fit_enabled ? Overrides(parameters, fitted) : std::vector<std::string>{};
  for (const auto& r : rows) result.rows.push_back(EvaluateRow(setup, r, ov));
  Config first = RowConfig(setup, rows.front(), 0, ov);
  BuildExperiment(first);
  result.base_config = first.Dump();
  return result;
}

std::string Table2Csv(const Table2Result& result) {
  std::ostringstream out;
  out << "row,method,speed_mps,rod_mm,setpoint_N,role,paper_mean_kPa,model_mean_kPa,"
         "mean_error_percent,paper_std_kPa,model_std_kPa,std_error_percent,paper_cv_percent,"
         "model_cv_percent,model_std_min_kPa,model_std_max_kPa,within_band,moves\n";
  for (const auto& r : result.rows) {
    const auto& p = r.row;
    out << p.Name() << ',' << (p.force_control ? "force control" : "constant depth") << ','
        << Num(p.speed_mps, 6) << ',' << (p.force_control ? "" : Num(p.rod_mm, 6)) << ','
        << (p.force_control ? Num(p.setpoint_N, 6) : "") << ','
        << (p.force_control ? "predicted" : (result.fitted ? "fitted" : "simulated")) << ','
        << Num(p.paper_mean_kPa, 6) << ',' << Fixed(r.mean_kPa, 2) << ','
        << Fixed(100 * (r.mean_kPa - p.paper_mean_kPa) / p.paper_mean_kPa, 2) << ','
        << Num(p.paper_std_kPa, 6) << ',' << Fixed(r.std_kPa, 2) << ','
        << Fixed(100 * (r.std_kPa - p.paper_std_kPa) / p.paper_std_kPa, 2) << ','
        << Num(p.paper_cv_percent, 6) << ',' << Fixed(r.cv_percent, 2) << ','
        << Fixed(r.std_min_kPa, 2) << ',' << Fixed(r.std_max_kPa, 2) << ','
        << Fixed(r.within_band, 4) << ',' << Fixed(r.moves, 1) << '\n';
  }
  return out.str();
}

std::string Table2Markdown(const Table2Result& result) {
  std::ostringstream out;
  out << "# Table 2 reproduction\n\n";
  out << "Each row: " << result.replicates << " seeded fields (seeds " << result.seed << " ... "
      << result.seed + static_cast<std::uint64_t>(result.replicates) - 1
      << "), 40 penetrometer readings per field. Model std = sqrt(mean variance over fields); "
         "the range is the spread of single-field stds.\n\n";
  out << "| method | v (m/s) | z (mm) | F0 (N) | role | SC mean paper | SC mean model | "
         "SC std paper | SC std model (range) | std/mean paper (%) | std/mean model (%) |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : result.rows) {
    const auto& p = r.row;
    out << "| " << (p.force_control ? "force control" : "constant depth") << " | "
        << Fixed(p.speed_mps, 2) << " | " << (p.force_control ? "–" : Fixed(p.rod_mm, 0)) << " | "
        << (p.force_control ? Fixed(p.setpoint_N, 0) : "–") << " | "
        << (p.force_control ? "predicted" : (result.fitted ? "fitted" : "simulated")) << " | "
        << Num(p.paper_mean_kPa, 6) << " | " << Fixed(r.mean_kPa, 1) << " | "
        << Num(p.paper_std_kPa, 6) << " | " << Fixed(r.std_kPa, 1) << " ("
        << Fixed(r.std_min_kPa, 1) << "–" << Fixed(r.std_max_kPa, 1) << ") | "
        << Num(p.paper_cv_percent, 6) << " | " << Fixed(r.cv_percent, 2) << " |\n";
  }
  if (!result.parameters.empty()) {
    out << "\n## " << (result.fitted ? "Fitted parameters" : "Parameters (not fitted)") << "\n\n";
    out << "| key | start | " << (result.fitted ? "fitted" : "value") << " | bounds |\n";
    out << "|---|---|---|---|\n";
    for (const auto& p : result.parameters) {
      out << "| `" << p.key << "` | " << Num(p.initial, 6) << " | " << Num(p.fitted, 6) << " | ["
          << Num(p.lower, 6) << ", " << Num(p.upper, 6) << "] |\n";
    }
    if (result.fitted) {
      out << "\nCeres: " << result.fit_report << "\n";
    }
  }
  // Summary of the predictions.
  double mean_err = 0, cv_err = 0;
  int n = 0;
  for (const auto& r : result.rows) {
    if (!r.row.force_control) continue;
    mean_err += std::abs(r.mean_kPa - r.row.paper_mean_kPa) / r.row.paper_mean_kPa;
    cv_err += std::abs(r.cv_percent - r.row.paper_cv_percent);
    ++n;
  }
  if (n > 0) {
    out << "\nForce-control rows (predictions): mean |SC mean error| "
        << Fixed(100 * mean_err / n, 1) << " %, mean |std/mean error| " << Fixed(cv_err / n, 2)
        << " percentage points.\n";
  }
  return out.str();
}

std::string FittedYaml(const Table2Result& result) {
  YAML::Node root(YAML::NodeType::Map);
  for (const auto& p : result.parameters) {
    std::vector<std::string> parts;
    std::istringstream in(p.key);
    for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
    YAML::Node node = root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = node[parts[i]];
      node.reset(child);
    }
    node[parts.back()] = Num(p.fitted, 6);
  }
  YAML::Emitter out;
  out << root;
  return std::string("# Table 2 fit (seedbed control --table2)\n") + out.c_str() + "\n";
}

}  // namespace seedbed::experiments
