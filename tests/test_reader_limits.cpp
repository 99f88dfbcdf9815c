// Every reader of user input refuses, in one line naming the key or line: a NaN or an
// infinity where a finite number is meant, a negative count, an empty array where one
// element is needed, a key given twice, a table where a value is meant (or the reverse),
// and an unknown key, named with its line and the key meant when it looks like a typo.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "app/scenario/input_keys.hpp"
#include "app/validate/measured.hpp"
#include "app/scenario/scenario.hpp"
#include "app/sweep/sweep.hpp"
#include "model/track/irregularity.hpp"
#include "tests/support/scenario_text.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

// The line numbers the messages give are this text's.
const std::string kOneSpan = testing::toml_text::sprung_mass_on_a_span(8, "1.196e9");

fs::path write(const std::string& name, const std::string& text) {
  return testing::write_temp_file("limits", name, text);
}

/// The one-line message of the exception `read` throws (of type E), or a failure.
template <class E = ScenarioError>
std::string message_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const E& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "accepted";
  return "";
}

void expect_parts(const std::string& what, std::initializer_list<std::string> parts) {
  for (const std::string& part : parts) EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}

std::string replaced(std::string text, const std::string& old, const std::string& now) {
  const auto at = text.find(old);
  EXPECT_NE(at, std::string::npos) << old;
  return text.replace(at, old.size(), now);
}

// ---- scenario

std::string scenario_error(const std::string& text, const std::vector<Override>& overrides = {}) {
  const fs::path file = write("s.toml", text);
  return message_of([&] { (void)load_scenario(file, overrides); });
}

TEST(ScenarioReader, RefusesNonFiniteNumbers) {
  expect_parts(scenario_error(replaced(kOneSpan, "A = 2.0", "A = inf")), {"bridge.section.A = inf", "finite"});
  expect_parts(scenario_error(replaced(kOneSpan, "A = 2.0", "A = -inf")), {"bridge.section.A = -inf", "finite"});
  expect_parts(scenario_error(replaced(kOneSpan, "spans = [25.0]", "spans = [25.0, nan]")), {"bridge.spans", "finite"});
  expect_parts(scenario_error(kOneSpan + "[output]\nrate = nan\n"), {"output.rate = nan", "finite"});
  expect_parts(scenario_error(kOneSpan, {parse_override("vehicle.mass=nan")}), {"(--set)", "vehicle.mass = nan"});
}

TEST(ScenarioReader, RefusesNegativeCounts) {
  expect_parts(scenario_error(replaced(kOneSpan, "elements_per_span = 8", "elements_per_span = -8")),
               {"bridge.elements_per_span = -8"});
  expect_parts(scenario_error(kOneSpan + "[irregularity]\nvertical = \"irregularity-2\"\ncomponents = -1\n"),
               {"irregularity.components = -1"});
  expect_parts(scenario_error(kOneSpan + "max_steps = -1\n"), {"solver.max_steps = -1"});
  expect_parts(scenario_error(kOneSpan, {parse_override("solver.max_order=-2")}), {"solver.max_order = -2"});
}

TEST(ScenarioReader, RefusesEmptyArrays) {
  expect_parts(scenario_error(replaced(kOneSpan, "spans = [25.0]", "spans = []")), {"bridge.spans"});
  expect_parts(scenario_error(kOneSpan + "[bridge.damping]\nratio = 0.02\nfrequencies = []\n"),
               {"bridge.damping.frequencies"});
  expect_parts(scenario_error(kOneSpan, {parse_override("bridge.spans=[]")}), {"(--set)", "bridge.spans"});
}

TEST(ScenarioReader, NamesTablesAndValuesOfTheWrongKind) {
  expect_parts(scenario_error(replaced(kOneSpan, "speed_kmh = 100.0\n", "") + "[vehicle.speed_kmh]\nv = 1\n"),
               {"s.toml:", "vehicle.speed_kmh = {…}: expected a number (km/h), not a table"});
  expect_parts(scenario_error("solver = 3\n" + replaced(kOneSpan, "[solver]\nname = \"newmark\"\n", "")),
               {"s.toml:1: solver = 3: expected a table ([solver])"});
  expect_parts(scenario_error(kOneSpan, {parse_override("vehicle=3")}), {"(--set)", "vehicle = 3: expected a table"});
}

