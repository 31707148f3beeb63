// replay.html: self-contained, bounded size, and it plays in headless Chromium without JS errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "fleetform/io/files.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/plot/plot.hpp"
#include "plot/png_decode.hpp"
#include "plot/synthetic_run.hpp"

namespace fs = std::filesystem;
using namespace fleetform::plot;

namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

fs::path temp_dir(const std::string& name) {
  return fs::temp_directory_path() / ("fleetform_replay_test_" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json embedded_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"ff-data\">";
  const std::size_t b = html.find(open);
  const std::size_t e = html.find("</script>", b);
  if (b == std::string::npos || e == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(b + open.size(), e - b - open.size()));
}

/// Runs headless Chromium on `url` with extra arguments; returns its stdout.
std::string chromium(const fs::path& work, const std::string& args, const std::string& url) {
  const fs::path profile = work / "chrome-profile";
  fs::remove_all(profile);
  fs::create_directories(profile);
  const fs::path out = work / "chrome.out", err = work / "chrome.err";
  const std::string cmd = std::string(kChromium) +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update"
                          " --disable-sync --user-data-dir=" +
                          profile.string() + " " + args + " '" + url + "' >" + out.string() +
                          " 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << slurp(err);
  return slurp(out);
}

}  // namespace

TEST(Replay, AFileThatCannotBeWrittenIsAWriteErrorWithTheSystemsReason) {
  const fs::path dir = temp_dir("efbig");
  fs::remove_all(dir);
  test::write_synthetic_run(dir, {});
  const RunData run = load_run(dir);
  // In a child with a 4 KB file size limit (no root needed): write() fails with EFBIG as it
  // would with ENOSPC on a full disk. The child's exit status says what write_replay threw.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_replay(run);
    } catch (const fleetform::io::WriteError& e) {
      const bool named = std::string(e.what()).find("replay.html") != std::string::npos &&
                         std::string(e.what()).find(std::strerror(EFBIG)) != std::string::npos;
      ::_exit(e.error_number() == EFBIG && named ? 10 : 11);
    } catch (...) {
      ::_exit(12);
    }
    ::_exit(13);
  }
  int raw = 0;
  ASSERT_EQ(::waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 10) << "11: another errno or message, 12: not an io::WriteError, "
                                     "13: nothing thrown";
}

