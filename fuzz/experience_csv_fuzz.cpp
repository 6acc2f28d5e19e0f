// libFuzzer target for the experience CSV: an error naming the file, or entries that the
// experience memory accepts (a parsed file never breaks the memory's invariants).
#include "fuzz_common.hpp"
#include "learning/experience_csv.hpp"
#include "learning/experience_memory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto entries = learning::parse_experience_csv(in, "fuzz-input");
  fuzz::require_good_error(entries);
  if (!entries) return 0;
  learning::ExperienceMemory memory(12);
  fuzz::require(static_cast<bool>(memory.load(*entries)), "the memory refused parsed entries");
  return 0;
}
