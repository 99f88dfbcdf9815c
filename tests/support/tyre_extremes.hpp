#pragma once
// A tyres.csv's extremes per kind of force, the columns told apart by their documented names
// (docs/output.md), not by the code under test: car{k}.bogie{j}.{running|guide|stabilising}.{where}
// is a tyre's radial force; a further .lateral or .longitudinal is a running tyre's signed force.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "model/track/csv.hpp"

namespace monovbi::testing {

struct ForceExtremes {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  std::string lowest;  ///< the column that holds min
};

/// "radial", "lateral" and "longitudinal" (the last only when the train's speed changes).
inline std::map<std::string, ForceExtremes> tyre_extremes(const std::filesystem::path& tyres_csv) {
  std::ifstream in(tyres_csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = csv::split(line);
  auto kind = [](const std::string& column) -> std::string {
    if (column.ends_with(".lateral")) return "lateral";
    if (column.ends_with(".longitudinal")) return "longitudinal";
    return std::count(column.begin(), column.end(), '.') == 3 ? "radial" : "unexpected column " + column;
  };
  std::map<std::string, ForceExtremes> extremes;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = csv::split(line);
    for (std::size_t j = 1; j < header.size() && j < cells.size(); ++j) {
      ForceExtremes& e = extremes[kind(header[j])];
      const double value = std::stod(cells[j]);
      if (value < e.min) e.min = value, e.lowest = header[j];
      e.max = std::max(e.max, value);
    }
  }
  return extremes;
}

}  // namespace monovbi::testing
