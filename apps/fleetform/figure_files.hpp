#pragma once
// Checking the figures a plotting library wrote: its writers do not report every failed write
// (e.g. on a full disk), so `fleetform run`, `plot` and `sweep` check each file they drew and
// flush it to the disk, and classify failures as write failures (exit status 4).
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace fleetform::cli {

/// A figure file that its writer left incomplete.
struct IncompleteFile : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A failure to write output (exit status 4): our own io::WriteError, a file-system error of a
/// library (e.g. creating plots/), or an incomplete figure.
bool is_write_failure(const std::exception& e);

/// True when `path` ends as a complete file of its kind does: a PNG with its IEND chunk, an SVG
/// or HTML page with its closing tag; any other file when it is not empty.
bool looks_complete(const std::filesystem::path& path);

/// Checks each file (looks_complete) and flushes it to the disk (fsync).
/// @throws IncompleteFile naming the first incomplete file, io::WriteError.
void check_figures(const std::vector<std::filesystem::path>& files);

}  // namespace fleetform::cli
