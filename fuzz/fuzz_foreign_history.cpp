// Fuzz target: another code's time history (read_foreign_history), the reader behind
// `monovbi validate --history`: renames, its own time column or sampling rate.

#include "app/validate/history_check.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "history.csv", fuzz::as_text(data, size));
  try {
    (void)read_foreign_history(file);
  } catch (const ScenarioError&) {
  }
  return 0;
}