TEST(ScenarioReader, NamesUnknownKeysWithTheirLineAndTheKeyMeant) {
  expect_parts(scenario_error(kOneSpan + "[vehicel]\nspeed = 3.0\n"),
               {"s.toml:20: vehicel.speed = 3.0: unknown key (did you mean vehicle.speed?)"});
  expect_parts(scenario_error(kOneSpan + "[outptu]\n"), {"s.toml:19: outptu = {…}: unknown key"});
  expect_parts(scenario_error("\"bridge.spans\" = [1.0]\n" + kOneSpan), {"s.toml:1: bridge.spans = [ 1.0 ]: unknown key"});
  expect_parts(scenario_error(kOneSpan, {parse_override("vehicle.stifness=3.0")}),
               {"(--set): vehicle.stifness = 3.0: unknown key (did you mean vehicle.stiffness?)"});
}

TEST(ScenarioReader, ReportsAnUnknownKeyOfATableReadBeforeABadValueOfALaterOne) {
  const std::string text = replaced(replaced(kOneSpan, "stiffness = 1.595e6\n", "stiffness = 1.595e6\ndampng = 1.0\n"),
                                    "name = \"newmark\"", "name = \"newmark\"\ndt = -1.0");
  expect_parts(scenario_error(text), {"s.toml:17: vehicle.dampng = 1.0: unknown key (did you mean vehicle.damping?)"});
  expect_parts(scenario_error("nmae = \"x\"\n" + replaced(kOneSpan, "E = 2.87e9", "E = -1.0")),
               {"s.toml:1: nmae = \"x\": unknown key (did you mean name?)"});
}

TEST(ScenarioReader, KeyGivenTwiceIsASyntaxErrorWithItsLine) {
  expect_parts(scenario_error(replaced(kOneSpan, "mass = 5750.0\n", "mass = 5750.0\nmass = 1.0\n")), {"s.toml:16:"});
}

TEST(OverrideReader, RefusesMalformedKeys) {
  for (const char* bad : {"=1", ".a=1", "a.=1", "a..b=1", "a b=1", "a[0]=1", "novalue"})
    expect_parts(message_of([&] { (void)parse_override(bad); }), {"--set"});
}

std::string measured_error_at(const fs::path& file);

// ---- limits on what a file may ask for

TEST(ScenarioLimits, RefuseWhatWouldExhaustTheMachineWithAnEstimate) {
  std::string spans = "spans = [25.0";
  for (int i = 1; i < 200; ++i) spans += ", 25.0";
  spans += "]";
  expect_parts(scenario_error(replaced(replaced(kOneSpan, "spans = [25.0]", spans), "elements_per_span = 8",
                                       "elements_per_span = 1000")),
               {"bridge.elements_per_span = 1000", "1200006 bridge unknowns", "more than the 1000000", "GiB of memory"});
  expect_parts(scenario_error(kOneSpan + "[output]\nrate = 100000.0\nduration = 200.0\n"),
               {"output.duration = 200", "20000001 history rows", "GiB of memory", "--force"});
  expect_parts(scenario_error(kOneSpan + "[output]\nrate = 2e7\n"), {"output.rate = 20000000", "history rows"});
  expect_parts(scenario_error(kOneSpan + "[irregularity]\nvertical = \"irregularity-2\"\nwavelength_min = 0.001\n"
                                          "components = 1000000\n"),
               {"irregularity.components = 1000000", "terms (limit 1e+10)"});
}

TEST(ScenarioLimits, ForceLiftsTheRowLimitOnly) {
  const fs::path file = write("s.toml", kOneSpan + "[output]\nrate = 100000.0\nduration = 200.0\n");
  EXPECT_NO_THROW((void)load_scenario(file, {}, true));
}

TEST(MeasuredLimits, RefuseAFileOverTheSizeBound) {
  const fs::path file = write("huge.csv", "# sampling_rate_hz = 100\ncar1.az\n");
  fs::resize_file(file, 600u << 20);  // sparse: no disk used
  expect_parts(measured_error_at(file), {"huge.csv: a measured file of 600 MiB, more than the 512 MiB allowed"});
  fs::remove(file);
}

