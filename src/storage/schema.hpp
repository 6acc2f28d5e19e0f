#pragma once
// The store's schema and its migrations, one function per version. Internal to the storage
// module (and its tests, which build old stores with the old code path).
#include <string>

#include "core/expected.hpp"

namespace SQLite {
class Database;
}

namespace staygo::storage {
struct Settings;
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

// The settings row: each setting under its declared name (store_settings()), but the memory H
// in column memory_h (NULL: H = inf), the name schema version 1 gave it. Writes the version-1
// columns (every setting but the policy and the adaptive policy's). rows::read_settings reads them
// back.
void write_settings(SQLite::Database& db, const Settings& settings);

// Single steps, for migrate() and the tests: version n-1 -> n.
void migrate_to_v1(SQLite::Database& db);
void migrate_to_v2(SQLite::Database& db);
void migrate_to_v3(SQLite::Database& db);
void migrate_to_v4(SQLite::Database& db);
// `created`: the settings of a store being created (its adaptive settings are written), else
// nullptr (an older store: the values it was flown with, store.hpp adaptive_as_flown_before()).
void migrate_to_v5(SQLite::Database& db, const Settings* created);
void migrate_to_v6(SQLite::Database& db, const Settings* created);
void migrate_to_v7(SQLite::Database& db);

}  // namespace staygo::storage::schema
