// Opening a store: the file's header, SQLite's failures as codes, the checks before writing
// anything, the migrations to this build's schema, the settings row, the checks of meaning.
#include <SQLiteCpp/SQLiteCpp.h>
#include <fmt/core.h>
#include <sqlite3.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "storage/rows.hpp"
#include "storage/schema.hpp"
#include "storage/store.hpp"
#include "storage/store_internal.hpp"

namespace staygo::storage {

namespace internal {

Error corrupt_error(std::string message) {
  return Error{ErrorCode::store_corrupt, std::move(message)};
}
Error foreign_error(std::string message) {
  return Error{ErrorCode::store_foreign, std::move(message)};
}

}  // namespace internal

namespace {

// SQLite's failure in words and as a code (not a database and corrupt are both "corrupt":
// the file is not a store this build can trust).
std::pair<ErrorCode, std::string> sqlite_failure(const std::exception& e) {
  if (const auto* s = dynamic_cast<const SQLite::Exception*>(&e)) {
    switch (s->getErrorCode()) {
      case SQLITE_NOTADB:
        return {ErrorCode::store_corrupt, "not a SQLite database"};
      case SQLITE_CORRUPT:
        return {ErrorCode::store_corrupt, fmt::format("the database is corrupt ({})", e.what())};
      case SQLITE_CANTOPEN:
        return {ErrorCode::io_error, fmt::format("cannot open ({})", e.what())};
      case SQLITE_READONLY:
        return {ErrorCode::io_error, fmt::format("the file is read-only ({})", e.what())};
      case SQLITE_IOERR:
      case SQLITE_FULL:
        return {ErrorCode::io_error, e.what()};
      default:
        break;
    }
  }
  return {ErrorCode::internal, e.what()};
}

bool is_busy(const std::exception& e) {
  const auto* s = dynamic_cast<const SQLite::Exception*>(&e);
  return s && (s->getErrorCode() == SQLITE_BUSY || s->getErrorCode() == SQLITE_LOCKED);
}

}  // namespace

// Called from a catch handler only: a std::logic_error (a broken invariant) is thrown on as it
// was; everything else becomes an Error.
Error Store::failure(const std::exception& e, const std::string& doing) const {
  rethrow_if_broken(e);
  if (is_busy(e))
    return Error{
        ErrorCode::store_locked,
        fmt::format("{}: the store is locked by another process (waited {:.1f} s while {})", path_,
                    busy_timeout_ms_ / 1000.0, doing)};
  const auto [code, what] = sqlite_failure(e);
  return Error{code, fmt::format("{}: {} while {}", path_, what, doing)};
}

Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

namespace {

using internal::corrupt_error;
using internal::foreign_error;

// Looks at the file's header before SQLite opens it (read-only opens): an empty file, a file
// that is not SQLite or a SQLite database of another program is refused without SQLite ever
// touching it. Skipped while a -wal file exists (the header may then be in the WAL).
Status check_header(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path + "-wal", ec)) return Ok{};
  if (std::filesystem::is_directory(path, ec))
    return foreign_error(fmt::format("{}: a directory, not a staygo store", path));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
    return Error{ErrorCode::io_error, fmt::format("{}: cannot read ({})", path, ec.message())};
  if (size == 0)
    return foreign_error(
        fmt::format("{}: an empty file, not a staygo store; left untouched", path));
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 100> header{};
  if (!in.read(reinterpret_cast<char*>(header.data()), header.size()) ||
      std::memcmp(header.data(), "SQLite format 3", 16) != 0)
    return corrupt_error(fmt::format("{}: not a SQLite database; left untouched", path));
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  if (be32(68) != static_cast<std::uint32_t>(schema::kApplicationId))
    return foreign_error(
        fmt::format("{}: {} SQLite database, not a staygo store; left untouched", path,
                    be32(68) == 0 && be32(60) == 0 ? "an empty or foreign" : "another program's"));
  return Ok{};
}

}  // namespace

