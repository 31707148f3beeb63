// Videos of a run (fleetform::plot::write_video, `fleetform plot RUN --video/--gif`): a short
// synthetic run encoded to MP4 and GIF, decoded again with ffprobe / ffmpeg: frame count, size,
// codec, and robots at the pixels where robots.csv puts them.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fleetform/plot/video.hpp"
#include "plot/synthetic_run.hpp"

namespace fs = std::filesystem;
using namespace fleetform::plot;

namespace {

// A 5 s run logged every 0.05 s; at 10 fps and speed 1 every video frame k is log tick 2k.
constexpr int kTicks = 101;
constexpr int kW = 320, kH = 240;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fleetform_video_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A synthetic run folder (with faults: follower 2 stops at 4 s, follower 3 leaves at 6.5 s).
fs::path synthetic(const std::string& name, bool events = false) {
  const fs::path dir = temp_dir(name) / "run";
  test::SyntheticRun c;
  c.ticks = kTicks;
  test::write_synthetic_run(dir, c);
  if (events) test::write_synthetic_events(dir);
  return dir;
}

VideoOptions small_options(VideoFormat format) {
  VideoOptions o;
  o.format = format;
  o.fps = 10;
  o.width_px = kW;
  o.height_px = kH;
  return o;
}

/// Runs a shell command; its stdout, and its exit status in `status`.
std::string run(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    status = -1;
    return out;
  }
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = pclose(p);
  status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

struct StreamInfo {
  std::string codec;
  int width = 0, height = 0;
  long frames = -1;
  std::string pix_fmt;
};

/// ffprobe's view of the first video stream, frames counted by decoding.
StreamInfo probe(const fs::path& file) {
  int status = 0;
  const std::string out =
      run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
          "stream=codec_name,width,height,nb_read_frames,pix_fmt -of default=noprint_wrappers=1 '" +
              file.string() + "'",
          status);
  EXPECT_EQ(status, 0) << out;
  StreamInfo s;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "codec_name") s.codec = value;
    if (key == "width") s.width = std::stoi(value);
    if (key == "height") s.height = std::stoi(value);
    if (key == "nb_read_frames") s.frames = std::stol(value);
    if (key == "pix_fmt") s.pix_fmt = value;
  }
  return s;
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  std::array<int, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Frame `k` of a video, decoded by ffmpeg to a binary PPM (P6).
Image frame(const fs::path& video, int k) {
  const fs::path ppm = video.parent_path() / ("frame" + std::to_string(k) + ".ppm");
  int status = 0;
  const std::string out =
      run("ffmpeg -v error -y -i '" + video.string() + "' -vf 'select=eq(n\\," + std::to_string(k) +
              ")' -frames:v 1 -f image2 -c:v ppm '" + ppm.string() + "' 2>&1",
          status);
  EXPECT_EQ(status, 0) << out;
  Image img;
  std::ifstream in(ppm, std::ios::binary);
  std::string magic;
  int maxval = 0;
  in >> magic >> img.width >> img.height >> maxval;
  in.get();
  EXPECT_EQ(magic, "P6");
  EXPECT_EQ(maxval, 255);
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height * 3);
  in.read(reinterpret_cast<char*>(img.rgb.data()), static_cast<std::streamsize>(img.rgb.size()));
  EXPECT_TRUE(in.good()) << ppm;
  return img;
}

