#pragma once
// The store's schema and its migrations, one function per version. Internal to the storage
// module (and its tests, which build old stores with the old code path).
#include <string>

#include "core/expected.hpp"

namespace SQLite {
class Database;
}

#include "policies/policy_settings.hpp"

namespace staygo::storage {
using Settings = policies::LearnerSettings;
}

namespace staygo::storage::schema {

// A staygo store carries this PRAGMA application_id, so another program's SQLite file is
// recognised and left alone ("SGO1").
inline constexpr int kApplicationId = 0x53474f31;

int user_version(SQLite::Database& db);

// Brings db from its version to `target` (1..kSchemaVersion) inside one IMMEDIATE transaction,
// writing `settings` when the store is new. Throws SQLite::Exception; the transaction rolls
// back on failure, so a store is never left between versions.
void migrate(SQLite::Database& db, int target, const Settings& settings);

// The settings row: each setting under its declared name, but the memory H in column
// memory_h (NULL: H = inf), the name schema version 1 gave it.
void write_settings(SQLite::Database& db, const Settings& settings);
// Reads the row back through the declarations; an error names the setting and says what is
// wrong with the value in the words of core/settings.hpp ("memory: 0 is outside ...").
// Throws SQLite::Exception for SQLite failures; no row is an error.
Expected<Settings> read_settings(SQLite::Database& db);

// Single steps, for migrate() and the tests: version n-1 -> n.
void migrate_to_v1(SQLite::Database& db);
void migrate_to_v2(SQLite::Database& db);

}  // namespace staygo::storage::schema