TEST(Replay, IsSelfContainedWithTheRunAsJson) {
  const fs::path dir = temp_dir("content");
  const int n = test::write_synthetic_run(dir, {});
  write_replay(dir);
  const std::string html = slurp(dir / "replay.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("http://"), std::string::npos);  // nothing to fetch: works from file://
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  const nlohmann::json d = embedded_data(html);
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["robots"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(d["t"].size(), 201u);  // short run: every log tick kept
  EXPECT_EQ(d["landmarks_true"].size(), 6u);
  EXPECT_EQ(d["landmarks_est"].size(), 6u);  // 5 mapped true landmarks + 1 spurious
  EXPECT_EQ(d["obstacles"].size(), 2u);
  EXPECT_EQ(d["formation"].size(), 201u);
  EXPECT_EQ(d["slam"].size(), 201u);
  EXPECT_EQ(d["metrics"]["scenario"], "synthetic");
  // Poses are delta-encoded mm: the running sum reproduces robots.csv to 1 mm.
  const RunData run = load_run(dir);
  long long acc = 0;
  for (std::size_t k = 0; k < 201; ++k) {
    acc += d["pose"][2]["x"][k].get<long long>();
    EXPECT_NEAR(acc / 1000.0, run.robots.x[run.robots.at(k, 2)], 0.0006) << k;
  }
  // Look-ahead offsets measured from the data.
  EXPECT_NEAR(d["robots"][1]["d"].get<double>(), 0.8, 1e-3);
}

TEST(Replay, CarriesFaultsOutagesAndMessagesOnlyWhenTheRunHasThem) {
  const fs::path dir = temp_dir("events");
  test::write_synthetic_run(dir, {});
  write_replay(dir);
  const std::string plain = slurp(dir / "replay.html");
  EXPECT_EQ(plain.find("@@FF_EVENTS"), std::string::npos);  // every hook filled
  EXPECT_EQ(plain.find("EV."), std::string::npos);          // ... with nothing
  const nlohmann::json p = embedded_data(plain);
  EXPECT_FALSE(p.contains("faults"));
  EXPECT_FALSE(p.contains("messages"));

  test::write_synthetic_events(dir);
  write_replay(dir);
  const std::string html = slurp(dir / "replay.html");
  EXPECT_EQ(html.find("@@FF_EVENTS"), std::string::npos);
  EXPECT_NE(html.find("EV.regroup("), std::string::npos);
  EXPECT_NE(html.find("EV.drawMessages("), std::string::npos);
  const nlohmann::json d = embedded_data(html);
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["faults"],
            nlohmann::json::parse(R"([[4.0, "stop", 2, -1], [6.5, "remove", 3, -1]])"));
  EXPECT_EQ(d["outages"], nlohmann::json::parse("[[6.0, 8.0]]"));
  const nlohmann::json& m = d["messages"];
  ASSERT_EQ(m["sent"].size(), 101u);
  ASSERT_EQ(m["arrival"].size(), 101u);
  int lost = 0;
  for (std::size_t k = 0; k < 101; ++k) {
    if (m["arrival"][k].is_null()) {
      ++lost;
      EXPECT_EQ(k % 3, 2u) << k;
    } else {
      EXPECT_NEAR(m["arrival"][k].get<double>() - m["sent"][k].get<double>(), 0.2, 1e-9) << k;
    }
    EXPECT_EQ(m["leader"][k], 0);
    EXPECT_EQ(m["group"][k], 0);
  }
  EXPECT_EQ(lost, 33);
}

/// The "Run metrics" panel of a page: the HTML between its opening and closing tags.
std::string metrics_panel(const std::string& html) {
  const std::string open = "<div id=\"metrics\">";
  const std::size_t b = html.find(open);
  const std::size_t e = html.find("</div>", b);
  if (b == std::string::npos || e == std::string::npos) return "";
  return html.substr(b + open.size(), e - b - open.size());
}

TEST(Replay, MetricsPanelReadsLikeAReport) {
  const fs::path dir = temp_dir("panel");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  // metrics.json as a run with faults writes it, with the float noise of sums of steps.
  nlohmann::json m = nlohmann::json::parse(slurp(dir / "metrics.json"));
  m["faults"] = nlohmann::json::parse(
      R"([{"robot": "f2", "at": 4.0, "kind": "stop", "reformation_time_s": 10.050000000000004},
          {"robot": "f3", "at": 6.5, "kind": "remove", "reformation_time_s": null},
          {"robot": "leader0", "at": 7, "kind": "stop", "successor": "f1",
           "reformation_time_s": 2.5}])");
  m["formation"]["time_to_formation_s"] = 4.2500000000000009;
  m["tracking"]["rms_m"] = 0.010000000000000002;
  m["formation"]["spacing_m"] = 1234.56;  // whole metres, not 1.23e+03
  m["safety"] = {{"obstacle_collisions", 0}, {"min_obstacle_clearance_m", 0.30000000000000004}};
  test::write_file(dir / "metrics.json", m.dump());
  write_replay(dir);
  const std::string panel = metrics_panel(slurp(dir / "replay.html"));
  ASSERT_FALSE(panel.empty());
  // Faults as a table: robot (its name), kind, time, re-formation time.
  EXPECT_NE(panel.find("<table id=\"ff-faults\">\n<tr><th>robot</th><th>kind</th><th>time</th>"
                       "<th>re-formation</th></tr>\n"
                       "<tr><td>f2</td><td>stop</td><td>4.00 s</td><td>10.05 s</td></tr>\n"
                       "<tr><td>f3</td><td>remove</td><td>6.50 s</td><td>not re-formed</td></tr>\n"
                       "<tr><td>leader0</td><td>stop → f1</td><td>7.00 s</td><td>2.50 s</td></tr>\n"
                       "</table>"),
            std::string::npos)
      << panel;
  // Sections in report order, with units and rounding.
  const std::size_t formation = panel.find("<h2>formation</h2>"),
                    tracking = panel.find("<h2>tracking</h2>"),
                    safety = panel.find("<h2>safety</h2>"), slam = panel.find("<h2>slam</h2>"),
                    control = panel.find("<h2>control</h2>");
  ASSERT_NE(formation, std::string::npos) << panel;
  EXPECT_LT(formation, tracking);
  EXPECT_LT(tracking, safety);
  EXPECT_LT(safety, slam);
  EXPECT_LT(slam, control);
  EXPECT_NE(panel.find("<tr><td>time to formation</td><td>4.25 s</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>rms</td><td>0.01 m</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>spacing</td><td>1235 m</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>min obstacle clearance</td><td>0.3 m</td></tr>"),
            std::string::npos);
  EXPECT_NE(panel.find("<tr><td>collisions</td><td>0</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>saturation</td><td>0 %</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>torque rms</td><td>3 N m</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>enabled</td><td>yes</td></tr>"), std::string::npos);
  EXPECT_NE(panel.find("<tr><td>scenario</td><td>synthetic</td></tr>"), std::string::npos);
  // No float noise, no raw JSON, no dotted keys.
  EXPECT_EQ(panel.find("0000000000"), std::string::npos) << panel;
  EXPECT_EQ(panel.find("9999999"), std::string::npos) << panel;
  EXPECT_EQ(panel.find("{\""), std::string::npos) << panel;
  EXPECT_EQ(panel.find("formation.time"), std::string::npos) << panel;
}

