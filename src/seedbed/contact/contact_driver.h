// The single-contact driver behind `seedbed contact`: one contact model between two bodies (two
// spheres, or a sphere a against a plane b), either driven through a prescribed overlap history or
// let free to collide. Input YAML (configs/contact/*.yaml):
//
//   materials: ...               # as for the engine (interaction_table.h)
//   contact: {pairs: [...]}      # must contain the pair of the two bodies' materials
//   bodies:
//     a: {shape: sphere, radius: 0.005, material: soil}   # mass [kg]: default rho 4/3 pi r^3
//     b: {shape: plane, material: steel}                  # or a sphere
//   motion: motion.csv           # time_s,overlap_m[,tangential_displacement_m], relative to the
//   YAML impact: {steps_per_contact: 4000, max_contact_durations: 50}
//
// Geometry of both modes: the normal n points from a to b; a sphere's contact point is on the line
// of centres at its radius minus half the overlap, so arm = radius - overlap/2 (0 for the plane).
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "seedbed/contact/interaction_table.h"
#include "seedbed/core/config.h"

namespace seedbed::contact {

struct DriverBody {
  bool plane = false;  // a surface; only body b may be one
  double radius = 0;   // [m], spheres
  double mass = 0;     // [kg], spheres
  int material = -1;
};

struct SingleContact {
  InteractionTable table;
  DriverBody a, b;
  const ContactModel* model = nullptr;
  double r_eff = 0;         // R* [m]
  double m_eff = 0;         // m* [kg]
  std::string motion_path;  // resolved; empty when the config has none
  int steps_per_contact = 4000;
  double max_contact_durations = 50;
};

// Reads the bodies, the materials and the model of their pair. Throws Error naming the key.
SingleContact ReadSingleContact(const Config& root);

struct MotionSample {
  double time = 0;        // [s]
  double overlap = 0;     // [m]; <= 0 means apart
  double tangential = 0;  // tangential displacement of b relative to a along x [m]
};
// Reads a prescribed-motion CSV (columns time_s, overlap_m, optional tangential_displacement_m;
// at least two rows, strictly increasing times). Errors name the file and line.
std::vector<MotionSample> ReadMotion(const std::string& path);

struct ForceSample {
  double time = 0;              // [s]
  double overlap = 0;           // [m]
  double normal_force = 0;      // force on b along n [N], > 0 repulsive
  double tangential_force = 0;  // force on b along the tangential direction x [N]
  std::string branch;           // the model's branch name, "contact" if it has none, "separated"
};

// Drives the contact through `motion`: velocities are backward differences of the prescribed
// overlap and tangential displacement (zero at the first row), so the tangential spring sees
// exactly the prescribed increments. While overlap <= 0 the force is zero and the history is reset.
std::vector<ForceSample> RunPrescribed(const SingleContact& setup,
                                       const std::vector<MotionSample>& motion);

struct ImpactResult {
  bool separated = false;             // false: the bodies were still touching at the time limit
  double speed = 0;                   // approach speed [m/s]
  double angle_deg = 0;               // angle between the approach velocity and -n [deg]
  double estimated_duration = 0;      // ContactModel::ContactDuration [s]
  double time_step = 0;               // [s]
  double contact_time = 0;            // [s]
  double restitution = 0;             // normal: separation speed / approach speed
  double tangential_restitution = 0;  // -(tangential contact-point velocity after / before)
  double peak_force = 0;              // largest normal force on b [N]
  double max_overlap = 0;             // [m]
  std::vector<ForceSample> series;
};

// Lets the bodies collide at `speed` (relative approach speed; spheres in their centre-of-mass
// frame, the plane fixed), `angle_deg` away from head-on, starting at first touch. Symplectic
// Euler in translation and rotation (spheres with I = (2/5) m r^2) at
// dt = ContactDuration / steps_per_contact; the end of contact is interpolated between steps.
ImpactResult RunImpact(const SingleContact& setup, double speed, double angle_deg = 0);

// time_s,overlap_m,normal_force_N,tangential_force_N,branch with round-trip number formatting.
void WriteForces(std::ostream& out, const std::vector<ForceSample>& samples);
void WriteForcesFile(const std::string& path, const std::vector<ForceSample>& samples);

// Runs scripts/plot_contact.py with /usr/bin/python3 (or $SEEDBED_PYTHON) on a forces CSV, writing
// a PNG of force against overlap. Throws Error when the script is missing or fails.
void PlotForces(const std::string& csv_path, const std::string& png_path, const std::string& title);

}  // namespace seedbed::contact
