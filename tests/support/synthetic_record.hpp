#pragma once
// A "measured" time history made from a run (docs/measured.md, "Calibration"): the tests'
// synthetic truth for the calibration.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/run/simulation.hpp"

namespace monovbi::testing {

/// `channels` of `history` with white Gaussian noise of `noise` times each channel's RMS
/// (seeded), written to `path` as a measured time history at `rate_hz` from t0 = 0 (the
/// channels must share one unit: m/s²).
inline std::filesystem::path write_synthetic_record(const History& history, const std::vector<std::string>& channels,
                                                    double noise, unsigned seed, double rate_hz,
                                                    const std::filesystem::path& path) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  std::vector<std::vector<double>> columns;
  for (const std::string& channel : channels) {
    const std::size_t k = history.column(channel);
    double sum = 0.0;
    for (const auto& row : history.rows) sum += row[k] * row[k];
    const double rms = std::sqrt(sum / static_cast<double>(history.rows.size()));
    std::vector<double> x;
    for (const auto& row : history.rows) x.push_back(row[k] + noise * rms * normal(random));
    columns.push_back(std::move(x));
  }
  std::ofstream out(path);
  out << fmt::format("# synthetic\n# sampling_rate_hz = {:g}\n# t0_s = 0\n# unit = m/s^2\n{}\n", rate_hz,
                     fmt::join(channels, ","));
  for (std::size_t i = 0; i < columns.front().size(); ++i) {
    std::vector<std::string> cells;
    for (const auto& column : columns) cells.push_back(fmt::format("{:.10g}", column[i]));
    out << fmt::format("{}\n", fmt::join(cells, ","));
  }
  return path;
}

}  // namespace monovbi::testing
