// Pictures of one run (docs/output.md): `monovbi run --plot` writes a PNG beside the
// results, `--vtk DIR` a ParaView series whose files are well-formed VTK XML that agrees with
// history.csv, and the progress line stays silent off a terminal.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/run/progress_line.hpp"
#include "tests/support/cli.hpp"

namespace {

namespace fs = std::filesystem;

using monovbi::testing::read_text;

/// One element of a small XML reader: enough for the VTK files this project writes.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
  std::vector<Element> children;

  [[nodiscard]] const Element* child(const std::string& n) const {
    for (const Element& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
  [[nodiscard]] const Element* array(const std::string& named) const {
    for (const Element& c : children)
      if (c.name == "DataArray" && c.attributes.count("Name") && c.attributes.at("Name") == named) return &c;
    return nullptr;
  }
};

/// Parses `text` into its root element; fails the test (and returns an empty root) where a
/// tag does not close, closes another, or an attribute is not name="value".
Element parse_xml(const std::string& text) {
  std::vector<Element> stack(1);
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t open = text.find('<', at);
    if (open == std::string::npos) {
      stack.back().text += text.substr(at);
      break;
    }
    stack.back().text += text.substr(at, open - at);
    const std::size_t close = text.find('>', open);
    EXPECT_NE(close, std::string::npos) << "unclosed '<' at " << open;
    if (close == std::string::npos) return {};
    std::string tag = text.substr(open + 1, close - open - 1);
    at = close + 1;
    if (tag.starts_with("?")) continue;  // the declaration
    if (tag.starts_with("/")) {
      EXPECT_GE(stack.size(), 2u) << "closing </" << tag << "> without an opening";
      if (stack.size() < 2) return {};
      EXPECT_EQ(tag.substr(1), stack.back().name) << "</" << tag.substr(1) << "> closes <" << stack.back().name << ">";
      Element done = std::move(stack.back());
      stack.pop_back();
      stack.back().children.push_back(std::move(done));
      continue;
    }
    const bool empty = tag.ends_with("/");
    if (empty) tag.pop_back();
    std::istringstream parts(tag);
    Element element;
    parts >> element.name;
    for (std::string attribute; parts >> attribute;) {
      // Attribute values here hold no spaces except group="" (empty).
      const std::size_t eq = attribute.find('=');
      EXPECT_TRUE(eq != std::string::npos && attribute.size() >= eq + 3 && attribute[eq + 1] == '"' &&
                  attribute.back() == '"')
          << "attribute '" << attribute << "' in <" << element.name << ">";
      if (eq == std::string::npos || attribute.size() < eq + 3) continue;
      element.attributes[attribute.substr(0, eq)] = attribute.substr(eq + 2, attribute.size() - eq - 3);
    }
    if (empty)
      stack.back().children.push_back(std::move(element));
    else
      stack.push_back(std::move(element));
  }
  EXPECT_EQ(stack.size(), 1u) << "unclosed <" << stack.back().name << ">";
  EXPECT_EQ(stack.front().children.size(), 1u) << "one root element";
  return stack.size() == 1 && stack.front().children.size() == 1 ? stack.front().children.front() : Element{};
}

std::vector<double> numbers(const Element* array) {
  std::vector<double> values;
  if (!array) return values;
  std::istringstream in(array->text);
  for (double x; in >> x;) values.push_back(x);
  return values;
}

/// history.csv's value of `column` at the row whose time is `t`.
double history_value(const fs::path& file, const std::string& column, double t) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  const auto j = static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin());
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::stringstream fields(line); std::getline(fields, line, ',');) row.push_back(std::stod(line));
    if (std::abs(row[0] - t) < 1e-9) return row.at(j);
  }
  ADD_FAILURE() << "no row at t = " << t;
  return NAN;
}

