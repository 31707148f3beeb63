// draw_run_folder: the figures and replay.html of a run folder, each file checked to be whole and
// flushed to the disk, for the CLI (`fleetform run`, `fleetform plot`), studies and scripts.
#include <fstream>
#include <string>

#include "fleetform/io/files.hpp"
#include "fleetform/io/run_folder_schema.hpp"
#include "fleetform/plot/plot.hpp"

namespace fleetform::plot {

namespace fs = std::filesystem;
namespace schema = io::run_folder;

bool looks_complete(const fs::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 64);
  std::string end(static_cast<std::size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(end.data(), tail);
  if (!in) return false;
  const std::string ext = path.extension().string();
  if (ext == ".png") {
    static constexpr char kIend[] = {'I', 'E', 'N', 'D', '\xae', '\x42', '\x60', '\x82'};
    return end.size() >= sizeof kIend &&
           end.compare(end.size() - sizeof kIend, sizeof kIend, kIend, sizeof kIend) == 0;
  }
  if (ext == ".svg") return end.find("</svg>") != std::string::npos;
  if (ext == ".html") return end.find("</html>") != std::string::npos;
  return size > 0;
}

void check_figures(const std::vector<fs::path>& files) {
  for (const fs::path& file : files) {
    if (!looks_complete(file)) {
      throw IncompleteFile("cannot write " + file.string() +
                           ": the file is incomplete (is the disk full?)");
    }
    io::sync_file(file);
  }
}

std::vector<fs::path> draw_run_folder(RunData run, const fs::path& out_dir,
                                      const DrawOptions& options) {
  run.dir = out_dir;
  std::vector<fs::path> files;
  if (options.figures) {
    for (const std::string& name : render_figures(run, options.plot)) {
      for (std::string_view ext : schema::kFigureExtensions) {
        const fs::path file = out_dir / schema::kPlotsFolder / (name + std::string(ext));
        if (fs::exists(file)) files.push_back(file);
      }
    }
  }
  if (options.replay) {
    write_replay(run);
    files.push_back(out_dir / schema::kReplayFile);
  }
  check_figures(files);
  return files;
}

std::vector<fs::path> draw_run_folder(const fs::path& run_dir, const fs::path& out_dir,
                                      const DrawOptions& options) {
  return draw_run_folder(load_run(run_dir), out_dir, options);
}

}  // namespace fleetform::plot