TEST(ScenarioLimits, EveryShippedFileIsWithinThem) {
  const fs::path root(MONOVBI_SOURCE_DIR);
  for (const auto& entry : fs::directory_iterator(root / "scenarios"))
    if (entry.path().extension() == ".toml") EXPECT_NO_THROW((void)load_scenario(entry.path())) << entry.path();
  for (const auto& entry : fs::directory_iterator(root / "scenarios/sweeps"))
    EXPECT_NO_THROW((void)load_sweep(entry.path())) << entry.path();
  for (const char* study : {"radius.toml", "speed-irregular.toml", "speed-smooth.toml"})
    EXPECT_NO_THROW((void)load_sweep(root / "validation/jiaoxin" / study)) << study;
  EXPECT_NO_THROW((void)read_validation_file(root / "validation/example.toml"));
  for (const char* record : {"example_history.csv", "example_peaks.csv"})
    EXPECT_NO_THROW((void)read_measured(root / "validation/measured" / record));
}

// ---- sweep

std::string sweep_error(const std::string& text) {
  write("base.toml", kOneSpan);
  const fs::path file = write("sweep.toml", "scenario = \"base.toml\"\n" + text);
  return message_of([&] { (void)load_sweep(file); });
}

TEST(SweepReader, RefusesNonFiniteValuesNamingTheLine) {
  expect_parts(sweep_error("[grid]\nvehicle.speed_kmh = [50.0, nan]\n"),
               {"sweep.toml:3: grid.vehicle.speed_kmh: case 0001:", "vehicle.speed_kmh = nan"});
  expect_parts(sweep_error("[set]\nvehicle.mass = inf\n[grid]\nvehicle.speed_kmh = [50.0]\n"),
               {"sweep.toml:3: set.vehicle.mass: case 0000:", "vehicle.mass = inf"});
}

TEST(SweepReader, RefusesEmptyListsAndNegativeCounts) {
  expect_parts(sweep_error("[grid]\nvehicle.speed_kmh = []\n"), {"sweep.toml:3:", "an empty list gives no cases"});
  expect_parts(sweep_error("[grid]\nbridge.elements_per_span = [4, -4]\n"),
               {"sweep.toml:3: grid.bridge.elements_per_span: case 0001:", "bridge.elements_per_span = -4"});
  expect_parts(sweep_error("case = []\n"), {"sweep.toml:2: case"});
}

TEST(SweepReader, NamesUnknownKeysWithTheKeyMeant) {
  expect_parts(sweep_error("[gird]\nvehicle.speed_kmh = [50.0]\n"), {"sweep.toml:2: gird: unknown key (did you mean grid?)"});
  expect_parts(sweep_error("[grid]\nvehicle.stifness = [1e6]\n"),
               {"sweep.toml:3: grid.vehicle.stifness: case 0000:", "unknown key (did you mean vehicle.stiffness?)"});
}

// Found by fuzz_sweep: a path the system cannot look up (a name over 255 bytes) threw
// std::filesystem::filesystem_error out of the reader (exit 1 instead of 2).
TEST(SweepReader, APathTooLongToLookUpIsBadInput) {
  const fs::path file = write("long.toml", "scenario = \"" + std::string(300, 'a') + ".toml\"\n[grid]\nvehicle.mass = [1.0]\n");
  expect_parts(message_of([&] { (void)load_sweep(file); }), {"long.toml:1: scenario = \"aaa", "cannot be read"});
}

TEST(SweepReader, ReportsAnUnknownKeyBeforeAnyValue) {
  expect_parts(sweep_error("[grid]\nvehicle.speed_kmh = []\n[pairde]\nvehicle.mass = [1.0]\n"),
               {"sweep.toml:4: pairde: unknown key (did you mean paired?)"});
}

// ---- validation file

std::string validation_error(const std::string& text) {
  const fs::path file = write("cases.toml", "[[case]]\nscenario = \"s.toml\"\nmeasured = \"m.csv\"\n" + text);
  return message_of([&] { (void)read_validation_file(file); });
}

