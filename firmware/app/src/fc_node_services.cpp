// FcNode's answers to the services it serves: uavcan.protocol.GetNodeInfo (who it is, and its
// NodeStatus now) and uavcan.protocol.RestartNode (only while disarmed). Each returns false when
// the request does not decode (counted in FcNodeCounters::undecodable by poll()); a response the
// port refused is counted in the node's tx_failures().
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/fc_version.hpp"

namespace quv::fw {

using namespace quv::dronecan;

bool FcNode::answer_node_info(const RxTransfer& request, uint64_t now_us) {
  GetNodeInfoRequest q;
  if (!decode_transfer(request, q)) return false;
  GetNodeInfoResponse r;
  r.status = node_status(now_us, fc_.last_output());
  const FcVersion v = fc_version();
  r.software_version.major = v.major;
  r.software_version.minor = v.minor;
  if (v.vcs_commit_known) {
    r.software_version.optional_field_flags = SoftwareVersion::kOptionalFieldFlagVcsCommit;
    r.software_version.vcs_commit = v.vcs_commit;
  }
  for (size_t i = 0; i < kUniqueIdLen; ++i) r.hardware_version.unique_id[i] = unique_id_[i];
  r.name_len = sizeof kFcNodeName - 1;
  for (uint8_t i = 0; i < r.name_len; ++i) r.name[i] = kFcNodeName[i];
  ++counters_.node_info_requests;
  node_.respond(r, request);
  return true;
}

bool FcNode::answer_restart(const RxTransfer& request) {
  RestartNodeRequest q;
  if (!decode_transfer(request, q)) return false;
  ++counters_.restart_requests;
  // Never under way: a restart stops the thrusters' commands and the control law mid-flight.
  RestartNodeResponse r;
  r.ok = q.has_magic_number() && fc_.mode() == FlightMode::Disarmed;
  if (!r.ok) ++counters_.restarts_refused;
  // The flag only once the answer is on its way: the board's loop stops at the next poll of it.
  node_.respond(r, request);
  if (r.ok) restart_requested_ = true;
  return true;
}

}  // namespace quv::fw
