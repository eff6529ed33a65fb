#pragma once
// quv-cmd info and quv-cmd nodes: who a node is (uavcan.protocol.GetNodeInfo), and every node on
// the bus with its health. Each returns the program's exit status.
#include <cstdint>

#include "bus_link.hpp"

namespace quv::cmd {

int print_node_info(Link& link, uint8_t node, double timeout_s);
/// Listens for NodeStatus for listen_s, asks each node heard for its name at once, and waits up to
/// timeout_s after the listening for the last answers.
int print_nodes(Link& link, double listen_s, double timeout_s);

}  // namespace quv::cmd
