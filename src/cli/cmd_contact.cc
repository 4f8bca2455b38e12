// `seedbed contact`: the single-contact driver (contact/contact_driver.h).
//
//   seedbed contact CONFIG [-o forces.csv] [--plot forces.png]           prescribed motion
//   seedbed contact CONFIG --impact SPEED [--angle DEG] [-o] [--plot]    free collision
//   seedbed contact [CONFIG] --list-models                               registered models
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "seedbed/contact/contact_driver.h"
#include "seedbed/core/log.h"
#include "src/cli/commands.h"

namespace seedbed::cli {

namespace {

struct ContactArgs {
  ConfigArgs config;
  std::string output;
  std::string plot;
  std::string motion;
  std::optional<double> impact_speed;
  double angle_deg = 0;
  bool list_models = false;
};

void ListModels(const ContactArgs& args) {
  contact::ModelRegistry registry = contact::ModelRegistry::WithBuiltins();
  if (!args.config.path.empty()) {
    const Config root = Config::LoadFile(args.config.path, args.config.overrides);
    contact::InteractionTable::FromConfig(root, registry);
  }
  for (const auto& e : registry.Entries()) {
    std::printf("%-16s %s [%s]\n", e.name.c_str(), e.summary.c_str(), e.origin.c_str());
  }
}

void Run(const ContactArgs& args) {
  if (args.list_models) return ListModels(args);
  if (args.config.path.empty()) Fail("seedbed contact: a CONFIG file is required");
  const Config root = Config::LoadFile(args.config.path, args.config.overrides);
  const contact::SingleContact setup = contact::ReadSingleContact(root);
  root.CheckAllUsed();
  const std::string pair = StrCat(setup.table.GetMaterial(setup.a.material).name, "-",
                                  setup.table.GetMaterial(setup.b.material).name);

  std::vector<contact::ForceSample> samples;
  std::string title;
  if (args.impact_speed) {
    const contact::ImpactResult r = contact::RunImpact(setup, *args.impact_speed, args.angle_deg);
    samples = r.series;
    title = StrCat(setup.model->Name(), " ", pair, ": impact at ", r.speed, " m/s");
    std::printf("impact: model %s, materials %s, R* = %.6g m, m* = %.6g kg, speed %.6g m/s",
                std::string(setup.model->Name()).c_str(), pair.c_str(), setup.r_eff, setup.m_eff,
                r.speed);
    if (r.angle_deg > 0) std::printf(", %.6g deg from head-on", r.angle_deg);
    std::printf("\n  time step            %.6g s (elastic estimate %.6g s / %d)\n", r.time_step,
                r.estimated_duration, setup.steps_per_contact);
    if (!r.separated) {
      std::printf("  the bodies did not separate within %.6g s (adhesion holds them)\n",
                  r.contact_time);
    } else {
      std::printf("  contact time         %.6g s\n", r.contact_time);
      std::printf("  restitution          %.6g\n", r.restitution);
      if (r.angle_deg > 0) {
        std::printf("  tangential restitution %.6g\n", r.tangential_restitution);
      }
    }
    std::printf("  peak normal force    %.6g N\n", r.peak_force);
    std::printf("  max overlap          %.6g m\n", r.max_overlap);
  } else {
    const std::string motion_path = !args.motion.empty() ? args.motion : setup.motion_path;
    if (motion_path.empty()) {
      Fail(root.Origin(),
           ": no prescribed motion: set motion: <file.csv> or pass --motion "
           "(or use --impact SPEED)");
    }
    samples = contact::RunPrescribed(setup, contact::ReadMotion(motion_path));
    title = StrCat(setup.model->Name(), " ", pair, ": ", motion_path);
  }

  if (args.output.empty() && args.plot.empty()) {
    if (!args.impact_speed) contact::WriteForces(std::cout, samples);
    return;
  }
  if (!args.output.empty()) {
    contact::WriteForcesFile(args.output, samples);
    log::Info("wrote ", samples.size(), " rows to ", args.output);
  }
  if (!args.plot.empty()) {
    std::string data = args.output;
    if (data.empty()) {  // the plot script reads a file: a temporary one
      data =
          (std::filesystem::temp_directory_path() / StrCat("seedbed_contact_", ::getpid(), ".csv"))
              .string();
      contact::WriteForcesFile(data, samples);
    }
    contact::PlotForces(data, args.plot, title);
    if (args.output.empty()) std::filesystem::remove(data);
    log::Info("wrote ", args.plot);
  }
}

}  // namespace

void AddContactCommand(CLI::App& app) {
  auto args = std::make_shared<ContactArgs>();
  CLI::App* sub = app.add_subcommand(
      "contact",
      "Single-contact driver: drive one contact model through a prescribed overlap history "
      "(CSV time_s,overlap_m[,tangential_displacement_m]) or let two bodies collide (--impact)");
  AddConfigArgs(*sub, args->config, false);
  sub->add_option("-o,--output", args->output,
                  "Forces CSV time_s,overlap_m,normal_force_N,tangential_force_N,branch "
                  "(default: stdout for prescribed motion)");
  sub->add_option("--plot", args->plot, "Also draw force against overlap into this PNG");
  sub->add_option("--motion", args->motion, "Prescribed-motion CSV (overrides motion: in CONFIG)")
      ->check(CLI::ExistingFile);
  sub->add_option("--impact", args->impact_speed,
                  "Let the bodies collide at this approach speed [m/s] and print contact time, "
                  "restitution and peak force")
      ->check(CLI::PositiveNumber);
  sub->add_option("--angle", args->angle_deg,
                  "Impact angle from head-on [deg] (oblique impact, with --impact)")
      ->check(CLI::Range(0.0, 89.9));
  sub->add_flag("--list-models", args->list_models,
                "List the contact models (built-in, and the plugins of CONFIG if given)");
  sub->callback([args] { Run(*args); });
}

}  // namespace seedbed::cli
