#include "calibration/fit/fit_io.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "seedbed/core/error.h"
#include "seedbed/core/version.h"
#include "seedbed/io/atomic_file.h"
#include "seedbed/io/h5.h"

namespace seedbed::calibration {

using nlohmann::json;
using ojson = nlohmann::ordered_json;  // output keeps the documented key order

namespace {

ojson FitToJson(const CurveFit& f) {
  const auto names = ParamNames(f.model);
  ojson j;
  j["label"] = f.label;
  j["model"] = ModelName(f.model);
  j["formula"] = Formula(f.model, f.data.x_name, f.data.y_name);
  j["x_name"] = f.data.x_name;
  j["y_name"] = f.data.y_name;
  j["param_names"] = names;
  ojson params = ojson::object(), errors = ojson::object();
  for (std::size_t k = 0; k < names.size(); ++k) {
    params[names[k]] = f.params[k];
    errors[names[k]] = f.std_errors[k];
  }
  j["params"] = params;
  j["std_errors"] = errors;
  ojson cov = ojson::array();
  for (Eigen::Index r = 0; r < f.covariance.rows(); ++r) {
    ojson row = ojson::array();
    for (Eigen::Index c = 0; c < f.covariance.cols(); ++c) row.push_back(f.covariance(r, c));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  j["weighting"] = WeightingName(f.weighting);
  j["r_squared"] = f.r_squared;
  j["ssr"] = f.ssr;
  j["chi2"] = f.chi2;
  j["residual_std"] = f.residual_std;
  j["n_points"] = f.n_points;
  j["dof"] = f.dof;
  j["iterations"] = f.iterations;
  j["x"] = f.data.x;
  j["y"] = f.data.y;
  if (!f.data.sigma.empty()) j["sigma"] = f.data.sigma;
  j["fitted"] = f.fitted;
  j["residuals"] = f.residuals;
  return j;
}

// Typed access with messages naming the origin and the key path.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  const json& At(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object()) Fail(origin_, ": ", where, ": expected an object");
    auto it = j.find(key);
    if (it == j.end()) Fail(origin_, ": ", Join(where, key), ": missing");
    return *it;
  }
  double Number(const json& j, const std::string& key, const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_number()) Fail(origin_, ": ", Join(where, key), ": expected a number");
    return v.get<double>();
  }
  int Integer(const json& j, const std::string& key, const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_number_integer()) Fail(origin_, ": ", Join(where, key), ": expected an integer");
    return v.get<int>();
  }
  std::string String(const json& j, const std::string& key, const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_string()) Fail(origin_, ": ", Join(where, key), ": expected a string");
    return v.get<std::string>();
  }
  std::vector<double> Numbers(const json& j, const std::string& key,
                              const std::string& where) const {
    const json& v = At(j, key, where);
    if (!v.is_array()) Fail(origin_, ": ", Join(where, key), ": expected an array of numbers");
    std::vector<double> out;
    for (const auto& e : v) {
      if (!e.is_number()) Fail(origin_, ": ", Join(where, key), ": expected an array of numbers");
      out.push_back(e.get<double>());
    }
    return out;
  }
  [[noreturn]] void Bad(const std::string& where, const std::string& what) const {
    Fail(origin_, ": ", where, ": ", what);
  }
  template <class F>
  auto Wrap(const std::string& where, F f) const {
    try {
      return f();
    } catch (const Error& e) {
      const std::string msg = e.what();
      if (msg.rfind(origin_, 0) == 0) throw;
      Fail(origin_, ": ", where, ": ", msg);
    }
  }
  static std::string Join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  std::string origin_;
};

