#pragma once
// The observer that writes a run folder (docs/outputs.md): scenario.yaml and fleet.csv at the
// start, robots.csv, nn.csv, formation.csv and slam.csv rows at every log tick, landmarks.csv and
// metrics.json at the end. Attach it to any Simulation to get the files `fleetform run` writes.
#include <filesystem>
#include <memory>

#include "fleetform/sim/simulation.hpp"

namespace fleetform::sim {

class RunFolderWriter final : public Observer {
 public:
  /// `dir` is created if missing. Files of an earlier fleetform run there that this run does not
  /// write are removed at the start; other files are left alone.
  explicit RunFolderWriter(std::filesystem::path dir);
  ~RunFolderWriter() override;

  void on_start(const Simulation& sim) override;
  void on_log(const Simulation& sim) override;
  void on_finish(const Simulation& sim, Status status) override;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Files;
  std::filesystem::path dir_;
  std::unique_ptr<Files> files_;
};

}  // namespace fleetform::sim
