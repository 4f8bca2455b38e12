#include "calibration/calibrate/parameters.h"

#include <cmath>
#include <set>

#include "seedbed/io/csv.h"

namespace seedbed::calibration {

double FreeParameter::FromUnit(double u) const {
  if (scale == ParameterScale::kLog) return lower * std::pow(upper / lower, u);
  return lower + (upper - lower) * u;
}

double FreeParameter::ToUnit(double theta) const {
  if (scale == ParameterScale::kLog) return std::log(theta / lower) / std::log(upper / lower);
  return (theta - lower) / (upper - lower);
}

double FreeParameter::Derivative(double u) const {
  if (scale == ParameterScale::kLog) return FromUnit(u) * std::log(upper / lower);
  return upper - lower;
}

namespace {

// The particle material (particles.material, default the first material) and the index of its
// self pair in contact.pairs.
std::pair<std::string, int> ParticlePair(const Config& scenario) {
  const YAML::Node& root = scenario.Node();
  std::string material;
  if (root["particles"] && root["particles"]["material"]) {
    material = root["particles"]["material"].as<std::string>();
  } else if (root["materials"] && root["materials"].IsMap() && root["materials"].size() > 0) {
    material = root["materials"].begin()->first.as<std::string>();
  }
  if (material.empty()) Fail(scenario.Origin(), ": materials: no particle material is defined");
  const YAML::Node pairs = root["contact"] ? root["contact"]["pairs"] : YAML::Node();
  if (pairs && pairs.IsSequence()) {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const YAML::Node m = pairs[i]["materials"];
      if (m && m.IsSequence() && m.size() == 2 && m[0].as<std::string>() == material &&
          m[1].as<std::string>() == material) {
        return {material, static_cast<int>(i)};
      }
    }
  }
  Fail(scenario.Origin(), ": contact.pairs has no entry for materials [", material, ", ", material,
       "]: the default free parameters belong to it (or list `parameters` explicitly)");
}

}  // namespace

std::vector<FreeParameter> DefaultParameters(const Config& scenario) {
  const auto [material, pair] = ParticlePair(scenario);
  const std::string p = StrCat("contact.pairs.", pair, ".");
  std::vector<FreeParameter> out;
  out.push_back(
      {"surface_energy", {p + "params.surface_energy"}, 5, 60, ParameterScale::kLinear, "J/m^2"});
  out.push_back(
      {"plasticity_ratio", {p + "params.plasticity_ratio"}, 0.3, 0.9, ParameterScale::kLinear, ""});
  out.push_back({"shear_modulus",
                 {StrCat("materials.", material, ".shear_modulus")},
                 3e5,
                 3e6,
                 ParameterScale::kLog,
                 "Pa"});
  out.push_back({"friction", {p + "friction"}, 0.1, 0.8, ParameterScale::kLinear, ""});
  out.push_back(
      {"rolling_friction", {p + "rolling_friction"}, 0.02, 0.4, ParameterScale::kLinear, ""});
  return out;
}

std::vector<FreeParameter> ReadParameters(const Config& root, const Config& scenario) {
  if (!root.Has("parameters")) return DefaultParameters(scenario);
  const Config list = root.List("parameters");
  if (list.Size() == 0) Fail(root.Origin(), ": parameters: empty list (no parameter is free)");
  std::vector<FreeParameter> out;
  std::set<std::string> names, keys;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const Config e = list.Element(i);
    const std::string where = StrCat(list.OriginOf(std::to_string(i)), ": ", e.Path());
    FreeParameter p;
    p.name = e.Require<std::string>("name");
    if (p.name.empty()) Fail(where, ".name: empty");
    if (!names.insert(p.name).second) Fail(where, ".name = ", p.name, ": used twice");
    if (e.Has("key") == e.Has("keys")) Fail(where, ": give either key or keys");
    p.keys = e.Has("key") ? std::vector<std::string>{e.Require<std::string>("key")}
                          : e.Require<std::vector<std::string>>("keys");
    if (p.keys.empty()) Fail(where, ".keys: empty list");
    for (const auto& k : p.keys) {
      if (k.empty() || k.front() == '.' || k.back() == '.' || k.find("..") != std::string::npos) {
        Fail(where, ": key '", k, "' is not a dotted config path");
      }
      if (!keys.insert(k).second) Fail(where, ": key '", k, "' is set by two parameters");
    }
    p.lower = e.Require<double>("lower");
    p.upper = e.Require<double>("upper");
    if (!(p.lower < p.upper)) {
      Fail(where, ": lower = ", p.lower, " must be below upper = ", p.upper);
    }
    const std::string scale = e.OneOf("scale", "linear", {"linear", "log"});
    p.scale = scale == "log" ? ParameterScale::kLog : ParameterScale::kLinear;
    if (p.scale == ParameterScale::kLog && !(p.lower > 0)) {
      Fail(where, ": scale log needs lower > 0 (lower = ", p.lower, ")");
    }
    p.unit = e.Get<std::string>("unit", "");
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<std::string> ParameterOverrides(const std::vector<FreeParameter>& params,
                                            const Eigen::VectorXd& theta) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < params.size(); ++i) {
    for (const auto& k : params[i].keys) out.push_back(k + "=" + io::FormatDouble(theta(i)));
  }
  return out;
}

Eigen::VectorXd ToPhysical(const std::vector<FreeParameter>& params, const Eigen::VectorXd& u) {
  Eigen::VectorXd t(u.size());
  for (Eigen::Index i = 0; i < u.size(); ++i) t(i) = params[i].FromUnit(u(i));
  return t;
}

Eigen::VectorXd ToUnitCube(const std::vector<FreeParameter>& params, const Eigen::VectorXd& theta) {
  Eigen::VectorXd u(theta.size());
  for (Eigen::Index i = 0; i < theta.size(); ++i) u(i) = params[i].ToUnit(theta(i));
  return u;
}

}  // namespace seedbed::calibration
