#include "quv/sim/law_scalar_names.hpp"

#include "quv/sim/named_choice.hpp"

namespace quv::sim {

namespace {
const char* name_of(LawScalar s) { return law_scalar_name(s); }
}  // namespace

bool parse_law_scalar(const std::string& name, LawScalar& out) { return parse_choice(name, kLawScalars, name_of, out); }

std::string law_scalar_names() { return choice_names(kLawScalars, name_of); }

std::string apply_scalar_option(const std::string& name, SimParams& params) {
  if (name.empty()) return "";
  if (!parse_law_scalar(name, params.scalar))
    return "unknown scalar '" + name + "' (expected one of " + law_scalar_names() + ")";
  return "";
}

}  // namespace quv::sim