CurveFit FitFromJson(const Reader& r, const json& j, const std::string& where) {
  CurveFit f;
  f.model = r.Wrap(where, [&] { return ModelFromName(r.String(j, "model", where)); });
  f.label = r.String(j, "label", where);
  f.data.x_name = r.String(j, "x_name", where);
  f.data.y_name = r.String(j, "y_name", where);
  const auto names = ParamNames(f.model);
  const json& params = r.At(j, "params", where);
  const json& errors = r.At(j, "std_errors", where);
  for (const auto& n : names) {
    f.params.push_back(r.Number(params, n, where + ".params"));
    f.std_errors.push_back(r.Number(errors, n, where + ".std_errors"));
  }
  const json& cov = r.At(j, "covariance", where);
  const auto p = static_cast<Eigen::Index>(names.size());
  if (!cov.is_array() || static_cast<Eigen::Index>(cov.size()) != p) {
    r.Bad(where + ".covariance", StrCat("expected a ", p, " x ", p, " array"));
  }
  f.covariance.resize(p, p);
  for (Eigen::Index row = 0; row < p; ++row) {
    const json& cr = cov[static_cast<std::size_t>(row)];
    if (!cr.is_array() || static_cast<Eigen::Index>(cr.size()) != p) {
      r.Bad(where + ".covariance", StrCat("expected a ", p, " x ", p, " array"));
    }
    for (Eigen::Index c = 0; c < p; ++c) {
      const json& v = cr[static_cast<std::size_t>(c)];
      if (!v.is_number()) r.Bad(where + ".covariance", "expected numbers");
      f.covariance(row, c) = v.get<double>();
    }
  }
  f.weighting = r.Wrap(where, [&] { return WeightingFromName(r.String(j, "weighting", where)); });
  f.r_squared = r.Number(j, "r_squared", where);
  f.ssr = r.Number(j, "ssr", where);
  f.chi2 = r.Number(j, "chi2", where);
  f.residual_std = r.Number(j, "residual_std", where);
  f.n_points = r.Integer(j, "n_points", where);
  f.dof = r.Integer(j, "dof", where);
  f.iterations = r.Integer(j, "iterations", where);
  f.data.x = r.Numbers(j, "x", where);
  f.data.y = r.Numbers(j, "y", where);
  if (j.contains("sigma")) f.data.sigma = r.Numbers(j, "sigma", where);
  f.fitted = r.Numbers(j, "fitted", where);
  f.residuals = r.Numbers(j, "residuals", where);
  const std::size_t n = f.data.x.size();
  if (static_cast<int>(n) != f.n_points || f.data.y.size() != n || f.fitted.size() != n ||
      f.residuals.size() != n || (!f.data.sigma.empty() && f.data.sigma.size() != n)) {
    r.Bad(where, StrCat("x, y, sigma, fitted and residuals must hold n_points = ", f.n_points,
                        " values each"));
  }
  return f;
}

}  // namespace

std::string FitJsonText(const SweepFit& fit) {
  ojson j;
  j["schema"] = kFitSchema;
  j["seedbed_version"] = kVersion;
  j["input"] = fit.input;
  j["n_rows"] = fit.n_rows;
  j["options"] = {
      {"error_model",
       fit.options.error_model == ErrorModel::kConstant ? "constant" : "proportional"},
      {"sigma_mode", fit.options.sigma_mode == SigmaMode::kAbsolute ? "absolute" : "relative"}};
  for (const char* family : kKeyedFamilies) {
    ojson list = ojson::array();
    for (const auto& k : fit.Family(family)) {
      ojson e;
      e[FamilyKeyName(family)] = k.key;
      e.update(FitToJson(k.fit));
      list.push_back(e);
    }
    j[family] = list;
  }
  j["sc_vs_fn0"] = fit.sc_vs_fn0 ? FitToJson(*fit.sc_vs_fn0) : ojson(nullptr);
  ojson skipped = ojson::array();
  for (const auto& s : fit.skipped) {
    ojson e = {{"family", s.family}, {"reason", s.reason}};
    if (s.family != "sc_vs_fn0") e[FamilyKeyName(s.family)] = s.key;
    skipped.push_back(e);
  }
  j["skipped"] = skipped;
  return j.dump(2) + "\n";
}

SweepFit ParseFitJson(const std::string& text, const std::string& origin) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    Fail(origin, ": not valid JSON (", e.what(), ")");
  }
  Reader r(origin);
  const std::string schema = r.String(j, "schema", "");
  if (schema != kFitSchema) {
    Fail(origin, ": schema '", schema, "' is not ", kFitSchema, " (not a seedbed fit file?)");
  }
  SweepFit fit;
  fit.input = r.String(j, "input", "");
  fit.n_rows = r.Integer(j, "n_rows", "");
  const json& options = r.At(j, "options", "");
  fit.options.error_model = r.Wrap("options.error_model", [&] {
    return ErrorModelFromName(r.String(options, "error_model", "options"));
  });
  fit.options.sigma_mode = r.Wrap("options.sigma_mode", [&] {
    return SigmaModeFromName(r.String(options, "sigma_mode", "options"));
  });
  for (const char* family : kKeyedFamilies) {
    const json& list = r.At(j, family, "");
    if (!list.is_array()) r.Bad(family, "expected an array");
    auto& out = fit.Family(family);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = StrCat(family, "[", i, "]");
      out.push_back(
          {r.Number(list[i], FamilyKeyName(family), where), FitFromJson(r, list[i], where)});
    }
  }
  const json& sc_fn0 = r.At(j, "sc_vs_fn0", "");
  if (!sc_fn0.is_null()) fit.sc_vs_fn0 = FitFromJson(r, sc_fn0, "sc_vs_fn0");
  const json& skipped = r.At(j, "skipped", "");
  if (!skipped.is_array()) r.Bad("skipped", "expected an array");
  for (std::size_t i = 0; i < skipped.size(); ++i) {
    const std::string where = StrCat("skipped[", i, "]");
    SkippedFit s;
    s.family = r.String(skipped[i], "family", where);
    s.reason = r.String(skipped[i], "reason", where);
    if (s.family != "sc_vs_fn0") {
      s.key = r.Wrap(where, [&] { return r.Number(skipped[i], FamilyKeyName(s.family), where); });
    }
    fit.skipped.push_back(s);
  }
  return fit;
}

