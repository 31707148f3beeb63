// Built-in studies: the files of studies/, embedded at build time (cmake/embed_scenarios.cmake).
#include "fleetform/study/study.hpp"
#include "fleetform/scenario/yaml_archive.hpp"

namespace fleetform::study {

const std::vector<std::pair<std::string, std::string>>& embedded_studies();

const std::vector<BuiltinStudy>& builtin_studies() {
  static const std::vector<BuiltinStudy> list = [] {
    std::vector<BuiltinStudy> out;
    for (const auto& [name, yaml] : embedded_studies()) {
      BuiltinStudy b{name, "", yaml};
      b.description = scenario::embedded_description(yaml);
      out.push_back(std::move(b));
    }
    return out;
  }();
  return list;
}

const BuiltinStudy* find_builtin_study(const std::string& name) {
  for (const BuiltinStudy& b : builtin_studies()) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

}  // namespace fleetform::study
