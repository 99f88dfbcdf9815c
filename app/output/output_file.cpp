#include "app/output/output_file.hpp"

#include <cerrno>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

namespace monovbi {

namespace {

/// The system's reason for the last failed call ("No space left on device"), or a plain
/// "write failed" when the stream left none.
std::string last_reason() {
  const int code = errno;
  return code != 0 ? std::error_code(code, std::generic_category()).message() : "write failed";
}

}  // namespace

void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path partial = path.string() + ".partial";
  const auto fail = [&](const std::string& reason) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    return OutputError(fmt::format("cannot write {}: {}", path.string(), reason));
  };
  errno = 0;
  {
    std::ofstream out(partial);
    if (!out) throw fail(last_reason());
    write(out);
    // A full disk shows at the latest when the buffer goes out: flush and close both checked.
    if (!out.flush()) throw fail(last_reason());
    out.close();
    if (out.fail()) throw fail(last_reason());
  }
  std::error_code renamed;
  std::filesystem::rename(partial, path, renamed);
  if (renamed) throw fail(renamed.message());
}

void make_output_directory(const std::filesystem::path& dir) {
  std::error_code made;
  std::filesystem::create_directories(dir, made);
  if (made) throw OutputError(fmt::format("cannot make the output folder {}: {}", dir.string(), made.message()));
}

void remove_output_file(const std::filesystem::path& path) {
  std::error_code removed;
  std::filesystem::remove(path, removed);
  if (removed) throw OutputError(fmt::format("cannot remove {}: {}", path.string(), removed.message()));
}

}  // namespace monovbi