void WriteFitJson(const SweepFit& fit, const std::string& path) {
  const std::string text = FitJsonText(fit);
  io::WriteFileAtomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << text;
    out.close();
    if (!out) Fail(path, ": cannot write the fit results");
  });
}

ResponseSurface ResponseSurface::FromFitJson(const std::string& path) {
  return ReadFitJson(path).Surface();
}

SweepFit ReadFitJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, ": cannot open the fit file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseFitJson(text.str(), path);
}

namespace {

void WriteFitGroup(io::Group& g, const CurveFit& f) {
  g.SetAttribute("label", f.label);
  g.SetAttribute("model", std::string(ModelName(f.model)));
  g.SetAttribute("formula", Formula(f.model, f.data.x_name, f.data.y_name));
  g.SetAttribute("x_name", f.data.x_name);
  g.SetAttribute("y_name", f.data.y_name);
  g.SetAttribute("param_names", ParamNames(f.model));
  g.SetAttribute("weighting", std::string(WeightingName(f.weighting)));
  g.SetAttribute("r_squared", f.r_squared);
  g.SetAttribute("ssr", f.ssr);
  g.SetAttribute("chi2", f.chi2);
  g.SetAttribute("residual_std", f.residual_std);
  g.SetAttribute("n_points", f.n_points);
  g.SetAttribute("dof", f.dof);
  g.SetAttribute("iterations", f.iterations);
  const auto p = static_cast<std::size_t>(f.covariance.rows());
  std::vector<double> cov;
  for (std::size_t r = 0; r < p; ++r) {
    for (std::size_t c = 0; c < p; ++c) {
      cov.push_back(f.covariance(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)));
    }
  }
  g.WriteVector("params", f.params);
  g.WriteVector("std_errors", f.std_errors);
  g.WriteMatrix("covariance", cov, p, p);
  g.WriteVector("x", f.data.x);
  g.WriteVector("y", f.data.y);
  if (!f.data.sigma.empty()) g.WriteVector("sigma", f.data.sigma);
  g.WriteVector("fitted", f.fitted);
  g.WriteVector("residuals", f.residuals);
}

void WriteFitTree(io::Group& root, const SweepFit& fit) {
  io::Group g = root.CreateGroup("fit");
  g.SetAttribute("schema", kFitSchema);
  g.SetAttribute("seedbed_version", kVersion);
  g.SetAttribute("input", fit.input);
  g.SetAttribute("n_rows", fit.n_rows);
  g.SetAttribute("error_model",
                 fit.options.error_model == ErrorModel::kConstant ? "constant" : "proportional");
  g.SetAttribute("sigma_mode",
                 fit.options.sigma_mode == SigmaMode::kAbsolute ? "absolute" : "relative");
  for (const char* family : kKeyedFamilies) {
    io::Group fg = g.CreateGroup(family);
    const auto& list = fit.Family(family);
    fg.SetAttribute("count", static_cast<int>(list.size()));
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::string name = std::to_string(i);
      name.insert(0, name.size() < 3 ? 3 - name.size() : 0, '0');  // "000", "001", ...
      io::Group one = fg.CreateGroup(name);
      one.SetAttribute(FamilyKeyName(family), list[i].key);
      WriteFitGroup(one, list[i].fit);
    }
  }
  if (fit.sc_vs_fn0) {
    io::Group one = g.CreateGroup("sc_vs_fn0");
    WriteFitGroup(one, *fit.sc_vs_fn0);
  }
  std::vector<std::string> skipped;
  for (const auto& s : fit.skipped) {
    skipped.push_back(s.family == "sc_vs_fn0" ? StrCat(s.family, ": ", s.reason)
                                              : StrCat(s.family, " ", FamilyKeyName(s.family),
                                                       " = ", s.key, ": ", s.reason));
  }
  if (!skipped.empty()) g.WriteStrings("skipped", skipped);
}

}  // namespace

void WriteFitH5(const SweepFit& fit, const std::string& path) {
  if (!std::filesystem::exists(path)) {
    io::WriteH5Atomically(path, [&](io::H5File& file) { WriteFitTree(file, fit); });
    return;
  }
  io::H5File file = io::H5File::OpenReadWrite(path);
  if (file.Exists("fit")) file.Delete("fit");
  WriteFitTree(file, fit);
  file.Close();
}

}  // namespace seedbed::calibration
