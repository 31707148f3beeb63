#!/usr/bin/env bash
# Installs fleetform into a temporary prefix and uses it the way another project would:
# builds examples/cpp against the installed CMake package, runs the example in an empty folder
# and checks what it prints and that it wrote nothing; checks that the `plot` component links and
# that the package works without PLplot; with the ROS 2 bridge built, builds and runs a consumer
# of fleetform::ros2; runs the installed program, the built-in office-map
# (whose map is installed beside the scenarios) included. Exits non-zero when any step fails.
#
#   scripts/test_install.sh                  # uses the Release build in build/ (configured and
#   BUILD_DIR=build-x scripts/test_install.sh   built first if it does not exist yet)
#   scripts/test_install.sh build-x
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build_dir=${1:-${BUILD_DIR:-build}}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}

fail() {
  echo "test_install: $*" >&2
  exit 1
}

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j "$jobs"
fi
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build_dir/CMakeCache.txt")

tmp=$(mktemp -d "${TMPDIR:-/tmp}/fleetform-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

# 1. Install.
cmake --install "$build_dir" --prefix "$prefix" >"$tmp/install.log" ||
  { cat "$tmp/install.log" >&2; fail "cmake --install $build_dir failed"; }
config_dir=$(dirname "$(find "$prefix" -name fleetformConfig.cmake | head -n 1)")
[ -f "$config_dir/fleetformConfig.cmake" ] ||
  fail "no fleetformConfig.cmake installed (is $build_dir configured from this CMakeLists.txt?)"
for f in fleetformConfigVersion.cmake fleetformTargets.cmake fleetformPlotTargets.cmake; do
  [ -f "$config_dir/$f" ] || fail "missing $f in $config_dir"
done
[ -f "$prefix/include/fleetform/fleetform.hpp" ] || fail "public headers not installed"
[ -x "$prefix/bin/fleetform" ] || fail "program not installed"
# The package must stand on its own: nothing may point back into the source or build tree.
if grep -rlF -e "$root/" "$config_dir" >&2; then
  fail "the installed package refers to the source tree $root"
fi

# 2. The example, built against the installed package only.
example_build=$tmp/example-build
cmake -S examples/cpp -B "$example_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" >"$tmp/example-configure.log" ||
  { cat "$tmp/example-configure.log" >&2; fail "configuring examples/cpp failed"; }
cmake --build "$example_build" -j "$jobs" >"$tmp/example-build.log" ||
  { cat "$tmp/example-build.log" >&2; fail "building examples/cpp failed"; }

# 3. Run it in an empty folder: it prints states and metrics and writes nothing.
run_dir=$tmp/run
mkdir "$run_dir"
status=0
(cd "$run_dir" && "$example_build/step_fleet") >"$tmp/example.out" || status=$?
if [ "$status" -ne 0 ]; then
  cat "$tmp/example.out" >&2
  fail "step_fleet exited with status $status"
fi
for expected in "t = 10.0 s (running)" "t = 40.0 s (finished)" "saturated_pd" \
  "time to formation: " "radius error (rms): " "collisions: "; do
  grep -qF -e "$expected" "$tmp/example.out" ||
    { cat "$tmp/example.out" >&2; fail "step_fleet did not print '$expected'"; }
done
if [ -n "$(ls -A "$run_dir")" ]; then
  ls -A "$run_dir" >&2
  fail "step_fleet wrote files into its working directory"
fi

# 4. The optional `plot` component resolves (PLplot via pkg-config) and links.
plot_src=$tmp/plot-check
mkdir "$plot_src"
cat >"$plot_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(fleetform_plot_check LANGUAGES CXX)
find_package(fleetform CONFIG REQUIRED COMPONENTS plot)
add_executable(plot_check main.cpp)
target_link_libraries(plot_check PRIVATE fleetform::fleetform fleetform::plot)
CMAKE
cat >"$plot_src/main.cpp" <<'CPP'
#include "fleetform/plot/plot.hpp"
int main() { return fleetform::plot::confidence_ellipse_95(4.0, 0.0, 1.0).a > 0.0 ? 0 : 1; }
CPP
if ! { cmake -S "$plot_src" -B "$tmp/plot-build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" && cmake --build "$tmp/plot-build" &&
  "$tmp/plot-build/plot_check"; } >"$tmp/plot.log" 2>&1; then
  cat "$tmp/plot.log" >&2
  fail "the plot component did not configure, build or run"
fi

# 5. Without PLplot (pkg-config finds nothing) the package still gives fleetform::fleetform, and
# only a request for the `plot` component fails.
noplot_src=$tmp/noplot-check
mkdir "$noplot_src" "$tmp/empty-pkgconfig"
cat >"$noplot_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(fleetform_noplot_check LANGUAGES CXX)
if(WANT_PLOT)
  find_package(fleetform CONFIG REQUIRED COMPONENTS plot)
else()
  find_package(fleetform CONFIG REQUIRED)
endif()
if(NOT TARGET fleetform::fleetform OR TARGET fleetform::plot)
  message(FATAL_ERROR "expected fleetform::fleetform and no fleetform::plot")
endif()
CMAKE
PKG_CONFIG_LIBDIR=$tmp/empty-pkgconfig cmake -S "$noplot_src" -B "$tmp/noplot-build" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" >"$tmp/noplot.log" 2>&1 ||
  { cat "$tmp/noplot.log" >&2; fail "without PLplot, find_package(fleetform) failed"; }
if PKG_CONFIG_LIBDIR=$tmp/empty-pkgconfig cmake -S "$noplot_src" -B "$tmp/noplot-build-2" \
  -DWANT_PLOT=ON -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" >"$tmp/noplot.log" 2>&1; then
  fail "without PLplot, find_package(fleetform COMPONENTS plot) should have failed"
fi

# 5b. The ROS 2 bridge, when this build has it: the `ros2` component gives fleetform::ros2, and a
# tiny consumer that attaches the bridge to a simulation builds against the installed package
# and steps it (one participant, on the loopback-only configuration, domain 65).
if [ -f "$build_dir/libfleetform_ros2.a" ]; then
  [ -f "$config_dir/fleetformRos2Targets.cmake" ] ||
    fail "the ROS 2 bridge was built but fleetformRos2Targets.cmake is not installed"
  ros2_src=$tmp/ros2-check
  mkdir "$ros2_src"
  cat >"$ros2_src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(fleetform_ros2_check LANGUAGES C CXX)
find_package(fleetform CONFIG REQUIRED COMPONENTS ros2)
add_executable(ros2_check main.cpp)
target_link_libraries(ros2_check PRIVATE fleetform::fleetform fleetform::ros2)
CMAKE
  cat >"$ros2_src/main.cpp" <<'CPP'
#include <cstdio>
#include "fleetform/fleetform.hpp"
#include "fleetform/ros2/bridge.hpp"
int main() {
  namespace fs = fleetform::scenario;
  fleetform::sim::Simulation sim(
      fs::parse_scenario("robots:\n  - {name: rover, start: [0, 0, 0], path: {type: hold}}\n",
                         "rover.yaml"),
      {.threads = 1});
  fleetform::ros2::BridgeOptions options;
  options.network.domain_id = 65;
  options.realtime_factor = 0.0;
  fleetform::ros2::Bridge bridge(options);
  bridge.attach(sim);
  for (int k = 0; k < 10; ++k) sim.step();
  std::printf("ros2 bridge ok at t = %.2f s\n", sim.time_s());
  return 0;
}
CPP
  if ! { cmake -S "$ros2_src" -B "$tmp/ros2-build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_PREFIX_PATH="$prefix" && cmake --build "$tmp/ros2-build" &&
    CYCLONEDDS_URI="file://$root/ros2/cyclonedds-loopback.xml" "$tmp/ros2-build/ros2_check"; } \
    >"$tmp/ros2.log" 2>&1; then
    cat "$tmp/ros2.log" >&2
    fail "the ros2 component did not configure, build or run"
  fi
  grep -qF "ros2 bridge ok at t = 0.10 s" "$tmp/ros2.log" ||
    { cat "$tmp/ros2.log" >&2; fail "the ros2 consumer did not step the simulation"; }
fi

# 6. The installed program works from anywhere.
(cd "$run_dir" && "$prefix/bin/fleetform" list) >"$tmp/list.out" ||
  fail "the installed fleetform program failed"
grep -qF "paper-fig5a" "$tmp/list.out" ||
  fail "the installed fleetform program does not list the built-in scenarios"

# 7. The installed program finds the files the built-in scenarios refer to (office-map's
# occupancy map) in <prefix>/share/fleetform/scenarios, from any folder: a short run works, and
# with the installed map broken the run fails naming that file, so it is the one read (not the
# source tree's).
installed_map=$prefix/share/fleetform/scenarios/maps/office.yaml
[ -f "$installed_map" ] && [ -f "$prefix/share/fleetform/scenarios/maps/office.pgm" ] ||
  fail "scenarios/maps/ not installed in $prefix/share/fleetform/scenarios"
(cd "$run_dir" && "$prefix/bin/fleetform" run office-map --duration 0.5 --no-figures -q \
  -o "$tmp/office-run") >"$tmp/office.out" 2>&1 ||
  { cat "$tmp/office.out" >&2; fail "the installed fleetform could not run office-map"; }
[ -f "$tmp/office-run/metrics.json" ] || fail "the installed office-map run wrote no metrics.json"
cp "$installed_map" "$tmp/office.yaml.saved"
echo "image: nothing.pgm" >"$installed_map"
status=0
(cd "$run_dir" && "$prefix/bin/fleetform" run office-map --duration 0.5 --no-figures -q \
  -o "$tmp/office-run-2") >"$tmp/office-2.out" 2>&1 || status=$?
cp "$tmp/office.yaml.saved" "$installed_map"
if [ "$status" -eq 0 ] || ! grep -qF "$installed_map" "$tmp/office-2.out"; then
  cat "$tmp/office-2.out" >&2
  fail "the installed office-map did not read its map from $installed_map"
fi

echo "test_install: installed package, examples/cpp, the plot and (when built) ros2 components OK ($build_dir)"
