#pragma once
// Running the `fleetform` program from the study tests: exit statuses, captured output, and
// study files written into a test folder.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fleetform::testing {

inline const std::filesystem::path kProgram =
    std::filesystem::path(FLEETFORM_BINARY_DIR) / "fleetform";

/// The exit status of a shell command, its output discarded (-1 when it did not exit).
inline int exit_status(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What a shell command prints on stdout.
inline std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buffer[4096];
    std::size_t n;
    while ((n = fread(buffer, 1, sizeof buffer, p)) > 0) out.append(buffer, n);
    pclose(p);
  }
  return out;
}

inline std::filesystem::path write_study(const std::filesystem::path& dir, const std::string& text,
                                         const std::string& name = "study.in.yaml") {
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace fleetform::testing
