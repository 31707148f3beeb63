#pragma once
// Reading a YAML file (scenario or study) from the disk, bounded: only a regular file of at most
// kMaxYamlFileBytes is read, so that a device (/dev/zero), a fifo or a huge file is refused at
// once instead of being read until the memory runs out.
#include <cstdint>
#include <optional>
#include <string>

namespace fleetform::scenario {

/// The largest YAML file read (16 MiB): a scenario or study is a few kB; a generated one with
/// thousands of robots stays far below this.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 16u * 1024u * 1024u;

/// The text of the file at `path`, or nullopt when nothing is there (a built-in of that name
/// may be meant). @throws ScenarioError naming the file when it is a directory ("is a
/// directory"), not a regular file ("is not a regular file"), larger than kMaxYamlFileBytes, or
/// cannot be read.
std::optional<std::string> read_yaml_file(const std::string& path);

}  // namespace fleetform::scenario
