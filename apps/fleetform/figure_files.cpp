#include "figure_files.hpp"

#include <algorithm>
#include <fstream>
#include <string>

#include "fleetform/io/files.hpp"

namespace fleetform::cli {

bool is_write_failure(const std::exception& e) {
  return dynamic_cast<const io::WriteError*>(&e) ||
         dynamic_cast<const std::filesystem::filesystem_error*>(&e) ||
         dynamic_cast<const IncompleteFile*>(&e);
}

bool looks_complete(const std::filesystem::path& path) {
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

void check_figures(const std::vector<std::filesystem::path>& files) {
  for (const std::filesystem::path& file : files) {
    if (!looks_complete(file)) {
      throw IncompleteFile("cannot write " + file.string() +
                           ": the file is incomplete (is the disk full?)");
    }
    io::sync_file(file);
  }
}

}  // namespace fleetform::cli
