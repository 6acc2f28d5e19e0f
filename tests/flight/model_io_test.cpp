// Calibration against SITL, the parameter file, the calibration table and `staygo timings`.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/text.hpp"
#include "flight/ardupilot_params.hpp"
#include "flight/flight_model.hpp"
#include "flight/params.hpp"
#include "flight/timings.hpp"

using namespace staygo::flight;

namespace {

TEST(Calibration, GuidedReproducesSitlWithinFivePercent) {
  std::ifstream in(STAYGO_CALIBRATION_DIR "/arducopter-sitl-guided-4mps.csv");
  ASSERT_TRUE(in) << "calibration file missing";
  const auto model = make_kinematic_model(FlightParams{}, Profile::guided);
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    const auto f = staygo::split_csv(line);
    ASSERT_EQ(f.size(), 4u) << line;
    const auto kind = std::string(staygo::trim(f[0]));
    const double sitl = *staygo::parse_double(f[3]);
    double ours = 0;
    if (kind == "takeoff") ours = model->takeoff_time_s();
    if (kind == "land") ours = model->land_time_s();
    if (kind == "leg") ours = model->leg_time_s(*staygo::parse_double(f[1]));
    if (kind == "penalty") {
      ours = model->penalty_time_s(*staygo::parse_double(f[1]), *staygo::parse_double(f[2]));
    }
    EXPECT_NEAR(ours, sitl, 0.05 * sitl) << line;
    // The horizontal rows are fitted by the controller alone: hold them to 2 %.
    if (kind == "leg" || kind == "penalty") {
      EXPECT_NEAR(ours, sitl, 0.02 * sitl) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 8);
}

TEST(Calibration, AutoReproducesSitlWithinFivePercent) {
  std::ifstream in(STAYGO_CALIBRATION_DIR "/arducopter-sitl-auto-4mps.csv");
  ASSERT_TRUE(in) << "calibration file missing";
  const auto model = make_kinematic_model(FlightParams{}, Profile::auto_mission);
  std::string line;
  std::getline(in, line);  // header
  int rows = 0;
  while (std::getline(in, line)) {
    const auto f = staygo::split_csv(line);
    ASSERT_EQ(f.size(), 4u) << line;
    const auto kind = std::string(staygo::trim(f[0]));
    const double leg_m = *staygo::parse_double(f[1]);
    const double sitl = *staygo::parse_double(f[3]);
    // The SITL penalty rows count proc_s from the vehicle starting toward B, the legs from the
    // AUTO command (config/calibration/README.md): the model's penalty from the go command is
    // that at proc_s + STAYGO_AUTO_START_DELAY.
    const double ours = kind == "leg"
                            ? model->leg_time_s(leg_m)
                            : model->penalty_time_s(leg_m, *staygo::parse_double(f[2]) +
                                                               FlightParams{}.auto_start_delay_s);
    EXPECT_NEAR(ours, sitl, 0.05 * sitl) << line;
    // The legs share one fitted constant (STAYGO_AUTO_START_DELAY): hold them to 1 %; the
    // penalties are not fitted at all.
    if (kind == "leg") {
      EXPECT_NEAR(ours, sitl, 0.01 * sitl) << line;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 6);
}

TEST(ParamFile, BothSyntaxesCommentsAndUnknownNames) {
  std::istringstream in(
      "# a vehicle dump\n"
      "WPNAV_SPEED,1000\n"
      "WPNAV_ACCEL 100   # MAVProxy style\n"
      "\n"
      "  PSC_JERK_XY\t8\n"
      "FRAME_CLASS,1\n"
      "LAND_ALT_LOW , 500\n"
      "STAYGO_MISSION_ALT 25\n");
  const auto r = parse_param_file(in, "v.parm");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->params.wpnav_speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(r->params.wpnav_accel_mps2, 1.0);
  EXPECT_DOUBLE_EQ(r->params.psc_jerk_xy_mps3, 8.0);
  EXPECT_DOUBLE_EQ(r->params.land_alt_low_m, 5.0);
  EXPECT_DOUBLE_EQ(r->params.mission_alt_m, 25.0);
  EXPECT_DOUBLE_EQ(r->params.wpnav_speed_dn_mps, FlightParams{}.wpnav_speed_dn_mps);
  ASSERT_EQ(r->unknown_names.size(), 1u);
  EXPECT_EQ(r->unknown_names[0], "FRAME_CLASS");
  // The line of each parameter the file sets (fly names it when the vehicle disagrees).
  std::istringstream again(
      "# a vehicle dump\n"
      "WPNAV_SPEED,1000\n"
      "WPNAV_ACCEL 100   # MAVProxy style\n"
      "\n"
      "  PSC_JERK_XY\t8\n"
      "FRAME_CLASS,1\n"
      "LAND_ALT_LOW , 500\n"
      "STAYGO_MISSION_ALT 25\n");
  const auto with_lines = parse_param_file_lines(again, "v.parm");
  ASSERT_TRUE(with_lines);
  EXPECT_DOUBLE_EQ(with_lines->file.params.land_alt_low_m, 5.0);
  EXPECT_EQ(with_lines->lines, (std::map<std::string, int>{{"WPNAV_SPEED", 2},
                                                           {"WPNAV_ACCEL", 3},
                                                           {"PSC_JERK_XY", 5},
                                                           {"LAND_ALT_LOW", 7},
                                                           {"STAYGO_MISSION_ALT", 8}}));
}

// The vehicle's parameters: every ArduPilot (not STAYGO_) setting of FlightParams, each once;
// GUIDED uses all but the AUTO S-curve's three; ArduCopter's defaults equal the paper's vehicle
// but for WPNAV_SPEED (paper-setup §2: "ArduCopter defaults except WPNAV_SPEED = 4 m/s").
TEST(VehicleParams, DeclaredOnceWithArduCopterDefaults) {
  std::vector<std::string> ardupilot_names;
  for (const auto& field : flight_param_settings().fields())
    if (!field.info.name.starts_with("STAYGO_")) ardupilot_names.push_back(field.info.name);
  std::vector<std::string> vehicle_names;
  for (const auto& p : vehicle_params()) vehicle_names.emplace_back(p.name);
  EXPECT_EQ(vehicle_names, ardupilot_names);
  std::vector<std::string> auto_only;
  const auto guided = vehicle_params_used(Profile::guided);
  for (const auto& p : vehicle_params()) {
    const bool used = std::any_of(guided.begin(), guided.end(),
                                  [&](const VehicleParam& g) { return g.name == p.name; });
    if (!used) auto_only.emplace_back(p.name);
  }
  EXPECT_EQ(auto_only, (std::vector<std::string>{"WPNAV_JERK", "WPNAV_RADIUS", "ATC_INPUT_TC"}));
  EXPECT_EQ(vehicle_params_used(Profile::auto_mission).size(), vehicle_params().size());

  const FlightParams paper, copter = arducopter_defaults();
  for (const auto& p : vehicle_params()) {
    if (std::string_view(p.name) == "WPNAV_SPEED") continue;
    EXPECT_DOUBLE_EQ(p.get(copter), p.get(paper)) << p.name;
  }
  EXPECT_DOUBLE_EQ(copter.wpnav_speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(paper.wpnav_speed_mps, 4.0);
  // Set/get in the parameter's unit, refused outside ArduPilot's @Range.
  FlightParams p;
  const auto* speed = find_vehicle_param("WPNAV_SPEED");
  ASSERT_NE(speed, nullptr);
  ASSERT_TRUE(speed->set(p, 750));
  EXPECT_DOUBLE_EQ(p.wpnav_speed_mps, 7.5);
  EXPECT_DOUBLE_EQ(speed->get(p), 750);
  const auto refused = speed->set(p, 5000);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("WPNAV_SPEED = 5000"), std::string::npos);
  EXPECT_EQ(find_vehicle_param("STAYGO_MISSION_ALT"), nullptr);
}

TEST(ParamFile, ErrorsNameFileLineAndParameter) {
  struct Case {
    const char* name;
    const char* text;
    const char* expect;
  };
  for (const auto& c :
       {Case{"no value", "WPNAV_SPEED\n", "p.parm:1:"},
        Case{"not a number", "\nWPNAV_SPEED,fast\n", "p.parm:2: WPNAV_SPEED"},
        Case{"too fast", "WPNAV_SPEED 2500\n", "p.parm:1: WPNAV_SPEED = 2500"},
        Case{"accel too low", "WPNAV_ACCEL,10\n", "WPNAV_ACCEL = 10 is out of range"},
        Case{"jerk z", "PSC_JERK_Z 2\n", "PSC_JERK_Z"}}) {
    std::istringstream in(c.text);
    const auto r = parse_param_file(in, "p.parm");
    ASSERT_FALSE(r) << c.name;
    EXPECT_NE(r.error().message.find(c.expect), std::string::npos)
        << c.name << ": " << r.error().message;
  }
}

TEST(ParamFile, ExampleFileIsValid) {
  std::ifstream in(STAYGO_SOURCE_DIR "/config/params/paper.parm");
  ASSERT_TRUE(in);
  const auto r = parse_param_file(in, "paper.parm");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->unknown_names.empty());
  EXPECT_DOUBLE_EQ(r->params.wpnav_speed_mps, 4.0);
}

std::unique_ptr<FlightModel> table(const std::string& text) {
  std::istringstream in(text);
  auto r = parse_calibration_table(in, "t.csv");
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(*r);
}

TEST(CalibrationTable, ExactAtNodesLinearBetweenAndRangeErrors) {
  const auto t = table(
      "kind,leg_m,proc_s,time_s\n"
      "takeoff,10,,10\nland,10,,20\n"
      "leg,20,,8\nleg,60,,16\nleg,100,,30\n"
      "penalty,50,4,8\npenalty,50,8,12\npenalty,100,4,9\npenalty,100,8,15\n");
  EXPECT_DOUBLE_EQ(t->takeoff_time_s(), 10);
  EXPECT_DOUBLE_EQ(t->land_time_s(), 20);
  EXPECT_DOUBLE_EQ(t->leg_time_s(60), 16);
  EXPECT_DOUBLE_EQ(t->leg_time_s(40), 12);
  EXPECT_DOUBLE_EQ(t->leg_time_s(90), 16 + 14 * 0.75);
  EXPECT_DOUBLE_EQ(t->penalty_time_s(50, 6), 10);
  // Bilinear: 75 m halfway between the 50 m and 100 m rows.
  EXPECT_DOUBLE_EQ(t->penalty_time_s(75, 8), 13.5);
  EXPECT_DOUBLE_EQ(t->penalty_time_s(75, 6), 0.5 * (10 + 12));
  // procT past the leg time: the whole leg back.
  EXPECT_DOUBLE_EQ(t->penalty_time_s(60, 30), 16);
  // Outside the measured range: the checks say so as values, before anything is asked.
  EXPECT_TRUE(t->check_takeoff());
  EXPECT_TRUE(t->check_land());
  EXPECT_TRUE(t->check_leg(60));
  EXPECT_TRUE(t->check_penalty(75, 6));
  EXPECT_TRUE(t->check_penalty(60, 30));  // past arrival: the leg's range is enough
  const auto far = t->check_leg(150);
  ASSERT_FALSE(far);
  EXPECT_EQ(far.error().message,
            "calibration table t.csv: leg_m = 150 is outside the table's range [20, 100]");
  const auto early = t->check_penalty(50, 2);
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().message,
            "calibration table t.csv: penalty proc_s (leg_m 50) = 2 is outside the table's "
            "range [4, 8]");
  const auto short_leg = t->check_penalty(30, 6);
  ASSERT_FALSE(short_leg);
  EXPECT_EQ(short_leg.error().message,
            "calibration table t.csv: penalty leg_m = 30 is outside the table's range [50, 100]");
  // Asking what a check refused is a bug in the caller, not bad input.
  EXPECT_THROW((void)t->leg_time_s(150), std::logic_error);
  EXPECT_THROW((void)t->penalty_time_s(50, 2), std::logic_error);
}

