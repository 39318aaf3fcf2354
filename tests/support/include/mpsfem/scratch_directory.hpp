// A test's own folder for the files it writes, removed with everything in it when the test is done.
#pragma once

#include <stdlib.h>  // mkdtemp (POSIX)

#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>

namespace mpsfem {

// Unique per object, not per process or per test name: ctest runs the tests of one executable side by side, each in
// its own process, and a name reused by a later run would find the earlier run's files. mkdtemp creates the folder
// atomically under the system temp folder (TMPDIR where set).
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mpsfem-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::system_error(errno, std::generic_category(), pattern);
    path_ = pattern;
  }

  ~ScratchDirectory() {
    std::error_code ignored;  // a destructor must not throw; what it could not remove stays visible in the temp folder
    std::filesystem::remove_all(path_, ignored);
  }

  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace mpsfem
