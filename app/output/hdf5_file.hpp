#pragma once
// results.h5, output.format = "hdf5" (docs/output.md): the tables of the CSV files in one
// HDF5 file, one group per table and one compressed 1-D dataset per column, named as the
// CSV file's column, with its SI unit as the attribute `units`; the provenance as the
// file's attributes. Built only where HDF5's C API was found (MONOVBI_HDF5 = 1).

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/run/simulation.hpp"

namespace monovbi {

/// One table of results.h5: its group's name ("history", "tyres"), its columns, and the
/// significant decimal digits its values must keep (those its CSV file prints; 0: all).
struct Hdf5Table {
  std::string group;
  const History* table = nullptr;
  int digits = 0;
};

/// The mantissa bits (of a double's 52) that keep `digits` significant decimal digits,
/// ceil(digits log2 10) + 1: the rounding error, at most 2^-(bits+1) ≤ 10^-digits / 4
/// relative, is below the least rounding of a CSV file's `digits` digits (half a unit of
/// the last, 10^-digits / 2 relative or more); 52 (exact) for digits = 0.
[[nodiscard]] int mantissa_bits_for(int digits);

/// x rounded to nearest on the first `bits` bits of its mantissa, the others zero (so that
/// the shuffle and deflate filters compress them away); −0 as +0, inf and NaN unchanged.
[[nodiscard]] double rounded_to_mantissa_bits(double x, int bits);

/// Writes `path` (truncating an existing file): for each table a group with a dataset per
/// column (float64 rounded to the table's mantissa_bits_for(digits), chunked, shuffled and
/// deflated) and its `units`, the group's attributes `columns` (the column names in order)
/// and `mantissa_bits`; the file's attributes from `provenance`
/// (summary.json's, may be null). Throws std::runtime_error naming the file and the step
/// when any HDF5 call fails.
void write_hdf5_results(const std::filesystem::path& path, const std::vector<Hdf5Table>& tables,
                        const nlohmann::ordered_json& provenance);

/// One group of a results.h5 read back: its columns in the order of its `columns`
/// attribute, their `units` and the rows. Throws std::runtime_error when any HDF5 call fails.
[[nodiscard]] History read_hdf5_table(const std::filesystem::path& path, const std::string& group);

/// The file's string attributes (the provenance's), by name; array attributes are left out.
[[nodiscard]] std::map<std::string, std::string> read_hdf5_file_attributes(const std::filesystem::path& path);

}  // namespace monovbi
