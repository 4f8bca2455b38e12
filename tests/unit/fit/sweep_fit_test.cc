#include "calibration/fit/sweep_fit.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "calibration/fit/fit_io.h"
#include "calibration/fit/plot.h"
#include "calibration/fit/response_surface.h"
#include "calibration/fit/sweep.h"
#include "seedbed/core/error.h"
#include "seedbed/core/rng.h"
#include "seedbed/io/h5.h"
#include "tests/unit/fit/paper_data.h"

namespace seedbed::calibration {
namespace {

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a seedbed::Error";
  return "";
}

#define EXPECT_ERROR(expr, text)                                          \
  do {                                                                    \
    const std::string msg_ = ErrorOf([&] { (void)(expr); });              \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_; \
  } while (false)

// The paper's sweep: 3 speeds x 7 depths with 2 % noise, SC_std_kPa = the true 2 % (+1 kPa so
// that the h = 0 runs have a sigma too).
Sweep PaperSweep(std::uint64_t seed = 1) {
  const auto paper = ResponseSurface::Paper();
  Rng rng(seed);
  Sweep s;
  s.origin = "paper sweep";
  for (double v : {0.6, 1.0, 1.4}) {
    for (double h : fit_testing::Depths(20)) {
      const double f = paper.Fn0_N(h, v), sc = paper.SC_kPa(h, v);
      const double sd = std::hypot(0.02 * sc, 1.0);
      s.speed_mps.push_back(v);
      s.depth_mm.push_back(h);
      s.fn0_N.push_back(f * (1 + 0.02 * rng.Normal()));
      s.sc_kPa.push_back(sc + sd * rng.Normal());
      s.sc_std_kPa.push_back(sd);
    }
  }
  return s;
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("seedbed_fit_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
  }
  std::filesystem::path dir_;
};

TEST(SweepFit, FitsEveryFamilyOfThePapersSweep) {
  const Sweep sweep = PaperSweep();
  const SweepFit fit = FitSweep(sweep);
  ASSERT_EQ(fit.fn0_vs_depth.size(), 3u);
  ASSERT_EQ(fit.sc_vs_depth.size(), 3u);
  ASSERT_EQ(fit.fn0_vs_speed.size(), 6u);  // depths 20..120; h = 0 has no Fn0(v) fit
  ASSERT_TRUE(fit.sc_vs_fn0.has_value());
  EXPECT_TRUE(fit.skipped.empty());
  EXPECT_EQ(fit.n_rows, 21);
  const auto paper = ResponseSurface::Paper();
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& f = fit.fn0_vs_depth[i];
    const auto& s = fit.sc_vs_depth[i];
    EXPECT_EQ(f.key, paper.Fn0Curves()[i].speed_mps);
    EXPECT_EQ(f.fit.label, StrCat("Fn0(h) at v = ", f.key, " m/s"));
    EXPECT_EQ(f.fit.weighting, Weighting::kConstant);
    EXPECT_EQ(s.fit.weighting, Weighting::kSigmaAbsolute);  // SC_std_kPa is given
    EXPECT_EQ(f.fit.n_points, 7);
    EXPECT_LT(std::abs(s.fit.Param("a") - paper.SCCurves()[i].a), 3 * s.fit.StdError("a"));
    EXPECT_LT(std::abs(s.fit.Param("b") - paper.SCCurves()[i].b), 3 * s.fit.StdError("b"));
  }
  EXPECT_EQ(fit.fn0_vs_speed[0].key, 20.0);
  EXPECT_EQ(fit.fn0_vs_speed[0].fit.label, "Fn0(v) at h = 20 mm");
  EXPECT_EQ(fit.fn0_vs_speed[0].fit.data.x_name, "speed_mps");
  EXPECT_EQ(fit.sc_vs_fn0->n_points, 21);
  EXPECT_GT(fit.sc_vs_fn0->r_squared, 0.95);

