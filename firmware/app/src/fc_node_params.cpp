// FcNode's answers to uavcan.protocol.param.GetSet and param.ExecuteOpcode: the parameter table
// (fc_params.hpp) read and written while disarmed, saved and erased through the board's
// ParamStore. A set that is not taken is answered with the value that stands, as DroneCAN tools
// expect (they read the answer back to see what the node did); FcNodeCounters says how many.
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/fc_params.hpp"

namespace quv::fw {

using namespace quv::dronecan;

namespace {

void fill_response(const FcParam& p, const FcConfig& now, ParamGetSetResponse& r) {
  r.value = read_fc_param(p, now);
  r.default_value = read_fc_param(p, fc_config_defaults());
  r.min_value = fc_param_min(p);
  r.max_value = fc_param_max(p);
  size_t n = 0;
  while (p.name[n] != '\0' && n < ParamGetSetResponse::kMaxNameLen) {
    r.name[n] = p.name[n];
    ++n;
  }
  r.name_len = static_cast<uint8_t>(n);
}

}  // namespace

bool FcNode::answer_param(const RxTransfer& request) {
  ParamGetSetRequest q;
  if (!decode_transfer(request, q)) return false;
  ++counters_.param_requests;
  // By name when one is given; by index only to list them (the spec's rule).
  const FcParam* p = q.name_len != 0 ? find_fc_param(q.name, q.name_len) : fc_param_at(q.index);
  ParamGetSetResponse r;  // an empty name: no such parameter
  if (p) {
    if (q.value.tag != ParamValue::Tag::kEmpty) {
      ++counters_.param_sets;
      // Written in place (a bad value leaves cfg_ as it was): no second FcConfig on the stack.
      if (!fc_.configurable() || write_fc_param(*p, q.value, cfg_) != FcParamError::kNone)
        ++counters_.param_sets_refused;
      else
        fc_.reconfigure(cfg_);  // configurable: taken
    }
    fill_response(*p, cfg_, r);
  }
  node_.respond(r, request);
  return true;
}

bool FcNode::answer_param_opcode(const RxTransfer& request) {
  ParamExecuteOpcodeRequest q;
  if (!decode_transfer(request, q)) return false;
  ++counters_.opcode_requests;
  ParamExecuteOpcodeResponse r;
  // Disarmed only: writing flash stalls the core for milliseconds, and nothing in flight needs it.
  if (param_store_ != nullptr && fc_.configurable()) {
    if (q.opcode == ParamExecuteOpcode::kOpcodeSave) r.ok = param_store_->save(cfg_);
    else if (q.opcode == ParamExecuteOpcode::kOpcodeErase) r.ok = param_store_->erase();
  }
  if (!r.ok) ++counters_.opcodes_refused;
  node_.respond(r, request);
  return true;
}

}  // namespace quv::fw
