#include "quv/sim/outer_law_names.hpp"

namespace quv::sim {

bool parse_outer_law(const std::string& name, OuterLawKind& out) {
  for (OuterLawKind k : kOuterLaws) {
    if (name == outer_law_name(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

std::string outer_law_names() {
  std::string names;
  for (OuterLawKind k : kOuterLaws) names += (names.empty() ? "" : ", ") + std::string(outer_law_name(k));
  return names;
}

std::string apply_outer_law_option(const std::string& name, SimParams& params) {
  if (name.empty()) return "";
  if (!parse_outer_law(name, params.controller.outer_law))
    return "unknown outer law '" + name + "' (expected one of " + outer_law_names() + ")";
  return "";
}

}  // namespace quv::sim
