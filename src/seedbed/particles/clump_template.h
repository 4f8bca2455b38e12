// Clump templates: the shape of a rigid soil clod as a set of overlapping spheres, in metres,
// before scaling. The five default fragment-soil templates (SPEC section 2, docs/particles.md)
// are compiled into the library from data/templates/fragment_soil.yaml; users give their own in
// a YAML file of the same format:
//
//   templates:
//     - name: pair                 # unique, non-empty
//       spheres:                   # at least one
//         - {center: [-0.003, 0, 0], radius: 0.005}   # [m], radius > 0
//         - {center: [0.004, 0, 0], radius: 0.004}
//
// Template coordinates are arbitrary: mass properties (mass_properties.h) re-express a template
// in its principal frame before use.
#pragma once

#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/core/types.h"

namespace seedbed::particles {

struct Sphere {
  Vec3 center = Vec3::Zero();  // [m]
  double radius = 0;           // [m]
};

struct ClumpTemplate {
  std::string name;
  std::vector<Sphere> spheres;
};

// Reads a list of templates from `list` (the value of a `templates:` key). Validates every
// template: non-empty unique name, at least one sphere, finite centre of three numbers, finite
// radius > 0. Errors name the file, the template and the sphere index, e.g.
//   "clods.yaml: templates.2 ('flat'): sphere 1: radius = -0.001: must be > 0".
std::vector<ClumpTemplate> ParseTemplates(const Config& list);
// Loads a YAML file whose root has a `templates:` list; rejects unknown keys.
std::vector<ClumpTemplate> LoadTemplates(const std::string& path);
// The same from YAML text (`origin` names it in messages).
std::vector<ClumpTemplate> TemplatesFromYaml(const std::string& yaml, const std::string& origin);

// The five default fragment-soil templates, parsed from the compiled-in YAML.
const std::vector<ClumpTemplate>& DefaultTemplates();
// The compiled-in YAML text itself (written into output files so a run records its templates).
const std::string& DefaultTemplatesYaml();

// Throws Error if `t` breaks the rules above (for templates built in code).
void ValidateTemplate(const ClumpTemplate& t, const std::string& where);

}  // namespace seedbed::particles
