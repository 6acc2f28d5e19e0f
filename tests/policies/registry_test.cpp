// The registry checks every built policy the way scikit-learn's check_estimator checks an
// estimator: each descriptor builds its policy, and each policy is in every list a user sees
// (the --policy choices, policy_names(), the policy settings, `staygo simulate --help`); a
// policy class in src/policies without a descriptor fails the test.
#include "policies/registry.hpp"

#include <gtest/gtest.h>

#include <cxxabi.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "policies/static_policies.hpp"
#include "world/world.hpp"

namespace staygo::policies {
namespace {

// Every entry builds the policy of its name; a static one is the one make_static_policy builds,
// and of those only the oracles need the world.
TEST(Registry, EveryEntryBuildsThePolicyOfItsName) {
  const world::World w("test", 2, 3);
  for (const auto& p : registered_policies()) {
    const auto policy = p.make_default({&w, 0});
    ASSERT_NE(policy, nullptr) << p.name;
    const std::string name(p.name);
    if (name != "learned") {
      EXPECT_EQ(policy->name(), name);
    } else {
      EXPECT_EQ(policy->name(), "learned-tree-H12-reset1");
    }
    auto by_name = make_static_policy(p.name, w);
    EXPECT_EQ(by_name.has_value(), is_static(p)) << name;
    if (!by_name) continue;
    EXPECT_EQ((*by_name)->name(), policy->name());
    if (name.starts_with("oracle"))
      EXPECT_THROW(p.make_default({nullptr, 0}), std::logic_error) << name;
    else
      EXPECT_NE(p.make_default({nullptr, 0}), nullptr) << name;
  }
  EXPECT_FALSE(make_static_policy("learned", w));
  EXPECT_EQ(build_static_policy("adaptive", &w), nullptr);
}

std::string demangled(const Policy& policy) {
  int status = 0;
  std::unique_ptr<char, decltype(&std::free)> name(
      abi::__cxa_demangle(typeid(policy).name(), nullptr, nullptr, &status), &std::free);
  std::string out = status == 0 ? std::string(name.get()) : std::string(typeid(policy).name());
  // A class in an unnamed namespace (a policy's own .cpp) is named as the sources name it.
  const std::string unnamed = "(anonymous namespace)::";
  for (auto at = out.find(unnamed); at != std::string::npos; at = out.find(unnamed))
    out.erase(at, unnamed.size());
  return out;
}

// The classes deriving from Policy in src/policies' sources, as the compiler names them.
std::set<std::string> policy_classes_in_the_sources() {
  std::set<std::string> out;
  const std::regex declared(R"(class\s+(\w+)\s+(final\s+)?:\s*public\s+Policy\b)");
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(STAYGO_SOURCE_DIR) + "/src/policies")) {
    if (entry.path().extension() != ".hpp" && entry.path().extension() != ".cpp") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (auto it = std::sregex_iterator(s.begin(), s.end(), declared); it != std::sregex_iterator();
         ++it)
      out.insert("staygo::policies::" + (*it)[1].str());
  }
  return out;
}

std::string run(const std::string& args) {
  const std::string command = std::string(STAYGO_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (pipe && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  if (pipe) pclose(pipe);
  return out;
}

// Every class deriving from Policy is built by a descriptor (but the scripted policy, which
// replays the decisions a test or a validation scenario gives it and is no user's choice), and
// every descriptor is in the lists a user sees: PolicyKind's names, find_policy, the --policy
// choices, policy_names(), `staygo simulate --help`, and the settings it declares among the
// policy settings.
TEST(Registry, EveryBuiltPolicyIsInEveryListAUserSees) {
  const world::World w("test", 2, 3);
  std::set<std::string> built{"staygo::policies::ScriptedPolicy"};
  const auto& schema = policy_settings();
  const auto& choices = schema.find("policy")->info.choices;
  const auto setting_names = schema.names();
  const std::string help = run("simulate --help");
  const std::string names = policy_names();
  std::set<std::string> seen;
  std::size_t index = 0;
  for (const auto& p : registered_policies()) {
    const std::string name(p.name);
    EXPECT_TRUE(seen.insert(name).second) << name << " is registered twice";
    EXPECT_EQ(static_cast<std::size_t>(p.kind), index++) << name;
    EXPECT_EQ(to_string(p.kind), p.name);
    EXPECT_EQ(&descriptor(p.kind), &p) << name;
    EXPECT_EQ(find_policy(name), &p) << name;
    EXPECT_FALSE(p.description.empty()) << name;
    EXPECT_NE(std::find(choices.begin(), choices.end(), name), choices.end())
        << name << " is not a --policy choice";
    EXPECT_NE(names.find(name), std::string::npos) << name << " is not in policy_names()";
    EXPECT_NE(help.find(name), std::string::npos) << name << " is not in simulate --help";
    for (const auto& setting : p.setting_names()) {
      EXPECT_NE(std::find(setting_names.begin(), setting_names.end(), setting), setting_names.end())
          << name << "'s setting " << setting << " is not a policy setting";
      EXPECT_EQ(std::count(setting_names.begin(), setting_names.end(), setting), 1) << setting;
    }
    PolicySettings settings;
    settings.policy = p.kind;
    auto made = make_policy(settings, w);
    ASSERT_TRUE(made) << name << ": " << made.error().message;
    built.insert(demangled(**made));
  }
  EXPECT_EQ(choices.size(), registered_policies().size());
  EXPECT_EQ(built, policy_classes_in_the_sources());
}

}  // namespace
}  // namespace staygo::policies