  // The response surface of the fits is close to the paper's.
  const ResponseSurface surface = fit.Surface();
  for (double v : {0.6, 0.8, 1.2}) {
    for (double h : {30.0, 90.0}) {
      EXPECT_NEAR(surface.Fn0_N(h, v), paper.Fn0_N(h, v), 0.05 * paper.Fn0_N(h, v));
      EXPECT_NEAR(surface.SC_kPa(h, v), paper.SC_kPa(h, v), 0.05 * paper.SC_kPa(h, v));
    }
  }
}

TEST(SweepFit, Fn0SigmaWeightsTheFn0Fits) {
  Sweep sweep = PaperSweep();
  for (double f : sweep.fn0_N) sweep.fn0_std_N.push_back(0.02 * f + 1.0);
  const SweepFit fit = FitSweep(sweep);
  EXPECT_EQ(fit.fn0_vs_depth[0].fit.weighting, Weighting::kSigmaAbsolute);
  EXPECT_EQ(fit.fn0_vs_speed[0].fit.weighting, Weighting::kSigmaAbsolute);
  EXPECT_EQ(fit.fn0_vs_depth[0].fit.data.sigma.size(), 7u);
}

TEST(SweepFit, GroupsWithTooFewPointsAreSkippedAndListed) {
  Sweep sweep = PaperSweep();
  // One more speed with runs at two depths only, and a depth run at one speed only.
  for (auto [v, h] : {std::pair{0.8, 40.0}, std::pair{0.8, 80.0}, std::pair{1.0, 50.0}}) {
    sweep.speed_mps.push_back(v);
    sweep.depth_mm.push_back(h);
    sweep.fn0_N.push_back(ResponseSurface::Paper().Fn0_N(h, v));
    sweep.sc_kPa.push_back(ResponseSurface::Paper().SC_kPa(h, v));
    sweep.sc_std_kPa.push_back(5);
  }
  const SweepFit fit = FitSweep(sweep);
  EXPECT_EQ(fit.fn0_vs_depth.size(), 3u);
  EXPECT_EQ(fit.fn0_vs_speed.size(), 6u);
  ASSERT_EQ(fit.skipped.size(), 3u);
  EXPECT_EQ(fit.skipped[0].family, "fn0_vs_depth");
  EXPECT_EQ(fit.skipped[0].key, 0.8);
  EXPECT_EQ(fit.skipped[0].reason, "too few points: 2 points, needs at least 3 (parameters + 1)");
  EXPECT_EQ(fit.skipped[1].family, "sc_vs_depth");
  EXPECT_EQ(fit.skipped[2].family, "fn0_vs_speed");
  EXPECT_EQ(fit.skipped[2].key, 50.0);
  // The 0.8 m/s runs still join Fn0(v) at 40 and 80 mm, and the pooled SC(Fn0).
  EXPECT_EQ(fit.fn0_vs_speed[1].fit.n_points, 4);
  EXPECT_EQ(fit.sc_vs_fn0->n_points, 24);
}

TEST(SweepFit, AnSCOfOneSpeedTheDataDoNotDetermineIsSkippedWithItsReason) {
  // SC at 1.0 m/s already saturated at the smallest depth (as the few probes of a small sweep
  // can measure): its rate is not determined. That SC(h) is skipped and listed with the reason;
  // the other speeds, Fn0 and SC(Fn0) are fitted as before.
  Sweep sweep = PaperSweep();
  for (std::size_t i = 0; i < sweep.Size(); ++i) {
    if (sweep.speed_mps[i] == 1.0 && sweep.depth_mm[i] > 0) sweep.sc_kPa[i] = 300;
  }
  const SweepFit fit = FitSweep(sweep);
  ASSERT_EQ(fit.sc_vs_depth.size(), 2u);
  EXPECT_EQ(fit.sc_vs_depth[0].key, 0.6);
  EXPECT_EQ(fit.sc_vs_depth[1].key, 1.4);
  EXPECT_EQ(fit.fn0_vs_depth.size(), 3u);
  ASSERT_EQ(fit.skipped.size(), 1u);
  EXPECT_EQ(fit.skipped[0].family, "sc_vs_depth");
  EXPECT_EQ(fit.skipped[0].key, 1.0);
  EXPECT_NE(fit.skipped[0].reason.find("b is not determined"), std::string::npos)
      << fit.skipped[0].reason;
  // Fn0 data the form cannot follow still stop the fit (SweepFit.ProblemsNameTheFitOrTheRow).
}