TEST(ValidationReader, RefusesNonFiniteNumbers) {
  expect_parts(validation_error("band_hz = [nan, 30.0]\n"), {"cases.toml:4: case[1].band_hz = [ nan, 30.0 ]"});
  expect_parts(validation_error("window_s = [0.0, inf]\n"), {"cases.toml:4: case[1].window_s"});
  expect_parts(validation_error("tolerance = inf\n"), {"cases.toml:4: case[1].tolerance = inf"});
}

TEST(ValidationReader, RefusesNegativeCountsAndEmptyArrays) {
  expect_parts(validation_error("filter_order = -4\n"), {"case[1]", "filter order -4"});
  expect_parts(validation_error("filter_order = 10000000000\n"), {"cases.toml:4: case[1].filter_order = 10000000000"});
  expect_parts(validation_error("band_hz = []\n"), {"cases.toml:4: case[1].band_hz"});
  expect_parts(message_of([&] { (void)read_validation_file(write("none.toml", "case = []\n")); }), {"case"});
}

TEST(ValidationReader, NamesUnknownKeysAndWrongKinds) {
  expect_parts(validation_error("tolerence = 0.1\n"),
               {"cases.toml:4: case[1].tolerence = 0.1: unknown key (did you mean tolerance?)"});
  expect_parts(validation_error("metric = { a = 1 }\n"), {"cases.toml:4: case[1].metric = {…}: expected"});
  expect_parts(validation_error("set = [\"=3\"]\n"), {"cases.toml:4: case[1].set: --set =3"});
  expect_parts(message_of([&] { (void)read_validation_file(write("top.toml", "cases = 1\n")); }),
               {"top.toml:1: cases = 1: unknown key (did you mean case?)"});
}

TEST(ValidationReader, ReportsAnUnknownKeyOfAnyCaseBeforeAnyValue) {
  expect_parts(validation_error("band_hz = [30.0, 1.0]\n[[case]]\nscenario = \"s.toml\"\nmeasured = \"m.csv\"\n"
                                "metrc = \"rms\"\n"),
               {"cases.toml:8: case[2].metrc = \"rms\": unknown key (did you mean metric?)"});
}

// ---- measured records

std::string measured_error(const std::string& text) {
  const fs::path file = write("m.csv", text);
  return message_of([&] { (void)read_measured(file); });
}

std::string measured_error_at(const fs::path& file) {
  return message_of([&] { (void)read_measured(file); });
}

TEST(MeasuredHistoryReader, RefusesNonFiniteNumbersAndTooFewSamples) {
  expect_parts(measured_error("# sampling_rate_hz = 100\ncar1.az\n0.1\nnan\n"), {"m.csv:4:", "'nan'"});
  expect_parts(measured_error("# sampling_rate_hz = 100\ncar1.az\n0.1\n-inf\n"), {"m.csv:4:", "'-inf'"});
  expect_parts(measured_error("# sampling_rate_hz = inf\ncar1.az\n0.1\n0.2\n"), {"m.csv:1:", "'inf'"});
  expect_parts(measured_error("# sampling_rate_hz = 100\n# t0_s = nan\ncar1.az\n0.1\n0.2\n"), {"m.csv:2:", "'nan'"});
  expect_parts(measured_error("# sampling_rate_hz = 100\ncar1.az\n0.1\n"), {"at least two samples"});
}

TEST(MeasuredHistoryReader, NamesTyposOfItsKeys) {
  expect_parts(measured_error("# sampling_rate = 100\ncar1.az\n0.1\n0.2\n"),
               {"m.csv:1: # sampling_rate = 100: unknown key (did you mean sampling_rate_hz?)"});
  expect_parts(measured_error("# sampling_rate_hz = 100\n# units = mm\ncar1.uz\n0.1\n0.2\n"),
               {"m.csv:2:", "did you mean unit?"});
  expect_parts(measured_error("# sampling_rate_hz = 100\n# sampling_rate_hz = 200\ncar1.az\n0.1\n0.2\n"),
               {"m.csv:2:", "given twice"});
}

