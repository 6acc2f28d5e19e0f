// Error codes: what a caller branches on, kept through prefixing, named in words.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/expected.hpp"

namespace staygo {
namespace {

TEST(Error, TextAloneIsBadInputAndACodeIsKept) {
  const Error plain{"plan.csv:3: x_m is not a number"};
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
  const Status s = Error{"bad"};
  EXPECT_EQ(s.error().code, ErrorCode::invalid_input);
}

TEST(Error, EveryCodeHasItsOwnName) {
  std::set<std::string_view> names;
  const ErrorCode all[] = {
      ErrorCode::invalid_input,   ErrorCode::not_found,      ErrorCode::io_error,
      ErrorCode::store_locked,    ErrorCode::store_corrupt,  ErrorCode::store_foreign,
      ErrorCode::store_newer,     ErrorCode::link_timeout,   ErrorCode::link_lost,
      ErrorCode::vehicle_refused, ErrorCode::pilot_override, ErrorCode::internal};
  for (auto code : all) names.insert(to_string(code));
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_EQ(names.count("unknown"), 0u);
  EXPECT_EQ(to_string(ErrorCode::store_corrupt), "store_corrupt");
}

}  // namespace
}  // namespace staygo