Expected<Store> Store::open(const std::string& path, const OpenOptions& options) {
  return open_internal(path, options, /*refuse_problems=*/true);
}

Expected<Store> Store::open_internal(const std::string& path, const OpenOptions& options,
                                     bool refuse_problems) {
  Store store;
  store.path_ = path;
  store.busy_timeout_ms_ = options.busy_timeout_ms;
  store.read_only_ = options.mode == OpenMode::read_only;
  const bool in_memory = path == ":memory:";
  std::error_code ec;
  const bool exists = !in_memory && std::filesystem::exists(path, ec);
  if (!in_memory && !exists && options.mode != OpenMode::create_if_missing)
    return Error{ErrorCode::not_found, fmt::format("{}: no such store", path)};
  if (!exists && !store.read_only_) {
    if (auto valid = store_settings().validate(options.settings_for_new); !valid)
      return valid.error().prefixed(path + ": settings");
    if (auto valid = policies::check(options.settings_for_new.adaptive); !valid)
      return valid.error().prefixed(path + ": settings");
  }
  if (store.read_only_ && !in_memory)
    if (auto header = check_header(path); !header) return header.error();
  try {
    store.db_ = std::make_unique<SQLite::Database>(
        path,
        store.read_only_ ? SQLite::OPEN_READONLY : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE,
        options.busy_timeout_ms);
  } catch (const std::exception& e) {
    return store.failure(e, "opening");
  }
  auto& db = *store.db_;
  try {
    // Look before writing anything: reading the header fails on a file that is not SQLite.
    const int version = schema::user_version(db);
    const int app_id = db.execAndGet("PRAGMA application_id").getInt();
    const int tables = db.execAndGet("SELECT count(*) FROM sqlite_master").getInt();
    if ((app_id != 0 && app_id != schema::kApplicationId) ||
        (app_id == 0 && (version != 0 || tables != 0)))
      return foreign_error(
          fmt::format("{}: a SQLite database but not a staygo store; left untouched", path));
    if (version > kSchemaVersion)
      return Error{
          ErrorCode::store_newer,
          fmt::format(
              "{}: schema version {} is newer than this staygo supports ({}); upgrade staygo", path,
              version, kSchemaVersion)};
    if (version == 0 && store.read_only_)
      return foreign_error(
          fmt::format("{}: an empty SQLite database, not a staygo store; left untouched", path));
    if (version > 0) {
      const std::string check = db.execAndGet("PRAGMA quick_check").getString();
      if (check != "ok")
        return corrupt_error(fmt::format(
            "{}: the database is corrupt (quick_check: {}); left untouched", path, check));
    }
    if (!store.read_only_) {
      db.exec("PRAGMA journal_mode = WAL");
      // FULL: fsync the WAL at every commit; a mission a day makes the cost irrelevant and a
      // recorded mission then survives a power cut, not only a crash.
      db.exec("PRAGMA synchronous = FULL");
      db.exec("PRAGMA foreign_keys = ON");
      if (version < kSchemaVersion) schema::migrate(db, kSchemaVersion, options.settings_for_new);
    }
    store.version_ = schema::user_version(db);
    const auto row = rows::read_settings(db, store.version_);
    if (!row) return corrupt_error(fmt::format("{}: the store has no settings row", path));
    // Through the declarations: a value outside them is a problem of meaning (audit()).
    std::tie(store.settings_, store.settings_problems_) = rows::settings_of(*row);
    store.settings_checksum_ = row->checksum;
    store.settings_row_checksum_ = rows::checksum(*row);
  } catch (const std::exception& e) {
    return store.failure(e, "opening");
  }
  auto problems = store.audit();
  if (!problems) return problems.error();
  store.problems_ = std::move(*problems);
  if (refuse_problems && !store.read_only_ && !store.problems_.empty())
    return corrupt_error(store.problem_summary() + "; refused for writing");
  return store;
}

int Store::schema_version() const { return version_; }

}  // namespace staygo::storage
