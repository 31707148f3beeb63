// Drawing in forked processes (src/plot/figure_processes.hpp, private to the library, hence the
// path): every task runs once, in some process, and the lowest failing task's error comes back
// with its type (a write failure stays an io::WriteError).
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "../../src/plot/figure_processes.hpp"
#include "fleetform/io/files.hpp"

namespace fs = std::filesystem;
using fleetform::plot::draw_in_processes;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(FLEETFORM_BINARY_DIR) / "test-output" / "plot" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(FigureProcesses, EveryTaskRunsOnceWhateverTheJobCount) {
  for (int jobs : {0, 1, 2, 3, 7, 20}) {
    const fs::path dir = scratch("processes_" + std::to_string(jobs));
    draw_in_processes(7, jobs, [&](std::size_t i) {
      std::ofstream(dir / std::to_string(i), std::ios::app) << "x";
    });
    for (int i = 0; i < 7; ++i) {
      std::ifstream in(dir / std::to_string(i));
      std::string text;
      in >> text;
      EXPECT_EQ(text, "x") << "task " << i << " with " << jobs << " jobs";
    }
  }
  draw_in_processes(0, 3, [](std::size_t) { FAIL() << "no task"; });
}

TEST(FigureProcesses, TheLowestFailingTaskOfAChildComesBackWithItsType) {
  // With 3 jobs, tasks 1 and 4 are the first child's, 2 and 5 the second's; 0 and 3 are ours.
  try {
    draw_in_processes(6, 3, [](std::size_t i) {
      if (i == 5) throw std::runtime_error("task 5");
      if (i == 4) throw fleetform::io::WriteError("plots/f.png", ENOSPC);
    });
    FAIL() << "no exception";
  } catch (const fleetform::io::WriteError& e) {
    EXPECT_EQ(e.path(), fs::path("plots/f.png"));
    EXPECT_EQ(e.error_number(), ENOSPC);
  }
  try {
    draw_in_processes(6, 3, [](std::size_t i) {
      if (i == 5) throw std::runtime_error("task 5\nwith two lines");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 5\nwith two lines");
  }
}

}  // namespace