TEST(SweepFit, ProblemsNameTheFitOrTheRow) {
  Sweep sweep = PaperSweep();
  // Fn0 falling with depth at 1.0 m/s.
  Sweep bad = sweep;
  for (std::size_t i = 7; i < 14; ++i) bad.fn0_N[i] = 9000 - 60 * bad.depth_mm[i];
  EXPECT_ERROR(FitSweep(bad), "Fn0(h) at v = 1 m/s: Fn0_N does not increase with depth_mm");
  bad = sweep;
  bad.sc_kPa[3] = NAN;
  EXPECT_ERROR(FitSweep(bad), "paper sweep row 3: SC_kPa = nan: must be a finite number");
  bad = sweep;
  bad.speed_mps[2] = 0;
  EXPECT_ERROR(FitSweep(bad), "paper sweep row 2: speed_mps = 0: must be > 0");
  bad = sweep;
  bad.depth_mm[4] = -5;
  EXPECT_ERROR(FitSweep(bad), "paper sweep row 4: depth_mm = -5: must be >= 0");
  bad = sweep;
  bad.sc_std_kPa[5] = 0;
  EXPECT_ERROR(FitSweep(bad), "paper sweep row 5: SC_std_kPa = 0: must be > 0");
  bad = sweep;
  bad.fn0_N.pop_back();
  EXPECT_ERROR(FitSweep(bad), "paper sweep: column Fn0_N has 20 values but speed_mps has 21");
  EXPECT_ERROR(FitSweep(Sweep{}), "sweep: the sweep has no rows");
  Sweep two;
  two.origin = "two.csv";
  two.speed_mps = {1, 1};
  two.depth_mm = {20, 40};
  two.fn0_N = {800, 1700};
  two.sc_kPa = {300, 420};
  EXPECT_ERROR(FitSweep(two), "two.csv: nothing could be fitted");
  EXPECT_ERROR(SweepFit{}.Surface(), "a response surface needs Fn0(h) and SC(h) fits");
}

using SweepFiles = TempDir;

TEST_F(SweepFiles, CsvSweepIsReadWithOptionalColumns) {
  Write("s.csv",
        "# a comment\n"
        "speed_mps,depth_mm,Fn0_N,SC_kPa,note\n"
        "1.0,20,900,280,x\n"
        "1.0,40,2000,400,y\n");
  EXPECT_ERROR(ReadSweepCsv(Path("s.csv")), "column 'note': 'x' is not a number");
  Write("s.csv",
        "speed_mps,depth_mm,Fn0_N,SC_kPa,SC_std_kPa\n"
        "1.0,20,900,280,6\n"
        "1.0,40,2000,400,8\n");
  Sweep s = ReadSweepCsv(Path("s.csv"));
  EXPECT_EQ(s.Size(), 2u);
  EXPECT_EQ(s.sc_std_kPa, (std::vector<double>{6, 8}));
  EXPECT_TRUE(s.fn0_std_N.empty());
  EXPECT_EQ(s.Where(1), Path("s.csv") + ":3");
  EXPECT_FALSE(IsHdf5File(Path("s.csv")));
  EXPECT_EQ(ReadSweep(Path("s.csv")).fn0_N, s.fn0_N);

  Write("bad.csv", "speed_mps,depth_mm,Fn0_N,SC_kPa\n1.0,20,900,280\n-1,40,2000,400\n");
  EXPECT_ERROR(ReadSweepCsv(Path("bad.csv")), Path("bad.csv") + ":3: speed_mps = -1: must be > 0");
  Write("bad.csv", "speed_mps,depth_mm,Fn0_N\n1.0,20,900\n");
  EXPECT_ERROR(ReadSweepCsv(Path("bad.csv")), "missing column 'SC_kPa'");
  Write("bad.csv", "speed_mps,depth_mm,Fn0_N,SC_kPa\n1.0,20,nan,280\n");
  EXPECT_ERROR(ReadSweepCsv(Path("bad.csv")), "column 'Fn0_N': 'nan' is not a finite number");
  EXPECT_ERROR(ReadSweep(Path("missing.csv")), "missing.csv: cannot open the file");
}

