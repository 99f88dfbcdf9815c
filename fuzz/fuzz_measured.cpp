// Fuzz target: a measured record (read_measured), the reader behind both the time-history
// and the peak-table formats; built twice, fuzz_measured_history and fuzz_peak_table, each
// with its own seed corpus.

#include "app/validate/measured.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "measured.csv", fuzz::as_text(data, size));
  try {
    (void)read_measured(file);
  } catch (const ScenarioError&) {
  }
  return 0;
}
