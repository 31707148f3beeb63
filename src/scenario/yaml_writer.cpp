// Writing scenarios back as YAML: YamlWriter and the text of numbers and texts that read back
// the same (yaml_archive.hpp).
#include <algorithm>
#include <charconv>
#include <cmath>

#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::scenario {
std::string format_double(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  // Keep it a float in YAML's eyes: "2" -> "2.0" (only when there is no exponent or dot).
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

void write_text(YAML::Emitter& out, const std::string& value) {
  const bool control = std::any_of(value.begin(), value.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (control) out << YAML::DoubleQuoted;
  out << value;
}

void YamlWriter::write(double value) {
  out_ << format_double(value);
}

void YamlWriter::write(const control::DynamicControllerConfig& value) {
  out_ << YAML::BeginMap << YAML::Key << "type" << YAML::Value << value.type;
  for (const auto& [key, param] : value.params.items()) {
    out_ << YAML::Key << key << YAML::Value;
    write_param(param);
  }
  out_ << YAML::EndMap;
}

void YamlWriter::write_param(const control::ControllerParams& value) {
  if (value.is_object()) {
    out_ << YAML::BeginMap;
    for (const auto& [key, item] : value.items()) {
      out_ << YAML::Key << key << YAML::Value;
      write_param(item);
    }
    out_ << YAML::EndMap;
  } else if (value.is_array()) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& item : value) write_param(item);
    out_ << YAML::EndSeq;
  } else if (value.is_boolean()) {
    out_ << value.get<bool>();
  } else if (value.is_number_integer()) {
    out_ << value.get<long long>();
  } else if (value.is_number()) {
    out_ << format_double(value.get<double>());
  } else if (value.is_string()) {
    write_text(out_, value.get<std::string>());
  } else {
    out_ << YAML::Null;
  }
}

void YamlWriter::write(const Vec2& value) {
  out_ << YAML::Flow << YAML::BeginSeq << format_double(value.x()) << format_double(value.y())
       << YAML::EndSeq;
}

void YamlWriter::write(const Vec3& value) {
  out_ << YAML::Flow << YAML::BeginSeq << format_double(value.x()) << format_double(value.y())
       << format_double(value.z()) << YAML::EndSeq;
}

void YamlWriter::write(const std::vector<Vec2>& value) {
  out_ << YAML::BeginSeq;
  for (const Vec2& p : value) write(p);
  out_ << YAML::EndSeq;
}

}  // namespace fleetform::scenario