TEST(Replay, MetricsPanelWithoutFaultsHasNoFaultTable) {
  const fs::path dir = temp_dir("panel-plain");
  test::write_synthetic_run(dir, {});
  write_replay(dir);
  const std::string panel = metrics_panel(slurp(dir / "replay.html"));
  EXPECT_EQ(panel.find("ff-faults"), std::string::npos);
  EXPECT_NE(panel.find("<h2>formation</h2>"), std::string::npos) << panel;
}

/// Every name `page` uses as `<alias>.<name>` for an alias of `C.<table>` (or as C.<table>.<name>),
/// by table; and the words it uses as KIND.<word> and ROLE.<word>.
std::map<std::string, std::set<std::string>> names_used(const std::string& page) {
  std::map<std::string, std::set<std::string>> used;
  std::map<std::string, std::string> alias;  // alias -> table
  const std::regex alias_re(R"(\b([A-Za-z_]\w*) = C\.(\w+)\b(?!\.))");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), alias_re);
       it != std::sregex_iterator(); ++it)
    alias[(*it)[1]] = (*it)[2];
  const std::regex direct_re(R"(\bC\.(\w+)\.(\w+))");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), direct_re);
       it != std::sregex_iterator(); ++it)
    used[(*it)[1]].insert((*it)[2]);
  for (const auto& [a, table] : alias) {
    const std::regex use_re("(^|[^\\w.])" + a + R"(\.(\w+))");
    for (auto it = std::sregex_iterator(page.begin(), page.end(), use_re);
         it != std::sregex_iterator(); ++it)
      used[table].insert((*it)[2]);
  }
  for (const char* words : {"KIND", "ROLE"}) {
    const std::regex word_re(std::string("\\b") + words + R"(\.(\w+))");
    for (auto it = std::sregex_iterator(page.begin(), page.end(), word_re);
         it != std::sregex_iterator(); ++it)
      used[words].insert((*it)[1]);
  }
  return used;
}

std::vector<std::string> schema_names(std::span<const std::string_view> names) {
  return {names.begin(), names.end()};
}

