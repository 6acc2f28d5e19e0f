#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/splitmix64.hpp"
#include "core/text.hpp"

namespace staygo {
namespace {

TEST(SplitMix64, MatchesReferenceSequenceForSeedZero) {
  // First outputs of Vigna's splitmix64.c with x = 0.
  SplitMix64 rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(rng.next(), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(rng.next(), 0x06C45D188009454FULL);
}

TEST(SplitMix64, UnitDrawIsTop53BitsScaled) {
  SplitMix64 a(42), b(42);
  const auto x = a.next();
  EXPECT_EQ(b.next_unit(), static_cast<double>(x >> 11) / 9007199254740992.0);
}

// append_fixed must write fmt's "{:.Nf}" bytes: the CSVs are compared byte for byte.
TEST(Text, AppendFixedWritesFmtsBytes) {
  const auto check = [](double v, int decimals) {
    std::string out = "x,";
    append_fixed(out, v, decimals);
    std::string want = "x,";
    want += fmt::format("{:.{}f}", v, decimals);
    EXPECT_EQ(out, want) << v;
  };
  SplitMix64 rng(7);
  for (int i = 0; i < 20000; ++i) {
    // Any bit pattern (every exponent), and ordinary mission-sized values.
    const std::uint64_t bits = rng.next();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    check(v, 6);
    check((rng.next_unit() - 0.5) * 2e5, 6);
    check((rng.next_unit() - 0.5) * 2e5, 3);
  }
  // Exact ties at the last digit (k / 128 has 7 decimals): fmt rounds them to even.
  for (int k = -3000; k <= 3000; ++k) check(k / 128.0, 6);
  // The exact integer path (decimals 0..9, results below 2^64) and its edges: every exponent
  // from tiny to 2^70, every decimals it takes and the two beside them, ties at each decimals
  // (k / 2^(d+1) is a tie at d decimals), and the largest results that still fit.
  for (int i = 0; i < 20000; ++i) {
    const int exponent = static_cast<int>(rng.next_unit() * 140) - 70;
    const double v = (rng.next_unit() - 0.5) * std::ldexp(1.0, exponent);
    for (int decimals = 0; decimals <= 10; ++decimals) check(v, decimals);
  }
  for (int decimals = 0; decimals <= 9; ++decimals) {
    for (int k = -200; k <= 200; ++k) check(std::ldexp(k, -(decimals + 1)), decimals);
    const double limit = 18446744073709551616.0 / std::pow(10.0, decimals);
    for (double v : {limit, std::nextafter(limit, 0.0), limit * 0.999999, limit * 1.000001})
      check(v, decimals);
  }
  for (double v :
       {0.0, -0.0, -1e-9, 0.5e-6, 1e300, -1e300, 1e22, std::numeric_limits<double>::quiet_NaN(),
        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()})
    check(v, 6);
}

TEST(Text, AppendIntWritesDecimal) {
  for (long long v : {0LL, 7LL, -7LL, 1234567890123LL, std::numeric_limits<long long>::min(),
                      std::numeric_limits<long long>::max()}) {
    std::string out;
    append_int(out, v);
    EXPECT_EQ(out, fmt::format("{}", v));
  }
}

// hour_of's integer path against the formula in doubles it replaces.
TEST(Text, HourOfMatchesTheDoubleFormula) {
  const auto formula = [](double t) {
    if (!std::isfinite(t)) return 0;
    const double h = std::fmod(std::floor(t / 3600.0), 24.0);
    return static_cast<int>(h < 0 ? h + 24.0 : h);
  };
  SplitMix64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const double t = (rng.next_unit() - 0.5) * 4e6;
    EXPECT_EQ(hour_of(t), formula(t)) << t;
    const std::uint64_t bits = rng.next();
    double any;
    std::memcpy(&any, &bits, sizeof any);
    EXPECT_EQ(hour_of(any), formula(any)) << any;
  }
  for (double t :
       {0.0, -0.0, -0.5, 3599.999, 3600.0, -3600.0, 86400.0, 1e300, -1e300, 3.3e19, -3.3e19,
        std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_EQ(hour_of(t), formula(t)) << t;
}

TEST(Text, ParsesRanges) {
  EXPECT_EQ(parse_int_range("3-7")->first, 3);
  EXPECT_EQ(parse_int_range("3-7")->last, 7);
  EXPECT_EQ(parse_int_range("5")->last, 5);
  EXPECT_FALSE(parse_int_range("7-3"));
  EXPECT_FALSE(parse_int_range("a-3"));
}

TEST(Text, ParsesAndFormatsClock) {
  EXPECT_DOUBLE_EQ(*parse_clock("08:00"), 8 * 3600.0);
  EXPECT_DOUBLE_EQ(*parse_clock("15:59:30"), 15 * 3600.0 + 59 * 60 + 30);
  EXPECT_FALSE(parse_clock("24:00"));
  EXPECT_FALSE(parse_clock("8"));
  EXPECT_EQ(format_clock(8 * 3600.0 + 61.25), "08:01:01.250");
  EXPECT_EQ(hour_of(12 * 3600.0 - 0.001), 11);
  EXPECT_EQ(hour_of(25 * 3600.0), 1);
}

TEST(Text, SplitsCsvAndParsesNumbers) {
  const auto f = split_csv(" a, 1.5 ,,x");
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[1], "1.5");
  EXPECT_EQ(f[2], "");
  EXPECT_EQ(*parse_double("1e3"), 1000.0);
  EXPECT_FALSE(parse_double("1.5x"));
  EXPECT_FALSE(parse_int("1.5"));
}

TEST(Text, RangesAreCheckedBeforeConversionNeverWrapped) {
  // 4294967296 would wrap to 0 in 32 bits.
  auto wrap = parse_int_range("0-4294967296");
  ASSERT_FALSE(wrap);
  EXPECT_EQ(wrap.error().message,
            "range '0-4294967296': 4294967296 is outside -2147483648..2147483647");
  auto bounded = parse_int_range("1-2147483647", 1, 10000);
  ASSERT_FALSE(bounded);
  EXPECT_EQ(bounded.error().message, "range '1-2147483647': 2147483647 is outside 1..10000");
  EXPECT_FALSE(parse_int_range("1-99999999999999999999999", 0, 5));
  EXPECT_FALSE(parse_int_range("-3-2", 0, 5));
  EXPECT_FALSE(parse_int_range("1.5-2"));
  EXPECT_EQ(parse_int_range("0-23", 0, 23)->last, 23);
}

TEST(Text, WholeAndFiniteNumbersWithBounds) {
  EXPECT_EQ(*parse_int_in("255", 1, 255), 255);
  EXPECT_EQ(parse_int_in("256", 1, 255).error().message, "256 is outside 1..255");
  EXPECT_EQ(parse_int_in("99999999999999999999", 1, 255).error().message,
            "99999999999999999999 is outside 1..255");
  EXPECT_EQ(parse_int_in("2.5", 1, 255).error().message, "'2.5' is not a whole number");
  EXPECT_EQ(*parse_uint("18446744073709551615"), 18446744073709551615ULL);
  EXPECT_FALSE(parse_uint("18446744073709551616"));
  EXPECT_FALSE(parse_uint("-1"));
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "", "1e", "0x10"})
    EXPECT_FALSE(parse_double_in(bad, 0, 10)) << bad;
  // Bounds print short, not as 309 digits.
  EXPECT_EQ(parse_double_in("-1", 0, 1.7976931348623157e308).error().message,
            "-1 is outside [0, 1.79769e+308]");
}

TEST(Text, ByteOrderMarkAndDidYouMean) {
  EXPECT_EQ(skip_bom("\xEF\xBB\xBF"
                     "days = 3"),
            "days = 3");
  EXPECT_EQ(skip_bom("days"), "days");
  EXPECT_EQ(closest_name("mision", {"mission", "flight", "learner"}).value_or(""), "mission");
  EXPECT_EQ(closest_name("default_probabilty", {"days", "default_probability"}).value_or(""),
            "default_probability");
  EXPECT_FALSE(closest_name("zzzzzz", {"mission", "flight"}));
  EXPECT_EQ(quote_value(std::string("a\x01"
                                    "b")),
            "a?b");
}

TEST(Text, HourOfAHugeClockIsStillAnHour) {
  // The old integer conversion turned 1e300 s into LLONG_MIN % 24 = -8.
  EXPECT_GE(hour_of(1e300), 0);
  EXPECT_LE(hour_of(1e300), 23);
  EXPECT_EQ(hour_of(-3600.0), 23);
  for (int h = 0; h < 48; ++h) EXPECT_EQ(hour_of(h * 3600.0 + 1.0), h % 24);
}

}  // namespace
}  // namespace staygo