TEST(PeakTableReader, RefusesNonFiniteNumbersNegativesAndEmptyTables) {
  const std::string header = "speed_kmh,channel,value,unit,tolerance\n";
  expect_parts(measured_error(header + "40,car1.az,inf,m/s^2,\n"), {"m.csv:2: value: 'inf'"});
  expect_parts(measured_error(header + "nan,car1.az,1,m/s^2,\n"), {"m.csv:2: speed_kmh: 'nan'"});
  expect_parts(measured_error(header + "40,car1.az,1,m/s^2,-0.1\n"), {"m.csv:2: tolerance: -0.1"});
  expect_parts(measured_error(header + "-40,car1.az,1,m/s^2,\n"), {"m.csv:2: speed_kmh: -40"});
  expect_parts(measured_error(header), {"m.csv:1: the table has no rows"});
}

TEST(PeakTableReader, NamesTyposOfItsColumnsAndColumnsGivenTwice) {
  expect_parts(measured_error("speed_kph,channel,value,unit\n40,car1.az,1,m/s^2\n"),
               {"m.csv:1: column 'speed_kph': unknown column (did you mean speed_kmh?)"});
  expect_parts(measured_error("speed_kmh,channel,value,unit,unit\n40,car1.az,1,m/s^2,g\n"),
               {"m.csv:1: column 'unit' given twice"});
}

// ---- profile tables (model readers: std::invalid_argument, wrapped by the scenario's run)

TEST(MeasuredProfileReader, RefusesNonFiniteNumbersAndTooFewRows) {
  auto error = [](const std::string& text) {
    const fs::path file = write("p.csv", text);
    return message_of<std::invalid_argument>([&] { (void)read_measured_profiles(file); });
  };
  expect_parts(error("x,vertical,lateral\n0,0,0\n1,nan,0\n2,0,0\n3,0,0\n"), {"p.csv:3:", "'nan' is not a finite number"});
  expect_parts(error("x,vertical,lateral\n0,0,0\n1,0,0\n2,0,inf\n3,0,0\n"), {"p.csv:4:", "'inf'"});
  expect_parts(error("x,vertical,lateral\n0,0,0\n1,0,0\n2,0,0\n"), {"3 data rows", "at least 4"});
  expect_parts(error("x,vertical,lateral\n"), {"0 data rows"});
}

TEST(ProfileTableHeaders, NameTheColumnMeant) {
  const std::vector<std::string> columns = {"x", "vertical", "lateral"};
  expect_parts(message_of([&] { check_csv_header_typos(write("h.csv", "\n x, vertcal ,lateral\n0,0,0\n"), columns); }),
               {"h.csv:2: column 'vertcal': unknown column (did you mean vertical?)"});
  EXPECT_NO_THROW(check_csv_header_typos(write("ok.csv", "x,vertical,lateral\n0,0,0\n"), columns));
  EXPECT_NO_THROW(check_csv_header_typos(write("other.csv", "a,b,c\n"), columns));  // left to the reader
  expect_parts(message_of([&] {
                 check_csv_header_typos(write("psd.csv", "omega_rad_per_m,psd\n"), {"omega_rad_per_m", "psd_m2_per_rad_per_m"});
               }),
               {"psd.csv:1: column 'psd': unknown column (did you mean psd_m2_per_rad_per_m?)"});
}

TEST(SpectrumTableReader, RefusesNonFiniteNumbersNegativesAndTooFewRows) {
  auto error = [](const std::string& text) {
    const fs::path file = write("t.csv", text);
    return message_of<std::invalid_argument>([&] { (void)TabulatedSpectrum::read_csv(file); });
  };
  const std::string header = "omega_rad_per_m,psd_m2_per_rad_per_m\n";
  expect_parts(error(header + "0.1,1e-5\n1.0,nan\n"), {"t.csv:3:", "'nan'"});
  expect_parts(error(header + "inf,1e-5\n1.0,1e-6\n"), {"t.csv:2:", "'inf'"});
  expect_parts(error(header + "0.1,1e-5\n1.0,-1e-6\n"), {"t.csv:3:", "≥ 0"});
  expect_parts(error(header + "-0.1,1e-5\n1.0,1e-6\n"), {"t.csv:2:", "omega must be > 0"});
  expect_parts(error(header + "0.1,1e-5\n"), {"1 data rows", "at least 2"});
}

}  // namespace
}  // namespace monovbi
