#pragma once
// summary.json's "comfort" object: Sperling ride index and ISO 2631-1 weighted RMS of every
// car body at its centre of gravity and on the floor above each bogie (docs/comfort.md).

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/signal.hpp"
#include "app/run/simulation.hpp"

namespace monovbi {

/// A history column as a uniformly sampled record at rate_hz (also used by monovbi validate).
analysis::Record history_record(const History& history, const std::string& channel, double rate_hz);

/// Comfort measures of the named bodies' history columns over the whole record, sampled at
/// rate_hz. A measure the record cannot support (too short, too low a rate, no lateral
/// motion) is null, with the reason in "notes".
nlohmann::ordered_json comfort_summary(const History& history, const std::vector<std::string>& bodies, double rate_hz);

/// The comfort table for print_summary; prints nothing when there are no bodies.
void print_comfort(std::ostream& out, const nlohmann::ordered_json& comfort);

}  // namespace monovbi
