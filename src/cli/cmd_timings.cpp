// staygo timings: the flight model's takeoff, landing, leg and penalty times (paper-setup §2).
#include <fmt/core.h>

#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/command.hpp"
#include "cli/settings_options.hpp"
#include "cli/settings_registry.hpp"
#include "cli/setup_options.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "flight/timings.hpp"

namespace {

using namespace staygo;

constexpr double kLegs_m[] = {25, 50, 100, 200, 500};
constexpr double kProcs_s[] = {2, 4, 6, 8, 10, 12, 14};
constexpr double kPenaltyLeg_m = 50.0;

std::string key(double x) { return fmt::format("{:g}", x); }

nlohmann::json params_json(const flight::FlightParams& p) {
  // ArduPilot names and units, as in a parameter file, so the output can be pasted back.
  return {{"WPNAV_SPEED", p.wpnav_speed_mps * 100},
          {"WPNAV_ACCEL", p.wpnav_accel_mps2 * 100},
          {"WPNAV_JERK", p.wpnav_jerk_mps3},
          {"PSC_JERK_XY", p.psc_jerk_xy_mps3},
          {"WPNAV_SPEED_UP", p.wpnav_speed_up_mps * 100},
          {"WPNAV_SPEED_DN", p.wpnav_speed_dn_mps * 100},
          {"WPNAV_ACCEL_Z", p.wpnav_accel_z_mps2 * 100},
          {"PSC_JERK_Z", p.psc_jerk_z_mps3},
          {"WPNAV_RADIUS", p.wpnav_radius_m * 100},
          {"LAND_SPEED", p.land_speed_mps * 100},
          {"LAND_ALT_LOW", p.land_alt_low_m * 100},
          {"PSC_POSXY_P", p.psc_posxy_p},
          {"PSC_VELXY_P", p.psc_velxy_p},
          {"PSC_VELXY_I", p.psc_velxy_i},
          {"PSC_POSZ_P", p.psc_posz_p},
          {"PSC_VELZ_P", p.psc_velz_p},
          {"ATC_INPUT_TC", p.atc_input_tc_s},
          {"STAYGO_MISSION_ALT", p.mission_alt_m},
          {"STAYGO_ARRIVAL_RADIUS", p.arrival_radius_m},
          {"STAYGO_ARRIVAL_SPEED", p.arrival_speed_mps},
          {"STAYGO_ACCEL_TC", p.accel_tc_s},
          {"STAYGO_TAKEOFF_DELAY", p.takeoff_delay_s},
          {"STAYGO_LAND_DELAY", p.land_detect_delay_s},
          {"STAYGO_AUTO_START_DELAY", p.auto_start_delay_s}};
}

struct Options : cli::ParamFileOption {
  // The setup's [flight] section: --profile, --calibration and the flight parameters.
  app::SetupConfig flight = app::paper_setup();
  bool json = false;
  std::shared_ptr<cli::CommandSettings> settings;
};

int run(const Options& opt) {
  flight::FlightParams params = opt.flight.params;
  if (!opt.params_file.empty()) {
    auto parsed = flight::load_param_file(opt.params_file, params);
    if (!parsed) return cli::input_error(parsed.error().message);
    params = parsed->params;
    for (const auto& name : parsed->unknown_names) {
      fmt::print(stderr, "staygo: warning: {}: unknown parameter {} ignored\n", opt.params_file,
                 name);
    }
  }
  const auto profile = &opt.flight.profile;
  const std::string& calibration_file = opt.flight.calibration_file;
  std::unique_ptr<flight::FlightModel> model;
  if (!calibration_file.empty()) {
    auto table = flight::load_calibration_table(calibration_file);
    if (!table) return cli::input_error(table.error().message);
    model = std::move(*table);
  } else {
    model = flight::make_kinematic_model(params, *profile);
  }

  // A calibration table answers only inside its range: null outside.
  const auto value = [](const Status& answers, auto&& f) -> nlohmann::json {
    if (!answers) return nullptr;
    return f();
  };
  nlohmann::json out;
  out["profile"] = calibration_file.empty() ? std::string(flight::to_string(*profile))
                                            : std::string("calibration");
  out["model"] = model->describe();
  out["params"] = params_json(params);
  out["takeoff_s"] = value(model->check_takeoff(), [&] { return model->takeoff_time_s(); });
  out["land_s"] = value(model->check_land(), [&] { return model->land_time_s(); });
  out["leg_s"] = nlohmann::json::object();
  for (double d : kLegs_m)
    out["leg_s"][key(d)] = value(model->check_leg(d), [&] { return model->leg_time_s(d); });
  out["penalty_leg_m"] = kPenaltyLeg_m;
  // AUTO legs start STAYGO_AUTO_START_DELAY after their command, so procT has two origins:
  // penalty_s counts it from the vehicle leaving (as the SITL table does), mission_penalty_s
  // from the go command (what a mission waits, what simulate and fly use). GUIDED and tables:
  // one and the same.
  const bool auto_model = calibration_file.empty() && *profile == flight::Profile::auto_mission;
  out["penalty_s"] = nlohmann::json::object();
  out["mission_penalty_s"] = nlohmann::json::object();
  for (double p : kProcs_s) {
    const Status answers = model->check_penalty(kPenaltyLeg_m, p);
    out["mission_penalty_s"][key(p)] =
        value(answers, [&] { return model->penalty_time_s(kPenaltyLeg_m, p); });
    out["penalty_s"][key(p)] =
        auto_model ? nlohmann::json(flight::auto_penalty_after_leaving_s(params, kPenaltyLeg_m, p))
                   : out["mission_penalty_s"][key(p)];
  }
  if (opt.json) {
    fmt::print("{}\n", out.dump(2));
    return 0;
  }
  const auto cell = [](const nlohmann::json& j) {
    return j.is_null() ? std::string("out of table") : fmt::format("{:.2f} s", j.get<double>());
  };
  fmt::print("{}\n", model->describe());
  fmt::print("  takeoff to {:g} m      {}\n", params.mission_alt_m, cell(out["takeoff_s"]));
  fmt::print("  land from {:g} m       {}\n", params.mission_alt_m, cell(out["land_s"]));
  fmt::print("  leg (hover to hover)\n");
  for (double d : kLegs_m) fmt::print("    {:>5g} m           {}\n", d, cell(out["leg_s"][key(d)]));
  fmt::print("  penalty on a {:g} m leg (return commanded procT after leaving)\n", kPenaltyLeg_m);
  for (double p : kProcs_s) {
    fmt::print("    procT {:>3g} s       {}\n", p, cell(out["penalty_s"][key(p)]));
  }
  if (auto_model) {
    fmt::print(
        "  penalty in a mission (return commanded procT after the go command; the leg starts\n"
        "  STAYGO_AUTO_START_DELAY {:g} s after it): what simulate and fly use\n",
        params.auto_start_delay_s);
    for (double p : kProcs_s) {
      fmt::print("    procT {:>3g} s       {}\n", p, cell(out["mission_penalty_s"][key(p)]));
    }
  }
  return 0;
}

cli::Runner setup(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  opt->settings = std::make_shared<cli::CommandSettings>("timings", cli::settings_registry());
  cli::bind_flight_model(*opt->settings, opt->flight, *opt);
  opt->settings->add_to(app);
  app.add_flag("--json", opt->json, "print one JSON object instead of the table");
  return [opt] { return run(*opt); };
}

const cli::Registration registration{"timings", "Print the flight model's timings", setup, 20};

}  // namespace
