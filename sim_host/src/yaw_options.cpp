#include "quv/sim/yaw_options.hpp"

namespace quv::sim {

std::string parse_yaw_option(const std::string& name, bool& yaw_free) {
  if (name == "held") yaw_free = false;
  else if (name == "free") yaw_free = true;
  else return "unknown yaw '" + name + "' (expected held or free)";
  return "";
}

std::string apply_heading_option(const std::string& name, SimParams& params) {
  if (name.empty()) return "";
  if (name == "on") params.heading_hold = true;
  else if (name == "off") params.heading_hold = false;
  else return "unknown heading '" + name + "' (expected on or off)";
  return "";
}

}  // namespace quv::sim
