#pragma once
// The closed set of policies, one line each (X(enumerator)), in the order the registry, --policy,
// --help, `staygo settings` and the benchmark list them. Adding a policy is its file, which
// defines its descriptor (descriptor.hpp), and its line here (src/policies/README.md, "Adding a
// policy"); the enum, the names, the choice lists and the registry are made from this list.
#define STAYGO_POLICIES(X) \
  X(wait)                  \
  X(go)                    \
  X(random)                \
  X(oracle)                \
  X(learned)               \
  X(perceptron)            \
  X(adaptive)              \
  X(oracle_yesterday)

namespace staygo::policies {

#define STAYGO_POLICY_ENUMERATOR(id) id,
enum class PolicyKind { STAYGO_POLICIES(STAYGO_POLICY_ENUMERATOR) };
#undef STAYGO_POLICY_ENUMERATOR

}  // namespace staygo::policies
