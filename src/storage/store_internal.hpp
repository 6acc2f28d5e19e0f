#pragma once
// What the parts of the store share (store_open, store_audit, store_records): not part of the
// storage module's interface.
#include <optional>
#include <string>

#include "core/expected.hpp"
#include "storage/store.hpp"

namespace staygo::storage::internal {

// Error kinds, so a caller can tell a locked store from a corrupt or foreign one.
Error corrupt_error(std::string message);
Error foreign_error(std::string message);

// The checks of one mission's values that need no store (shared by check_new_mission and the
// checks on open, so a mission the store would refuse is a problem when found stored).
std::optional<std::string> values_problem(const MissionRecord& m);
// The same for an abandoned mission, which may hold any number of its plan's visits (none: it
// ended before the first POI), and says why in one line.
std::optional<std::string> abandoned_problem(const AbandonedMission& m);

}  // namespace staygo::storage::internal
