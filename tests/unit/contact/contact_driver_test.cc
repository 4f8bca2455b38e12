// The single-contact driver (contact/contact_driver.h) in prescribed-motion mode: the branch
// sequence of the EEPA example cycle, separation with history reset, CSV input errors.
#include "seedbed/contact/contact_driver.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/unit/contact/contact_fixture.h"

namespace seedbed::contact {
namespace {

const std::string kConfigs = std::string(SEEDBED_SOURCE_DIR) + "/configs/contact/";

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ContactDriver, ExampleCycleVisitsEveryEepaBranchInOrder) {
  const Config root = Config::LoadFile(kConfigs + "eepa_soil_spheres.yaml");
  const SingleContact s = ReadSingleContact(root);
  EXPECT_NO_THROW(root.CheckAllUsed());
  EXPECT_DOUBLE_EQ(s.r_eff, 0.0025);
  EXPECT_NEAR(s.m_eff, 0.5 * 2600 * 4.0 / 3.0 * kPi * 1.25e-7, 1e-15);
  const std::vector<ForceSample> f = RunPrescribed(s, ReadMotion(s.motion_path));
  ASSERT_EQ(f.size(), 2001u);
  // Collapse runs of equal branches: the sequence of the cycle.
  std::vector<std::string> runs;
  for (const ForceSample& x : f) {
    if (runs.empty() || runs.back() != x.branch) runs.push_back(x.branch);
  }
  const std::vector<std::string> expected = {"separated", "loading", "unloading", "adhesive",
                                             "unloading", "loading", "unloading", "adhesive",
                                             "separated", "loading"};
  EXPECT_EQ(runs, expected);
  // The fresh contact after separation starts on the virgin curve again, with the EDEM damping
  // of its approach speed (0.11 mm in 0.15 s).
  const double e_star = 1.0 / (2 * (1 - 0.28 * 0.28) / (2.56e6));
  const double k1 = 4.0 / 3.0 * e_star * std::sqrt(0.0025);
  const ForceSample& last = f.back();
  EXPECT_EQ(last.branch, "loading");
  const double ln_e = std::log(0.55);
  const double beta = ln_e / std::sqrt(ln_e * ln_e + kPi * kPi);
  const double kn = 2 * e_star * std::sqrt(0.0025 * last.overlap);
  const double damping =
      -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(kn * s.m_eff) * 0.11e-3 / 0.15;
  EXPECT_NEAR(last.normal_force, k1 * std::pow(last.overlap, 1.5) + damping,
              1e-10 * last.normal_force);
  // Adhesion pulls: the most negative force is close to f_min of the first cycle.
  double lowest = 0;
  for (const ForceSample& x : f) lowest = std::min(lowest, x.normal_force);
  EXPECT_LT(lowest, -0.1);
}

TEST(ContactDriver, TangentialDisplacementFollowsTheSpringThenSlides) {
  const Config root = Config::LoadFile(kConfigs + "hertz_mindlin_sliding.yaml");
  const SingleContact s = ReadSingleContact(root);
  const std::vector<MotionSample> motion = ReadMotion(s.motion_path);
  const std::vector<ForceSample> f = RunPrescribed(s, motion);
  const double g_star = 1.0 / (2 * 2 * (2 - 0.28) * (1 + 0.28) / 2.56e6);
  const double k_t = 8 * g_star * std::sqrt(0.0025 * 1e-4);  // Mindlin at the held 0.1 mm
  bool slid = false;
  int sticking = 0;
  for (std::size_t i = 2; i < f.size(); ++i) {
    // The first forward shear, after its first step (where the damping sets in).
    if (motion[i - 1].time <= 0.1 || motion[i].time > 0.4) continue;
    const double limit = 0.33 * f[i].normal_force;
    // Force on b opposes b's displacement and never exceeds the Coulomb limit.
    EXPECT_LE(std::abs(f[i].tangential_force), limit * (1 + 1e-12));
    EXPECT_LE(f[i].tangential_force, 0);
    if (std::abs(f[i].tangential_force) < (1 - 1e-9) * limit) {
      // Sticking at constant speed: the damping is constant, the spring grows by k_t ds.
      const double step = f[i - 1].tangential_force - f[i].tangential_force;
      EXPECT_NEAR(step, k_t * (motion[i].tangential - motion[i - 1].tangential), 1e-12);
      ++sticking;
    } else {
      EXPECT_NEAR(-f[i].tangential_force, limit, 1e-12);
      slid = true;
    }
  }
  EXPECT_GT(sticking, 10);
  EXPECT_TRUE(slid);
}

TEST(ContactDriver, WritesTheDocumentedColumns) {
  std::ostringstream out;
  WriteForces(out, {{0.5, 1e-4, 0.25, -0.01, "loading"}});
  EXPECT_EQ(out.str(),
            "time_s,overlap_m,normal_force_N,tangential_force_N,branch\n"
            "0.5,0.0001,0.25,-0.01,loading\n");
}

TEST(ContactDriver, MotionFileErrorsNameFileAndLine) {
  const std::string back = WriteFile("m_back.csv", "time_s,overlap_m\n0,0\n0.1,1e-5\n0.1,2e-5\n");
  try {
    ReadMotion(back);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(back + ":4: time_s = 0.1: times must increase strictly"),
              std::string::npos)
        << e.what();
  }
  const std::string wrong = WriteFile("m_cols.csv", "t,overlap_m\n0,0\n1,1e-5\n");
  try {
    ReadMotion(wrong);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("time_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadMotion(WriteFile("m_one.csv", "time_s,overlap_m\n0,0\n")), Error);
}

TEST(ContactDriver, BodiesAreValidated) {
  const std::string pairs = "- {materials: [soil, steel]}";
  const auto error = [&](const std::string& bodies) {
    try {
      ReadSingleContact(Config::FromString(testing::ContactYaml(pairs) + bodies, {}, "d.yaml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("bodies:\n  a: {shape: plane, material: steel}\n  b: {radius: 0.005, "
                  "material: soil}\n")
                .find("d.yaml: bodies.a.shape = plane: only body b may be a plane"),
            std::string::npos);
  EXPECT_NE(error("bodies:\n  a: {radius: -1, material: soil}\n  b: {shape: plane, material: "
                  "steel}\n")
                .find("bodies.a.radius = -1: must be > 0"),
            std::string::npos);
  EXPECT_NE(error("bodies:\n  a: {radius: 0.005, material: soil}\n  b: {radius: 0.005, "
                  "material: soil}\n")
                .find("no contact model for materials (soil, soil)"),
            std::string::npos);
}

}  // namespace
}  // namespace seedbed::contact
