#pragma once
// Shared by the sweep module's files only (not part of its public header).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/settings.hpp"
#include "sweep/sweep.hpp"

namespace staygo::sweep {

// The declared setting an axis names, as a field of CellConfig ("mission.proc_time_s").
const settings::Field<CellConfig>* axis_field(std::string_view qualified);

// Reads a shard's file, checking it is a complete result of `shard` of `grid`; fills
// (*values)[cell] for its cells when `values` is given.
Status read_shard(const Grid& grid, const std::filesystem::path& file, ShardId shard,
                  std::vector<std::vector<double>>* values);

// "%016x" of the grid's hash.
std::string hash_text(const Grid& grid);

}  // namespace staygo::sweep
