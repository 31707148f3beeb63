#pragma once
// Files for the tests: a fresh folder under the build tree, and a file read back as bytes.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace fleetform::testing {

/// <build>/test-output/<name>, emptied (even if a test left it read-only) and created.
inline std::filesystem::path fresh_dir(const std::filesystem::path& name) {
  const std::filesystem::path dir =
      std::filesystem::path(FLEETFORM_BINARY_DIR) / "test-output" / name;
  std::error_code ignored;
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all,
                               std::filesystem::perm_options::add, ignored);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The whole file as bytes ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace fleetform::testing
