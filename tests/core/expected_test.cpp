// Error codes: what a caller branches on, kept through prefixing, named in words.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/expected.hpp"

namespace staygo {
namespace {

// No error from text alone, explicitly or implicitly: every one names its code.
static_assert(!std::is_constructible_v<Error, std::string>);
static_assert(!std::is_constructible_v<Error, const char*>);
static_assert(!std::is_convertible_v<std::string, Error>);
static_assert(!std::is_convertible_v<const char*, Error>);
static_assert(!std::is_default_constructible_v<Error>);

TEST(Error, NamesItsCodeAndPrefixingKeepsIt) {
  const Error plain{ErrorCode::invalid_input, "plan.csv:3: x_m is not a number"};
  EXPECT_EQ(plain.code, ErrorCode::invalid_input);
  EXPECT_EQ(plain.message, "plan.csv:3: x_m is not a number");
  const Error locked{ErrorCode::store_locked, "exp.db: locked"};
  EXPECT_EQ(locked.code, ErrorCode::store_locked);
  const Error where = locked.prefixed("recording");
  EXPECT_EQ(where.code, ErrorCode::store_locked);
  EXPECT_EQ(where.message, "recording: exp.db: locked");
}

TEST(Error, TravelsThroughExpectedWithItsCode) {
  const auto fails = []() -> Expected<int> { return Error{ErrorCode::link_timeout, "silent"}; };
  const auto r = fails();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::link_timeout);
  const Status s = Error{ErrorCode::invalid_input, "bad"};
  EXPECT_EQ(s.error().code, ErrorCode::invalid_input);
}

TEST(Error, EveryCodeHasItsOwnName) {
  std::set<std::string_view> names;
  const ErrorCode all[] = {
      ErrorCode::invalid_input,   ErrorCode::not_found,      ErrorCode::io_error,
      ErrorCode::store_locked,    ErrorCode::store_corrupt,  ErrorCode::store_foreign,
      ErrorCode::store_newer,     ErrorCode::link_timeout,   ErrorCode::link_lost,
      ErrorCode::vehicle_refused, ErrorCode::pilot_override, ErrorCode::no_position,
      ErrorCode::link_malformed,  ErrorCode::process_failed, ErrorCode::process_timeout,
      ErrorCode::internal};
  for (auto code : all) {
    names.insert(to_string(code));
    // A store reads a recorded code back by its name: every code, the new ones too.
    EXPECT_EQ(error_code_named(to_string(code)), code) << to_string(code);
  }
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_EQ(names.count("unknown"), 0u);
  EXPECT_EQ(to_string(ErrorCode::store_corrupt), "store_corrupt");
  EXPECT_EQ(to_string(ErrorCode::process_timeout), "process_timeout");
  EXPECT_FALSE(error_code_named("timeout"));
}

// Issue 25.7: a catch-all that turns exceptions into Errors (the store's, the benchmark's)
// throws a broken invariant on; any other exception is for the caller to turn into an Error.
std::string caught(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    rethrow_if_broken(e);
    return e.what();
  }
  return "nothing thrown";
}

TEST(Error, ALogicErrorIsNeverTurnedIntoAnError) {
  EXPECT_EQ(caught([] { throw std::runtime_error("disk full"); }), "disk full");
  EXPECT_THROW(caught([] { throw std::logic_error("broken"); }), std::logic_error);
  // A subclass too, with its own type kept (std::out_of_range is a logic_error).
  EXPECT_THROW(caught([] { throw std::out_of_range("index"); }), std::out_of_range);
  // Expected::value() on an error is a broken invariant, and stays one.
  EXPECT_THROW(caught([] {
                 const Expected<int> e = Error{ErrorCode::io_error, "failed"};
                 (void)e.value();
               }),
               std::logic_error);
}

}  // namespace
}  // namespace staygo
