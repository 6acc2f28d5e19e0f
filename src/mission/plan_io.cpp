#include "mission/plan_io.hpp"

#include <fmt/format.h>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/input_file.hpp"
#include "core/limits.hpp"
#include "core/text.hpp"

namespace staygo::mission {

namespace {

using nlohmann::json;

constexpr int kNavWaypoint = 16;  // MAV_CMD_NAV_WAYPOINT

struct LatLon {
  double lat_deg = 0;
  double lon_deg = 0;
};

std::string plan_name(const std::string& source) {
  auto stem = std::filesystem::path(source).stem().string();
  return stem.empty() ? source : stem;
}

bool valid_lat_lon(double lat_deg, double lon_deg) {
  return std::isfinite(lat_deg) && std::isfinite(lon_deg) && std::abs(lat_deg) <= 90.0 &&
         std::abs(lon_deg) <= 180.0;
}

// Every POI within the mission radius of home, by the geodesic on WGS84 (a waypoint on the far
// side of the Earth would otherwise project close to home on the tangent plane).
Status check_geo_radius(const std::string& where, LatLon home, LatLon p) {
  double distance_m = 0;
  GeographicLib::Geodesic::WGS84().Inverse(home.lat_deg, home.lon_deg, p.lat_deg, p.lon_deg,
                                           distance_m);
  if (!(distance_m <= limits::kMaxMissionRadius_m))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: ({:g}, {:g}) is {:.0f} km from home, beyond the mission "
                             "radius of {:g} km",
                             where, p.lat_deg, p.lon_deg, distance_m / 1000.0,
                             limits::kMaxMissionRadius_m / 1000.0)};
  return Ok{};
}

Error too_many_pois(const std::string& where) {
  return Error{
      ErrorCode::invalid_input,
      fmt::format("{}: more than {} POIs (the most a plan may have)", where, limits::kMaxPois)};
}

// x east, y north on the tangent plane at home; altitudes are dropped (plans are 2-D, the
// mission altitude is a flight setting).
Plan project(const std::string& source, LatLon home, const std::vector<LatLon>& pois) {
  const GeographicLib::LocalCartesian frame(home.lat_deg, home.lon_deg, 0.0);
  Plan plan;
  plan.name = plan_name(source);
  plan.home = {0.0, 0.0};
  for (const auto& p : pois) {
    double x = 0, y = 0, z = 0;
    frame.Forward(p.lat_deg, p.lon_deg, 0.0, x, y, z);
    plan.pois.push_back({x, y});
  }
  return plan;
}

// ---- QGroundControl .plan -------------------------------------------------------------------

Error field_error(const std::string& source, const std::string& field, const std::string& what) {
  return Error{ErrorCode::invalid_input, fmt::format("{}: {}: {}", source, field, what)};
}

