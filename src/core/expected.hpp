#pragma once
// Expected failures (a bad file, a bad option, a locked store, a silent vehicle) travel as
// values that say what failed, in the words a user needs: "plan.csv:3: x_m is not a number",
// with a code a caller can branch on without reading the text (as MAVSDK's `enum class
// Result`). Broken invariants are not errors: they stop the program (assert or
// std::logic_error).
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace staygo {

enum class ErrorCode {
  invalid_input,    // a malformed file, an option or setting outside its range (exit status 2)
  not_found,        // a file, store, plan or policy that does not exist
  io_error,         // reading, writing, opening or syncing failed (exit status 1)
  store_locked,     // another process holds the store's write lock past the busy timeout
  store_corrupt,    // not SQLite, or SQLite / staygo integrity checks fail; left untouched
  store_foreign,    // a SQLite database that is not a staygo store; left untouched
  store_newer,      // a staygo store of a newer schema than this build knows
  link_timeout,     // the vehicle did not answer (no HEARTBEAT, no ACK) in time
  link_lost,        // the link closed or went silent during a mission
  vehicle_refused,  // the autopilot refused a command or mode, or disarmed in flight
  pilot_override,   // someone else (the pilot, another GCS) switched the vehicle's mode
  no_position,     // the vehicle sent no position (LOCAL_POSITION_NED, GLOBAL_POSITION_INT) in time
  link_malformed,  // a MAVLink frame staygo cannot decode (unknown id, payload too long)
  process_failed,  // the POI's processing command could not start, failed or was killed
  process_timeout,  // the POI's processing gave no result in time
  internal,         // a failure that is a bug in staygo (keep it the last: error_code_named)
};

constexpr std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_input:
      return "invalid_input";
    case ErrorCode::not_found:
      return "not_found";
    case ErrorCode::io_error:
      return "io_error";
    case ErrorCode::store_locked:
      return "store_locked";
    case ErrorCode::store_corrupt:
      return "store_corrupt";
    case ErrorCode::store_foreign:
      return "store_foreign";
    case ErrorCode::store_newer:
      return "store_newer";
    case ErrorCode::link_timeout:
      return "link_timeout";
    case ErrorCode::link_lost:
      return "link_lost";
    case ErrorCode::vehicle_refused:
      return "vehicle_refused";
    case ErrorCode::pilot_override:
      return "pilot_override";
    case ErrorCode::no_position:
      return "no_position";
    case ErrorCode::link_malformed:
      return "link_malformed";
    case ErrorCode::process_failed:
      return "process_failed";
    case ErrorCode::process_timeout:
      return "process_timeout";
    case ErrorCode::internal:
      return "internal";
  }
  return "unknown";
}

// The code named `text` (to_string's words), as a store reads a recorded code back.
constexpr std::optional<ErrorCode> error_code_named(std::string_view text) {
  for (int c = 0; c <= static_cast<int>(ErrorCode::internal); ++c)
    if (to_string(static_cast<ErrorCode>(c)) == text) return static_cast<ErrorCode>(c);
  return std::nullopt;
}

// Every error names its code where it is made: there is no default and no error from text
// alone, so a vehicle's or a link's failure cannot pass as bad input.
struct Error {
  Error(ErrorCode error_code, std::string text) : code(error_code), message(std::move(text)) {}

  // The same failure, its message behind "prefix: " (where it happened), code kept.
  Error prefixed(std::string_view prefix) const {
    return Error{code, std::string(prefix) + ": " + message};
  }

  ErrorCode code;
  std::string message;
};

// For a catch handler that turns exceptions into Errors (SQLite's, a worker's): a
// std::logic_error (a broken invariant, a staygo bug) is never an ordinary error, so it is
// thrown on as it was; any other exception returns for the caller to turn into an Error.
// Call it only while handling `e` (it rethrows the exception being handled).
inline void rethrow_if_broken(const std::exception& e) {
  if (dynamic_cast<const std::logic_error*>(&e) != nullptr)
    throw;  // NOLINT(misc-throw-by-value-catch-by-reference)
}

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  T& value() & { return checked(); }
  const T& value() const& { return const_cast<Expected*>(this)->checked(); }
  T&& value() && { return std::move(checked()); }
  T& operator*() & { return checked(); }
  const T& operator*() const& { return value(); }
  T&& operator*() && { return std::move(checked()); }
  T* operator->() { return &checked(); }
  const T* operator->() const { return &value(); }

  const Error& error() const {
    if (has_value()) throw std::logic_error("Expected::error() on a value");
    return std::get<1>(state_);
  }

 private:
  T& checked() {
    if (!has_value()) throw std::logic_error("Expected::value() on an error: " + error().message);
    return std::get<0>(state_);
  }
  std::variant<T, Error> state_;
};

// For operations that return nothing but may fail.
struct Ok {};
using Status = Expected<Ok>;

}  // namespace staygo