TEST(Replay, PageDataAndScriptAgreeWithTheRunFolderSchema) {
  namespace schema = fleetform::io::run_folder;
  const fs::path dir = temp_dir("schema");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  write_replay(dir);
  const std::string html = slurp(dir / "replay.html");
  const nlohmann::json d = embedded_data(html);
  ASSERT_TRUE(d.is_object());
  const nlohmann::json& columns = d["columns"];
  // The data's words and rows are the schema's.
  EXPECT_EQ(d["kinds"].get<std::vector<std::string>>(), schema_names(schema::kEventKinds));
  EXPECT_EQ(d["roles"].get<std::vector<std::string>>(), schema_names(schema::kRoles));
  std::vector<std::string> formation;
  for (std::size_t c = 1; c < schema::kFormation.columns.size(); ++c)
    formation.emplace_back(schema::kFormation.columns[c].name);
  EXPECT_EQ(columns["formation"].get<std::vector<std::string>>(), formation);
  const std::map<std::string, const schema::CsvFile*> source = {
      {"formation", &schema::kFormation},
      {"slam", &schema::kSlam},
      {"landmarks_est", &schema::kLandmarks},
      {"faults", &schema::kEvents},
      {"outages", &schema::kEvents}};
  for (const auto& [table, file] : source) {
    SCOPED_TRACE(table);
    ASSERT_TRUE(columns.contains(table));
    for (const auto& name : columns[table]) {
      const std::string n = name.get<std::string>();
      EXPECT_TRUE(file->has(n) || n.rfind("ellipse_", 0) == 0) << n;
    }
    ASSERT_TRUE(d.contains(table));
    for (const auto& row : d[table]) EXPECT_EQ(row.size(), columns[table].size());
  }
  // Every name the script looks up is in the data.
  const auto used = names_used(html);
  for (const char* table : {"formation", "slam", "landmarks_est", "faults", "outages"}) {
    ASSERT_TRUE(used.count(table)) << table << " is never read by name";
    const auto have = columns[table].get<std::vector<std::string>>();
    for (const std::string& n : used.at(table))
      EXPECT_NE(std::find(have.begin(), have.end(), n), have.end()) << table << "." << n;
  }
  for (const auto& [words, list] : {std::pair{"KIND", d["kinds"]}, std::pair{"ROLE", d["roles"]}}) {
    ASSERT_TRUE(used.count(words));
    const auto have = list.get<std::vector<std::string>>();
    for (const std::string& w : used.at(words))
      EXPECT_NE(std::find(have.begin(), have.end(), w), have.end()) << words << "." << w;
  }
  // The script holds no quoted event kind or role of its own.
  const std::size_t script = html.find("<script>\n");
  ASSERT_NE(script, std::string::npos);
  for (std::string_view w : schema::kEventKinds)
    EXPECT_EQ(html.find("'" + std::string(w) + "'", script), std::string::npos) << w;
  for (std::string_view w : schema::kRoles)
    EXPECT_EQ(html.find("'" + std::string(w) + "'", script), std::string::npos) << w;
}

TEST(Replay, LongRunsAreDecimatedToAtMost600Frames) {
  const fs::path dir = temp_dir("long");
  test::SyntheticRun c;
  c.ticks = 1500;
  c.nn = c.slam = false;
  test::write_synthetic_run(dir, c);
  write_replay(dir);
  const nlohmann::json d = embedded_data(slurp(dir / "replay.html"));
  ASSERT_TRUE(d.is_object());
  EXPECT_LE(d["t"].size(), 600u);
  EXPECT_GE(d["t"].size(), 500u);
  EXPECT_DOUBLE_EQ(d["t"].back().get<double>(), 1499 * 0.05);  // the last tick is kept
}

