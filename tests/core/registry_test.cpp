// The settings registry (core/registry.hpp): qualified names, the commands of each setting,
// lookups with a did-you-mean, and bindings that set a struct's member by qualified name with
// the declaration's check.
#include "core/registry.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace staygo::settings {
namespace {

struct Speeds {
  double speed_mps = 4;
  int count = 3;
};

struct Files {
  std::string file;
};

const Schema<Speeds>& speeds() {
  static const Schema<Speeds> schema{
      "flight",
      {number(Info{.name = "speed_mps", .option = "--speed", .unit = "m/s", .min = 0, .max = 20},
              &Speeds::speed_mps),
       count(Info{.name = "count", .min = 1, .max = 10}, &Speeds::count)}};
  return schema;
}

const Schema<Files>& files() {
  static const Schema<Files> schema{"flight", {text(Info{.name = "file"}, &Files::file)}};
  return schema;
}

Registry registry() {
  Registry r;
  r.add("flight", speeds(), {"simulate", "run"});
  r.add("flight", files(), {"timings"});
  r.use("flight.count", "timings");
  r.unuse("flight.count", "run");
  return r;
}

TEST(Registry, QualifiedNamesAndTheirCommands) {
  const auto r = registry();
  EXPECT_EQ(r.names(),
            (std::vector<std::string>{"flight.speed_mps", "flight.count", "flight.file"}));
  EXPECT_EQ(r.find("flight.count")->commands, (std::vector<std::string>{"simulate", "timings"}));
  EXPECT_EQ(r.used_by("run").size(), 1u);
  EXPECT_EQ(r.find("flight.speed_mps")->info.default_text, "4");
  EXPECT_EQ(r.find("nope"), nullptr);
  Registry twice = registry();
  EXPECT_THROW(twice.add("flight", files(), {}), std::logic_error);
  EXPECT_THROW(twice.use("flight.nope", "run"), std::logic_error);
}

TEST(Registry, LookupsNameTheSettingAndSuggest) {
  const auto r = registry();
  ASSERT_TRUE(r.lookup("flight.count", "simulate"));
  const auto typo = r.lookup("flight.speed_mp", "simulate");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("did you mean 'flight.speed_mps'"), std::string::npos)
      << typo.error().message;
  const auto bare = r.lookup("file");
  ASSERT_FALSE(bare);
  EXPECT_NE(bare.error().message.find("did you mean 'flight.file'"), std::string::npos);
  const auto other = r.lookup("flight.file", "run");
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("run does not use the setting 'flight.file'"),
            std::string::npos);
}

TEST(Registry, BindingsSetTheirStructByQualifiedName) {
  Speeds s;
  Files f;
  Bindings b;
  b.add(Binding("flight", speeds(), s)).add(Binding("flight", files(), f));
  ASSERT_TRUE(b.set("flight.speed_mps", Value("6.5")));
  ASSERT_TRUE(b.set("flight.file", Value("x.parm")));
  EXPECT_EQ(s.speed_mps, 6.5);
  EXPECT_EQ(f.file, "x.parm");
  EXPECT_EQ(b.text("flight.count"), "3");
  const auto bad = b.set("flight.speed_mps", Value("fast"));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message.rfind("flight.speed_mps: ", 0), 0u) << bad.error().message;
  const auto outside = b.check("flight.count", Value("11"));
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("outside 1..10"), std::string::npos);
  EXPECT_EQ(s.count, 3);  // check() leaves the struct as it was
  EXPECT_THROW((void)b.set("mission.x", Value("1")), std::logic_error);
}

TEST(Registry, AssignmentsSplitAtTheFirstEqualsSign) {
  const auto a = parse_assignment("mission.plan=a=b.csv");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->first, "mission.plan");
  EXPECT_EQ(a->second, "a=b.csv");
  EXPECT_FALSE(parse_assignment("mission.plan"));
  EXPECT_FALSE(parse_assignment("=3"));
}

}  // namespace
}  // namespace staygo::settings
