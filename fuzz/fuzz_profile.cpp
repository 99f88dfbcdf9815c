// Fuzz target: a measured irregularity profile (x,vertical,lateral), read as a scenario's
// irregularity.measured is: read_measured_profiles, then the profiles evaluated over the
// range they cover.

#include "fuzz/fuzz_input.hpp"
#include "model/track/irregularity.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "profile.csv", fuzz::as_text(data, size));
  try {
    const MeasuredProfiles p = read_measured_profiles(file);
    const double lo = p.vertical->x_min(), hi = p.vertical->x_max();
    for (int i = 0; i <= 16; ++i) {
      const double x = lo + (hi - lo) * i / 16.0;
      (void)p.vertical->at(x);
      (void)p.lateral->at(x);
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
