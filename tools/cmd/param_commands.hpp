#pragma once
// quv-cmd param list|get|set|save|erase and quv-cmd restart: the flight controller's parameters
// (uavcan.protocol.param.GetSet, param.ExecuteOpcode) and its restart (uavcan.protocol.RestartNode),
// as a DroneCAN GUI tool does them. A set is confirmed by the value the node answers with, never
// assumed. Each returns the program's exit status: 0 done, 1 refused or no answer, 2 a bad value.
#include <cstdint>
#include <string>

#include "bus_link.hpp"

namespace quv::cmd {

int param_list(Link& link, uint8_t node, double timeout_s);
int param_get(Link& link, uint8_t node, const std::string& name, double timeout_s);
int param_set(Link& link, uint8_t node, const std::string& name, const std::string& value, double timeout_s);
/// save: keep the parameters for the next start; erase: back to the build's defaults then.
int param_save(Link& link, uint8_t node, bool erase, double timeout_s);
int restart_node(Link& link, uint8_t node, double timeout_s);

}  // namespace quv::cmd
