#pragma once
// Validation problems found in a configuration struct. `key` is the key path relative to the
// struct being validated (e.g. "mass", "friction.viscous"); the scenario loader prefixes it with
// the struct's own location and turns it into "file:line:column: key: message".
#include <string>
#include <vector>

namespace fleetform {

struct ConfigError {
  std::string key;
  std::string message;
};

using ConfigErrors = std::vector<ConfigError>;

/// Appends {key, message} when `ok` is false: the one-line form every validate() uses. Throws only
/// std::bad_alloc.
void require(ConfigErrors& errors, bool ok, const std::string& key, const std::string& message);

/// Appends `prefix.` to the key of every error appended after `first` (used by nested validate()).
/// An empty key becomes `prefix`; first >= errors.size() changes nothing. Throws only
/// std::bad_alloc.
void prefix_errors(ConfigErrors& errors, std::size_t first, const std::string& prefix);

/// The candidate closest to `word` by edit distance when it is a likely misspelling (distance
/// <= 2), else "" -- for "did you mean" hints.
std::string closest_spelling(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace fleetform
