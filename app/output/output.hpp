#pragma once
// The output contract: DIR/history.csv, DIR/summary.json and a readable table on stdout.
// Users script against these names: extend, don't rename (docs/output.md).

#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

#include "app/run/simulation.hpp"

namespace monovbi {

/// summary.json's content: peak values per probe group and the solver's counters.
nlohmann::ordered_json make_summary(const Simulation& simulation, const RunResult& result);

/// Writes history.csv and tyres.csv (where the run has tyres) as `output` asks for them (an
/// earlier run's file that is not asked for is removed) and summary.json into dir, each through a temporary file renamed
/// into place, so that a reader never sees a half-written file. With output.format = "hdf5" the
/// tables go into one file, results.h5, instead of the CSV files (docs/output.md).
void write_results(const std::filesystem::path& dir, const RunResult& result, const nlohmann::ordered_json& summary,
                   const OutputSpec& output);

/// Per mid-span vertical deflection and pier-base moment (mx, my): the train's peak effect
/// (the structure's weight taken off) in the run and in the crawl, and their ratio, the
/// dynamic amplification (null where the crawl's peak is zero).
nlohmann::ordered_json amplification_summary(const Simulation& simulation, const RunResult& run, const RunResult& crawl);

/// summary.json's dynamic_amplification as a table: per effect its run, crawl and factor.
void print_amplification(std::ostream& out, const nlohmann::ordered_json& amplification);

void print_summary(std::ostream& out, const nlohmann::ordered_json& summary);

}  // namespace monovbi