Status collect_items(const json& items, const std::string& path, const std::string& source,
                     LatLon home, std::vector<LatLon>& out) {
  if (!items.is_array()) return field_error(source, path, "expected an array of mission items");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& item = items[i];
    const std::string here = fmt::format("{}[{}]", path, i);
    if (!item.is_object()) return field_error(source, here, "expected an object");
    const auto type = item.find("type");
    if (type == item.end() || !type->is_string())
      return field_error(source, here + ".type", "missing (expected SimpleItem or ComplexItem)");
    if (*type == "SimpleItem") {
      const auto command = item.find("command");
      if (command == item.end() || !command->is_number_integer())
        return field_error(source, here + ".command", "missing or not an integer");
      // Compared as the JSON's own integer, so a huge command cannot wrap to 16.
      if (!(command->is_number_unsigned() ? command->get<std::uint64_t>() == kNavWaypoint
                                          : command->get<std::int64_t>() == kNavWaypoint))
        continue;  // takeoff, RTL, land, DO_*: not POIs
      const auto params = item.find("params");
      if (params == item.end() || !params->is_array() || params->size() != 7)
        return field_error(source, here + ".params", "expected an array of 7 parameters");
      const auto& lat = (*params)[4];
      const auto& lon = (*params)[5];
      if (!lat.is_number())
        return field_error(source, here + ".params[4]", "latitude not a number");
      if (!lon.is_number())
        return field_error(source, here + ".params[5]", "longitude not a number");
      const LatLon p{lat.get<double>(), lon.get<double>()};
      if (!valid_lat_lon(p.lat_deg, p.lon_deg))
        return field_error(
            source, here + ".params",
            fmt::format("({:g}, {:g}) is not a latitude/longitude", p.lat_deg, p.lon_deg));
      if (auto s = check_geo_radius(fmt::format("{}: {}.params", source, here), home, p); !s)
        return s;
      if (out.size() >= static_cast<std::size_t>(limits::kMaxPois))
        return too_many_pois(fmt::format("{}: {}", source, here));
      out.push_back(p);
    } else if (*type == "ComplexItem") {
      // Surveys and corridor scans store the waypoints QGC generated for them; fly those.
      const auto transect = item.find("TransectStyleComplexItem");
      if (transect != item.end() && transect->is_object() && transect->contains("Items")) {
        auto status = collect_items((*transect)["Items"], here + ".TransectStyleComplexItem.Items",
                                    source, home, out);
        if (!status) return status;
      } else if (item.contains("Items")) {
        auto status = collect_items(item["Items"], here + ".Items", source, home, out);
        if (!status) return status;
      } else {
        const auto kind_it = item.find("complexItemType");
        const std::string kind =
            kind_it != item.end() && kind_it->is_string() ? kind_it->get<std::string>() : "?";
        return field_error(source, here,
                           fmt::format("complex item '{}' has no TransectStyleComplexItem.Items "
                                       "(its waypoints are not in the file)",
                                       kind));
      }
    } else {
      return field_error(
          source, here + ".type",
          fmt::format("unknown item type '{}'", quote_value(type->get<std::string>())));
    }
  }
  return Ok{};
}

int line_of_byte(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 +
         static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

std::string read_all(std::istream& in) {
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

// The deepest nesting of arrays and objects, outside strings, with the byte where it first
// exceeds `limit` (nlohmann's parser and our walk recurse, so depth is bounded first).
std::optional<std::size_t> too_deep_at(std::string_view text, int limit) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

Expected<Plan> parse_qgc_plan(std::istream& in, const std::string& source) {
  const std::string text_read = read_all(in);
  const std::string_view text = skip_bom(text_read);
  if (const auto at = too_deep_at(text, limits::kMaxJsonDepth))
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:{}: JSON nested deeper than {} levels", source,
                             line_of_byte(text, *at), limits::kMaxJsonDepth)};
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character. Our words, not the
    // library's.
    const std::size_t byte = e.byte == 0 ? 0 : e.byte - 1;
    return Error{ErrorCode::invalid_input, fmt::format("{}:{}: invalid JSON at byte {}", source,
                                                       line_of_byte(text, byte), byte + 1)};
  } catch (const json::out_of_range&) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: invalid JSON: a number too large for a double", source)};
  } catch (const json::exception&) {
    return Error{ErrorCode::invalid_input, fmt::format("{}: invalid JSON", source)};
  }
  if (!root.is_object())
    return Error{ErrorCode::invalid_input, fmt::format("{}: expected a JSON object", source)};
  const auto file_type = root.find("fileType");
  if (file_type == root.end() || !file_type->is_string() || *file_type != "Plan")
    return field_error(source, "fileType", "expected \"Plan\" (a QGroundControl plan file)");
  const auto mission = root.find("mission");
  if (mission == root.end() || !mission->is_object())
    return field_error(source, "mission", "missing or not an object");
  const auto home = mission->find("plannedHomePosition");
  if (home == mission->end() || !home->is_array() || home->size() < 2 || !(*home)[0].is_number() ||
      !(*home)[1].is_number())
    return field_error(source, "mission.plannedHomePosition", "expected [lat, lon, alt]");
  const LatLon home_ll{(*home)[0].get<double>(), (*home)[1].get<double>()};
  if (!valid_lat_lon(home_ll.lat_deg, home_ll.lon_deg))
    return field_error(source, "mission.plannedHomePosition", "not a latitude/longitude");
  const auto items = mission->find("items");
  if (items == mission->end()) return field_error(source, "mission.items", "missing");
  std::vector<LatLon> pois;
  if (auto status = collect_items(*items, "mission.items", source, home_ll, pois); !status)
    return status.error();
  if (pois.empty())
    return field_error(source, "mission.items", "no NAV_WAYPOINT (command 16) items: no POIs");
  return project(source, home_ll, pois);
}

