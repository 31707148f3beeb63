#pragma once
// How the CLI classifies a failure: a write failure (exit status 4) or another error.
#include <exception>

namespace fleetform::cli {

/// A failure to write output (exit status 4): our own io::WriteError, a file-system error of a
/// library (e.g. creating plots/), or a figure its library left incomplete (plot::IncompleteFile).
bool is_write_failure(const std::exception& e);

}  // namespace fleetform::cli
