// Videos (fleetform::plot::write_video): frames per second of drawing with cairo and encoding with
// ffmpeg, for a 4-robot formation and a 1,000-robot fleet (100 groups of a leader and 9
// followers), 1280x720 MP4 at the defaults. The run folders are synthetic (as in the plot tests),
// so only the video is timed.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fleetform/plot/video.hpp"
#include "plot/synthetic_run.hpp"

namespace fp = fleetform::plot;
namespace fs = std::filesystem;

namespace {

/// A 2 s run (41 log ticks) of `groups` x (1 + followers) robots, read once.
const fp::RunData& synthetic_run(int groups, int followers) {
  static std::vector<std::unique_ptr<fp::RunData>> runs;
  const fs::path dir = fs::temp_directory_path() /
                       ("fleetform-bench-video-" + std::to_string(groups * (followers + 1)));
  fp::test::SyntheticRun c;
  c.groups = groups;
  c.followers = followers;
  c.ticks = 41;
  fp::test::write_synthetic_run(dir, c);
  runs.push_back(std::make_unique<fp::RunData>(fp::load_run(dir)));
  return *runs.back();
}

void video(benchmark::State& state, int groups, int followers, fp::VideoFormat format) {
  const fp::RunData& run = synthetic_run(groups, followers);
  fp::VideoOptions options;
  options.format = format;
  const fs::path file = run.dir / (format == fp::VideoFormat::gif ? "bench.gif" : "bench.mp4");
  const std::size_t frames =
      fp::video_frame_count(run.robots.t.back() - run.robots.t.front(), options);
  for (auto _ : state) fp::write_video(run, file, options);
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames * state.iterations()), benchmark::Counter::kIsRate);
}

void BM_VideoMp4_4Robots(benchmark::State& state) {
  video(state, 1, 3, fp::VideoFormat::mp4);
}
void BM_VideoMp4_1000Robots(benchmark::State& state) {
  video(state, 100, 9, fp::VideoFormat::mp4);
}
void BM_VideoGif_1000Robots(benchmark::State& state) {
  video(state, 100, 9, fp::VideoFormat::gif);
}

}  // namespace

// Wall time (ffmpeg encodes in other processes, in parallel with the drawing).
BENCHMARK(BM_VideoMp4_4Robots)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VideoMp4_1000Robots)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VideoGif_1000Robots)->Unit(benchmark::kMillisecond)->UseRealTime();
