// `monovbi validate` with no measured file: the analytical cases (Frýba, Yang & Yau, bare
// and curved span frequencies) all pass, in a few seconds, and the table and CSV agree.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"

namespace {

namespace fs = std::filesystem;

TEST(ValidateCommand, AnalyticalCasesAllPass) {
  const fs::path out = monovbi::testing::fresh_dir("validate_analytical", "out");
  const auto o = monovbi::testing::run_cli("validate --no-plot --out " + out.string(), out.parent_path());
  ASSERT_NE(o.exit_code, -1) << "did not exit";
  EXPECT_EQ(o.exit_code, 0) << o.err;
  const std::string text = monovbi::testing::read_text(out / "validation.csv");
  EXPECT_EQ(text.find(",FAIL"), std::string::npos) << text;
  std::size_t rows = 0;
  for (std::size_t at = text.find(",PASS"); at != std::string::npos; at = text.find(",PASS", at + 1)) ++rows;
  EXPECT_EQ(rows, 16u) << text;  // 2 Frýba, 2 Yang & Yau, 9 straight-span and 3 curved-span frequencies
}

}  // namespace
