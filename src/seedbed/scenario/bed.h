// `seedbed bed`: a settled seedbed in the soil bin, made by pluviation (SPEC section 4: the five
// clump types fall "loosely and evenly" under gravity).
//
//   bed:                       # bin dimensions: scenario/bin.h
//     fill:
//       solid_fraction: 0.5    # expected solid fraction of the loose bed: sets the clump count
//       excess: 1.15           # generate this much more, then trim to depth_m
//       batch_height_m: 0.1    # each batch of rain: a layer of loose clods this thick ...
//       gap_m: 0.02            # ... starting this far above the top of the bed ...
//       drop_speed_mps: 0.5    # ... falling at this speed
//       batch_time_s: 0.12     # time given to a batch before the next one starts
//       scale: {distribution: uniform, min: 0.6, max: 1.5}
//       templates: [round, elongated, bent, flat, compact]   # default: all
//     settle:
//       max_time_s: 3.0        # give up (with a warning) after this long
//       speed_mps: 0.005       # settled when no clump moves faster
//       check_interval_s: 0.02
//     trim: true               # remove clumps whose centre is above depth_m, then settle again
//     surface: {ball_radius_m: 0.005, spacing_m: 0.005}   # scenario/surface.h
//
// The output is a checkpoint of the settled bed (io/checkpoint.h) with a /bed group: surface
// height (which defines h = 0), surface map, bulk density, solid fraction, counts.
#pragma once

#include <string>

#include "seedbed/core/config.h"
#include "seedbed/scenario/bin.h"
#include "seedbed/scenario/surface.h"

namespace seedbed::scenario {

struct BedReport {
  int clumps = 0;
  int spheres = 0;
  double surface_height = 0;  // median surface height [m]
  double surface_p10 = 0;     // 10th and 90th percentile of the surface map [m]
  double surface_p90 = 0;
  double bulk_density = 0;    // mass / (length x width x surface height) [kg/m^3]
  double solid_fraction = 0;  // solid volume / (length x width x surface height)
  double simulated_s = 0;
  bool settled = false;
  bool stopped = false;  // interrupted (Ctrl-C): only the checkpoint was written, not the bed
  SurfaceMap map;
  std::string Describe() const;
};

// The sections a bed is made of: a compaction run must use a bed made with the same ones.
inline constexpr const char* kBedSections[] = {"bed", "materials", "contact", "templates", "seed"};

struct FillOptions {
  double solid_fraction = 0.5;
  double excess = 1.15;
  double batch_height = 0.1;
  double gap = 0.02;
  double drop_speed = 0.5;
  double batch_time = 0.12;
};

struct SettleOptions {
  double max_time = 3.0;
  double speed = 0.005;
  double check_interval = 0.02;
};

// Everything the bed section says (reading it also records its defaults in the config).
struct BedOptions {
  BinOptions bin;
  FillOptions fill;
  SettleOptions settle;
  bool trim = true;
  SurfaceOptions surface;
  Config fill_node = Config::Empty();  // for the size distribution
  std::vector<std::string> templates;  // empty: all templates of the scene
  static BedOptions FromConfig(const Config& root);
};

// Runs `seedbed bed`: builds the bed from `root` and writes it to `out` (a .h5 checkpoint).
// With `resume` it continues an interrupted run from <out without .h5>.run.checkpoint.h5.
BedReport MakeBed(const Config& root, const std::string& out, bool resume);

// Reads the /bed group of a bed file.
BedReport ReadBedReport(const std::string& path);

// Surface measurement of a bin packing (the bed's own definition of h = 0).
SurfaceMap MeasureBinSurface(const particles::ParticleStore& store, const BinOptions& bin,
                             const SurfaceOptions& options);
SurfaceOptions ReadSurfaceOptions(const Config& node, const BinOptions& bin);

}  // namespace seedbed::scenario
