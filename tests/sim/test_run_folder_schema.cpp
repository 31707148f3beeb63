// The run-folder schema (fleetform/io/run_folder_schema.hpp) against what RunFolderWriter writes:
// a run that writes every CSV file (SLAM with an outage, a fault, a lossy radio, a lidar) must give
// each file the schema's header, rows of the schema's width, and only the schema's words.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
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

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// A short run of the SLAM scenario with a sensor outage, a follower that stops and a lossy
/// radio and a lidar on the leader: it writes every CSV file of the schema.
std::filesystem::path run_everything() {
  fs::ScenarioDocument doc = fs::ScenarioDocument::load("slam-outage");
  doc.set("duration", "2.0");
  doc.set("leader.slam.sensor.outages", "[[0.5, 1.0]]");
  doc.set("faults", "[{robot: follower3, at: 1.0, kind: stop}]");
  // Three followers leave two after the fault: their polygon needs room for the leader's body.
  doc.set("formation.spacing", "2.6");
  doc.set("communication", "{latency: 0.2, rate: 10.0, loss: 0.3, timeout: 1.0}");
  doc.set("leader.lidar", "{beams: 8, range: 5.0, rate: 10.0}");
  doc.set("output.scans_every", "2");
  // A navigating leader (map.yaml, map.pgm, learned_map_history.csv): the SLAM leader maps at
  // its estimate.
  doc.erase("leader.path");
  doc.set("leader.navigation", "{goals: [[7.0, 0.0]], map: unknown}");
  const auto dir = ft::fresh_dir("schema-every-file");
  fsim::Simulation sim(doc.resolve());
  fsim::RunFolderWriter writer(dir);
  sim.add_observer(writer);
  sim.run();
  return dir;
}

/// The spellings a text column may hold.
std::set<std::string> words_of(const schema::Column& c) {
  std::set<std::string> words;
  auto add = [&](const auto& list) {
    for (std::string_view w : list) words.emplace(w);
  };
  if (c.name == "role") add(schema::kRoles);
  if (c.name == "kind") add(schema::kEventKinds);
  if (c.name == "status") add(schema::kMessageStatuses);
  if (c.name == "state") add(schema::kMapCellStates);
  return words;
}

}  // namespace

TEST(RunFolderSchema, EveryWrittenFileHasTheSchemasHeaderAndRowWidth) {
  const auto dir = run_everything();
  for (const schema::CsvFile& file : schema::kCsvFiles) {
    SCOPED_TRACE(std::string(file.name));
    const auto path = dir / file.name;
    ASSERT_TRUE(std::filesystem::exists(path)) << "the run did not write it";
    std::istringstream in(ft::read_file(path));
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(line, file.header());
    std::size_t rows = 0;
    while (std::getline(in, line)) {
      const std::vector<std::string> fields = split(line);
      ASSERT_EQ(fields.size(), file.columns.size()) << "row " << rows + 2;
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const schema::Column& col = file.columns[c];
        if (col.type == schema::ColumnType::text) {
          const std::set<std::string> words = words_of(col);
          if (!words.empty()) {
            EXPECT_TRUE(words.count(fields[c])) << col.name << " " << fields[c];
          }
        } else if (col.type == schema::ColumnType::flag) {
          EXPECT_TRUE(fields[c] == "0" || fields[c] == "1") << col.name << " " << fields[c];
        } else if (col.type == schema::ColumnType::integer) {
          EXPECT_EQ(fields[c].find_first_not_of("-0123456789"), std::string::npos)
              << col.name << " " << fields[c];
        }
      }
      ++rows;
    }
    EXPECT_GT(rows, 0u);
  }
}

TEST(RunFolderSchema, TheFilesOfARunAreTheSchemasFiles) {
  const auto dir = run_everything();
  std::set<std::string> written;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    written.insert(e.path().filename().string());
  std::set<std::string> data(std::begin(schema::kDataFiles), std::end(schema::kDataFiles));
  EXPECT_EQ(written, data);
  // run_folder_files() is the schema's data files, replay.html and every figure in both formats.
  std::set<std::string> owned;
  for (const auto& p : fsim::run_folder_files()) owned.insert(p.string());
  EXPECT_EQ(owned.size(), std::size(schema::kDataFiles) + 1 +
                              std::size(schema::kFigures) * std::size(schema::kFigureExtensions));
  for (const std::string& f : data) EXPECT_TRUE(owned.count(f)) << f;
  EXPECT_TRUE(owned.count(std::string(schema::kReplayFile)));
  for (std::string_view fig : schema::kFigures)
    EXPECT_TRUE(owned.count("plots/" + std::string(fig) + ".svg")) << fig;
}

TEST(RunFolderSchema, ColumnLookupAndEnumSpellings) {
  EXPECT_EQ(schema::kRobots.index("t"), 0u);
  EXPECT_EQ(schema::kRobots.index("tau_l"), schema::kRobots.columns.size() - 1);
  EXPECT_THROW((void)schema::kRobots.index("no_such_column"), std::out_of_range);
  EXPECT_TRUE(schema::kSlam.has("nees"));
  EXPECT_FALSE(schema::kSlam.has("tau_r"));
  static_assert(schema::spelled_as<fsim::Role>(schema::kRoles));
  static_assert(schema::spelled_as<fs::FaultKind>(schema::kEventKinds));
  // A list that differs is told apart.
  constexpr std::string_view kWrong[] = {"robot", "leader", "virtual", "follower"};
  static_assert(!schema::spelled_as<fsim::Role>(kWrong));
  // Column names are unique in every file, and every file name ends in .csv.
  for (const schema::CsvFile& file : schema::kCsvFiles) {
    std::set<std::string_view> names;
    for (const schema::Column& c : file.columns) EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_TRUE(file.name.ends_with(".csv"));
  }
}
