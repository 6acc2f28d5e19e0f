#include "policies/registry.hpp"

#include <gtest/gtest.h>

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
    const auto policy = p.make({&w, 0});
    ASSERT_NE(policy, nullptr) << p.name;
    const std::string name(p.name);
    if (name != "learned") {
      EXPECT_EQ(policy->name(), name);  // learned-tree-H12-reset1
    }
    auto by_name = make_static_policy(p.name, w);
    if (!by_name) continue;
    EXPECT_EQ((*by_name)->name(), policy->name());
    if (name.starts_with("oracle"))
      EXPECT_THROW(p.make({nullptr, 0}), std::logic_error) << name;
    else
      EXPECT_NE(p.make({nullptr, 0}), nullptr) << name;
  }
  EXPECT_FALSE(make_static_policy("learned", w));
  EXPECT_EQ(build_static_policy("adaptive", &w), nullptr);
}

}  // namespace
}  // namespace staygo::policies
