// Fuzz target: a scenario file read and validated (load_scenario), with --set overrides.
// The input is the file's text; lines after a line "%%" are --set assignments.

#include "app/scenario/scenario.hpp"
#include "fuzz/fuzz_input.hpp"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const std::string_view text = fuzz::as_text(data, size);
  const std::size_t marker = text.find("\n%%\n");
  const auto file = fuzz::write_file(fuzz::scratch() / "scenario.toml", text.substr(0, marker));
  std::vector<Override> overrides;
  try {
    if (marker != std::string_view::npos) {
      std::istringstream sets(std::string(text.substr(marker + 4)));
      for (std::string line; std::getline(sets, line);) overrides.push_back(parse_override(line));
    }
    (void)load_scenario(file, overrides);
  } catch (const ScenarioError&) {
    // bad input, reported in one line: expected
  }
  return 0;
}
