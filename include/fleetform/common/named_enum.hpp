#pragma once
// Choices are enums inside the library and text only at the scenario boundary. An enum opts in by
// specialising EnumNames<E> with the list of its values and their spellings; parse_enum, to_string
// and enum_choices then work for it, and the scenario reader and writer use them.
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace fleetform {

/// Specialise with `static constexpr std::array<std::pair<E, std::string_view>, N> values`.
template <class E>
struct EnumNames;

template <class E>
concept NamedEnum = requires {
  EnumNames<E>::values;
};

/// The spelling of `value` ("" for a value that is not listed, which a specialisation must avoid).
template <NamedEnum E>
constexpr std::string_view to_string(E value) {
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (v == value) return name;
  }
  return {};
}

/// Sets `out` to the value spelled `text`; returns false (and leaves `out` alone) otherwise.
template <NamedEnum E>
constexpr bool parse_enum(std::string_view text, E& out) {
  for (const auto& [v, name] : EnumNames<E>::values) {
    if (name == text) {
      out = v;
      return true;
    }
  }
  return false;
}

/// "'a', 'b' or 'c'": the valid spellings, for error messages.
template <NamedEnum E>
std::string enum_choices();

/// The value spelled `text`. @throws std::invalid_argument listing the valid spellings otherwise.
template <NamedEnum E>
E enum_from_string(std::string_view text) {
  E value{};
  if (!parse_enum(text, value)) {
    std::string message = "'";
    message.append(text);
    message += "' is not one of ";
    message += enum_choices<E>();
    throw std::invalid_argument(message);
  }
  return value;
}

template <NamedEnum E>
std::string enum_choices() {
  std::string text;
  const auto& values = EnumNames<E>::values;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += i + 1 == values.size() ? " or " : ", ";
    text += '\'';
    text.append(values[i].second);
    text += '\'';
  }
  return text;
}

}  // namespace fleetform
