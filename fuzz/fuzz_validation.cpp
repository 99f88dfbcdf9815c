// Fuzz target: a validation file of [[case]] tables (read_validation_file).

#include "app/validate/measured.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "validation.toml", fuzz::as_text(data, size));
  try {
    (void)read_validation_file(file);
  } catch (const ScenarioError&) {
  }
  return 0;
}