int distance(const std::array<int, 3>& a, const std::array<std::uint8_t, 3>& b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

/// The pixel inside robot i's body at log tick `tick`: 0.55 body radii above its centre (clear of
/// the heading line along theta ~ 0.4 rad and of a stopped robot's diagonal cross).
std::pair<int, int> body_pixel(const RunData& run, std::size_t i, std::size_t tick) {
  const VideoView view = video_view(run, kW, kH);
  const std::size_t c = run.robots.at(tick, i);
  const double y = run.robots.y[c] + 0.55 * run.fleet[i].body_radius_m;
  return {static_cast<int>(std::lround(view.u(run.robots.x[c]))),
          static_cast<int>(std::lround(view.v(y)))};
}

/// True when no other robot's body comes within `margin_m` of robot i's test pixel at `tick`.
bool clear_of_others(const RunData& run, std::size_t i, std::size_t tick, double margin_m) {
  const std::size_t c = run.robots.at(tick, i);
  const double x = run.robots.x[c], y = run.robots.y[c] + 0.55 * run.fleet[i].body_radius_m;
  for (std::size_t j = 0; j < run.fleet.size(); ++j) {
    if (j == i) continue;
    const std::size_t cj = run.robots.at(tick, j);
    if (std::hypot(run.robots.x[cj] - x, run.robots.y[cj] - y) <
        run.fleet[j].body_radius_m + margin_m)
      return false;
  }
  return true;
}

/// Checks that at video frame k (= log tick 2k) every robot clear of the others shows its colour
/// at its test pixel, and that the pixel where it was at `other_tick` no longer does (it moved).
/// Returns the number of robots checked.
int check_bodies(const fs::path& video, const RunData& run, int k, std::size_t other_tick,
                 int tolerance) {
  const Image img = frame(video, k);
  EXPECT_EQ(img.width, kW);
  EXPECT_EQ(img.height, kH);
  if (img.width != kW || img.height != kH) return 0;
  const std::size_t tick = 2 * static_cast<std::size_t>(k);
  int checked = 0;
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    if (!clear_of_others(run, i, tick, 0.2)) continue;
    const auto rgb = video_robot_rgb(run, i);
    const auto [u, v] = body_pixel(run, i, tick);
    EXPECT_LE(distance(img.at(u, v), rgb), tolerance)
        << "robot " << i << " at frame " << k << ", pixel (" << u << ", " << v << ")";
    const auto [u0, v0] = body_pixel(run, i, other_tick);
    EXPECT_GT(distance(img.at(u0, v0), rgb), 2 * tolerance)
        << "robot " << i << " still drawn at its tick-" << other_tick << " place (" << u0 << ", "
        << v0 << ") in frame " << k;
    ++checked;
  }
  return checked;
}

bool only_run_files(const fs::path& dir, const std::vector<std::string>& allowed) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find("video") != std::string::npos || name.find(".tmp-") != std::string::npos) {
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        ADD_FAILURE() << "unexpected file " << e.path();
        return false;
      }
    }
  }
  return true;
}

}  // namespace

TEST(VideoOptions, DefaultsAreValid) {
  const VideoOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.fps, 30);
  EXPECT_EQ(o.speed, 1.0);
  EXPECT_EQ(o.width_px, 1280);
  EXPECT_EQ(o.height_px, 720);
  EXPECT_EQ(o.format, VideoFormat::mp4);
}

