#pragma once
// Where the monovbi command finds the files it reads besides its input: the scenarios of
// `monovbi validate`'s analytical cases and the plotting scripts (docs/install.md). They are
// found from the executable's own place, so that an installed tree can be moved as a whole; no
// path is compiled in.

#include <filesystem>
#include <string_view>

namespace monovbi {

/// The file beside a build tree's executable that names its data directory (the source tree).
inline constexpr std::string_view kDataDirectoryMarker = "monovbi-data-dir";

/// The running executable (/proc/self/exe), symbolic links resolved.
std::filesystem::path executable_path();

/// The data directory of the executable `executable`: the directory named on the first line
/// of kDataDirectoryMarker beside it when that file exists (a build tree), else the installed
/// layout's share/monovbi, reached from the executable's directory by `from_bindir`. Either must
/// hold scenarios/ and scripts/; otherwise throws std::runtime_error naming the places looked at.
std::filesystem::path data_directory(const std::filesystem::path& executable, const std::filesystem::path& from_bindir);

/// data_directory() of the running executable with the relative path this build installs under.
std::filesystem::path data_directory();

}  // namespace monovbi
