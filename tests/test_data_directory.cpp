// Where the command finds its data files (app/scenario/data_directory.hpp, docs/install.md): the
// directory a build tree's marker file names, else the installed share/monovbi reached from
// the executable's directory; neither holding scenarios/ and scripts/ is an error naming both.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "app/scenario/data_directory.hpp"

namespace monovbi {
namespace {

namespace fs = std::filesystem;

class DataDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(root_);
    fs::create_directories(root_ / "bin");
  }
  void TearDown() override { fs::remove_all(root_); }

  static void make_data(const fs::path& dir) {
    fs::create_directories(dir / "scenarios");
    fs::create_directories(dir / "scripts");
  }

  const fs::path root_ = fs::temp_directory_path() / ("monovbi_data_dir_" + std::to_string(::getpid()));
  const fs::path executable_ = root_ / "bin" / "monovbi";
};

TEST_F(DataDirectory, InstalledLayoutFromTheExecutablesDirectory) {
  make_data(root_ / "share" / "monovbi");
  EXPECT_EQ(data_directory(executable_, "../share/monovbi"), root_ / "share" / "monovbi");
}

TEST_F(DataDirectory, MarkerBesideTheExecutableComesFirst) {
  make_data(root_ / "share" / "monovbi");
  make_data(root_ / "source");
  std::ofstream(root_ / "bin" / kDataDirectoryMarker) << (root_ / "source").string() << "\n";
  EXPECT_EQ(data_directory(executable_, "../share/monovbi"), root_ / "source");
  std::ofstream(root_ / "bin" / kDataDirectoryMarker) << "../source\n";  // relative to bin/
  EXPECT_EQ(data_directory(executable_, "../share/monovbi"), root_ / "source");
}

TEST_F(DataDirectory, NoDataNamesWhereItLooked) {
  fs::create_directories(root_ / "share" / "monovbi" / "scenarios");  // no scripts/
  try {
    (void)data_directory(executable_, "../share/monovbi");
    FAIL() << "no data directory should be found";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((root_ / "bin" / kDataDirectoryMarker).string()), std::string::npos) << what;
    EXPECT_NE(what.find((root_ / "share" / "monovbi").string()), std::string::npos) << what;
  }
}

TEST_F(DataDirectory, MarkerNamingNoDataIsAnError) {
  make_data(root_ / "share" / "monovbi");
  std::ofstream(root_ / "bin" / kDataDirectoryMarker) << (root_ / "gone").string() << "\n";
  EXPECT_THROW((void)data_directory(executable_, "../share/monovbi"), std::runtime_error);
}

}  // namespace
}  // namespace monovbi
