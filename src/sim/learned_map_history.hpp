#pragma once
// learned_map_history.csv (docs/outputs.md): snapshots of the navigating leader's learned grid as
// it grows, for the replay. Part of RunFolderWriter; it reads Simulation::navigation_grid() only.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "fleetform/io/csv_writer.hpp"
#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

class LearnedMapHistory {
 public:
  /// Opens the file in `dir` when the scenario's leader learns its map (leader.navigation with
  /// map: unknown) and output.map_every (1 s when not given) is > 0; otherwise active() is false
  /// and nothing is written. Sizes its buffers once here. @throws io::WriteError when the file
  /// cannot be created.
  LearnedMapHistory(const std::filesystem::path& dir, const Simulation& sim);
  bool active() const { return csv_ != nullptr; }

  /// At a log tick: the grid's runs of unknown and occupied cells when this tick is the first of
  /// a new map_every_s period and a cell's state changed since the last snapshot (the first
  /// snapshot is always written). @throws io::WriteError
  void on_log(const Simulation& sim);
  /// @throws io::WriteError
  void close();

 private:
  std::unique_ptr<io::CsvWriter> csv_;
  double every_s_ = 0.0;
  long long period_ = -1;             // the last map_every_s period that was looked at
  std::vector<std::int8_t> written_;  // per cell the state of the last snapshot (kNone: none yet)
};

}  // namespace fleetform::sim
