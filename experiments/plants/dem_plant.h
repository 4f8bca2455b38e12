// The DEM plant: the roller in the DEM seedbed, closed loop (issue 7, SPEC sections 4-5).
//
// Each Advance moves the roller kinematically over one controller sample — forward at the run's
// speed, spinning (175 rpm, rolling sense by default), its bottom ramped linearly from
// height_from to height_to above the bed's initial surface (h = 0 of scenario/surface.h) — runs
// the DEM for that time and returns the mean vertical force on the roller over the sample,
// scaled from the periodic slice to the 1100 mm roller (both sensors together).
//
// The track may be far longer than the bed. The bed file (a settled periodic slice from
// `seedbed bed`) is a tile: copies of it are laid end to end ahead of the roller and the
// compacted soil behind it is dropped, so the world holds a bounded stretch of soil and the cost
// grows with simulated time, not with track length:
//
//   rear wall | dropped ... probes (behind the roller) ... roller ... | tile k | tile k+1 | front
//   wall
//
//   - Tiles alternate with their mirror images (x -> -x): every seam is a mirror plane at which
//     the packing meets its own reflection, exactly as it met the bin's end wall when the bed
//     settled. Each clod touching the wall now touches its mirror image instead; for a
//     Hertz-type law the mirror contact (half the radius, twice the overlap, half the modulus of
//     a rigid wall) carries the same force as the wall did, so the seam starts in equilibrium
//     (no overlaps, no gaps). Copies keep the tile's contact history (mirrored: world-vector
//     slots reflected), so a tile is laid in its settled state; only seam contacts start fresh.
//     `tiling.mirror: false` lays plain translated copies instead (the seam then joins the packing
//     of the start wall to that of the end wall: fewer contacts across it; kept for comparison).
//   - The bin has a floor and two moving end walls: the front wall closes the last tile (it is
//     where that tile's end wall was; its contacts keep their history) and jumps ahead by one
//     tile whenever a tile is appended; a tile is appended when the soil ends less than
//     lookahead_m ahead of the roller's front edge. The rear wall follows the dropped soil: clods
//     are dropped in steps of drop_step_m once they lie wholly behind both the roller's rear edge
//     and every unfinished probe by keep_behind_m, and the rear wall moves to the cut.
//   - The roller starts before the first tile (its centre approach_m + one radius before it) and
//     enters the bed like the roller of `seedbed compact`; travel is measured from there.
//
// Probes (SPEC section 4 penetrometers, TJSD-750: 12 mm, 30 degree cone) measure the compacted
// soil behind the roller while the run goes on: probe j, at track position x_j, starts when the
// roller's rear edge is gap_m past it, its tip clearance_m above the local surface, and
// penetrates depth_m at speed_mps (the local surface: the ball drop of scenario/surface.h over
// the resting clumps, slower than resting_speed_mps, so that a clod the roller throws or carries
// over the spot is not taken for the surface); its force is averaged over 1 / rate_hz windows and
// SC_j = max / (pi d^2 / 4). By default there is one probe at each position the closed loop will
// ask Compactness_kPa for (PlantSetup::reading_positions_m); with probes.count = N they are N
// equally spaced over [probes.from_m, track]. Compactness_kPa reports the nearest probe's SC
// (not an interpolation: each reading is one penetration, as in the field). After the last
// Advance the roller goes on at its last height until every probe has finished.
// The default probe speed is 0.5 m/s instead of the paper's 0.05 m/s: at 0.05 m/s a 100 mm
// penetration takes 2.2 s, in which the roller travels 1.3-3 m that would have to be kept
// behind it; docs/control.md has the measured effect on SC.
//
// Config (`plant.dem:`, unknown keys rejected; lengths in m):
//   bed: bed.h5                 # required: the tile (relative to the config file's folder)
//   roller: {diameter_m: 0.23, length_m: 1.1, rpm: 175, sense: rolling, material: steel,
//            approach_m: 0.02}
//   tiling: {mirror: true, lookahead_m: 0.1, keep_behind_m: 0.05, drop_step_m: 0.05}
//   probes: {count: 0, from_m: (2 R + approach), diameter_m: 0.012, tip_angle_deg: 30,
//            length_m: 0.3, speed_mps: 0.5, depth_m: 0.1, clearance_m: 0.01, gap_m: 0.03,
//            rate_hz: 100, material: steel, resting_speed_mps: 0.2}
//   min_floor_clearance_m: 0.01  # error if the roller bottom is commanded closer to the floor
//
// The plant draws no random numbers: the bed is the field (the seed is only recorded).
// Checkpoints hold the world (io/checkpoint.h format) with the plant's state in /extra/plant.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "experiments/control/plant.h"
#include "seedbed/collision/contact_key.h"
#include "seedbed/particles/particle_store.h"
#include "seedbed/scenario/surface.h"

namespace seedbed::scenario {
class Scene;
}

namespace seedbed::experiments {

struct DemPlantOptions {
  std::string bed;  // bed file (absolute, or relative to the working directory once resolved)
  double roller_diameter_m = 0.23;
  double roller_length_m = 1.1;
  double rpm = 175;
  bool rolling = true;
  std::string roller_material = "steel";
  double approach_m = 0.02;
  bool mirror = true;
  double lookahead_m = 0.1;
  double keep_behind_m = 0.05;
  double drop_step_m = 0.05;
  int probe_count = 0;       // 0: one probe per reading position
  double probe_from_m = -1;  // < 0: 2 R + approach (the roller's rear edge enters the bed there)
  double probe_diameter_m = 0.012;
  double probe_tip_angle_deg = 30;
  double probe_length_m = 0.3;
  double probe_speed_mps = 0.5;
  double probe_depth_m = 0.1;
  double probe_clearance_m = 0.01;
  double probe_gap_m = 0.03;
  double probe_rate_hz = 100;
  std::string probe_material = "steel";
  double probe_resting_speed_mps = 0.2;  // clumps faster than this are not the probe's surface
  double min_floor_clearance_m = 0.01;