TEST(Pictures, QuickLookAndVtkSeriesOfTheMainJob) {
  const fs::path dir = monovbi::testing::fresh_dir("pictures", "main");
  const fs::path out = dir / "out", vtk = dir / "vtk";
  const auto o = monovbi::testing::run_cli(std::string("run ") + MONOVBI_SOURCE_DIR +
                                               "/scenarios/jiaoxin.toml --set output.duration=0.5 --set output.recovery=mode-displacement --plot --vtk " +
                                               vtk.string() + " --vtk-every 100 --vtk-scale 50 --out " + out.string(),
                                           dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.err, "") << "stderr is a file here: no progress line";

  const fs::path picture = out / "quicklook.png";
  const std::string png = read_text(picture);
  ASSERT_GE(png.size(), 33u) << "signature (8) + IHDR chunk (4 length, 4 type, 13 data, 4 CRC)";
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // The first chunk must be IHDR (PNG spec §11.2.2): big-endian width, height, then bit
  // depth and colour type. scripts/quicklook.py draws figsize=(13, 10) inches at dpi=100
  // with no bbox_inches="tight", so the canvas is exactly 1300 × 1000 pixels; matplotlib's
  // Agg backend writes 8-bit RGBA (colour type 6).
  const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
  const auto be32 = [&](std::size_t i) { return byte(i) << 24 | byte(i + 1) << 16 | byte(i + 2) << 8 | byte(i + 3); };
  EXPECT_EQ(be32(8), 13u) << "IHDR's length";
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 1300u) << "width: 13 in at 100 dpi";
  EXPECT_EQ(be32(20), 1000u) << "height: 10 in at 100 dpi";
  EXPECT_EQ(byte(24), 8u) << "bit depth";
  EXPECT_EQ(byte(25), 6u) << "colour type: RGBA";
  // Its content, decoded by the same /usr/bin/python3 and matplotlib that drew it (no zlib
  // needed here): the pixels' shape, how many distinct colours, the share of pixels that are
  // not the white background, and the pixels of the pure red (1, 0, 0) that the script uses
  // only for the ±1.40 m/s² limit lines and the zero-force line. A blank or all-background
  // canvas has one colour, no ink and no red.
  const fs::path script = dir / "pixels.py", counts = dir / "pixels.txt";
  {
    std::ofstream py(script);
    py << "import sys\nimport numpy as np\nimport matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.image as mpimg\n"
          "a = mpimg.imread(sys.argv[1])\n"
          "rgb = a[..., :3]\n"
          "colours = len(np.unique((255 * a).round().astype(np.uint8).reshape(-1, a.shape[2]), axis=0))\n"
          "ink = float((rgb < 0.98).any(axis=2).mean())\n"
          "red = int(((rgb[..., 0] > 0.9) & (rgb[..., 1] < 0.1) & (rgb[..., 2] < 0.1)).sum())\n"
          "print(a.shape[1], a.shape[0], a.shape[2], colours, ink, red)\n";
  }
  ASSERT_EQ(monovbi::testing::shell("/usr/bin/python3 '" + script.string() + "' '" + picture.string() + "' >'" +
                                    counts.string() + "'"),
            0);
  std::istringstream decoded(read_text(counts));
  std::size_t width = 0, height = 0, channels = 0, colours = 0, red = 0;
  double ink = 0.0;
  ASSERT_TRUE(decoded >> width >> height >> channels >> colours >> ink >> red) << read_text(counts);
  EXPECT_EQ(width, 1300u);
  EXPECT_EQ(height, 1000u);
  EXPECT_EQ(channels, 4u);
  // Measured on this run: 4049 colours, 7.9 % ink, 1257 red pixels. The same 3 × 2 grid of
  // axes with nothing plotted (frames, ticks, labels only) gives 170 colours, 2.5 % ink and
  // no red; a blank canvas 1, 0 and 0. The bounds sit between: the curves' anti-aliased
  // colours (over 1000), their ink (over 4 %), and the dashed red lines (±1.40 m/s² on the
  // beam's LVA panel, 0 kN on the tyre panel: over 200 pixels).
  EXPECT_GT(colours, 1000u);
  EXPECT_GT(ink, 0.04);
  EXPECT_LT(ink, 0.9) << "not a flood fill";
  EXPECT_GT(red, 200u);

  const Element pvd = parse_xml(read_text(vtk / "series.pvd"));
  EXPECT_EQ(pvd.name, "VTKFile");
  EXPECT_EQ(pvd.attributes.at("type"), "Collection");
  const Element* collection = pvd.child("Collection");
  ASSERT_NE(collection, nullptr);
  // 0.5 s at 1 kHz: rows 0 … 500, every 100th kept.
  ASSERT_EQ(collection->children.size(), 6u);
  for (std::size_t k = 0; k < collection->children.size(); ++k) {
    const Element& entry = collection->children[k];
    const fs::path file = vtk / entry.attributes.at("file");
    ASSERT_TRUE(fs::exists(file)) << file;
    const double t = std::stod(entry.attributes.at("timestep"));
    EXPECT_NEAR(t, 0.1 * static_cast<double>(k), 1e-12);

    const Element vtu = parse_xml(read_text(file));
    ASSERT_EQ(vtu.attributes.at("type"), "UnstructuredGrid") << file;
    const Element* piece = vtu.child("UnstructuredGrid") ? vtu.child("UnstructuredGrid")->child("Piece") : nullptr;
    ASSERT_NE(piece, nullptr) << file;
    const auto points = static_cast<std::size_t>(std::stoul(piece->attributes.at("NumberOfPoints")));
    const auto cells = static_cast<std::size_t>(std::stoul(piece->attributes.at("NumberOfCells")));
    ASSERT_TRUE(piece->child("Points") && piece->child("PointData") && piece->child("Cells") && piece->child("CellData"));
    EXPECT_EQ(numbers(piece->child("Points")->array("Points")).size(), 3 * points) << file;
    const std::vector<double> displacement = numbers(piece->child("PointData")->array("displacement"));
    EXPECT_EQ(displacement.size(), 3 * points) << file;
    const std::vector<double> connectivity = numbers(piece->child("Cells")->array("connectivity"));
    const std::vector<double> offsets = numbers(piece->child("Cells")->array("offsets"));
    EXPECT_EQ(offsets.size(), cells) << file;
    EXPECT_EQ(numbers(piece->child("Cells")->array("types")).size(), cells) << file;
    EXPECT_EQ(numbers(piece->child("CellData")->array("part")).size(), cells) << file;
    ASSERT_FALSE(offsets.empty());
    EXPECT_EQ(static_cast<std::size_t>(offsets.back()), connectivity.size()) << file;
    for (double index : connectivity) EXPECT_LT(static_cast<std::size_t>(index), points) << file;
    // 3 spans of 21 girder points, 2 piers (base, top) with cap ends, 4 car boxes of 8.
    EXPECT_EQ(points, 3u * 21 + 2 * 4 + 4 * 8) << file;
    EXPECT_EQ(cells, 3u + 2 * 2 + 4) << file;
    // Span 1's mid-span point (its 11th) moves vertically as history.csv's span1.mid.uz: both
    // the coordinates' field B q here (the pictures draw it; by default the history reads the
    // mode-acceleration displacement, a few 1e-8 m apart on this run).
    const double uz = history_value(out / "history.csv", "span1.mid.uz", t);
    EXPECT_NEAR(displacement[3 * 10 + 2], uz, 1e-7 * std::abs(uz) + 1e-15) << file;
  }
  fs::remove_all(dir);
}

