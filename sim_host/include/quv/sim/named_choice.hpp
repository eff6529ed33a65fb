#pragma once
// One option's values by name (the outer laws, the law's scalars): parse a name, list the names
// for an error message, in the order of the list given, the default first.
#include <cstddef>
#include <string>

namespace quv::sim {

/// Sets `out` and returns true when `name` is the name of one of `all`.
template <class E, std::size_t N> bool parse_choice(const std::string& name, const E (&all)[N], const char* (*name_of)(E), E& out) {
  for (E k : all) {
    if (name == name_of(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

/// "a, b, c": the names, for error messages and help texts.
template <class E, std::size_t N> std::string choice_names(const E (&all)[N], const char* (*name_of)(E)) {
  std::string names;
  for (E k : all) names += (names.empty() ? "" : ", ") + std::string(name_of(k));
  return names;
}

}  // namespace quv::sim
