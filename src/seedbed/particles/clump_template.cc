#include "seedbed/particles/clump_template.h"

#include <cmath>
#include <map>

#include "seedbed/core/error.h"

namespace seedbed::particles {

namespace detail {
// Generated from data/templates/fragment_soil.yaml (src/seedbed/particles/CMakeLists.txt).
extern const char kFragmentSoilYaml[];
}  // namespace detail

void ValidateTemplate(const ClumpTemplate& t, const std::string& where) {
  if (t.name.empty()) Fail(where, ": the template has no name");
  if (t.spheres.empty()) Fail(where, " ('", t.name, "'): the template has no spheres");
  for (std::size_t i = 0; i < t.spheres.size(); ++i) {
    const Sphere& s = t.spheres[i];
    if (!std::isfinite(s.radius)) {
      Fail(where, " ('", t.name, "'): sphere ", i, ": radius = ", s.radius,
           ": must be a finite number");
    }
    if (!(s.radius > 0)) {
      Fail(where, " ('", t.name, "'): sphere ", i, ": radius = ", s.radius, ": must be > 0");
    }
    if (!s.center.allFinite()) {
      Fail(where, " ('", t.name, "'): sphere ", i, ": center = [", s.center.x(), ", ", s.center.y(),
           ", ", s.center.z(), "]: must be finite");
    }
  }
}

std::vector<ClumpTemplate> ParseTemplates(const Config& list) {
  if (!list.IsSequence()) Fail(list.Origin(), ": ", list.Path(), ": must be a list of templates");
  if (list.Size() == 0) Fail(list.Origin(), ": ", list.Path(), ": no templates given");
  std::vector<ClumpTemplate> out;
  std::map<std::string, std::string> seen;  // name -> where
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const Config node = list.Element(i);
    const std::string where = StrCat(list.Origin(), ": ", node.Path());
    if (!node.IsMap()) Fail(where, ": must be a mapping with name and spheres");
    ClumpTemplate t;
    t.name = node.Require<std::string>("name");
    if (t.name.empty()) Fail(where, ": name must not be empty");
    if (const auto [it, fresh] = seen.emplace(t.name, node.Path()); !fresh) {
      Fail(where, " ('", t.name, "'): name already used by ", it->second);
    }
    const Config spheres = node.List("spheres");
    for (std::size_t j = 0; j < spheres.Size(); ++j) {
      const Config s = spheres.Element(j);
      if (!s.IsMap()) Fail(where, " ('", t.name, "'): sphere ", j, ": must be {center, radius}");
      Sphere sphere;
      std::vector<double> c;
      try {
        c = s.Require<std::vector<double>>("center");
        sphere.radius = s.Require<double>("radius");
      } catch (const Error& e) {
        // Config names the key path; add the template's name.
        throw Error(StrCat(e.what(), " (template '", t.name, "', sphere ", j, ")"));
      }
      if (c.size() != 3) {
        Fail(where, " ('", t.name, "'): sphere ", j, ": center has ", c.size(),
             " numbers, expected 3 (x, y, z in m)");
      }
      sphere.center = Vec3(c[0], c[1], c[2]);
      t.spheres.push_back(sphere);
    }
    ValidateTemplate(t, where);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<ClumpTemplate> TemplatesFromYaml(const std::string& yaml, const std::string& origin) {
  const Config root = Config::FromString(yaml, {}, origin);
  auto templates = ParseTemplates(root.List("templates"));
  root.CheckAllUsed();
  return templates;
}

std::vector<ClumpTemplate> LoadTemplates(const std::string& path) {
  const Config root = Config::LoadFile(path);
  auto templates = ParseTemplates(root.List("templates"));
  root.CheckAllUsed();
  return templates;
}

const std::string& DefaultTemplatesYaml() {
  static const std::string yaml(detail::kFragmentSoilYaml);
  return yaml;
}

const std::vector<ClumpTemplate>& DefaultTemplates() {
  static const std::vector<ClumpTemplate> templates =
      TemplatesFromYaml(DefaultTemplatesYaml(), "fragment_soil.yaml (built in)");
  return templates;
}

}  // namespace seedbed::particles
