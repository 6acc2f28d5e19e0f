#include "cli/mission_output.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ostream>
#include <sstream>

#include "cli/command.hpp"
#include "core/text.hpp"
#include "sim/mission_log.hpp"

namespace staygo::cli {

void write_timeline_csv(std::ostream& out, const sim::MissionResult& result) {
  fmt::print(out, "t_s,clock_s,clock,kind,poi,detail\n");
  for (const auto& e : result.timeline) {
    fmt::print(out, "{:.3f},{:.3f},{},{},{},{}\n", e.clock_s - result.start_clock_s, e.clock_s,
               format_clock(e.clock_s), sim::to_string(e.kind), e.poi, e.detail);
  }
}

nlohmann::json mission_json(const sim::MissionResult& result) {
  nlohmann::json j;
  j["start_clock"] = format_clock(result.start_clock_s);
  j["start_clock_s"] = result.start_clock_s;
  j["end_clock"] = format_clock(result.end_clock_s);
  j["mission_time_s"] = result.mission_time_s;
  j["daily_penalty_s"] = result.daily_penalty_s;
  auto& decisions = j["decisions"] = nlohmann::json::array();
  for (const auto& v : result.visits) {
    decisions.push_back({{"poi", v.poi},
                         {"hour", v.hour},
                         {"clock_s", v.clock_s},
                         {"decision", policies::to_string(v.decision)},
                         {"event", v.event ? 1 : 0}});
  }
  auto& events = j["events"] = nlohmann::json::array();
  for (const auto& e : result.timeline) {
    events.push_back({{"t_s", e.clock_s - result.start_clock_s},
                      {"clock_s", e.clock_s},
                      {"clock", format_clock(e.clock_s)},
                      {"kind", sim::to_string(e.kind)},
                      {"poi", e.poi},
                      {"detail", e.detail}});
  }
  return j;
}

void print_mission_text(const sim::MissionResult& result, const std::string& title) {
  int gos = 0, events = 0, wrong = 0;
  for (const auto& v : result.visits) {
    gos += v.decision == policies::Decision::go;
    events += v.event;
    wrong += (v.decision == policies::Decision::go) == v.event;
  }
  fmt::print("{}\n", title);
  fmt::print("  start {}  end {}  mission time {:.2f} s ({:.2f} min)\n",
             format_clock(result.start_clock_s), format_clock(result.end_clock_s),
             result.mission_time_s, result.mission_time_s / 60.0);
  fmt::print("  {} POIs: {} go, {} wait, {} events, {} wrong decisions, daily penalty {:.2f} s\n",
             result.visits.size(), gos, result.visits.size() - static_cast<std::size_t>(gos),
             events, wrong, result.daily_penalty_s);
}

int write_mission_files(const std::string& timeline_file, const std::string& log_file,
                        const mission::Plan& plan, int day, const sim::MissionResult& result) {
  if (!timeline_file.empty()) {
    std::ostringstream csv;
    write_timeline_csv(csv, result);
    if (int status = write_output(timeline_file, csv.str())) return status;
  }
  if (!log_file.empty()) {
    std::ostringstream log_csv;
    sim::write_mission_log(log_csv, {plan.name, plan.fingerprint(), day, result.start_clock_s,
                                     result.end_clock_s, result.visits});
    if (int status = write_output(log_file, log_csv.str())) return status;
  }
  return 0;
}

}  // namespace staygo::cli
