#pragma once
// The observer that writes a run folder (docs/outputs.md): scenario.yaml and fleet.csv at the
// start, robots.csv, nn.csv, formation.csv and slam.csv rows at every log tick, messages.csv rows
// at every control tick that sent one (non-ideal radio only), learned_map_history.csv snapshots
// of a navigating leader's learned grid (every output.map_every_s, when it changed),
// landmarks.csv, events.csv (faults and sensor outages, only when there are any) and metrics.json
// at the end. Attach it to any
// Simulation to get the files `fleetform run` writes.
//
// The files are written into a staging folder next to dir() (io::StagedFolder) and moved into
// dir() only when the run has ended (finished, diverged or stopped) and every file is complete:
// a run that is killed or fails to write leaves dir() as it was.
#include <filesystem>
#include <memory>
#include <vector>

#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

class RunFolderWriter final : public Observer {
 public:
  /// When the finished files are moved into dir().
  enum class Commit {
    on_finish,  // at the end of on_finish
    by_caller,  // when the caller calls commit() (e.g. after drawing figures into staging_dir())
  };

  /// Nothing is written before on_start. `dir` is created if missing; of its files only those of
  /// run_folder_files() are replaced or, when this run does not write them, removed.
  explicit RunFolderWriter(std::filesystem::path dir, Commit commit = Commit::on_finish);
  /// Removes the staging folder if the files were not committed.
  ~RunFolderWriter() override;

  /// @throws io::WriteError when the staging folder or a file cannot be written.
  void on_start(const Simulation& sim) override;
  /// @throws io::WriteError
  void on_log(const Simulation& sim) override;
  /// Reads the tick's fault and message events. @throws io::WriteError
  void on_tick(const Simulation& sim) override;
  /// Completes, flushes (fsync) and closes every file. @throws io::WriteError
  void on_finish(const Simulation& sim, Status status) override;

  /// Moves the files into dir() (see io::StagedFolder::commit; metrics.json is moved last).
  /// @pre on_finish has run. @throws std::logic_error otherwise, io::WriteError on failure.
  void commit();
  bool committed() const;

  const std::filesystem::path& dir() const { return dir_; }
  /// The folder the files are written into until commit(); empty before on_start.
  std::filesystem::path staging_dir() const;

 private:
  struct Files;
  /// Takes the events of the current tick (once per tick, whichever callback comes first).
  void read_events(const Simulation& sim);
  /// events.csv, when the run had faults or the scenario has sensor outages.
  void write_events(const Simulation& sim);
  std::filesystem::path dir_;
  Commit commit_;
  std::unique_ptr<Files> files_;
};

/// Every file of a run folder that fleetform writes, relative to the folder: the data files of
/// RunFolderWriter, replay.html and plots/<figure>.png|svg. A new run replaces these and only
/// these.
const std::vector<std::filesystem::path>& run_folder_files();
/// The part of run_folder_files() that fleetform::plot draws: replay.html and the figures.
const std::vector<std::filesystem::path>& figure_files();

}  // namespace fleetform::sim