TEST(Pictures, VtkOptionsNeedVtkAndSensibleValues) {
  const fs::path dir = monovbi::testing::process_dir("pictures_bad");
  const std::string run = std::string("run ") + MONOVBI_SOURCE_DIR + "/scenarios/yang-yau.toml --out " +
                          (dir / "out").string() + " ";
  for (const std::string& defect : {std::string("--vtk-every 5"), "--vtk " + (dir / "v").string() + " --vtk-every 0",
                                    "--vtk " + (dir / "v").string() + " --vtk-scale -1"}) {
    const auto o = monovbi::testing::run_cli(run + defect, dir);
    EXPECT_EQ(o.exit_code, 2) << defect << ": " << o.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << defect;
    EXPECT_FALSE(fs::exists(dir / "v")) << defect;
  }
  fs::remove_all(dir);
}

TEST(ProgressLine, SilentOffATerminal) {
  std::ostringstream log;
  {
    monovbi::ProgressLine progress(log, 2.0, /*terminal=*/false, /*quiet_seconds=*/0.0, /*interval_seconds=*/0.0);
    for (double t = 0.0; t <= 2.0; t += 0.1) progress.update(t);
  }
  EXPECT_EQ(log.str(), "");
}

TEST(ProgressLine, OnATerminalShowsSimulatedTimeAndEtaThenClears) {
  std::ostringstream log;
  monovbi::ProgressLine progress(log, 2.0, /*terminal=*/true, /*quiet_seconds=*/0.0, /*interval_seconds=*/0.0);
  progress.update(0.5);
  EXPECT_NE(log.str().find("t = 0.500 / 2.000 s simulated (25 %), ETA"), std::string::npos) << log.str();
  progress.finish();
  EXPECT_TRUE(log.str().ends_with("\r\033[K"));
  const std::string before = log.str();
  progress.update(1.0);  // after finish(): nothing more
  EXPECT_EQ(log.str(), before);
}

TEST(ProgressLine, QuietDuringTheFirstSeconds) {
  std::ostringstream log;
  monovbi::ProgressLine progress(log, 2.0, /*terminal=*/true, /*quiet_seconds=*/3600.0);
  progress.update(1.0);
  progress.finish();
  EXPECT_EQ(log.str(), "");
}

}  // namespace
