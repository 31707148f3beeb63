// Bounded reading of YAML files, see yaml_file.hpp.
#include "fleetform/scenario/yaml_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "fleetform/scenario/scenario.hpp"

namespace fleetform::scenario {
namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& message) {
  Diagnostic d;
  d.file = path;
  d.message = message;
  throw ScenarioError({d});
}

}  // namespace

std::optional<std::string> read_yaml_file(const std::string& path) {
  namespace fsys = std::filesystem;
  std::error_code ec;
  const fsys::file_status status = fsys::status(path, ec);  // follows symbolic links
  if (status.type() == fsys::file_type::not_found) return std::nullopt;
  if (ec) refuse(path, "cannot read the file: " + ec.message());
  if (fsys::is_directory(status)) refuse(path, "is a directory, not a YAML file");
  if (!fsys::is_regular_file(status)) {
    refuse(path, "is not a regular file (a device, fifo or socket cannot be read as YAML)");
  }
  const std::string limit =
      "larger than " + std::to_string(kMaxYamlFileBytes >> 20) + " MiB, the limit of a YAML file";
  const std::uintmax_t size = fsys::file_size(path, ec);
  if (!ec && size > kMaxYamlFileBytes) refuse(path, "is " + limit);
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse(path, "cannot read the file");
  // Read in pieces up to one past the limit: the file may grow after its size was taken.
  std::string text;
  char buffer[65536];
  while (in && text.size() <= kMaxYamlFileBytes) {
    in.read(buffer, sizeof(buffer));
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) refuse(path, "cannot read the file");
  if (text.size() > kMaxYamlFileBytes) refuse(path, "is " + limit);
  return text;
}

}  // namespace fleetform::scenario