TEST(Replay, PlaysInHeadlessChromiumWithoutErrors) {
  ASSERT_TRUE(fs::exists(kChromium))
      << kChromium << " is missing: install Debian's chromium (scripts/setup)";
  const fs::path dir = temp_dir("chromium");
  test::write_synthetic_run(dir, {});
  write_replay(dir);
  const std::string dom =
      chromium(dir, "--virtual-time-budget=15000 --window-size=1280,800 --dump-dom",
               "file://" + (dir / "replay.html").string() + "#selftest");
  EXPECT_NE(dom.find("<title>fleetform-selftest:done</title>"), std::string::npos)
      << dom.substr(0, 2000);
  const std::string open = "<pre id=\"ff-selftest\">";
  const std::size_t b = dom.find(open);
  ASSERT_NE(b, std::string::npos) << dom.substr(0, 2000);
  const std::size_t e = dom.find("</pre>", b);
  const nlohmann::json r = nlohmann::json::parse(dom.substr(b + open.size(), e - b - open.size()));
  EXPECT_TRUE(r["errors"].empty()) << r.dump();
  EXPECT_TRUE(r["ready"].get<bool>());
  EXPECT_EQ(r["frames"], 201);
  EXPECT_EQ(r["startFrame"], 0);
  EXPECT_EQ(r["frame"], 200) << "playback did not reach the end: " << r.dump();
  EXPECT_GT(r["draws"].get<int>(), 5) << r.dump();
  // The four bodies are drawn as opaque discs: most of their area has the exact robot colour.
  const double px = r["robotPixels"].get<double>(), expect = r["expectedRobotPixels"].get<double>();
  EXPECT_GT(expect, 100.0);
  EXPECT_GT(px, 0.5 * expect) << r.dump();
  EXPECT_LT(px, 3.0 * expect) << r.dump();
}

TEST(Replay, ShowsFailedRobotsAndMessagesInHeadlessChromium) {
  ASSERT_TRUE(fs::exists(kChromium))
      << kChromium << " is missing: install Debian's chromium (scripts/setup)";
  const fs::path dir = temp_dir("chromium-events");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  write_replay(dir);
  const std::string url = "file://" + (dir / "replay.html").string();
  // Frame 199 (t = 9.95 s): follower 2 stopped, follower 3 removed; in flight only the message
  // sent at 9.9 s (arrives 10.1 s; the one of 9.8 s was lost, that of 9.7 s arrived at 9.9 s);
  // lost so far: k = 2, 5, ..., 98: 33.
  const std::string dom = chromium(
      dir, "--virtual-time-budget=5000 --window-size=1280,800 --dump-dom", url + "#frame=199");
  auto row = [&](const std::string& key) {
    const std::string open = "<td>" + key + "</td><td>";
    const std::size_t b = dom.find(open);
    if (b == std::string::npos) return std::string("(no row)");
    const std::size_t e = dom.find("</td>", b + open.size());
    return dom.substr(b + open.size(), e - b - open.size());
  };
  EXPECT_EQ(row("stopped"), "f2");
  EXPECT_EQ(row("removed"), "f3");
  EXPECT_EQ(row("landmark sensor"), "on");
  EXPECT_EQ(row("messages in flight"), "1");
  EXPECT_EQ(row("messages lost so far"), "33");
  EXPECT_NE(dom.find("<div id=\"ff-errors\"></div>"), std::string::npos) << "JS errors";
  const std::string during =
      chromium(dir, "--virtual-time-budget=5000 --window-size=1280,800 --dump-dom",
               url + "#frame=140");  // t = 7 s, inside the outage
  EXPECT_NE(during.find("<td>landmark sensor</td><td>outage</td>"), std::string::npos);

  // The picture at the end: the stopped robot is grey (body and trail), the removed one gone.
  const fs::path shot = dir / "shot.png";
  chromium(dir, "--virtual-time-budget=5000 --window-size=1280,800 --screenshot=" + shot.string(),
           url + "#frame=last");
  std::string why;
  const auto img = test::decode_png(shot, why);
  ASSERT_TRUE(img.ok) << why;
  EXPECT_GT(img.count(31, 119, 180, 3), 300);   // the leader
  EXPECT_GT(img.count(255, 127, 14, 3), 300);   // follower 1
  EXPECT_LT(img.count(44, 160, 44, 3), 20);     // follower 2: stopped, greyed
  EXPECT_LT(img.count(214, 39, 40, 3), 20);     // follower 3: removed
  EXPECT_GT(img.count(180, 180, 180, 2), 300);  // the grey body of follower 2
}

