// Fuzz target: a PSD table (omega_rad_per_m,psd_m2_per_rad_per_m) for a "table" spectrum:
// TabulatedSpectrum::read_csv, then the density and variance over the table's range.

#include "fuzz/fuzz_input.hpp"
#include "model/track/irregularity.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace monovbi;
  const auto file = fuzz::write_file(fuzz::scratch() / "table.csv", fuzz::as_text(data, size));
  try {
    const TabulatedSpectrum s = TabulatedSpectrum::read_csv(file);
    const double lo = s.points.front().omega, hi = s.points.back().omega;
    for (int i = 0; i <= 16; ++i) (void)s.density(lo + (hi - lo) * i / 16.0);
    (void)s.variance(lo, hi);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