TEST_F(SweepFiles, Hdf5SweepIsReadFromResults) {
  const Sweep paper = PaperSweep();
  {
    io::H5File f = io::H5File::Create(Path("sweep.dat"));  // detected by content, not name
    io::Group r = f.CreateGroup("results");
    r.WriteVector("speed_mps", paper.speed_mps);
    r.WriteVector("depth_mm", paper.depth_mm);
    r.WriteVector("Fn0_N", paper.fn0_N);
    r.WriteVector("SC_kPa", paper.sc_kPa);
    r.WriteVector("SC_std_kPa", paper.sc_std_kPa);
  }
  EXPECT_TRUE(IsHdf5File(Path("sweep.dat")));
  const Sweep s = ReadSweep(Path("sweep.dat"));
  EXPECT_EQ(s.fn0_N, paper.fn0_N);
  EXPECT_EQ(s.sc_std_kPa, paper.sc_std_kPa);
  EXPECT_EQ(s.Where(2), Path("sweep.dat") + ": /results index 2");

  {
    io::H5File f = io::H5File::Create(Path("short.h5"));
    io::Group r = f.CreateGroup("results");
    r.WriteVector("speed_mps", paper.speed_mps);
    r.WriteVector("depth_mm", paper.depth_mm);
    r.WriteVector("Fn0_N", std::vector<double>(5, 1.0));
    r.WriteVector("SC_kPa", paper.sc_kPa);
  }
  EXPECT_ERROR(ReadSweepH5(Path("short.h5")), "/results/Fn0_N: has 5 elements, expected 21");
  { io::H5File f = io::H5File::Create(Path("empty.h5")); }
  EXPECT_ERROR(ReadSweepH5(Path("empty.h5")), "empty.h5: no group /results");
  Write("trunc.h5", std::string("\x89HDF\r\n\x1a\n", 8) + "garbage");
  EXPECT_ERROR(ReadSweep(Path("trunc.h5")), "trunc.h5: not an HDF5 file or truncated");
}

using FitFiles = TempDir;

TEST_F(FitFiles, JsonRoundTripsEveryField) {
  Sweep sweep = PaperSweep();
  sweep.speed_mps.push_back(0.8);  // one skipped group of each per-speed family
  sweep.depth_mm.push_back(40);
  sweep.fn0_N.push_back(1900);
  sweep.sc_kPa.push_back(400);
  sweep.sc_std_kPa.push_back(8);
  FitOptions options;
  options.sigma_mode = SigmaMode::kRelative;
  const SweepFit fit = FitSweep(sweep, options);
  WriteFitJson(fit, Path("fit.json"));
  const SweepFit back = ReadFitJson(Path("fit.json"));
  EXPECT_EQ(FitJsonText(back), FitJsonText(fit));  // every written field survives, bit for bit
  EXPECT_EQ(back.options.sigma_mode, SigmaMode::kRelative);
  ASSERT_EQ(back.skipped.size(), 2u);
  EXPECT_EQ(back.skipped[0].key, 0.8);
  const auto& a = fit.sc_vs_depth[1].fit;
  const auto& b = back.sc_vs_depth[1].fit;
  EXPECT_EQ(a.params, b.params);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.data.sigma, b.data.sigma);
  EXPECT_EQ(a.weighting, b.weighting);

  const std::string text = FitJsonText(fit);
  for (const char* key : {"\"schema\": \"seedbed.fit/1\"", "\"fn0_vs_depth\"", "\"sc_vs_depth\"",
                          "\"fn0_vs_speed\"", "\"sc_vs_fn0\"", "\"skipped\"", "\"speed_mps\": 0.6",
                          "\"depth_mm\": 20.0", "\"std_errors\"", "\"covariance\"", "\"r_squared\"",
                          "\"residuals\"", "\"n_points\"", "\"weighting\""}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }

  // The surrogate plant's view: the same surface as the fits give.
  const ResponseSurface surface = ResponseSurface::FromFitJson(Path("fit.json"));
  EXPECT_DOUBLE_EQ(surface.Fn0_N(50, 0.9), fit.Surface().Fn0_N(50, 0.9));
  EXPECT_DOUBLE_EQ(surface.SC_kPa(50, 0.9), fit.Surface().SC_kPa(50, 0.9));
}