  static DemPlantOptions FromConfig(const Config& node);
};

// The settled bed, as the tile that copies are made from.
struct DemTile {
  double length = 0, width = 0, depth = 0;   // bin [m]
  double surface = 0;                        // the bed's h = 0 [m above the floor]
  double dt = 0;                             // the bed's time step [s]
  std::string config_yaml;                   // the bed's resolved config
  std::vector<particles::ClumpSpec> clumps;  // sorted by id
  std::vector<Vec3> angular_momentum;
  std::vector<std::uint64_t> ids;
  // Contact history of the settled bed (keys as stored, values stride each).
  int stride = 0;
  std::vector<collision::PairKey> sphere_keys, geometry_keys;
  std::vector<double> sphere_values, geometry_values;
  std::vector<std::string> geometry_names;  // of the bed's world, by index
  std::vector<double> surface_profile;      // median over y of the surface map, per x cell [m]
  double profile_x0 = 0, profile_dx = 0;
  double max_bounding_radius = 0;
  int spheres = 0;
  static DemTile Load(const std::string& path);
};

class DemPlant final : public Plant {
 public:
  explicit DemPlant(const DemPlantOptions& options);
  ~DemPlant() override;

  std::string Name() const override { return "dem"; }
  void Start(const PlantSetup& setup) override;
  PlantSample Advance(double height_from_mm, double height_to_mm) override;
  std::vector<double> Compactness_kPa(const std::vector<double>& positions_m) override;
  std::vector<std::pair<std::string, std::string>> Info() const override;
  bool CanCheckpoint() const override { return true; }
  void WriteCheckpoint(const std::string& path,
                       const std::function<void(io::Group&)>& extra) const override;
  void Resume(const PlantSetup& setup, const std::string& path) override;

  // For tests and reports.
  struct Probe {
    double x = 0, y = 0;  // track position [m] and lateral position [m]
    int slot = -1;        // pool geometry while penetrating
    int state = 0;        // 0 waiting, 1 penetrating, 2 done
    double t_start = 0, t_end = 0, surface = 0;
    double sum = 0, max = 0;  // running window sum and the largest window mean [N]
    std::int64_t steps = 0, window = 0;
    double sc_kPa = kNaN;
  };
  const std::vector<Probe>& probes() const { return probes_; }
  std::size_t NumClumps() const;
  std::size_t MaxClumps() const { return max_clumps_; }
  std::size_t MaxSpheres() const { return max_spheres_; }
  std::int64_t TilesLaid() const { return tiles_; }
  std::int64_t ClumpsDropped() const { return dropped_; }
  double SoilFront_m() const { return front_x_; }  // world x of the front wall
  double SoilRear_m() const { return rear_x_; }    // world x of the rear wall
  double TileLength_m() const { return tile_.length; }
  double SurfaceHeight_m() const { return tile_.surface; }
  double RollerX_m() const;  // world x of the roller axis now
  double WallSeconds() const { return wall_s_; }
  std::int64_t Steps() const { return steps_; }

 private:
  void Build(const PlantSetup& setup);
  void LayTile();
  void FlushHistory();
  void DropBehind(double roller_x);
  void StartProbes(double roller_x);
  void AfterStep();
  void RunSample(double height_from_mm, double height_to_mm, double& mean_force);
  double LocalSurface(double x) const;
  double RollerXAt(std::int64_t k) const;
  double BottomZ(double height_mm) const;

  DemPlantOptions options_;
  DemTile tile_;
  PlantSetup setup_;
  std::unique_ptr<scenario::Scene> scene_;
  int roller_ = -1, floor_ = -1, rear_ = -1, front_ = -1;
  std::vector<int> slots_;          // geometry index of every probe of the pool
  std::vector<int> slot_probe_;     // probe using each slot, -1 if free
  std::vector<int> tile_geometry_;  // bed geometry index -> plant geometry index (-1: none)
  double radius_ = 0, scale_ = 1, x0_ = 0;
  double front_x_ = 0, rear_x_ = 0;
  std::int64_t k_ = 0;      // samples done
  std::int64_t tiles_ = 0;  // tiles laid
  std::int64_t dropped_ = 0;
  std::size_t max_clumps_ = 0, max_spheres_ = 0;
  std::vector<Probe> probes_;
  std::size_t next_probe_ = 0;  // first probe not started
  double force_sum_ = 0;
  std::int64_t force_steps_ = 0;
  double last_height_mm_ = 0;
  std::int64_t steps_ = 0;
  double wall_s_ = 0;
  bool finished_ = false;
  scenario::SurfaceOptions surface_options_;
  // History of the tiles laid since the last step, placed at the next neighbour-list build.
  std::vector<collision::PairKey> pending_sphere_keys_, pending_geometry_keys_;
  std::vector<double> pending_sphere_values_, pending_geometry_values_;
  bool history_dirty_ = false;  // pending entries not yet handed to the world
};

std::unique_ptr<Plant> MakeDemPlant(const Config& node);

}  // namespace seedbed::experiments
