#pragma once
// Figures drawn by several processes at once. PLplot keeps global state and is not thread-safe,
// so the figures of a folder cannot be drawn on threads; forked processes each draw a share of
// them (task i by process i mod jobs, the calling process one of them) into their own files.
#include <cstddef>
#include <functional>

namespace fleetform::plot {

/// Runs draw(i) for every i in [0, tasks), on `jobs` processes (the caller and jobs - 1 forked
/// children; one process when jobs <= 1 or fork fails). Returns once all are done. The same
/// files result for any job count when each task writes its own files.
/// @throws std::runtime_error with the message of the lowest task that threw (every task is still
///   attempted), or naming a child that died without reporting.
void draw_in_processes(std::size_t tasks, int jobs, const std::function<void(std::size_t)>& draw);

}  // namespace fleetform::plot