TEST_F(FitFiles, BadFitFilesAreNamed) {
  const std::string good = FitJsonText(FitSweep(PaperSweep()));
  EXPECT_ERROR(ParseFitJson("{", "f.json"), "f.json: not valid JSON");
  EXPECT_ERROR(ParseFitJson("{\"schema\": \"other/2\"}", "f.json"),
               "f.json: schema 'other/2' is not seedbed.fit/1");
  std::string missing = good;
  missing.replace(missing.find("\"a\":"), 4, "\"z\":");
  EXPECT_ERROR(ParseFitJson(missing, "f.json"), "f.json: fn0_vs_depth[0].params.a: missing");
  std::string mistyped = good;
  mistyped.replace(mistyped.find("\"n_points\": 7"), 13, "\"n_points\": \"7\"");
  EXPECT_ERROR(ParseFitJson(mistyped, "f.json"),
               "f.json: fn0_vs_depth[0].n_points: expected an integer");
  std::string model = good;
  model.replace(model.find("\"exponential\""), 13, "\"cubic\"");
  EXPECT_ERROR(ParseFitJson(model, "f.json"),
               "f.json: fn0_vs_depth[0]: unknown curve model 'cubic'");
  EXPECT_ERROR(ReadFitJson(Path("none.json")), "none.json: cannot open the fit file");
  EXPECT_ERROR(ResponseSurface::FromFitJson(Path("none.json")), "cannot open the fit file");
}