TEST(Replay, ScreenshotShowsTheRobots) {
  ASSERT_TRUE(fs::exists(kChromium))
      << kChromium << " is missing: install Debian's chromium (scripts/setup)";
  const fs::path dir = temp_dir("screenshot");
  test::write_synthetic_run(dir, {});
  write_replay(dir);
  const fs::path shot = dir / "shot.png";
  chromium(dir, "--virtual-time-budget=5000 --window-size=1280,800 --screenshot=" + shot.string(),
           "file://" + (dir / "replay.html").string() + "#frame=last");
  std::string why;
  const auto img = test::decode_png(shot, why);
  ASSERT_TRUE(img.ok) << why;
  EXPECT_EQ(img.width, 1280);
  // Leader (31, 119, 180) and the three followers' colours fill their bodies.
  for (const auto& c : std::vector<std::array<int, 3>>{
           {31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}})
    EXPECT_GT(img.count(c[0], c[1], c[2], 3), 300) << c[0] << "," << c[1] << "," << c[2];
}

namespace {

/// The synthetic run with a 4 x 2 cell occupancy map (cells (1, 0), (2, 0) and (3, 1) occupied,
/// origin (1, 2) with a quarter-turn yaw) and two scans of robot 0 with 3 beams in scans.csv.
fs::path run_with_map_and_scans(const std::string& name) {
  const fs::path dir = temp_dir(name);
  test::write_synthetic_run(dir, {});
  // P5 rows from the top: the top row is map row 1.
  const unsigned char top[4] = {254, 254, 254, 0}, bottom[4] = {254, 0, 0, 254};
  std::ofstream pgm(dir / "tiny.pgm", std::ios::binary);
  pgm << "P5\n4 2\n255\n";
  pgm.write(reinterpret_cast<const char*>(top), 4);
  pgm.write(reinterpret_cast<const char*>(bottom), 4);
  pgm.close();
  std::ofstream(dir / "tiny.yaml") << "image: tiny.pgm\nresolution: 0.5\norigin: [1.0, 2.0, "
                                      "1.5707963267948966]\nnegate: 0\noccupied_thresh: 0.65\n"
                                      "free_thresh: 0.196\nmode: trinary\n";
  std::ofstream(dir / "scenario.yaml", std::ios::app)
      << "  map: " << (dir / "tiny.yaml").string() << "\n";
  std::ofstream scans(dir / "scans.csv");
  scans << "t_s,robot,beam,angle_rad,range_m\n";
  for (const double t : {0.5, 1.5}) {
    for (int b = 0; b < 3; ++b)
      scans << t << ",0," << b << "," << (b - 1) * 0.5 << "," << t + b << "\n";
  }
  return dir;
}

}  // namespace

