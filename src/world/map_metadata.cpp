// The YAML half of a map_server map: keys, types and ranges, each error at its file:line:column.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fleetform/common/config_error.hpp"
#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::world {

namespace {

const std::vector<std::string> kKeys = {"image",           "resolution",  "origin", "negate",
                                        "occupied_thresh", "free_thresh", "mode"};

[[noreturn]] void fail(const std::filesystem::path& file, const YAML::Mark& mark,
                       const std::string& key, const std::string& message) {
  std::string where = file.string();
  if (mark.line >= 0)
    where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  throw MapError(where + ": " + (key.empty() ? "" : key + ": ") + message);
}

double read_number(const std::filesystem::path& file, const YAML::Node& node,
                   const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    fail(file, node.Mark(), key, "expected a finite number");
  }
  return v;
}

}  // namespace

MapMetadata read_map_metadata(const std::filesystem::path& yaml_path) {
  std::ifstream in(yaml_path, std::ios::binary);
  if (!in) fail(yaml_path, YAML::Mark::null_mark(), "", "cannot open the map file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(yaml_path, YAML::Mark::null_mark(), "", "cannot read the map file");
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    fail(yaml_path, e.mark, "", e.msg);
  }
  if (!root.IsMap())
    fail(yaml_path, root.Mark(), "",
         "expected a map of map_server keys (image, resolution, origin, ...)");

  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>("");
    bool known = false;
    for (const std::string& k : kKeys) known = known || k == key;
    if (!known) {
      const std::string hint = closest_spelling(key, kKeys);
      fail(yaml_path, item.first.Mark(), key,
           "unknown key" + (hint.empty() ? std::string() : " (did you mean `" + hint + "`?)"));
    }
  }
  MapMetadata m;
  for (const char* required : {"image", "resolution", "origin"}) {
    if (!root[required])
      fail(yaml_path, root.Mark(), required, "missing (a map needs image, resolution and origin)");
  }
  const YAML::Node image = root["image"];
  if (!image.IsScalar() || image.Scalar().empty())
    fail(yaml_path, image.Mark(), "image", "expected a file name");
  m.image = yaml_path.parent_path() / image.Scalar();

  m.resolution_m = read_number(yaml_path, root["resolution"], "resolution");
  if (!(m.resolution_m > 0.0))
    fail(yaml_path, root["resolution"].Mark(), "resolution", "must be > 0 (m per cell)");

  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3)
    fail(yaml_path, origin.Mark(), "origin", "expected [x, y, yaw]");
  for (std::size_t i = 0; i < 3; ++i) {
    m.origin[static_cast<int>(i)] =
        read_number(yaml_path, origin[i], "origin[" + std::to_string(i) + "]");
  }

  if (const YAML::Node negate = root["negate"]) {
    // map_server writes 0 / 1; true / false read too.
    bool b = false;
    int i = 0;
    if (negate.IsScalar() && YAML::convert<int>::decode(negate, i) && (i == 0 || i == 1)) {
      m.negate = i == 1;
    } else if (negate.IsScalar() && YAML::convert<bool>::decode(negate, b)) {
      m.negate = b;
    } else {
      fail(yaml_path, negate.Mark(), "negate", "expected 0 or 1");
    }
  }
  for (const auto& [key, value] :
       {std::pair<const char*, double*>{"occupied_thresh", &m.occupied_thresh},
        std::pair<const char*, double*>{"free_thresh", &m.free_thresh}}) {
    if (const YAML::Node node = root[key]) {
      *value = read_number(yaml_path, node, key);
      if (*value < 0.0 || *value > 1.0) fail(yaml_path, node.Mark(), key, "must be in [0, 1]");
    }
  }
  if (!(m.free_thresh <= m.occupied_thresh)) {
    fail(yaml_path, root["free_thresh"] ? root["free_thresh"].Mark() : root.Mark(), "free_thresh",
         "must be <= occupied_thresh");
  }
  if (const YAML::Node mode = root["mode"]) {
    if (!mode.IsScalar() || !parse_enum(mode.Scalar(), m.mode)) {
      fail(yaml_path, mode.Mark(), "mode", "expected " + enum_choices<MapMode>());
    }
    if (m.mode == MapMode::raw) {
      fail(yaml_path, mode.Mark(), "mode",
           "`raw` (pixel values as cell values) is not supported; use trinary or scale");
    }
  }
  return m;
}

OccupancyGrid load_map(const std::filesystem::path& yaml_path) {
  const MapMetadata metadata = read_map_metadata(yaml_path);
  return make_grid(read_map_image(metadata.image), metadata);
}

}  // namespace fleetform::world
