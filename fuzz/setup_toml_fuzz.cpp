// libFuzzer target for the setup TOML reader (config/paper.toml's shape): any bytes give an
// error naming the file or a setup; nothing crashes.
#include "app/setup.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace staygo;
  auto in = fuzz::as_stream(data, size);
  const auto setup = app::parse_setup_toml(in, "fuzz-input");
  fuzz::require_good_error(setup);
  return 0;
}
