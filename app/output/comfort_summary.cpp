#include "app/output/comfort_summary.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "analysis/comfort.hpp"

namespace monovbi {

namespace {

using analysis::Axis;

/// One measure, or null with the reason kept (once) in notes.
template <class Measure>
nlohmann::ordered_json measure_or_null(Measure measure, std::vector<std::string>& notes) {
  try {
    return measure();
  } catch (const std::invalid_argument& e) {
    if (std::find(notes.begin(), notes.end(), e.what()) == notes.end()) notes.emplace_back(e.what());
    return nullptr;
  }
}

/// The measuring points of a body: "cg" (car{k}.az/.ay) and "floor{j}" (car{k}.floor{j}.az/.ay).
std::vector<std::pair<std::string, std::string>> points_of(const History& h, const std::string& body) {
  std::vector<std::pair<std::string, std::string>> points = {{"cg", body}};
  for (int j = 1;; ++j) {
    const std::string prefix = fmt::format("{}.floor{}", body, j);
    if (std::find(h.columns.begin(), h.columns.end(), prefix + ".az") == h.columns.end()) break;
    points.emplace_back(fmt::format("floor{}", j), prefix);
  }
  return points;
}

std::string cell(const nlohmann::ordered_json& v, const char* format) {
  return v.is_null() ? std::string("—") : fmt::format(fmt::runtime(format), v.get<double>());
}

}  // namespace

analysis::Record history_record(const History& history, const std::string& channel, double rate_hz) {
  const std::size_t j = history.column(channel);
  analysis::Record r{{}, rate_hz, history.rows.empty() ? 0.0 : history.rows.front()[0]};
  r.x.reserve(history.rows.size());
  for (const auto& row : history.rows) r.x.push_back(row[j]);
  return r;
}

nlohmann::ordered_json comfort_summary(const History& history, const std::vector<std::string>& bodies, double rate_hz) {
  nlohmann::ordered_json comfort;
  const double t0 = history.rows.empty() ? 0.0 : history.rows.front()[0];
  const double t1 = history.rows.empty() ? 0.0 : history.rows.back()[0];
  comfort["window_s"] = {t0, t1};
  comfort["method"] = fmt::format(
      "whole record; Sperling Wz (GB 5599-1985 form, FFT lines {}-{} Hz); ISO 2631-1:1997 a_w, Wk vertical, "
      "Wd lateral",
      analysis::kSperlingLowHz, analysis::kSperlingHighHz);
  nlohmann::ordered_json& out = comfort["bodies"] = nlohmann::ordered_json::object();
  std::vector<std::string> notes;
  for (const std::string& body : bodies) {
    for (const auto& [point, prefix] : points_of(history, body)) {
      const analysis::Record vertical = history_record(history, prefix + ".az", rate_hz);
      const analysis::Record lateral = history_record(history, prefix + ".ay", rate_hz);
      const bool has_lateral = std::any_of(lateral.x.begin(), lateral.x.end(), [](double v) { return v != 0.0; });
      if (!has_lateral) {
        const std::string note = "lateral measures are null for a body without lateral motion";
        if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
      }
      auto sperling = [&](const analysis::Record& r, Axis axis) {
        return measure_or_null([&] { return analysis::sperling_index(r, axis); }, notes);
      };
      auto aw = [&](const analysis::Record& r, Axis axis) {
        return measure_or_null([&] { return analysis::weighted_rms(r, analysis::comfort_weighting(axis)); }, notes);
      };
      out[body][point] = {{"sperling_vertical", sperling(vertical, Axis::vertical)},
                          {"sperling_lateral", has_lateral ? sperling(lateral, Axis::lateral) : nullptr},
                          {"aw_vertical", aw(vertical, Axis::vertical)},
                          {"aw_lateral", has_lateral ? aw(lateral, Axis::lateral) : nullptr}};
    }
  }
  comfort["notes"] = notes;
  return comfort;
}

void print_comfort(std::ostream& out, const nlohmann::ordered_json& comfort) {
  if (comfort["bodies"].empty()) return;
  fmt::print(out, "\nride comfort over {:.3f}–{:.3f} s: Sperling W (–), ISO 2631-1 a_w (m/s2)\n",
             comfort["window_s"][0].get<double>(), comfort["window_s"][1].get<double>());
  fmt::print(out, "{:<14}{:>12}{:>12}{:>12}{:>12}\n", "point", "W vertical", "W lateral", "aw vertical", "aw lateral");
  for (const auto& [body, points] : comfort["bodies"].items())
    for (const auto& [point, v] : points.items())
      fmt::print(out, "{:<14}{:>12}{:>12}{:>12}{:>12}\n", body + "." + point, cell(v["sperling_vertical"], "{:.3f}"),
                 cell(v["sperling_lateral"], "{:.3f}"), cell(v["aw_vertical"], "{:.4f}"),
                 cell(v["aw_lateral"], "{:.4f}"));
  for (const auto& note : comfort["notes"]) fmt::print(out, "  note: {}\n", note.get<std::string>());
}

}  // namespace monovbi
