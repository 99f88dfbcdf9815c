// Fuzz target: a sweep file read, expanded and each case's scenario checked (load_sweep).
// The sweep file lies in <scratch>/sweeps/, beside a copy of the project's scenarios in
// <scratch>/, so that the seeds' `scenario = "../jiaoxin.toml"` resolves.

#include "app/sweep/sweep.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  for (const auto& entry : fs::directory_iterator(fs::path(MONOVBI_SOURCE_DIR) / "scenarios"))
    if (entry.is_regular_file())
      fs::copy_file(entry.path(), monovbi::fuzz::scratch() / entry.path().filename(), fs::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "sweeps" / "sweep.toml", fuzz::as_text(data, size));
  try {
    (void)load_sweep(file);
  } catch (const ScenarioError&) {
  }
  return 0;
}
