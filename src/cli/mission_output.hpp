#pragma once
// How a flown mission is printed, shared by simulate and fly so their outputs compare directly.
#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>

#include "mission/plan.hpp"
#include "sim/simulator.hpp"

namespace staygo::cli {

// CSV header t_s,clock_s,clock,kind,poi,detail; t_s counts from the takeoff command.
void write_timeline_csv(std::ostream& out, const sim::MissionResult& result);
nlohmann::json mission_json(const sim::MissionResult& result);
void print_mission_text(const sim::MissionResult& result, const std::string& title);

// Writes the --timeline and --log files of a flown mission (an empty name: not asked for)
// through write_output; returns its exit status (0, or 1 after naming the file).
int write_mission_files(const std::string& timeline_file, const std::string& log_file,
                        const mission::Plan& plan, int day, const sim::MissionResult& result);

}  // namespace staygo::cli
