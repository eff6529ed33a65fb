#include "quv/sim/outer_law_names.hpp"

#include "quv/sim/named_choice.hpp"

namespace quv::sim {

namespace {
const char* name_of(OuterLawKind k) { return outer_law_name(k); }
}  // namespace

bool parse_outer_law(const std::string& name, OuterLawKind& out) { return parse_choice(name, kOuterLaws, name_of, out); }

std::string outer_law_names() { return choice_names(kOuterLaws, name_of); }

std::string apply_outer_law_option(const std::string& name, SimParams& params) {
  if (name.empty()) return "";
  if (!parse_outer_law(name, params.controller.outer_law))
    return "unknown outer law '" + name + "' (expected one of " + outer_law_names() + ")";
  return "";
}

}  // namespace quv::sim
