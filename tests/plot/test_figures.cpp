#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fleetform/plot/plot.hpp"
#include "plot/synthetic_run.hpp"

namespace fs = std::filesystem;
using namespace fleetform::plot;

namespace {

fs::path temp_dir(const std::string& name) {
  return fs::temp_directory_path() / ("fleetform_plot_test_" + name);
}

}  // namespace

TEST(Figures, DevRender) {
  const fs::path dir = temp_dir("dev");
  test::write_synthetic_run(dir, {});
  auto names = render_figures(dir);
  EXPECT_EQ(names.size(), 7u);
}
TEST(Replay, DevWrite) {
  const fs::path dir = temp_dir("dev");
  write_replay(dir);
  EXPECT_TRUE(fs::exists(dir / "replay.html"));
}
