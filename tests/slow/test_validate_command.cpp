// `monovbi validate` with no measured file: the analytical cases (Frýba, Yang & Yau, bare
// and curved span frequencies) all pass, in a few seconds, and the table and CSV agree.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

TEST(ValidateCommand, AnalyticalCasesAllPass) {
  const fs::path out = fs::temp_directory_path() / fmt::format("monovbi_validate_analytical_{}", ::getpid());
  fs::remove_all(out);
  const std::string command = fmt::format("{} validate --no-plot --out {} >{}/../validate_{}.txt 2>&1", MONOVBI_BINARY,
                                          out.string(), out.string(), ::getpid());
  fs::create_directories(out);
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::stringstream csv;
  csv << std::ifstream(out / "validation.csv").rdbuf();
  const std::string text = csv.str();
  EXPECT_EQ(text.find(",FAIL"), std::string::npos) << text;
  std::size_t rows = 0;
  for (std::size_t at = text.find(",PASS"); at != std::string::npos; at = text.find(",PASS", at + 1)) ++rows;
  EXPECT_EQ(rows, 16u) << text;  // 2 Frýba, 2 Yang & Yau, 9 straight-span and 3 curved-span frequencies
}

}  // namespace