TEST(VideoOptions, BadValuesAreRefusedWithTheirName) {
  auto refused = [](auto change, const std::string& words) {
    VideoOptions o;
    change(o);
    try {
      o.validate();
      ADD_FAILURE() << "accepted; expected an error with '" << words << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused([](VideoOptions& o) { o.fps = 0; }, "fps");
  refused([](VideoOptions& o) { o.fps = 241; }, "fps");
  refused([](VideoOptions& o) { o.speed = 0; }, "speed");
  refused([](VideoOptions& o) { o.speed = -2; }, "speed");
  refused([](VideoOptions& o) { o.speed = std::nan(""); }, "speed");
  refused([](VideoOptions& o) { o.speed = INFINITY; }, "speed");
  refused([](VideoOptions& o) { o.width_px = 641; }, "odd");
  refused([](VideoOptions& o) { o.height_px = 361; }, "odd");
  refused([](VideoOptions& o) { o.width_px = 62; }, "width");
  refused([](VideoOptions& o) { o.height_px = 7682; }, "height");
  refused([](VideoOptions& o) { o.trail_s = 0; }, "trail");
  VideoOptions edge;
  edge.fps = 240;
  edge.width_px = 64;
  edge.height_px = 7680;
  edge.trail_s = INFINITY;
  EXPECT_NO_THROW(edge.validate());
}

TEST(VideoFrameCount, IsDurationTimesFpsOverSpeedPlusOne) {
  VideoOptions o;
  o.fps = 30;
  EXPECT_EQ(video_frame_count(5.0, o), 151u);
  o.speed = 10;
  EXPECT_EQ(video_frame_count(60.0, o), 181u);
  o.speed = 0.5;
  o.fps = 24;
  EXPECT_EQ(video_frame_count(1.0, o), 49u);
  EXPECT_EQ(video_frame_count(0.0, o), 1u);
  EXPECT_THROW(video_frame_count(-1.0, o), std::invalid_argument);
}

TEST(VideoFrameCount, ACountAboveTheMaximumOrBeyondAnyIntegerIsRefused) {
  VideoOptions o;
  o.fps = 1;
  o.speed = 1e-300;  // 5e300 frames: no integer type holds it
  EXPECT_THROW(video_frame_count(5.0, o), std::invalid_argument);
  o.speed = 5e-324;  // the smallest double: the count is infinite
  EXPECT_THROW(video_frame_count(5.0, o), std::invalid_argument);
  o.speed = 1e-6;  // 2,000,001 frames
  EXPECT_THROW(video_frame_count(2.0, o), std::invalid_argument);
  o.speed = 1.0;
  EXPECT_EQ(video_frame_count(static_cast<double>(kMaxVideoFrames - 1), o), kMaxVideoFrames);
  EXPECT_THROW(video_frame_count(static_cast<double>(kMaxVideoFrames), o), std::invalid_argument);
}

TEST(Video, ATargetThatIsNotARegularFileIsRefusedAndKept) {
  const fs::path dir = synthetic("fifo");
  const fs::path fifo = dir.parent_path() / "pipe", link = dir.parent_path() / "link";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(fifo, link);
  for (const fs::path& target : {fifo, link, dir.parent_path()}) {
    EXPECT_THROW(write_video(dir, target, small_options(VideoFormat::gif)), std::invalid_argument)
        << target;
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_NO_THROW(check_video_target(dir / "new.mp4"));
}

TEST(Video, Mp4HasTheFramesSizeAndCodecAndShowsTheRobots) {
  const fs::path dir = synthetic("mp4");
  const RunData run = load_run(dir);
  const fs::path file = dir / "video.mp4";
  std::size_t last_done = 0, calls = 0;
  VideoOptions o = small_options(VideoFormat::mp4);
  o.on_frame = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 51u);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
    ++calls;
  };
  write_video(run, file, o);
  EXPECT_EQ(calls, 51u);
  const StreamInfo s = probe(file);
  EXPECT_EQ(s.codec, "h264");
  EXPECT_EQ(s.pix_fmt, "yuv420p");
  EXPECT_EQ(s.width, kW);
  EXPECT_EQ(s.height, kH);
  EXPECT_EQ(s.frames, 51);  // 5 s * 10 fps / speed 1, + the frame at t = 0
  // H.264 in yuv420p shifts flat colours by a few levels: 40 of 255 is far below the distance
  // between a body colour and the white background or another palette colour.
  EXPECT_GE(check_bodies(file, run, 40, 0, 40), 2);
  EXPECT_GE(check_bodies(file, run, 0, 100, 40), 2);
  EXPECT_TRUE(only_run_files(dir, {"video.mp4", "frame0.ppm", "frame40.ppm"}));
}

TEST(Video, SpeedTwoHalvesTheFramesAndShowsLaterTimes) {
  const fs::path dir = synthetic("speed");
  const RunData run = load_run(dir);
  const fs::path file = dir / "fast.mp4";
  VideoOptions o = small_options(VideoFormat::mp4);
  o.speed = 2.0;
  write_video(run, file, o);
  EXPECT_EQ(probe(file).frames, 26);  // 5 s * 10 fps / 2 + 1
  // Frame 20 is t = 4 s, log tick 80 (= 2 * 40: check_bodies maps frame k to tick 2k).
  const Image img = frame(file, 20);
  int checked = 0;
  for (std::size_t i = 0; i < run.fleet.size(); ++i) {
    if (!clear_of_others(run, i, 80, 0.2)) continue;
    const auto [u, v] = body_pixel(run, i, 80);
    EXPECT_LE(distance(img.at(u, v), video_robot_rgb(run, i)), 40) << "robot " << i;
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(Video, GifHasTheFramesSizeAndCodecAndShowsTheRobots) {
  const fs::path dir = synthetic("gif");
  const RunData run = load_run(dir);
  const fs::path file = dir / "video.gif";
  write_video(run, file, small_options(VideoFormat::gif));
  const StreamInfo s = probe(file);
  EXPECT_EQ(s.codec, "gif");
  EXPECT_EQ(s.width, kW);
  EXPECT_EQ(s.height, kH);
  EXPECT_NEAR(s.frames, 51, 1);
  EXPECT_GE(check_bodies(file, run, 40, 0, 40), 2);
  EXPECT_TRUE(only_run_files(dir, {"video.gif", "frame40.ppm"}));
}

TEST(Video, AStoppedRobotIsGreyFromItsFaultOn) {
  const fs::path dir = synthetic("fault", true);
  const RunData run = load_run(dir);
  const fs::path file = dir / "video.mp4";
  write_video(run, file, small_options(VideoFormat::mp4));
  const std::array<std::uint8_t, 3> grey = {180, 180, 180};
  // Follower 2 stops at 4 s: in its colour at 3 s (frame 30), grey at 5 s (frame 50).
  ASSERT_TRUE(clear_of_others(run, 2, 60, 0.2));
  ASSERT_TRUE(clear_of_others(run, 2, 100, 0.2));
  const auto [u30, v30] = body_pixel(run, 2, 60);
  EXPECT_LE(distance(frame(file, 30).at(u30, v30), video_robot_rgb(run, 2)), 40);
  const auto [u50, v50] = body_pixel(run, 2, 100);
  const auto px = frame(file, 50).at(u50, v50);
  EXPECT_LE(distance(px, grey), 30);
  EXPECT_GT(distance(px, video_robot_rgb(run, 2)), 60);
}

TEST(Video, MissingFfmpegIsAClearErrorAndLeavesNoFile) {
  const fs::path dir = synthetic("noffmpeg");
  VideoOptions o = small_options(VideoFormat::mp4);
  o.ffmpeg = "fleetform-no-such-ffmpeg";
  try {
    write_video(dir, dir / "video.mp4", o);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const VideoEncoderUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("fleetform-no-such-ffmpeg"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos);
  }
  EXPECT_TRUE(only_run_files(dir, {}));
}

TEST(Video, AStopKeepsThePreviousVideoAndLeavesNoTemporaryFile) {
  const fs::path dir = synthetic("stop");
  const fs::path file = dir / "video.mp4";
  { std::ofstream(file) << "the previous video"; }
  std::atomic<bool> stop{false};
  VideoOptions o = small_options(VideoFormat::mp4);
  o.stop = &stop;
  o.on_frame = [&](std::size_t done, std::size_t) {
    if (done == 10) stop = true;
  };
  EXPECT_THROW(write_video(dir, file, o), VideoInterrupted);
  std::ifstream in(file);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "the previous video");
  EXPECT_TRUE(only_run_files(dir, {"video.mp4"}));
  // The GIF's two passes stop the same way.
  stop = false;
  o.format = VideoFormat::gif;
  EXPECT_THROW(write_video(dir, dir / "video.gif", o), VideoInterrupted);
  EXPECT_TRUE(only_run_files(dir, {"video.mp4"}));
}

TEST(Video, AFailingEncoderIsReportedWithItsMessage) {
  const fs::path dir = synthetic("fail");
  const fs::path fake = dir.parent_path() / "fake-ffmpeg";
  { std::ofstream(fake) << "#!/bin/sh\necho 'fake encoder: no space left' >&2\nexit 1\n"; }
  fs::permissions(fake, fs::perms::owner_all);
  VideoOptions o = small_options(VideoFormat::mp4);
  o.ffmpeg = fake.string();
  try {
    write_video(dir, dir / "video.mp4", o);
    ADD_FAILURE() << "no error from a failing encoder";
  } catch (const VideoEncodingFailed& e) {
    EXPECT_NE(std::string(e.what()).find("fake encoder: no space left"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(only_run_files(dir, {}));
}

TEST(Video, AMissingFolderIsAWriteError) {
  const fs::path dir = synthetic("nofolder");
  EXPECT_THROW(write_video(dir, dir / "no" / "such" / "video.mp4", small_options(VideoFormat::mp4)),
               std::filesystem::filesystem_error);
}

TEST(VideoCli, WritesTheDefaultFileAndRefusesBadOptions) {
  const fs::path dir = synthetic("cli");
  const std::string exe = std::string(FLEETFORM_BINARY_DIR) + "/fleetform";
  int status = 0;
  const std::string out = run(
      exe + " plot '" + dir.string() + "' --video --fps 10 --speed 5 --video-size 160x120 -q 2>&1",
      status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_EQ(probe(dir / "video.mp4").frames, 11);  // 5 s * 10 / 5 + 1
  EXPECT_EQ(probe(dir / "video.mp4").width, 160);

  std::string msg = run(exe + " plot '" + dir.string() + "' --gif --fps 0 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(msg.find("fps"), std::string::npos) << msg;
  msg = run(exe + " plot '" + dir.string() + "' --video --video-size 1279x720 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(msg.find("odd"), std::string::npos) << msg;
  msg = run(exe + " plot '" + dir.string() + "' --video --video-size big 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(msg.find("WxH"), std::string::npos) << msg;
  msg = run(exe + " plot '" + dir.string() + "' --fps 10 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(msg.find("need --video"), std::string::npos) << msg;
  // No ffmpeg on PATH: exit status 4 and a message naming it.
  msg = run("PATH=/nonexistent " + exe + " plot '" + dir.string() + "' --gif 2>&1", status);
  EXPECT_EQ(status, 4);
  EXPECT_NE(msg.find("ffmpeg"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir / "video.gif"));
}

TEST(VideoCli, AFifoTargetAndTooManyFramesAreBadInput) {
  const fs::path dir = synthetic("cli-refusals");
  const fs::path fifo = dir.parent_path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string exe = std::string(FLEETFORM_BINARY_DIR) + "/fleetform";
  int status = 0;
  std::string msg =
      run(exe + " plot '" + dir.string() + "' -q --video '" + fifo.string() + "' 2>&1", status);
  EXPECT_EQ(status, 2) << msg;
  EXPECT_NE(msg.find("not a regular file"), std::string::npos) << msg;
  EXPECT_TRUE(fs::is_fifo(fifo));
  for (const char* speed : {"1e-300", "1e-6"}) {
    msg = run(exe + " plot '" + dir.string() + "' -q --gif --fps 1 --speed " + speed + " 2>&1",
              status);
    EXPECT_EQ(status, 2) << msg;
    EXPECT_NE(msg.find("more than the 1000000"), std::string::npos) << msg;
  }
  EXPECT_TRUE(only_run_files(dir, {}));
}

TEST(VideoCli, CtrlCStopsTheVideoAndLeavesNoFile) {
  const fs::path dir = synthetic("sigint");
  const fs::path file = dir / "video.mp4";
  const std::string exe = std::string(FLEETFORM_BINARY_DIR) + "/fleetform";
  // 5 s at 240 fps in slow motion (x0.05): 24,001 frames, far more than the second it runs.
  std::vector<std::string> args = {exe,           "plot",         dir.string(), "--video",
                                   file.string(), "--fps",        "240",        "--speed",
                                   "0.05",        "--video-size", "160x120",    "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);  // SIGINT handled by the program, whatever this process does
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  // Wait until the encoding is under way (its temporary file exists), then press Ctrl-C.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  bool started = false;
  while (!started && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) started = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(started) << "no temporary video appeared";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(only_run_files(dir, {}));
}
