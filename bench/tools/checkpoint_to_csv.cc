// seedbed_checkpoint_to_csv CHECKPOINT.h5 OUT.csv: writes the clumps of a `seedbed run` checkpoint
// as a packing that particles.import reads back (format: clumps), so that a bed settled once can
// start every later run and benchmark.
//
// Columns x_m, y_m, z_m (centre of mass), qw, qx, qy, qz (orientation of the template's principal
// frame), template (name), scale: exactly what Scene::ImportParticles builds a clump from, written
// with "%.17g" so that the positions and orientations read back to the same doubles. Positions
// along the run's periodic axis are wrapped into [domain.min, domain.max). Template names come
// from the run's resolved config (templates.file, or the built-in templates). Velocities, spins
// and contact history are not carried: an imported packing starts at rest.
//
// A checkpoint with plain spheres (imported with format: spheres, no template) is refused.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "seedbed/core/config.h"
#include "seedbed/core/error.h"
#include "seedbed/io/csv.h"
#include "seedbed/io/h5.h"
#include "seedbed/particles/clump_template.h"

namespace {

using seedbed::Config;
using seedbed::Fail;
using seedbed::StrCat;

void Export(const std::string& checkpoint, const std::string& out) {
  seedbed::io::H5File f = seedbed::io::H5File::OpenRead(checkpoint);
  if (!f.HasAttribute("format") || f.Attribute<std::string>("format") != "seedbed-checkpoint") {
    Fail(checkpoint, ": not a seedbed checkpoint");
  }
  const Config config = Config::FromString(f.ReadString("run/config"), {}, checkpoint);
  const std::string file = config.ChildOrEmpty("templates").Get<std::string>("file", "builtin");
  const std::vector<seedbed::particles::ClumpTemplate> templates =
      file == "builtin" ? seedbed::particles::DefaultTemplates()
                        : seedbed::particles::LoadTemplates(file);
  const Config domain = config.Child("domain");
  const std::string periodic = domain.Get<std::string>("periodic", "none");
  const int axis = periodic == "x" ? 0 : periodic == "y" ? 1 : periodic == "z" ? 2 : -1;
  double lo = 0, length = 0;
  if (axis >= 0) {
    lo = domain.Require<std::vector<double>>("min").at(axis);
    length = domain.Require<std::vector<double>>("max").at(axis) - lo;
  }

  const seedbed::io::Group c = f.OpenGroup("clumps");
  const auto id = c.ReadVector<std::int64_t>("id");
  const std::size_t n = id.size();
  const auto pos = c.ReadMatrix<double>("position", 3, n);
  const auto q = c.ReadMatrix<double>("orientation", 4, n);
  const auto type = c.ReadVector<std::int32_t>("type", n);
  const auto scale = c.ReadVector<double>("scale", n);

  seedbed::io::CsvWriter csv(
      out, {"x_m", "y_m", "z_m", "qw", "qx", "qy", "qz", "template", "scale"},
      {StrCat("clumps of ", checkpoint, " at t = ", f.ReadScalar<double>("run/time"), " s (step ",
              f.ReadScalar<std::int64_t>("run/step"), "), seed ",
              f.ReadScalar<std::int64_t>("run/seed")),
       "read with particles.import: {file: <this file>, format: clumps}"});
  for (std::size_t i = 0; i < n; ++i) {
    if (type[i] < 0 || static_cast<std::size_t>(type[i]) >= templates.size()) {
      Fail(checkpoint, ": clump id ", id[i], " has template index ", type[i],
           ", which is not one of the run's ", templates.size(),
           " templates (a plain sphere cannot be written as a clump)");
    }
    double x[3] = {pos(i, 0), pos(i, 1), pos(i, 2)};
    if (axis >= 0) x[axis] -= length * std::floor((x[axis] - lo) / length);
    csv.TextRow({seedbed::io::FormatDouble(x[0]), seedbed::io::FormatDouble(x[1]),
                 seedbed::io::FormatDouble(x[2]), seedbed::io::FormatDouble(q(i, 0)),
                 seedbed::io::FormatDouble(q(i, 1)), seedbed::io::FormatDouble(q(i, 2)),
                 seedbed::io::FormatDouble(q(i, 3)), templates[type[i]].name,
                 seedbed::io::FormatDouble(scale[i])});
  }
  csv.Close();
  std::printf("%zu clumps written to %s\n", n, out.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CHECKPOINT.h5 OUT.csv\n", argv[0]);
    return 1;
  }
  try {
    Export(argv[1], argv[2]);
  } catch (const seedbed::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
