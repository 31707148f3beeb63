// Study figures: a synthetic study folder (results.csv + summary.csv as `fleetform sweep` writes
// them) gives the expected files, valid PNG/SVG, the same bytes twice; skip rules; errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fleetform/plot/study_plots.hpp"
#include "plot/png_decode.hpp"

namespace fs = std::filesystem;
using fleetform::plot::render_study_plots;

namespace {

fs::path study_dir(const std::string& name) {
  const fs::path dir = fs::path(FLEETFORM_BINARY_DIR) / "test-output" / "plot" / ("study_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) |
         (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The categorical parameter's values as YAML text and as written in the CSV files: the second
// holds a comma, so the files quote it.
const std::vector<std::string> kTypes = {"pd", "nn, fast"};
const std::vector<std::string> kTypeCells = {"pd", "\"nn, fast\""};
const std::vector<double> kSpacings = {1.0, 2.0, 4.0};
constexpr int kSeeds = 3;

/// A study over control.dynamic.type (categorical) x formation.spacing (numeric) x 3 seeds, with
/// robot.body_radius held at one value. Run 4 failed and run 13 diverged (no metrics);
/// time_to_formation_s is null at spacing 4 (so its mean is NaN there) and slam.nees_mean is
/// null everywhere (no figure). With `params = false`, a seeds-only study.
void write_study(const fs::path& dir, bool params = true, const std::string& eol = "\n") {
  const std::vector<std::string> metrics = {"tracking.rms_m", "formation.time_to_formation_s",
                                            "slam.nees_mean"};
  std::string results = "run,seed,";
  std::string summary;
  if (params) {
    results += "control.dynamic.type,formation.spacing,robot.body_radius,";
    summary += "control.dynamic.type,formation.spacing,robot.body_radius,";
  }
  results += "status,message";
  for (const auto& m : metrics) results += "," + m;
  results += ",wall_time_s" + eol;
  summary += "metric,n,failed,mean,std,ci95_low,ci95_high,min,max" + eol;
  const std::size_t n_types = params ? kTypes.size() : 1,
                    n_spacings = params ? kSpacings.size() : 1;
  int run = 0;
  for (std::size_t t = 0; t < n_types; ++t)
    for (std::size_t sp = 0; sp < n_spacings; ++sp) {
      std::vector<std::vector<double>> values(metrics.size());
      int failed = 0;
      for (int seed = 1; seed <= kSeeds; ++seed, ++run) {
        std::string status = "ok", message;
        if (run == 4) {
          status = "failed";
          message = "\"scenario error: robot 2, line 3\"";
        } else if (run == 13) {
          status = "diverged";
          message = "\"state not finite at t = 3.2 s, robot 0\"";
        }
        results += std::to_string(run) + "," + std::to_string(seed) + ",";
        if (params) results += kTypeCells[t] + "," + num(kSpacings[sp]) + ",0.3,";
        results += status + "," + message;
        const double rms = 0.05 + 0.02 * static_cast<double>(t) + 0.01 * kSpacings[sp] +
                           0.004 * static_cast<double>(seed);
        const double ttf = kSpacings[sp] > 3 ? NAN : 4.0 + kSpacings[sp] + 0.3 * seed + t;
        const std::vector<double> row = {rms, ttf, NAN};
        for (std::size_t m = 0; m < metrics.size(); ++m) {
          const double v = status == "ok" ? row[m] : NAN;
          results += "," + num(v);
          if (status == "ok" && std::isfinite(v)) values[m].push_back(v);
        }
        results += ",0.25" + eol;
        failed += status != "ok";
      }
      for (std::size_t m = 0; m < metrics.size(); ++m) {
        const auto& v = values[m];
        const double n = static_cast<double>(v.size());
        double mean = NAN, sd = NAN, lo = NAN, hi = NAN, mn = NAN, mx = NAN;
        if (!v.empty()) {
          mean = 0;
          for (double x : v) mean += x / n;
          mn = *std::min_element(v.begin(), v.end());
          mx = *std::max_element(v.begin(), v.end());
        }
        if (v.size() >= 2) {
          double ss = 0;
          for (double x : v) ss += (x - mean) * (x - mean);
          sd = std::sqrt(ss / (n - 1));
          const double tq = v.size() == 2 ? 12.7062047 : 4.30265273;  // t(0.975, n - 1)
          lo = mean - tq * sd / std::sqrt(n);
          hi = mean + tq * sd / std::sqrt(n);
        }
        if (params) summary += kTypeCells[t] + "," + num(kSpacings[sp]) + ",0.3,";
        summary += metrics[m] + "," + std::to_string(v.size()) + "," + std::to_string(failed);
        for (double x : {mean, sd, lo, hi, mn, mx}) summary += "," + num(x);
        summary += eol;
      }
    }
  write_file(dir / "results.csv", results);
  write_file(dir / "summary.csv", summary);
}

std::set<std::string> names_of(const std::vector<fs::path>& files) {
  std::set<std::string> out;
  for (const auto& f : files) out.insert(f.filename().string());
  return out;
}

const std::set<std::string> kExpected = {
    "tracking.rms_m__control.dynamic.type.png",
    "tracking.rms_m__control.dynamic.type.svg",
    "tracking.rms_m__formation.spacing.png",
    "tracking.rms_m__formation.spacing.svg",
    "formation.time_to_formation_s__control.dynamic.type.png",
    "formation.time_to_formation_s__control.dynamic.type.svg",
    "formation.time_to_formation_s__formation.spacing.png",
    "formation.time_to_formation_s__formation.spacing.svg",
};

// Replaces 1-based line `line` of a file.
void replace_line(const fs::path& p, int line, const std::string& text) {
  std::istringstream in(slurp(p));
  std::string out, l;
  for (int k = 1; std::getline(in, l); ++k) out += (k == line ? text : l) + "\n";
  write_file(p, out);
}

std::string error_of(const fs::path& dir) {
  try {
    render_study_plots(dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StudyPlots, WritesOneValidPngAndSvgPerMetricAndVaryingParameter) {
  const fs::path dir = study_dir("valid");
  write_study(dir);
  const auto files = render_study_plots(dir);
  ASSERT_EQ(files.size(), kExpected.size());
  EXPECT_EQ(names_of(files), kExpected);
  for (const fs::path& f : files) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(f.parent_path(), dir / "plots");
    const std::string bytes = slurp(f);
    if (f.extension() == ".png") {
      ASSERT_GT(bytes.size(), 1000u) << f;
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << f;
      EXPECT_EQ(bytes.substr(12, 4), "IHDR") << f;
      EXPECT_EQ(be32(bytes, 16), 1200u) << f;
      EXPECT_GT(be32(bytes, 20), 500u) << f;
      EXPECT_LT(be32(bytes, 20), 1300u) << f;
      std::string why;
      const auto img = fleetform::plot::test::decode_png(f, why);
      ASSERT_TRUE(img.ok) << why;
      EXPECT_GT(img.count(255, 255, 255, 0), img.width * img.height / 3) << f;
    } else {
      EXPECT_TRUE(bytes.rfind("<?xml", 0) == 0 || bytes.rfind("<svg", 0) == 0) << f;
      EXPECT_NE(bytes.find("</svg>"), std::string::npos) << f;
      EXPECT_NE(bytes.find("<path"), std::string::npos) << f;
    }
  }
  // The single-valued parameter and the all-null metric have no figure.
  for (const auto& entry : fs::directory_iterator(dir / "plots")) {
    EXPECT_EQ(entry.path().filename().string().find("robot.body_radius"), std::string::npos);
    EXPECT_EQ(entry.path().filename().string().find("slam.nees_mean"), std::string::npos);
  }
}

TEST(StudyPlots, SeriesAndBoxesUseThePaletteColours) {
  const fs::path dir = study_dir("pixels");
  write_study(dir);
  render_study_plots(dir);
  std::string why;
  // Against the spacing: one line per controller type (palette colours 0 and 1).
  const auto lines = fleetform::plot::test::decode_png(
      dir / "plots" / "tracking.rms_m__formation.spacing.png", why);
  ASSERT_TRUE(lines.ok) << why;
  EXPECT_GT(lines.count(31, 119, 180, 10), 300);
  EXPECT_GT(lines.count(255, 127, 14, 10), 300);
  // Against the controller type: side-by-side boxes per spacing (palette colours 0, 1, 2).
  const auto boxes = fleetform::plot::test::decode_png(
      dir / "plots" / "tracking.rms_m__control.dynamic.type.png", why);
  ASSERT_TRUE(boxes.ok) << why;
  EXPECT_GT(boxes.count(31, 119, 180, 10), 200);
  EXPECT_GT(boxes.count(255, 127, 14, 10), 200);
  EXPECT_GT(boxes.count(44, 160, 44, 10), 200);
}

TEST(StudyPlots, SameStudyGivesIdenticalBytes) {
  const fs::path a = study_dir("det_a"), b = study_dir("det_b");
  write_study(a);
  write_study(b);
  const auto fa = render_study_plots(a);
  std::vector<std::string> first;
  for (const auto& f : fa) first.push_back(slurp(f));
  const auto again = render_study_plots(a);  // twice in the same process and folder
  const auto fb = render_study_plots(b);     // and in another folder
  ASSERT_EQ(names_of(again), names_of(fa));
  ASSERT_EQ(names_of(fb), names_of(fa));
  for (std::size_t i = 0; i < fa.size(); ++i) {
    EXPECT_FALSE(first[i].empty());
    EXPECT_TRUE(first[i] == slurp(again[i])) << again[i] << " differs on a second render";
    EXPECT_TRUE(first[i] == slurp(fb[i])) << fb[i] << " differs from " << fa[i];
  }
}

TEST(StudyPlots, ProcessesDrawTheSameFilesAsOne) {
  const fs::path one = study_dir("jobs_1"), many = study_dir("jobs_3");
  write_study(one);
  write_study(many);
  const auto f1 = render_study_plots(one, 1);
  const auto f3 = render_study_plots(many, 3);  // two forked children and this process
  ASSERT_EQ(f1.size(), f3.size());
  ASSERT_GT(f1.size(), 3u);  // more figures than processes: each draws several
  for (std::size_t i = 0; i < f1.size(); ++i) {
    EXPECT_EQ(f1[i].filename(), f3[i].filename());  // same order
    const std::string bytes = slurp(f1[i]);
    EXPECT_FALSE(bytes.empty());
    EXPECT_TRUE(bytes == slurp(f3[i])) << f3[i] << " differs from " << f1[i];
  }
  EXPECT_THROW(render_study_plots(one, -1), std::invalid_argument);
}

TEST(StudyPlots, FiguresThatCannotBeWrittenAreAnErrorWithProcessesToo) {
  const fs::path dir = study_dir("jobs_unwritable");
  write_study(dir);
  // plots/ is a file: no figure can be written, in this process or a child.
  write_file(dir / "plots", "not a folder");
  EXPECT_THROW(render_study_plots(dir, 2), fs::filesystem_error);
  EXPECT_THROW(render_study_plots(dir, 1), fs::filesystem_error);
}

TEST(StudyPlots, CrlfFilesGiveTheSameFigures) {
  const fs::path a = study_dir("lf"), b = study_dir("crlf");
  write_study(a);
  write_study(b, true, "\r\n");
  const auto fa = render_study_plots(a), fb = render_study_plots(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_TRUE(slurp(fa[i]) == slurp(fb[i])) << fb[i];
}

TEST(StudyPlots, NothingToPlotAgainstGivesNoFigures) {
  // Seeds only: no parameter columns.
  const fs::path seeds = study_dir("seeds_only");
  write_study(seeds, false);
  EXPECT_TRUE(render_study_plots(seeds).empty());
  EXPECT_FALSE(fs::exists(seeds / "plots"));

  // Every parameter at a single value: only the first combination's rows are kept.
  const fs::path single = study_dir("single_values");
  write_study(single);
  std::istringstream in(slurp(single / "summary.csv"));
  std::string line, out;
  for (int k = 0; std::getline(in, line) && k < 4; ++k) out += line + "\n";  // header + 3 metrics
  write_file(single / "summary.csv", out);
  EXPECT_TRUE(render_study_plots(single).empty());
  EXPECT_FALSE(fs::exists(single / "plots"));
}

TEST(StudyPlots, MalformedFilesNameFileAndLine) {
  const fs::path dir = study_dir("malformed");
  write_study(dir);
  // summary.csv line 5 (type pd, spacing 2, tracking.rms_m) loses a field.
  replace_line(dir / "summary.csv", 5, "pd,2,0.3,tracking.rms_m,3,0,0.1,0.01,0.05,0.15,0.08");
  EXPECT_NE(error_of(dir).find("summary.csv:5: expected 12 fields"), std::string::npos)
      << error_of(dir);

  write_study(dir);
  replace_line(dir / "summary.csv", 3, "pd,1,0.3,tracking.rms_m,3,0,abc,,,,,");
  EXPECT_NE(error_of(dir).find("summary.csv:3: column 'mean': 'abc' is not a number"),
            std::string::npos)
      << error_of(dir);

  write_study(dir);
  replace_line(dir / "results.csv", 4, "2,3,pd,1,0.3,ok,,0.1,x7,,0.25");
  EXPECT_NE(error_of(dir).find("results.csv:4: column 'formation.time_to_formation_s'"),
            std::string::npos)
      << error_of(dir);

  write_study(dir);
  replace_line(dir / "results.csv", 6, "4,2,pd,2,0.3,done,,0.1,5,,0.25");
  EXPECT_NE(error_of(dir).find("results.csv:6: unknown status 'done'"), std::string::npos)
      << error_of(dir);

  // An unterminated quote is reported at the line where it opens (here the last line); elsewhere
  // it runs into the next quote, and the message says where the field began.
  write_study(dir);
  replace_line(dir / "results.csv", 19, "17,3,pd,4,0.3,ok,\"no closing quote,0.1,,,0.25");
  EXPECT_NE(error_of(dir).find("results.csv:19: unterminated quoted field"), std::string::npos)
      << error_of(dir);
  write_study(dir);
  replace_line(dir / "results.csv", 7, "5,3,pd,2,0.3,failed,\"no closing quote,,,,0.25");
  EXPECT_NE(error_of(dir).find("results.csv:11: unexpected 'n' after a closing quote (of a field "
                               "quoted from line 7)"),
            std::string::npos)
      << error_of(dir);

  write_study(dir);
  replace_line(dir / "results.csv", 2, "0,1,pd,1,0.3,ok,\"a\"b,0.1,5,,0.25");
  EXPECT_NE(error_of(dir).find("results.csv:2: unexpected 'b' after a closing quote"),
            std::string::npos)
      << error_of(dir);

  write_study(dir);
  replace_line(dir / "summary.csv", 1, "control.dynamic.type,formation.spacing,robot.body_radius");
  EXPECT_NE(error_of(dir).find("summary.csv:1: header has no column 'metric'"), std::string::npos)
      << error_of(dir);

  write_study(dir);
  write_file(dir / "results.csv", "");
  EXPECT_NE(error_of(dir).find("results.csv:1: empty file"), std::string::npos) << error_of(dir);

  fs::remove(dir / "summary.csv");
  EXPECT_NE(error_of(dir).find("summary.csv: cannot open"), std::string::npos) << error_of(dir);
}

TEST(StudyPlots, QuotedFieldsMayHoldLineBreaks) {
  // A message over two lines: the record keeps its line number, the next record is at line 4.
  const fs::path dir = study_dir("multiline");
  write_study(dir);
  replace_line(dir / "results.csv", 2,
               "0,1,pd,1,0.3,ok,\"first line\nsecond, \"\"quoted\"\"\",0.1,5,,0.25");
  EXPECT_EQ(render_study_plots(dir).size(), kExpected.size());
  replace_line(dir / "results.csv", 4, "2,3,pd,1,0.3,ok,,0.1");
  EXPECT_NE(error_of(dir).find("results.csv:4: expected 11 fields"), std::string::npos)
      << error_of(dir);
}