TEST(CalibrationTable, BadRowsNameFileAndLine) {
  for (const auto& [text, expect] : std::array<std::pair<const char*, const char*>, 5>{{
           {"kind,leg,proc,time\n", "t.csv:1:"},
           {"kind,leg_m,proc_s,time_s\nleg,25,,x\n", "t.csv:2: time_s"},
           {"kind,leg_m,proc_s,time_s\nhover,25,,3\n", "t.csv:2: kind 'hover'"},
           {"kind,leg_m,proc_s,time_s\npenalty,50,,3\n", "t.csv:2: proc_s is required"},
           {"kind,leg_m,proc_s,time_s\nleg,25,,3\nleg,25,,4\n", "t.csv:3: duplicate"},
       }}) {
    std::istringstream in(text);
    const auto r = parse_calibration_table(in, "t.csv");
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(expect), std::string::npos) << r.error().message;
  }
}

TEST(CalibrationTable, SharedSitlFileLoads) {
  std::ifstream in(STAYGO_CALIBRATION_DIR "/arducopter-sitl-guided-4mps.csv");
  auto r = parse_calibration_table(in, "sitl.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ((*r)->leg_time_s(50), 15.00);
  EXPECT_DOUBLE_EQ((*r)->penalty_time_s(50, 6), 0.5 * (8.16 + 12.12));
}

std::string run(const std::string& args, int* status) {
  const std::string cmd = std::string(STAYGO_BINARY) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int rc = pipe ? pclose(pipe) : -1;
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

TEST(TimingsCommand, JsonMatchesLibrary) {
  for (const auto profile : {Profile::guided, Profile::auto_mission}) {
    int status = 0;
    const auto out = run("timings --json --profile " + std::string(to_string(profile)), &status);
    ASSERT_EQ(status, 0);
    const auto j = nlohmann::json::parse(out);
    const auto model = make_kinematic_model(FlightParams{}, profile);
    EXPECT_EQ(j["profile"], std::string(to_string(profile)));
    EXPECT_DOUBLE_EQ(j["takeoff_s"].get<double>(), model->takeoff_time_s());
    EXPECT_DOUBLE_EQ(j["land_s"].get<double>(), model->land_time_s());
    for (double d : {25, 50, 100, 200, 500}) {
      EXPECT_DOUBLE_EQ(j["leg_s"][fmt::format("{:g}", d)].get<double>(), model->leg_time_s(d));
    }
    for (double p : {2, 4, 6, 8, 10, 12, 14}) {
      EXPECT_DOUBLE_EQ(j["mission_penalty_s"][fmt::format("{:g}", p)].get<double>(),
                       model->penalty_time_s(50, p));
      // penalty_s: procT from the vehicle leaving (the SITL table's rows); the same in GUIDED.
      const double after_leaving = profile == Profile::auto_mission
                                       ? auto_penalty_after_leaving_s(FlightParams{}, 50, p)
                                       : model->penalty_time_s(50, p);
      EXPECT_DOUBLE_EQ(j["penalty_s"][fmt::format("{:g}", p)].get<double>(), after_leaving);
    }
    EXPECT_EQ(j["params"]["WPNAV_SPEED"].get<double>(), 400.0);
  }
}

TEST(TimingsCommand, BadInputExitsTwo) {
  int status = 0;
  (void)run("timings --profile fast", &status);
  EXPECT_EQ(status, 2);
  (void)run("timings --params /nonexistent.parm", &status);
  EXPECT_EQ(status, 2);
  const std::string bad = testing::TempDir() + "/bad.parm";
  std::ofstream(bad) << "WPNAV_SPEED,99999\n";
  (void)run("timings --params " + bad, &status);
  EXPECT_EQ(status, 2);
}

TEST(ParamFile, AByteOrderMarkDoesNotHideTheFirstParameter) {
  // A BOM made "\xEF\xBB\xBFWPNAV_SPEED" an unknown name, silently ignored.
  std::istringstream in("\xEF\xBB\xBFWPNAV_SPEED,800\n");
  auto r = parse_param_file(in, "v.parm");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->unknown_names.empty());
  EXPECT_DOUBLE_EQ(r->params.wpnav_speed_mps, 8.0);
}

TEST(ParamFile, ADirectoryIsOneClearError) {
  auto r = load_param_file(STAYGO_CALIBRATION_DIR);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            std::string(STAYGO_CALIBRATION_DIR) + ": is a directory, not a parameter file");
  auto c = load_calibration_table(STAYGO_CALIBRATION_DIR);
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("is a directory"), std::string::npos);
}

TEST(CalibrationTable, ValuesAreBoundedWhenParsed) {
  for (const char* row : {"leg,1e300,,5", "leg,50,,1e300", "penalty,50,1e300,5", "leg,50,,nan"}) {
    std::istringstream in(std::string("kind,leg_m,proc_s,time_s\n") + row + "\n");
    auto r = parse_calibration_table(in, "c.csv");
    ASSERT_FALSE(r) << row;
    EXPECT_EQ(r.error().message.rfind("c.csv:2: ", 0), 0u) << r.error().message;
  }
}

}  // namespace
