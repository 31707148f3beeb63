// learned_map_history.csv: the navigating leader's learned grid as it grows. Each snapshot must be
// the grid the Simulation had at its time (read back cell by cell), written only at the period's
// first log tick and only when the grid changed; no file without a learned map or with
// output.map_every 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fleetform/fleetform.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "sim_fixture.hpp"

namespace fs = fleetform::scenario;
namespace fsim = fleetform::sim;
namespace ft = fleetform::testing;
namespace schema = fleetform::io::run_folder;

namespace {

enum Cell : std::int8_t { kFree, kUnknown, kOccupied };

/// The cell states of a grid as the file classifies them (< 0 unknown, >= 100 occupied).
std::vector<std::int8_t> states(const fleetform::world::OccupancyGrid& g) {
  std::vector<std::int8_t> s(g.cells.size());
  for (std::size_t c = 0; c < s.size(); ++c)
    s[c] = g.cells[c] < 0 ? kUnknown : (g.cells[c] >= 100 ? kOccupied : kFree);
  return s;
}

/// The snapshots of the file, rebuilt as cell states of a width x height grid, by time.
std::map<double, std::vector<std::int8_t>> snapshots(const std::filesystem::path& file, int width,
                                                     int height) {
  std::map<double, std::vector<std::int8_t>> out;
  std::istringstream in(ft::read_file(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, schema::kLearnedMapHistory.header());
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string t, r, first, end, state;
    std::getline(row, t, ',');
    std::getline(row, r, ',');
    std::getline(row, first, ',');
    std::getline(row, end, ',');
    std::getline(row, state, ',');
    auto& cells = out[std::stod(t)];
    if (cells.empty()) cells.assign(static_cast<std::size_t>(width) * height, kFree);
    for (int c = std::stoi(first); c < std::stoi(end); ++c)
      cells[static_cast<std::size_t>(std::stoi(r)) * width + c] =
          state == "occupied" ? kOccupied : kUnknown;
  }
  return out;
}

fs::Scenario office(double duration_s, const char* map_every) {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("unknown-office");
  doc.set("duration", std::to_string(duration_s));
  doc.set("output.map_every", map_every);
  doc.set("output.plots", "false");
  doc.set("output.replay", "false");
  return doc.resolve();
}

}  // namespace

TEST(LearnedMapHistory, EachSnapshotIsTheGridTheSimulationHadAtItsTime) {
  const auto dir = ft::fresh_dir("learned-map-history");
  fsim::Simulation sim(office(2.6, "1.0"));
  fsim::RunFolderWriter writer(dir);
  sim.add_observer(writer);
  std::map<double, std::vector<std::int8_t>> seen;  // the grid at 1 and 2 s
  for (const double t : {1.0, 2.0}) {
    sim.advance_to(t);
    ASSERT_NE(sim.navigation_grid(), nullptr);
    seen[t] = states(*sim.navigation_grid());
  }
  sim.run();
  const fleetform::world::OccupancyGrid& end = *sim.navigation_grid();
  const auto file = dir / schema::kLearnedMapHistory.name;
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto snaps = snapshots(file, end.width, end.height);
  // One snapshot per second (0, 1, 2): the grid grows every second while the leader drives.
  ASSERT_EQ(snaps.size(), 3u);
  EXPECT_EQ(snaps.begin()->first, 0.0);
  for (const auto& [t, cells] : seen) {
    SCOPED_TRACE(t);
    ASSERT_TRUE(snaps.count(t));
    const std::vector<std::int8_t>& got = snaps.at(t);
    std::size_t differ = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) differ += got[c] != cells[c];
    EXPECT_EQ(differ, 0u);
  }
  // It grew: fewer unknown cells and more occupied ones at 2 s than at 0 s.
  auto count = [](const std::vector<std::int8_t>& v, Cell s) {
    return std::count(v.begin(), v.end(), static_cast<std::int8_t>(s));
  };
  EXPECT_LT(count(snaps.at(2.0), kUnknown), count(snaps.at(0.0), kUnknown));
  EXPECT_GT(count(snaps.at(2.0), kOccupied), count(snaps.at(0.0), kOccupied));
}

TEST(LearnedMapHistory, OnlyWhenTheGridChanged) {
  // A snapshot due at every log tick (0.05 s), but the grid changes only with a scan (10 Hz):
  // snapshots at scan times only, 0, 0.1, ..., 1.0 at most.
  const auto dir = ft::fresh_dir("learned-map-history-changes");
  ft::run_quiet(office(1.0, "0.05"), dir);
  std::istringstream in(ft::read_file(dir / schema::kLearnedMapHistory.name));
  std::string line;
  std::vector<double> times;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (times.empty() || times.back() != t) times.push_back(t);
  }
  ASSERT_GE(times.size(), 5u);
  EXPECT_LE(times.size(), 11u);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(times[k] * 10.0, std::round(times[k] * 10.0), 1e-6) << times[k];
    if (k > 0) {
      EXPECT_GT(times[k], times[k - 1]);
    }
  }
}

TEST(LearnedMapHistory, NoFileWithoutALearnedMapOrWithMapEveryZero) {
  const auto name = std::string(schema::kLearnedMapHistory.name);
  {
    const auto dir = ft::fresh_dir("learned-map-history-off");
    ft::run_quiet(office(0.3, "0"), dir);
    EXPECT_TRUE(std::filesystem::exists(dir / schema::kMapYamlFile));
    EXPECT_FALSE(std::filesystem::exists(dir / name));
  }
  {
    const auto dir = ft::fresh_dir("learned-map-history-known");
    fs::ScenarioDocument doc = fs::ScenarioDocument::load("unknown-office");
    doc.set("duration", "0.3");
    doc.set("leader.navigation.map", "known");
    ft::run_quiet(doc.resolve(), dir);
    EXPECT_TRUE(std::filesystem::exists(dir / schema::kMapYamlFile));
    EXPECT_FALSE(std::filesystem::exists(dir / name));
  }
  {
    const auto dir = ft::fresh_dir("learned-map-history-none");
    fs::ScenarioDocument doc = fs::ScenarioDocument::load("paper-fig4a");
    doc.set("duration", "0.3");
    ft::run_quiet(doc.resolve(), dir);
    EXPECT_FALSE(std::filesystem::exists(dir / name));
  }
}