TEST(Replay, CarriesTheMapsOccupiedCellsAndTheScansOfEachRobot) {
  const fs::path dir = run_with_map_and_scans("world-layers");
  write_replay(dir);
  const nlohmann::json d = embedded_data(slurp(dir / "replay.html"));
  ASSERT_TRUE(d.contains("map"));
  EXPECT_NEAR(d["map"]["origin"][2].get<double>(), fleetform::kPi / 2, 1e-12);
  EXPECT_EQ(d["map"]["res"].get<double>(), 0.5);
  // Runs [row, first col, end col): the bottom row's two cells as one run, then the top row's.
  EXPECT_EQ(d["map"]["runs"], nlohmann::json::parse("[[0, 1, 3], [1, 3, 4]]"));
  ASSERT_TRUE(d.contains("scans"));
  const nlohmann::json& s = d["scans"]["0"];
  EXPECT_EQ(s["a"], nlohmann::json::parse("[-0.5, 0.0, 0.5]"));
  EXPECT_EQ(s["t"], nlohmann::json::parse("[0.5, 1.5]"));
  EXPECT_EQ(s["r"], nlohmann::json::parse("[[0.5, 1.5, 2.5], [1.5, 2.5, 3.5]]"));
  // The page draws them (map cells, the selected robot's beams) without a script error.
  ASSERT_TRUE(fs::exists(kChromium));
  const std::string dom =
      chromium(dir, "--virtual-time-budget=15000 --window-size=1280,800 --dump-dom",
               "file://" + (dir / "replay.html").string() + "#selftest");
  const std::string open = "<pre id=\"ff-selftest\">";
  const std::size_t b = dom.find(open);
  ASSERT_NE(b, std::string::npos) << dom.substr(0, 2000);
  const nlohmann::json r =
      nlohmann::json::parse(dom.substr(b + open.size(), dom.find("</pre>", b) - b - open.size()));
  EXPECT_TRUE(r["errors"].empty()) << r.dump();
  EXPECT_TRUE(r["ready"].get<bool>());
  EXPECT_NE(dom.find("<option value=\"0\">"), std::string::npos) << "no beams menu entry";
  // A run without them carries neither.
  const fs::path plain = temp_dir("world-layers-none");
  test::write_synthetic_run(plain, {});
  write_replay(plain);
  const nlohmann::json p = embedded_data(slurp(plain / "replay.html"));
  EXPECT_FALSE(p.contains("map"));
  EXPECT_FALSE(p.contains("scans"));
}

