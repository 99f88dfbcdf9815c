// The bad-input corpus (tests/bad_input/): every command of the table in
// docs/reliability.md is run through the CLI; each must exit with the code the table gives,
// print exactly the table's one-line message on stderr, nothing on stdout, and write no
// output folder.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"

namespace {

namespace fs = std::filesystem;

struct Row {
  std::string command;  ///< after "monovbi "
  int exit_code;
  std::string message;  ///< stderr, without "error: " and the newline
};

/// The cells of a Markdown table row, backticks and escaped pipes undone.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|', ++i;
    } else if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cell = b == std::string::npos ? "" : cell.substr(b, e - b + 1);
      if (cell.size() >= 2 && cell.front() == '`' && cell.back() == '`') cell = cell.substr(1, cell.size() - 2);
      out.push_back(cell);
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

std::vector<Row> corpus_table() {
  std::ifstream in(std::string(MONOVBI_SOURCE_DIR) + "/docs/reliability.md");
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("| `monovbi ")) continue;
    const auto c = cells(line);
    if (c.size() != 3) ADD_FAILURE() << "a row of 3 cells expected: " << line;
    if (c.size() != 3) continue;
    rows.push_back({c[0].substr(std::string("monovbi ").size()), std::stoi(c[1]), c[2]});
  }
  return rows;
}

TEST(BadInput, CorpusIsLargeEnough) {
  const auto rows = corpus_table();
  int toml = 0, csv = 0;
  for (const Row& r : rows) (r.command.find(".csv") != std::string::npos ? csv : toml) += 1;
  EXPECT_GE(toml, 20);
  EXPECT_GE(csv, 10);
  // Every file of tests/bad_input/ but the valid ones the others refer to is in the table.
  for (const auto& entry : fs::directory_iterator(fs::path(MONOVBI_SOURCE_DIR) / "tests/bad_input")) {
    const std::string name = entry.path().filename().string();
    if (name == "base.toml" || name == "peaks_ok.csv") continue;
    bool listed = false;
    for (const Row& r : rows) listed = listed || r.command.find("/" + name) != std::string::npos || r.command.find("=" + name) != std::string::npos;
    EXPECT_TRUE(listed) << name << " is not in docs/reliability.md";
  }
}

TEST(BadInput, EachFileGivesItsOneLineMessageAndWritesNothing) {
  const auto rows = corpus_table();
  ASSERT_FALSE(rows.empty());
  const fs::path scratch = monovbi::testing::fresh_dir("bad_input", "runs");
  for (const Row& row : rows) {
    const fs::path out = scratch / "out";
    // From the source folder: the table's paths are relative to it.
    const auto o = monovbi::testing::run_cli(row.command + " --out " + out.string(), scratch, MONOVBI_SOURCE_DIR);
    EXPECT_EQ(o.exit_code, row.exit_code) << row.command << "\n" << o.err;
    EXPECT_EQ(o.err, "error: " + row.message + "\n") << row.command;
    EXPECT_EQ(o.out, "") << row.command;
    EXPECT_FALSE(fs::exists(out)) << row.command << " wrote " << out;
    fs::remove_all(out);
  }
  fs::remove_all(scratch);
}

}  // namespace
