#include "seedbed/particles/clump_template.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "seedbed/core/error.h"
#include "seedbed/particles/mass_properties.h"

namespace seedbed::particles {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    TemplatesFromYaml(yaml, "clods.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// True if every sphere is linked to the first through a chain of overlapping spheres.
bool Connected(const ClumpTemplate& t) {
  const std::size_t n = t.spheres.size();
  std::vector<bool> seen(n, false);
  std::vector<std::size_t> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < n; ++j) {
      const double reach = t.spheres[i].radius + t.spheres[j].radius;
      if (!seen[j] && (t.spheres[i].center - t.spheres[j].center).norm() < reach) {
        seen[j] = true;
        stack.push_back(j);
      }
    }
  }
  return std::all_of(seen.begin(), seen.end(), [](bool b) { return b; });
}

TEST(ClumpTemplates, FiveDefaultFragmentSoilClods) {
  const auto& t = DefaultTemplates();
  ASSERT_EQ(t.size(), 5u);
  const std::vector<std::string> names{"round", "elongated", "bent", "flat", "compact"};
  for (std::size_t i = 0; i < t.size(); ++i) {
    SCOPED_TRACE(t[i].name);
    EXPECT_EQ(t[i].name, names[i]);
    EXPECT_EQ(t[i].spheres.size(), i + 1);
    EXPECT_TRUE(Connected(t[i]));
    bool has_primary = false;
    for (const Sphere& s : t[i].spheres) {
      // SPEC section 2: element diameters 6-15 mm (60-150 % of the 10 mm primary sphere).
      EXPECT_GE(2 * s.radius, 0.006 - 1e-12);
      EXPECT_LE(2 * s.radius, 0.015 + 1e-12);
      has_primary = has_primary || std::abs(s.radius - 0.005) < 1e-12;
    }
    if (i != 1) {
      EXPECT_TRUE(has_primary);  // the elongated clod has a 12 mm head instead
    }
  }
}

TEST(ClumpTemplates, DefaultShapesAreWhatTheirNamesSay) {
  const auto prepared = PrepareTemplates(DefaultTemplates(), {.rel_tol = 1e-3});
  const auto spread = [](const PreparedTemplate& p) {
    return p.principal_moments[2] / p.principal_moments[0];
  };
  // round: a sphere. elongated: one small moment (about the long axis), two equal large ones.
  EXPECT_NEAR(spread(prepared[0]), 1.0, 1e-9);
  EXPECT_GT(prepared[1].principal_moments[1] / prepared[1].principal_moments[0], 1.6);
  EXPECT_NEAR(prepared[1].principal_moments[2] / prepared[1].principal_moments[1], 1.0, 0.01);
  // flat: the plate's normal carries the largest moment, close to the sum of the other two.
  const Vec3 f = prepared[3].principal_moments;
  EXPECT_GT(f[2] / (f[0] + f[1]), 0.8);
  EXPECT_GT(spread(prepared[3]), 1.6);
  // compact: the most equant of the multi-sphere clods.
  for (int i : {1, 2, 3})
    EXPECT_LT(spread(prepared[4]), spread(prepared[static_cast<std::size_t>(i)]));
  for (const auto& p : prepared) {
    const double d = EquivalentDiameter(p.volume);
    EXPECT_GE(d, 0.0099);
    EXPECT_LE(d, 0.0140);
  }
}

TEST(ClumpTemplates, CompiledInYamlIsTheDataFile) {
  std::ifstream in(SEEDBED_SOURCE_DIR "/data/templates/fragment_soil.yaml");
  ASSERT_TRUE(in) << "data/templates/fragment_soil.yaml";
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(DefaultTemplatesYaml(), s.str());
  const auto from_file = LoadTemplates(SEEDBED_SOURCE_DIR "/data/templates/fragment_soil.yaml");
  ASSERT_EQ(from_file.size(), DefaultTemplates().size());
  for (std::size_t i = 0; i < from_file.size(); ++i) {
    EXPECT_EQ(from_file[i].name, DefaultTemplates()[i].name);
    EXPECT_EQ(from_file[i].spheres.back().center, DefaultTemplates()[i].spheres.back().center);
  }
}