TEST_F(FitFiles, Hdf5FitGroupInANewFileAndInTheSweepFile) {
  const Sweep sweep = PaperSweep();
  const SweepFit fit = FitSweep(sweep);
  WriteFitH5(fit, Path("fit.h5"));
  {
    io::H5File f = io::H5File::OpenRead(Path("fit.h5"));
    EXPECT_EQ(f.OpenGroup("fit").Attribute<std::string>("schema"), "seedbed.fit/1");
    io::Group g = f.OpenGroup("fit/sc_vs_depth/001");
    EXPECT_EQ(g.Attribute<double>("speed_mps"), 1.0);
    EXPECT_EQ(g.Attribute<std::string>("model"), "exponential");
    EXPECT_EQ(g.Attribute<std::vector<std::string>>("param_names"),
              (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(g.ReadVector<double>("params"), fit.sc_vs_depth[1].fit.params);
    EXPECT_EQ(g.ReadVector<double>("sigma"), fit.sc_vs_depth[1].fit.data.sigma);
    EXPECT_EQ(g.ReadMatrix<double>("covariance", 2, 2).data[1],
              fit.sc_vs_depth[1].fit.covariance(0, 1));
    EXPECT_EQ(f.OpenGroup("fit/fn0_vs_speed").Attribute<std::int64_t>("count"), 6);
    EXPECT_EQ(f.OpenGroup("fit/sc_vs_fn0").ReadVector<double>("params"), fit.sc_vs_fn0->params);
  }
  // Into the sweep file itself: /results stays, /fit is replaced on a second write.
  {
    io::H5File f = io::H5File::Create(Path("sweep.h5"));
    io::Group r = f.CreateGroup("results");
    r.WriteVector("speed_mps", sweep.speed_mps);
    r.WriteVector("depth_mm", sweep.depth_mm);
    r.WriteVector("Fn0_N", sweep.fn0_N);
    r.WriteVector("SC_kPa", sweep.sc_kPa);
  }
  const SweepFit from_file = FitSweep(ReadSweep(Path("sweep.h5")));
  WriteFitH5(from_file, Path("sweep.h5"));
  WriteFitH5(from_file, Path("sweep.h5"));
  io::H5File f = io::H5File::OpenRead(Path("sweep.h5"));
  EXPECT_EQ(f.Children(), (std::vector<std::string>{"fit", "results"}));
  EXPECT_EQ(f.OpenGroup("results").ReadVector<double>("Fn0_N"), sweep.fn0_N);
  EXPECT_EQ(f.OpenGroup("fit/fn0_vs_depth").Children(),
            (std::vector<std::string>{"000", "001", "002"}));
  EXPECT_FALSE(f.Exists("fit/sc_vs_depth/000/sigma"));  // no SC_std_kPa in this file
  Write("text.h5", "not hdf5");
  EXPECT_ERROR(WriteFitH5(fit, Path("text.h5")), "not an HDF5 file");
}

using Plots = TempDir;

TEST_F(Plots, PngsAreDrawnByTheScript) {
  if (access(PlotPython().c_str(), X_OK) != 0) GTEST_SKIP() << PlotPython() << " is missing";
  const Sweep sweep = PaperSweep();
  const SweepFit fit = FitSweep(sweep);
  const auto pngs = PlotSweepFit(sweep, fit, Path("plots"));
  ASSERT_EQ(pngs.size(), 4u);
  for (const auto& png : pngs) {
    std::ifstream in(png, std::ios::binary);
    char magic[8] = {};
    in.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    EXPECT_GT(std::filesystem::file_size(png), 10000u) << png;
  }
  EXPECT_TRUE(std::filesystem::exists(Path("plots/plot_data.json")));
  const std::string data = PlotDataJson(sweep, fit);
  EXPECT_NE(data.find("\"paper, v = 1.4 m/s\""), std::string::npos);
}

TEST_F(Plots, FailuresCarryTheScriptsMessage) {
  const Sweep sweep = PaperSweep();
  const SweepFit fit = FitSweep(sweep);
  Write("fail.py", "import sys\nsys.stderr.write('no matplotlib here\\n')\nsys.exit(3)\n");
  PlotOptions options;
  options.script = Path("fail.py");
  if (access(options.python.c_str(), X_OK) == 0) {
    EXPECT_ERROR(
        PlotSweepFit(sweep, fit, Path("plots"), options),
        "failed (exit status 3) on " + Path("plots/plot_data.json") + ":\nno matplotlib here");
    Write("lazy.py", "pass\n");
    options.script = Path("lazy.py");
    EXPECT_ERROR(PlotSweepFit(sweep, fit, Path("plots"), options),
                 "exited normally but did not write " + Path("plots/fn0_vs_depth.png"));
  }
  options.python = Path("no-python");
  EXPECT_ERROR(PlotSweepFit(sweep, fit, Path("plots"), options),
               "the Python interpreter " + Path("no-python") + " is missing or not executable");
  options.python = PlotPython();
  options.script = Path("none.py");
  if (access(options.python.c_str(), X_OK) == 0) {
    EXPECT_ERROR(PlotSweepFit(sweep, fit, Path("plots"), options),
                 "the plot script " + Path("none.py") + " is missing");
  }
}

}  // namespace
}  // namespace seedbed::calibration