TEST(Replay, AScanOfARobotThatIsNotInTheFleetIsRefusedWithItsLine) {
  const fs::path dir = run_with_map_and_scans("bad-scan");
  std::ofstream(dir / "scans.csv", std::ios::app) << "2.5,99,0,0.0,1.0\n";
  try {
    (void)load_run(dir);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("scans.csv:8"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot 99"), std::string::npos) << e.what();
  }
}

namespace {

/// The synthetic run of a navigating leader whose 20 x 10 cell learned map (0.5 m cells, origin
/// (-1, -2)) grows: at t = 0 every cell is unknown; at t = 5 s the left half is known (free, its
/// bottom row occupied); at the end (map.yaml) every cell is known, the bottom row occupied.
fs::path run_with_growing_map(const std::string& name) {
  const fs::path dir = temp_dir(name);
  test::write_synthetic_run(dir, {});
  std::ofstream pgm(dir / "map.pgm", std::ios::binary);
  pgm << "P5\n20 10\n255\n";
  for (int image_row = 0; image_row < 10; ++image_row) {  // image row 9 is grid row 0
    for (int c = 0; c < 20; ++c) pgm.put(static_cast<char>(image_row == 9 ? 0 : 254));
  }
  pgm.close();
  std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                                     "mode: trinary\n";
  std::ofstream h(dir / "learned_map_history.csv");
  h << "t_s,row,first_col,end_col,state\n";
  for (int row = 0; row < 10; ++row) h << "0," << row << ",0,20,unknown\n";
  h << "5,0,0,10,occupied\n5,0,10,20,unknown\n";
  for (int row = 1; row < 10; ++row) h << "5," << row << ",10,20,unknown\n";
  return dir;
}

}  // namespace

TEST(Replay, CarriesTheLearnedMapsSnapshotsInTimeOrder) {
  const fs::path dir = run_with_growing_map("learned-history");
  write_replay(dir);
  const nlohmann::json d = embedded_data(slurp(dir / "replay.html"));
  ASSERT_TRUE(d.contains("learned"));
  const nlohmann::json& h = d["learned"]["history"];
  EXPECT_EQ(h["t"], nlohmann::json::parse("[0.0, 5.0]"));
  ASSERT_EQ(h["unknown"].size(), 2u);
  EXPECT_EQ(h["unknown"][0].size(), 10u);
  EXPECT_EQ(h["unknown"][0][3], nlohmann::json::parse("[3, 0, 20]"));
  EXPECT_TRUE(h["occupied"][0].empty());
  EXPECT_EQ(h["occupied"][1], nlohmann::json::parse("[[0, 0, 10]]"));
  EXPECT_EQ(h["unknown"][1][0], nlohmann::json::parse("[0, 10, 20]"));
  // The map at the end is still there, for the last frame.
  EXPECT_TRUE(d["learned"]["unknown"].empty());
  EXPECT_EQ(d["learned"]["occupied"], nlohmann::json::parse("[[0, 0, 20]]"));
  // An old run folder without the history replays with the final map only.
  fs::remove(dir / "learned_map_history.csv");
  write_replay(dir);
  const nlohmann::json old = embedded_data(slurp(dir / "replay.html"));
  ASSERT_TRUE(old.contains("learned"));
  EXPECT_FALSE(old["learned"].contains("history"));
}

TEST(Replay, ALongLearnedMapHistoryIsThinnedToABoundedNumberOfRuns) {
  const fs::path dir = run_with_growing_map("learned-history-long");
  std::ofstream h(dir / "learned_map_history.csv");  // 2,500 snapshots of 100 runs: 250,000 runs
  h << "t_s,row,first_col,end_col,state\n";
  for (int k = 0; k < 2500; ++k) {
    for (int row = 0; row < 10; ++row) {
      for (int c = 0; c < 20; c += 2)
        h << k * 0.004 << "," << row << "," << c << "," << c + 1 << ",unknown\n";
    }
  }
  h.close();
  write_replay(dir);
  const nlohmann::json d = embedded_data(slurp(dir / "replay.html"));
  const nlohmann::json& t = d["learned"]["history"]["t"];
  std::size_t runs = 0;
  for (const auto& s : d["learned"]["history"]["unknown"]) runs += s.size();
  EXPECT_LE(runs, 200000u);
  EXPECT_GE(t.size(), 1000u);  // every other snapshot kept
  EXPECT_EQ(t[0].get<double>(), 0.0);
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_LT(t[k - 1].get<double>(), t[k].get<double>());
}

TEST(Replay, TheLearnedMapGrowsWithTheSliderInHeadlessChromium) {
  ASSERT_TRUE(fs::exists(kChromium))
      << kChromium << " is missing: install Debian's chromium (scripts/setup)";
  const fs::path dir = run_with_growing_map("chromium-learned");
  write_replay(dir);
  const std::string url = "file://" + (dir / "replay.html").string();
  struct Counts {
    long unknown = 0, occupied = 0;
  };
  auto shot_at = [&](const std::string& frame) {
    const fs::path shot = dir / ("shot-" + frame + ".png");
    chromium(dir, "--virtual-time-budget=5000 --window-size=1280,800 --screenshot=" + shot.string(),
             url + "#frame=" + frame);
    std::string why;
    const auto img = test::decode_png(shot, why);
    EXPECT_TRUE(img.ok) << why;
    return Counts{img.count(226, 226, 226, 1), img.count(96, 96, 96, 1)};
  };
  const Counts start = shot_at("0"), middle = shot_at("150"), end = shot_at("last");
  // t = 0: all unknown; t = 7.5 s: the 5 s snapshot, half unknown, the left bottom row
  // occupied; the last frame: the map at the end, nothing unknown, the whole bottom row occupied
  // (the page has a few pixels of these greys elsewhere: text, edges).
  SCOPED_TRACE(testing::Message() << "unknown " << start.unknown << " " << middle.unknown << " "
                                  << end.unknown << ", occupied " << start.occupied << " "
                                  << middle.occupied << " " << end.occupied);
  EXPECT_GT(start.unknown, 5000);
  EXPECT_LT(start.occupied, end.occupied / 20);  // other greys of the page aside: none
  EXPECT_GT(middle.unknown, start.unknown / 3);
  EXPECT_LT(middle.unknown, 2 * start.unknown / 3);
  EXPECT_GT(middle.occupied, 300);
  EXPECT_LT(end.unknown, start.unknown / 100);
  EXPECT_GT(end.occupied, middle.occupied * 3 / 2);
}