Expected<Plan> parse_qgc_wpl(std::istream& in, const std::string& source) {
  std::string line;
  if (!std::getline(in, line) || trim(skip_bom(line)) != "QGC WPL 110")
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}:1: expected the header 'QGC WPL 110'", source)};
  std::optional<LatLon> home;
  std::vector<LatLon> pois;
  long long expected_index = 0;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (trim(line).empty()) continue;
    // Tab-separated by the format; spaces are accepted too, as some tools write them.
    std::istringstream fields_in(line);
    std::vector<std::string> fields{std::istream_iterator<std::string>(fields_in),
                                    std::istream_iterator<std::string>()};
    if (fields.size() != 12)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: expected 12 fields (INDEX CURRENT FRAME COMMAND P1..P4 LAT "
                               "LON ALT AUTOCONTINUE), got {}",
                               source, line_no, fields.size())};
    static constexpr const char* kNames[12] = {"INDEX", "CURRENT", "FRAME", "COMMAND",
                                               "P1",    "P2",      "P3",    "P4",
                                               "LAT",   "LON",     "ALT",   "AUTOCONTINUE"};
    double values[12];
    for (int f = 0; f < 12; ++f) {
      const auto v = parse_double(fields[static_cast<std::size_t>(f)]);
      if (!v)
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}:{}: {} is not a finite number: '{}'", source, line_no,
                                 kNames[f], quote_value(fields[static_cast<std::size_t>(f)]))};
      values[f] = *v;
    }
    const auto index = parse_int(fields[0]);
    if (!index || *index != expected_index)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: INDEX {} out of sequence (expected {})", source, line_no,
                               quote_value(fields[0]), expected_index)};
    ++expected_index;
    const auto frame = parse_int(fields[2]);
    const auto command = parse_int(fields[3]);
    if (!frame || !command)
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: FRAME and COMMAND must be whole numbers", source, line_no)};
    const LatLon p{values[8], values[9]};
    if (!home) {  // item 0 is home, whatever its command
      if (!valid_lat_lon(p.lat_deg, p.lon_deg))
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}:{}: home ({:g}, {:g}) is not a latitude/longitude", source,
                                 line_no, p.lat_deg, p.lon_deg)};
      home = p;
      continue;
    }
    if (*command != kNavWaypoint) continue;
    // MAV_FRAME GLOBAL(_INT), GLOBAL_RELATIVE_ALT(_INT), GLOBAL_TERRAIN_ALT(_INT): lat/lon.
    static constexpr int kGlobalFrames[] = {0, 3, 5, 6, 10, 11};
    if (std::find(std::begin(kGlobalFrames), std::end(kGlobalFrames), *frame) ==
        std::end(kGlobalFrames))
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: FRAME {} is not a global (latitude/longitude) frame", source,
                               line_no, *frame)};
    if (!valid_lat_lon(p.lat_deg, p.lon_deg))
      return Error{ErrorCode::invalid_input,
                   fmt::format("{}:{}: ({:g}, {:g}) is not a latitude/longitude", source, line_no,
                               p.lat_deg, p.lon_deg)};
    if (auto s = check_geo_radius(fmt::format("{}:{}", source, line_no), *home, p); !s)
      return s.error();
    if (pois.size() >= static_cast<std::size_t>(limits::kMaxPois))
      return too_many_pois(fmt::format("{}:{}", source, line_no));
    pois.push_back(p);
  }
  if (!home)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: no items: item 0 (home) is missing", source)};
  if (pois.empty())
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: no NAV_WAYPOINT (command 16) items after home: no POIs", source)};
  return project(source, *home, pois);
}