TEST(ClumpTemplates, UserTemplatesFromFile) {
  const auto path = std::filesystem::temp_directory_path() / "seedbed_user_clods.yaml";
  {
    std::ofstream out(path);
    out << "templates:\n"
           "  - name: pair\n"
           "    spheres:\n"
           "      - {center: [-0.003, 0, 0], radius: 0.005}\n"
           "      - {center: [0.004, 0, 0], radius: 4.0e-3}\n"
           "  - name: dot\n"
           "    spheres: [{center: [0, 0, 0], radius: 0.002}]\n";
  }
  const auto t = LoadTemplates(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].name, "pair");
  EXPECT_EQ(t[0].spheres[1].center, Vec3(0.004, 0, 0));
  EXPECT_EQ(t[0].spheres[1].radius, 0.004);
  EXPECT_EQ(t[1].spheres.size(), 1u);
  EXPECT_THROW(LoadTemplates("/nonexistent/clods.yaml"), Error);
}

TEST(ClumpTemplates, ValidationNamesTemplateAndSphere) {
  const std::string ok =
      "templates:\n  - name: a\n    spheres: [{center: [0, 0, 0], radius: 0.001}]\n";
  EXPECT_EQ(ErrorOf(ok), "no error");
  EXPECT_EQ(ErrorOf("templates:\n"
                    "  - name: a\n    spheres: [{center: [0, 0, 0], radius: 0.001}]\n"
                    "  - name: flat\n"
                    "    spheres: [{center: [0, 0, 0], radius: 0.001},"
                    " {center: [0.001, 0, 0], radius: -0.001}]\n"),
            "clods.yaml: templates.1 ('flat'): sphere 1: radius = -0.001: must be > 0");
  EXPECT_EQ(ErrorOf("templates:\n  - name: z\n    spheres: [{center: [0, 0, 0], radius: 0}]\n"),
            "clods.yaml: templates.0 ('z'): sphere 0: radius = 0: must be > 0");
  const std::string nan =
      ErrorOf("templates:\n  - name: n\n    spheres: [{center: [0, 0, 0], radius: .nan}]\n");
  EXPECT_NE(nan.find("templates.0.spheres.0.radius"), std::string::npos) << nan;
  EXPECT_NE(nan.find("finite"), std::string::npos) << nan;
  EXPECT_NE(nan.find("(template 'n', sphere 0)"), std::string::npos) << nan;
  EXPECT_EQ(ErrorOf("templates:\n  - name: e\n    spheres: []\n"),
            "clods.yaml: templates.0 ('e'): the template has no spheres");
  EXPECT_EQ(ErrorOf("templates:\n"
                    "  - name: a\n    spheres: [{center: [0, 0, 0], radius: 0.001}]\n"
                    "  - name: a\n    spheres: [{center: [0, 0, 0], radius: 0.002}]\n"),
            "clods.yaml: templates.1 ('a'): name already used by templates.0");
  EXPECT_EQ(ErrorOf("templates:\n  - name: c\n    spheres: [{center: [0, 0], radius: 0.001}]\n"),
            "clods.yaml: templates.0 ('c'): sphere 0: center has 2 numbers, expected 3 (x, y, z "
            "in m)");
  EXPECT_NE(ErrorOf("templates:\n  - name: u\n    spheres: [{center: [0, 0, 0], radius_m: 1}]\n")
                .find("radius"),
            std::string::npos);
  EXPECT_NE(ErrorOf("templates:\n  - name: k\n    colour: red\n"
                    "    spheres: [{center: [0, 0, 0], radius: 0.001}]\n")
                .find("unknown key 'templates.0.colour'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("templates:\n  - spheres: [{center: [0, 0, 0], radius: 0.001}]\n")
                .find("templates.0.name"),
            std::string::npos);
  EXPECT_NE(ErrorOf("templates: []\n").find("no templates given"), std::string::npos);
  EXPECT_NE(ErrorOf("other: 1\n").find("templates"), std::string::npos);
}

TEST(ClumpTemplates, ValidateTemplateForCodeBuiltTemplates) {
  EXPECT_NO_THROW(ValidateTemplate({"a", {{Vec3::Zero(), 0.001}}}, "test"));
  EXPECT_THROW(ValidateTemplate({"", {{Vec3::Zero(), 0.001}}}, "test"), Error);
  EXPECT_THROW(ValidateTemplate({"a", {}}, "test"), Error);
  EXPECT_THROW(ValidateTemplate({"a", {{Vec3(0, 0, std::nan("")), 0.001}}}, "test"), Error);
  EXPECT_THROW(ValidateTemplate({"a", {{Vec3::Zero(), std::nan("")}}}, "test"), Error);
}

}  // namespace
}  // namespace seedbed::particles
