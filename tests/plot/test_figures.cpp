// Figures: valid PNG/SVG, drawn content follows the data, optional files, errors, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fleetform/common/types.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/plot/plot.hpp"
#include "plot/png_decode.hpp"
#include "plot/synthetic_run.hpp"

namespace fs = std::filesystem;
using namespace fleetform::plot;

namespace {

fs::path temp_dir(const std::string& name) {
  return fs::temp_directory_path() / ("fleetform_plot_test_" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

// Every figure of the run-folder schema, in its order: what render_figures draws for a full run.
const std::vector<std::string> kAll(std::begin(fleetform::io::run_folder::kFigures),
                                    std::end(fleetform::io::run_folder::kFigures));

// Replaces 1-based line `line` of a file.
void replace_line(const fs::path& p, int line, const std::string& text) {
  std::istringstream in(slurp(p));
  std::string out, l;
  for (int k = 1; std::getline(in, l); ++k) out += (k == line ? text : l) + "\n";
  test::write_file(p, out);
}

std::string error_of(const fs::path& dir) {
  try {
    render_figures(dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Figures, WritesValidPngAndSvgForEveryFigure) {
  const fs::path dir = temp_dir("valid");
  test::write_synthetic_run(dir, {});
  PlotOptions opt;
  opt.width_px = 900;
  const auto names = render_figures(dir, opt);
  EXPECT_EQ(names, kAll);
  for (const auto& name : kAll) {
    const std::string png = slurp(dir / "plots" / (name + ".png"));
    ASSERT_GT(png.size(), 1000u) << name;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    EXPECT_EQ(png.substr(12, 4), "IHDR") << name;
    EXPECT_EQ(be32(png, 16), 900u) << name;  // width as asked
    EXPECT_GT(be32(png, 20), 300u) << name;
    EXPECT_LT(be32(png, 20), 1000u) << name;
    const std::string svg = slurp(dir / "plots" / (name + ".svg"));
    EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0) << name;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << name;
    EXPECT_NE(svg.find("<path"), std::string::npos) << name;
  }
}

TEST(Figures, MapWindowCoversEveryTrajectoryLandmarkAndObstacle) {
  const fs::path dir = temp_dir("window");
  test::SyntheticRun c;
  c.followers = 5;
  test::write_synthetic_run(dir, c);
  const RunData run = load_run(dir);
  const MapWindow w = compute_map_window(run);
  const RobotSeries& rs = run.robots;
  ASSERT_EQ(rs.n_robots, 6u);
  ASSERT_EQ(rs.ticks(), 201u);
  for (std::size_t k = 0; k < rs.ticks(); ++k)
    for (std::size_t i = 0; i < rs.n_robots; ++i) {
      const double x = rs.x[rs.at(k, i)], y = rs.y[rs.at(k, i)];
      const double r = run.fleet[i].body_radius_m;
      EXPECT_LE(w.x_min, x - r);
      EXPECT_GE(w.x_max, x + r);
      EXPECT_LE(w.y_min, y - r);
      EXPECT_GE(w.y_max, y + r);
    }
  ASSERT_EQ(run.world.landmarks.size(), 6u);
  for (const auto& [x, y] : run.world.landmarks) {
    EXPECT_TRUE(x > w.x_min && x < w.x_max && y > w.y_min && y < w.y_max);
  }
  ASSERT_TRUE(run.landmarks.has_value());
  for (const LandmarkRow& l : *run.landmarks) {
    if (!std::isfinite(l.x_est)) continue;
    const Ellipse e = confidence_ellipse_95(l.cov_xx, l.cov_xy, l.cov_yy);
    EXPECT_LT(w.x_min, l.x_est - e.a * 0.99 * std::fabs(std::cos(e.angle_rad)));
    EXPECT_GT(w.y_max, l.y_est);
  }
  ASSERT_EQ(run.world.obstacles.size(), 2u);
  for (const Obstacle& o : run.world.obstacles) {
    EXPECT_LE(w.x_min, o.center.x() - o.radius_m);
    EXPECT_GE(w.x_max, o.center.x() + o.radius_m);
    EXPECT_LE(w.y_min, o.center.y() - o.radius_m);
    EXPECT_GE(w.y_max, o.center.y() + o.radius_m);
  }
  // ... and is not absurdly larger than the data (margin ~4 %).
  EXPECT_LT(w.x_max - w.x_min, 1.3 * (25.0 + 2.0));
}

TEST(Figures, ConfidenceEllipseMatchesChiSquare2) {
  // chi^2 with 2 dof is exponential with mean 2: its 95 % quantile is -2 ln(1 - 0.95).
  const double q = -2.0 * std::log(0.05);
  const Ellipse axis = confidence_ellipse_95(4.0, 0.0, 1.0);
  EXPECT_NEAR(axis.a, std::sqrt(q * 4.0), 1e-12);
  EXPECT_NEAR(axis.b, std::sqrt(q * 1.0), 1e-12);
  EXPECT_NEAR(axis.angle_rad, 0.0, 1e-12);
  // R diag(9, 1) R^T with R a rotation by 30 deg.
  const double a = 30.0 * fleetform::kPi / 180.0, c = std::cos(a), s = std::sin(a);
  const Ellipse rot = confidence_ellipse_95(9 * c * c + s * s, (9 - 1) * c * s, 9 * s * s + c * c);
  EXPECT_NEAR(rot.a, std::sqrt(q * 9.0), 1e-9);
  EXPECT_NEAR(rot.b, std::sqrt(q * 1.0), 1e-9);
  EXPECT_NEAR(rot.angle_rad, a, 1e-9);
  EXPECT_TRUE(std::isnan(confidence_ellipse_95(NAN, 0, 1).a));
}

TEST(Figures, MapPngShowsLeaderColourAndBackground) {
  const fs::path dir = temp_dir("pixels");
  test::write_synthetic_run(dir, {});
  render_figures(dir);
  std::string why;
  const auto img = test::decode_png(dir / "plots" / "map.png", why);
  ASSERT_TRUE(img.ok) << why;
  EXPECT_EQ(img.width, 1200);
  // The leader is palette colour 0 (31, 119, 180): its path (thick) and filled heading triangle.
  const long leader = img.count(31, 119, 180, 8);
  const long white = img.count(255, 255, 255, 0);
  EXPECT_GT(leader, 300);
  EXPECT_GT(white, img.width * img.height / 3);  // mostly background, not a smeared image
  // The obstacle fill colour is drawn (two obstacles of radius 0.7 and 0.5 m).
  EXPECT_GT(img.count(190, 190, 190, 2), 500);
}

namespace {

/// Pixels within +-tol of (r, g, b) in the image columns [x0, x1].
long count_in_columns(const test::Image& img, int x0, int x1, int r, int g, int b, int tol) {
  long n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, img.width - 1); ++x) {
      const std::uint32_t p = img.argb[static_cast<std::size_t>(y) * img.width + x];
      n += std::abs(int((p >> 16) & 255) - r) <= tol && std::abs(int((p >> 8) & 255) - g) <= tol &&
           std::abs(int(p & 255) - b) <= tol;
    }
  return n;
}

/// The image column holding the most pixels of (r, g, b), or -1 if there are none.
int densest_column(const test::Image& img, int r, int g, int b, int tol) {
  int best = -1;
  long most = 0;
  for (int x = 0; x < img.width; ++x) {
    const long n = count_in_columns(img, x, x, r, g, b, tol);
    if (n > most) {
      most = n;
      best = x;
    }
  }
  return best;
}

constexpr int kFaultRgb[3] = {148, 0, 211};     // the figures' fault colour
constexpr int kOutageRgb[3] = {255, 236, 179};  // the sensor-outage shading

test::Image decode(const fs::path& png) {
  std::string why;
  test::Image img = test::decode_png(png, why);
  EXPECT_TRUE(img.ok) << why;
  return img;
}

}  // namespace

TEST(Figures, FaultLinesAreDrawnAtTheFaultTimes) {
  const fs::path dir = temp_dir("faults");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  PlotOptions opt;
  opt.svg = false;
  render_figures(dir, opt);
  // The time axes span [0, 10] s over the viewport [0.12, 0.95] of the page width (0.13 for
  // slam_error): the stop at 4 s is at column 0.12 + 0.83 * 0.4 of 1200 px.
  for (const char* name :
       {"formation_errors", "tracking_error", "torques", "nn_weights", "slam_error", "slam_nees"}) {
    SCOPED_TRACE(name);
    const test::Image img = decode(dir / "plots" / (std::string(name) + ".png"));
    ASSERT_TRUE(img.ok);
    const double left = std::string(name) == "slam_error" ? 0.13 : 0.12;
    const double x4 = (left + (0.95 - left) * 0.4) * img.width;
    const double x65 = (left + (0.95 - left) * 0.65) * img.width;
    const int x = densest_column(img, kFaultRgb[0], kFaultRgb[1], kFaultRgb[2], 12);
    EXPECT_TRUE(std::abs(x - x4) <= 4 || std::abs(x - x65) <= 4) << x << " vs " << x4;
    // Dashed over most of the axes' height (labels only add a few pixels).
    const long at4 = count_in_columns(img, int(x4) - 3, int(x4) + 3, kFaultRgb[0], kFaultRgb[1],
                                      kFaultRgb[2], 12);
    const long at65 = count_in_columns(img, int(x65) - 3, int(x65) + 3, kFaultRgb[0], kFaultRgb[1],
                                       kFaultRgb[2], 12);
    EXPECT_GT(at4, img.height / 5);
    EXPECT_GT(at65, img.height / 5);
    // Nowhere else: at 2 s there is no fault.
    const double x2 = (left + (0.95 - left) * 0.2) * img.width;
    EXPECT_EQ(count_in_columns(img, int(x2) - 3, int(x2) + 3, kFaultRgb[0], kFaultRgb[1],
                               kFaultRgb[2], 12),
              0);
  }
  // The outage [6, 8] s is shaded on the SLAM figures only.
  for (const char* name : {"slam_error", "slam_nees"}) {
    SCOPED_TRACE(name);
    const test::Image img = decode(dir / "plots" / (std::string(name) + ".png"));
    const double left = std::string(name) == "slam_error" ? 0.13 : 0.12;
    const double x7 = (left + (0.95 - left) * 0.7) * img.width;
    const double x3 = (left + (0.95 - left) * 0.3) * img.width;
    EXPECT_GT(
        count_in_columns(img, int(x7), int(x7), kOutageRgb[0], kOutageRgb[1], kOutageRgb[2], 3),
        img.height / 4);
    EXPECT_EQ(
        count_in_columns(img, int(x3), int(x3), kOutageRgb[0], kOutageRgb[1], kOutageRgb[2], 3), 0);
  }
  const test::Image formation = decode(dir / "plots" / "formation_errors.png");
  EXPECT_EQ(formation.count(kOutageRgb[0], kOutageRgb[1], kOutageRgb[2], 3), 0);
  // The map marks the fault positions.
  EXPECT_GT(decode(dir / "plots" / "map.png").count(kFaultRgb[0], kFaultRgb[1], kFaultRgb[2], 12),
            50);
}

TEST(Figures, RunsWithoutEventsHaveNoFaultMarks) {
  const fs::path dir = temp_dir("no-faults");
  test::write_synthetic_run(dir, {});
  PlotOptions opt;
  opt.svg = false;
  render_figures(dir, opt);
  for (const auto& name : kAll) {
    const test::Image img = decode(dir / "plots" / (name + ".png"));
    EXPECT_EQ(img.count(kFaultRgb[0], kFaultRgb[1], kFaultRgb[2], 12), 0) << name;
    EXPECT_EQ(img.count(kOutageRgb[0], kOutageRgb[1], kOutageRgb[2], 3), 0) << name;
  }
}

TEST(Figures, EventsAndMessagesAreRead) {
  const fs::path dir = temp_dir("events-read");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  const RunData run = load_run(dir);
  ASSERT_EQ(run.events.size(), 3u);
  EXPECT_EQ(run.events[0].kind, EventKind::stop);
  EXPECT_EQ(run.events[0].robot, 2);
  EXPECT_EQ(run.events[1].kind, EventKind::sensor_outage);
  EXPECT_EQ(run.events[1].t_end_s, 8.0);
  EXPECT_EQ(run.events[2].kind, EventKind::remove);
  ASSERT_TRUE(run.messages.has_value());
  EXPECT_EQ(run.messages->size(), 101u);
  EXPECT_EQ(run.messages->lost[2], 1);
  EXPECT_TRUE(std::isnan(run.messages->t_arrival[2]));
  EXPECT_NEAR(run.messages->t_arrival[1] - run.messages->t_sent[1], 0.2, 1e-9);
  test::write_file(dir / "events.csv", "t_s,t_end_s,kind,robot,successor\n4,nan,explode,2,-1\n");
  EXPECT_NE(error_of(dir).find("events.csv:2: unknown event kind 'explode'"), std::string::npos)
      << error_of(dir);
  test::write_file(dir / "events.csv", "t_s,t_end_s,kind,robot,successor\n4,nan,stop,9,-1\n");
  EXPECT_NE(error_of(dir).find("events.csv:2: robot 9 is not in fleet.csv"), std::string::npos)
      << error_of(dir);
}

TEST(Figures, QuotedNamesInFleetCsvAreRead) {
  const fs::path dir = temp_dir("quoted-names");
  test::write_synthetic_run(dir, {});
  std::ifstream in(dir / "fleet.csv");
  std::string fleet((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fleet.replace(fleet.find(",f1,"), 4, ",\"../x,\"\"y\"\"\",");
  test::write_file(dir / "fleet.csv", fleet);
  const RunData run = load_run(dir);
  ASSERT_GT(run.fleet.size(), 1u);
  EXPECT_EQ(run.fleet[1].name, "../x,\"y\"");
  EXPECT_EQ(run.fleet[1].role, "follower");
  test::write_file(dir / "fleet.csv", fleet.substr(0, fleet.find("\"\",") + 1) + "\n");
  EXPECT_NE(error_of(dir).find("fleet.csv:3: field 2: a quoted field is not closed"),
            std::string::npos)
      << error_of(dir);
}

// The recovery shown in the fault labels comes from metrics.json's "faults", in event order.
TEST(Figures, FaultRecoveryIsReadFromTheMetrics) {
  const fs::path dir = temp_dir("events-recovery");
  test::write_synthetic_run(dir, {});
  test::write_synthetic_events(dir);
  RunData run = load_run(dir);
  EXPECT_FALSE(fault_recovery(run, 0).known);  // no "faults" in this metrics.json
  run.metrics["faults"] = nlohmann::json::array(
      {{{"robot", "follower2"}, {"at", 4.0}, {"kind", "stop"}, {"reformation_time_s", 5.25}},
       {{"robot", "follower3"}, {"at", 6.5}, {"kind", "remove"}, {"reformation_time_s", nullptr}}});
  const FaultRecovery first = fault_recovery(run, 0), second = fault_recovery(run, 1);
  EXPECT_TRUE(first.known);
  EXPECT_EQ(first.reformation_s, 5.25);
  EXPECT_TRUE(second.known);
  EXPECT_TRUE(std::isnan(second.reformation_s));  // never re-formed
  EXPECT_FALSE(fault_recovery(run, 2).known);
  // The figures draw with them (and without them) all the same.
  EXPECT_FALSE(render_figures(run).empty());
}

TEST(Figures, MissingOptionalFilesSkipTheirFigures) {
  const fs::path dir = temp_dir("optional");
  test::SyntheticRun c;
  c.slam = c.landmarks = c.nn = c.formation = false;
  test::write_synthetic_run(dir, c);
  const auto names = render_figures(dir);
  EXPECT_EQ(names, (std::vector<std::string>{"map", "tracking_error", "torques"}));
  for (const char* skipped : {"formation_errors", "nn_weights", "slam_error", "slam_nees"}) {
    EXPECT_FALSE(fs::exists(dir / "plots" / (std::string(skipped) + ".png"))) << skipped;
    EXPECT_FALSE(fs::exists(dir / "plots" / (std::string(skipped) + ".svg"))) << skipped;
  }
  // Without metrics.json and scenario.yaml the figures still draw (no bands, no world layer).
  fs::remove(dir / "metrics.json");
  fs::remove(dir / "scenario.yaml");
  EXPECT_EQ(render_figures(dir).size(), 3u);
}

TEST(Figures, RefusesAFileWhoseHeaderIsNotTheSchemas) {
  const fs::path dir = temp_dir("header");
  // Every column present, two of them swapped: the layout is not the run folder's.
  test::write_synthetic_run(dir, {});
  replace_line(dir / "robots.csv", 1, "t,robot,role,y,x,theta,v,omega,px,py,pdx,pdy,tau_r,tau_l");
  EXPECT_NE(error_of(dir).find("robots.csv:1: header column 4 is 'y' where the run-folder schema "
                               "has 'x'"),
            std::string::npos)
      << error_of(dir);
  // An extra column at the end.
  test::write_synthetic_run(dir, {});
  std::string nn = "t,robot,w_norm,v_norm,extra\n";
  test::write_file(dir / "nn.csv", nn);
  EXPECT_NE(error_of(dir).find("nn.csv:1: header has 5 columns where the run-folder schema has 4 "
                               "(expected header: t,robot,w_norm,v_norm)"),
            std::string::npos)
      << error_of(dir);
  // The schema's header itself is accepted.
  test::write_synthetic_run(dir, {});
  EXPECT_EQ(error_of(dir), "");
}

TEST(Figures, PngOnlyOrSvgOnly) {
  const fs::path dir = temp_dir("devices");
  test::write_synthetic_run(dir, {});
  PlotOptions opt;
  opt.svg = false;
  render_figures(dir, opt);
  EXPECT_TRUE(fs::exists(dir / "plots" / "map.png"));
  EXPECT_FALSE(fs::exists(dir / "plots" / "map.svg"));
}

TEST(Figures, MalformedFilesNameFileAndLine) {
  const fs::path dir = temp_dir("malformed");
  test::write_synthetic_run(dir, {});
  replace_line(dir / "robots.csv", 5, "0.05,3,follower,abc,1,0,0,0,1,1,1,1,0,0");
  EXPECT_NE(error_of(dir).find("robots.csv:5"), std::string::npos) << error_of(dir);
  EXPECT_NE(error_of(dir).find("'abc'"), std::string::npos) << error_of(dir);

  test::write_synthetic_run(dir, {});
  replace_line(dir / "formation.csv", 3, "0.05,0.1,0.2");
  EXPECT_NE(error_of(dir).find("formation.csv:3"), std::string::npos) << error_of(dir);

  test::write_synthetic_run(dir, {});
  replace_line(dir / "slam.csv", 1, "t,x,y");  // header without the needed columns
  EXPECT_NE(error_of(dir).find("slam.csv:1"), std::string::npos) << error_of(dir);

  test::write_synthetic_run(dir, {});
  replace_line(dir / "robots.csv", 7, "0.05,42,follower,1,1,0,0,0,1,1,1,1,0,0");
  EXPECT_NE(error_of(dir).find("robots.csv:7: robot 42"), std::string::npos) << error_of(dir);

  test::write_synthetic_run(dir, {});
  replace_line(dir / "fleet.csv", 2, "0,leader0,captain,0,0.55,0.8,pd");
  EXPECT_NE(error_of(dir).find("fleet.csv:2: unknown role 'captain'"), std::string::npos)
      << error_of(dir);

  test::write_synthetic_run(dir, {});
  test::write_file(dir / "metrics.json", "{\n \"scenario\": \"x\",\n oops\n}\n");
  EXPECT_NE(error_of(dir).find("metrics.json:3"), std::string::npos) << error_of(dir);

  fs::remove_all(dir);
  EXPECT_NE(error_of(dir).find("not a run folder"), std::string::npos);
}

TEST(Figures, SameInputGivesIdenticalFiles) {
  const fs::path a = temp_dir("det_a"), b = temp_dir("det_b");
  test::write_synthetic_run(a, {});
  test::write_synthetic_run(b, {});
  render_figures(a);
  render_figures(b);
  for (const auto& name : kAll)
    for (const char* ext : {".png", ".svg"}) {
      const std::string fa = slurp(a / "plots" / (name + ext)),
                        fb = slurp(b / "plots" / (name + ext));
      EXPECT_FALSE(fa.empty());
      EXPECT_TRUE(fa == fb) << name << ext << " differs between two renders of the same run";
    }
}

TEST(Figures, LargeFleetIsColouredByGroupAndDecimated) {
  const fs::path dir = temp_dir("large");
  test::SyntheticRun c;
  c.followers = 39;
  c.groups = 3;  // 120 robots
  c.ticks = 301;
  c.rho = 6.0;
  test::write_synthetic_run(dir, c);
  PlotOptions opt;
  opt.max_points = 20000;  // 166 points per robot path
  EXPECT_EQ(render_figures(dir, opt).size(), kAll.size());
  // The SVG size follows the point budget, not the data size.
  EXPECT_LT(fs::file_size(dir / "plots" / "map.svg"), 3'000'000u);
}

TEST(Figures, LoadedRunOverloadsWriteTheSameFilesAsThePathOnes) {
  const fs::path a = temp_dir("overload_a"), b = temp_dir("overload_b");
  test::write_synthetic_run(a, {});
  test::write_synthetic_run(b, {});
  render_figures(a);
  write_replay(a);
  const RunData run = load_run(b);
  EXPECT_EQ(render_figures(run), kAll);
  write_replay(run);
  for (const auto& name : kAll)
    for (const char* ext : {".png", ".svg"})
      EXPECT_TRUE(slurp(a / "plots" / (name + ext)) == slurp(b / "plots" / (name + ext)))
          << name << ext;
  // The replay embeds the run's name, identical here (both from metrics.json).
  EXPECT_TRUE(slurp(a / "replay.html") == slurp(b / "replay.html"));
}

TEST(Figures, StreamingReaderFillsTheDenseTableAndLeavesMissingCellsNaN) {
  const fs::path dir = temp_dir("dense");
  test::write_synthetic_run(dir, {});
  // Drop robot 2's row at the second tick (file line 2 + 4 + 2 = 8: header, 4 robots per tick)
  // and write the file with CRLF line ends and no final newline.
  std::istringstream in(slurp(dir / "robots.csv"));
  std::string line, out;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (l + 1 == 8) continue;
    out += lines[l];
    if (l + 1 < lines.size()) out += "\r\n";
  }
  test::write_file(dir / "robots.csv", out);
  const RunData run = load_run(dir);
  const RobotSeries& rs = run.robots;
  ASSERT_EQ(rs.n_robots, 4u);
  EXPECT_EQ(rs.ticks(), 201u);
  EXPECT_TRUE(std::isnan(rs.x[rs.at(1, 2)]));
  EXPECT_TRUE(std::isnan(rs.tau_l[rs.at(1, 2)]));
  EXPECT_FALSE(std::isnan(rs.x[rs.at(1, 1)]));
  EXPECT_FALSE(std::isnan(rs.x[rs.at(1, 3)]));
  // Values are the file's, parsed exactly (first data row).
  std::istringstream row(lines[1]);
  std::string t, robot, role, x;
  std::getline(row, t, ',');
  std::getline(row, robot, ',');
  std::getline(row, role, ',');
  std::getline(row, x, ',');
  EXPECT_EQ(rs.x[rs.at(0, static_cast<std::size_t>(std::stoi(robot)))], std::stod(x));
  EXPECT_NEAR(rs.t.back(), 200 * 0.05, 1e-9);
  // The map is still drawn around the gap.
  EXPECT_EQ(render_figures(run).size(), kAll.size());
}