Expected<Plan> parse_plan_csv(std::istream& in, const std::string& source) {
  std::string line;
  bool header_seen = false;
  std::vector<Point> points;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto t = trim(line_no == 1 ? skip_bom(line) : std::string_view(line));
    if (t.empty() || t.front() == '#') continue;
    const auto fields = split_csv(t);
    if (!header_seen) {
      if (fields.size() != 2 || fields[0] != "x_m" || fields[1] != "y_m")
        return Error{ErrorCode::invalid_input,
                     fmt::format("{}:{}: expected the header 'x_m,y_m'", source, line_no)};
      header_seen = true;
      continue;
    }
    if (fields.size() != 2)
      return Error{ErrorCode::invalid_input, fmt::format("{}:{}: expected 2 fields x_m,y_m, got {}",
                                                         source, line_no, fields.size())};
    const auto x = parse_double(fields[0]);
    if (!x)
      return Error{ErrorCode::invalid_input, fmt::format("{}:{}: x_m is not a finite number: '{}'",
                                                         source, line_no, quote_value(fields[0]))};
    const auto y = parse_double(fields[1]);
    if (!y)
      return Error{ErrorCode::invalid_input, fmt::format("{}:{}: y_m is not a finite number: '{}'",
                                                         source, line_no, quote_value(fields[1]))};
    const Point p{*x, *y};
    if (points.empty()) {
      // Home: anywhere a local frame makes sense (a CSV plan is in local metres).
      if (std::abs(p.x_m) > limits::kMaxMissionRadius_m ||
          std::abs(p.y_m) > limits::kMaxMissionRadius_m)
        return Error{
            ErrorCode::invalid_input,
            fmt::format("{}:{}: home ({:g}, {:g}) m is more than {:g} km from the "
                        "origin",
                        source, line_no, p.x_m, p.y_m, limits::kMaxMissionRadius_m / 1000.0)};
    } else if (!(distance_m(points.front(), p) <= limits::kMaxMissionRadius_m)) {
      return Error{
          ErrorCode::invalid_input,
          fmt::format("{}:{}: POI ({:g}, {:g}) m is {:.0f} km from home, beyond the "
                      "mission radius of {:g} km",
                      source, line_no, p.x_m, p.y_m, distance_m(points.front(), p) / 1000.0,
                      limits::kMaxMissionRadius_m / 1000.0)};
    } else if (points.size() > static_cast<std::size_t>(limits::kMaxPois)) {
      return too_many_pois(fmt::format("{}:{}", source, line_no));
    }
    points.push_back(p);
  }
  if (!header_seen)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: empty: expected the header 'x_m,y_m'", source)};
  if (points.size() < 2)
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: needs home (first row) and at least one POI, got {} row(s)",
                             source, points.size())};
  Plan plan;
  plan.name = plan_name(source);
  plan.home = points.front();
  plan.pois.assign(points.begin() + 1, points.end());
  return plan;
}

Expected<Plan> load_plan(const std::string& path_or_name) {
  if (path_or_name == "paper") return paper_plan();
  auto read = read_input_file(path_or_name, "plan");
  if (!read) return read.error();
  const std::string& text = *read;
  std::istringstream in(text);
  const auto start = text.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && text[start] == '{') {
    // JSON: only QGroundControl plans are understood; parse_qgc_plan names what is wrong.
    return parse_qgc_plan(in, path_or_name);
  }
  const auto first_line = text.substr(0, text.find('\n'));
  if (trim(first_line).substr(0, 7) == "QGC WPL") return parse_qgc_wpl(in, path_or_name);
  return parse_plan_csv(in, path_or_name);
}

}  // namespace staygo::mission
