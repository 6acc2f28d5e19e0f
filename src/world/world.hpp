#pragma once
// A world (paper-setup §4): the true probability of a detection event at every POI, hour of day and
// day. Stored as a dense table so the simulator and the Oracle look it up in O(1).
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "core/expected.hpp"

namespace staygo::mission {
struct Plan;
}

namespace staygo::world {

// A world file's parameter (src/world/README.md, "Parameters"): a named probability that its
// rules and default_probability may use instead of a number, so a sweep or a command line can
// set it without another file. Declared in the file: name, value (the default), description.
struct WorldParameter {
  std::string name;
  double value = 0;  // in [0, 1]
  std::string description;
};
// Values set over a file's defaults, by parameter name.
using WorldParameterValues = std::map<std::string, double, std::less<>>;

class World {
 public:
  World() = default;
  // All probabilities start at `initial`.
  World(std::string name, int day_count, int poi_count, double initial = 0.0);

  const std::string& name() const { return name_; }
  int day_count() const { return day_count_; }  // days 0..day_count-1
  int poi_count() const { return poi_count_; }  // POIs 1..poi_count
  // The day from which the world differs from day 0, or -1 when it never changes.
  int change_day() const;

  // poi is 1-based, hour 0..23, day 0..day_count-1.
  double p(int day, int poi, int hour) const { return table_[index(day, poi, hour)]; }
  void set_p(int day, int poi, int hour, double probability);

  // The same world over `day_count` days, its last day held after its end (a copy when
  // day_count <= day_count()). The benchmark flies every world for the same number of days;
  // a trace of the extended world begins with the trace of this one (paper-setup §4 draws
  // day by day).
  World extended(int day_count) const;

  // The parameters the world file declares, with the values this table was painted with.
  const std::vector<WorldParameter>& parameters() const { return parameters_; }
  void set_parameters(std::vector<WorldParameter> parameters) {
    parameters_ = std::move(parameters);
  }

 private:
  std::size_t index(int day, int poi, int hour) const {
    return (static_cast<std::size_t>(day) * static_cast<std::size_t>(poi_count_) +
            static_cast<std::size_t>(poi - 1)) *
               24 +
           static_cast<std::size_t>(hour);
  }
  std::string name_;
  int day_count_ = 0;
  int poi_count_ = 0;
  std::vector<double> table_;
  std::vector<WorldParameter> parameters_;
};

// The built-in worlds on the paper's plan, built from their TOML descriptions
// (config/worlds/*.toml, compiled in): the paper's "stable" (days 0..30) and "changing"
// (days 0..40, probabilities swapped from day 21), and the benchmark's worlds that change
// over days, 0..60 ("flip7", "drift", "seasonal", "moving"; src/world/README.md).
Expected<World> builtin_world(const std::string& name);

// The names builtin_world() knows, the paper's two first.
std::vector<std::string> builtin_world_names();

// A world from a TOML description (format: src/world/README.md) for a plan with `poi_count`
// POIs (and the plan itself, for regions given as rectangles). `values` sets declared
// parameters over the file's defaults; a name the file does not declare, or a value outside
// [0, 1], is ErrorCode::invalid_input ("world 'stable' has no parameter 'hgh' (did you mean
// 'high'?)").
Expected<World> parse_world_toml(std::istream& in, const std::string& source,
                                 const mission::Plan& plan,
                                 const WorldParameterValues& values = {});

// A built-in world's name -> its compiled-in TOML; otherwise reads the TOML file.
Expected<World> load_world(const std::string& name_or_path, const mission::Plan& plan,
                           const WorldParameterValues& values = {});

// "high=0.7" -> {"high", 0.7}; the value a number in [0, 1] (the name is checked against the
// world when it is loaded).
Expected<std::pair<std::string, double>> parse_parameter_assignment(std::string_view text);

}  // namespace staygo::world
