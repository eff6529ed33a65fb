// Every service decoder (hal/dronecan/services/), requests and responses, decode -> encode ->
// decode (round_trip.hpp). The first byte picks the type, the rest is its payload.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/param_value.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "round_trip.hpp"

namespace quv::fuzz {

using namespace quv::dronecan;

namespace {

void same_value(const char* name, const ParamValue& a, const ParamValue& b, Differ& d) {
  d.eq(name, a.tag, b.tag);
  switch (a.tag) {  // only the field the tag names is on the wire
    case ParamValue::Tag::kInteger: d.eq(name, a.integer_value, b.integer_value); break;
    case ParamValue::Tag::kReal: d.eq(name, a.real_value, b.real_value); break;
    case ParamValue::Tag::kBoolean: d.eq(name, a.boolean_value, b.boolean_value); break;
    case ParamValue::Tag::kString:
      d.eq(name, a.string_len <= ParamValue::kMaxStringLen, true);
      d.eq(name, a.string_len, b.string_len);
      d.array(name, a.string_value, b.string_value, a.string_len <= ParamValue::kMaxStringLen ? a.string_len : 0);
      break;
    case ParamValue::Tag::kEmpty: break;
    default: d.eq("a tag beyond the union's five", true, false);
  }
}

void same_numeric(const char* name, const ParamNumericValue& a, const ParamNumericValue& b, Differ& d) {
  d.eq(name, a.tag, b.tag);
  switch (a.tag) {
    case ParamNumericValue::Tag::kInteger: d.eq(name, a.integer_value, b.integer_value); break;
    case ParamNumericValue::Tag::kReal: d.eq(name, a.real_value, b.real_value); break;
    case ParamNumericValue::Tag::kEmpty: break;
    default: d.eq("a tag beyond the union's three", true, false);
  }
}

void same_name(const std::uint8_t len_a, const char* a, std::uint8_t len_b, const char* b, std::size_t max, Differ& d) {
  d.eq("name_len within its maximum", len_a <= max, true);
  d.eq("name_len", len_a, len_b);
  d.array("name", a, b, len_a <= max ? len_a : 0);
}

}  // namespace

template <> void same_message(const GetNodeInfoRequest&, const GetNodeInfoRequest&, Differ&) {}
template <> void same_message(const GetNodeInfoResponse& a, const GetNodeInfoResponse& b, Differ& d) {
  d.eq("status.uptime_sec", a.status.uptime_sec, b.status.uptime_sec);
  d.eq("status.health", a.status.health, b.status.health);
  d.eq("status.mode", a.status.mode, b.status.mode);
  d.eq("status.sub_mode", a.status.sub_mode, b.status.sub_mode);
  d.eq("status.vendor_specific_status_code", a.status.vendor_specific_status_code,
       b.status.vendor_specific_status_code);
  const SoftwareVersion &sa = a.software_version, &sb = b.software_version;
  d.eq("software_version.major", sa.major, sb.major);
  d.eq("software_version.minor", sa.minor, sb.minor);
  d.eq("software_version.optional_field_flags", sa.optional_field_flags, sb.optional_field_flags);
  d.eq("software_version.vcs_commit", sa.vcs_commit, sb.vcs_commit);
  d.eq("software_version.image_crc", sa.image_crc, sb.image_crc);
  const HardwareVersion &ha = a.hardware_version, &hb = b.hardware_version;
  d.eq("hardware_version.major", ha.major, hb.major);
  d.eq("hardware_version.minor", ha.minor, hb.minor);
  d.array("hardware_version.unique_id", ha.unique_id, hb.unique_id, HardwareVersion::kUniqueIdLen);
  d.eq("hardware_version.certificate_len", ha.certificate_len, hb.certificate_len);
  d.array("hardware_version.certificate_of_authenticity", ha.certificate_of_authenticity,
          hb.certificate_of_authenticity, ha.certificate_len);
  same_name(a.name_len, a.name, b.name_len, b.name, GetNodeInfoResponse::kMaxNameLen, d);
}
template <> void same_message(const RestartNodeRequest& a, const RestartNodeRequest& b, Differ& d) {
  d.eq("magic_number", a.magic_number, b.magic_number);
}
template <> void same_message(const RestartNodeResponse& a, const RestartNodeResponse& b, Differ& d) {
  d.eq("ok", a.ok, b.ok);
}
template <> void same_message(const ParamExecuteOpcodeRequest& a, const ParamExecuteOpcodeRequest& b, Differ& d) {
  d.eq("opcode", a.opcode, b.opcode);
  d.eq("argument", a.argument, b.argument);
}
template <> void same_message(const ParamExecuteOpcodeResponse& a, const ParamExecuteOpcodeResponse& b, Differ& d) {
  d.eq("argument", a.argument, b.argument);
  d.eq("ok", a.ok, b.ok);
}
template <> void same_message(const ParamGetSetRequest& a, const ParamGetSetRequest& b, Differ& d) {
  d.eq("index", a.index, b.index);
  same_value("value", a.value, b.value, d);
  same_name(a.name_len, a.name, b.name_len, b.name, ParamGetSetRequest::kMaxNameLen, d);
}
template <> void same_message(const ParamGetSetResponse& a, const ParamGetSetResponse& b, Differ& d) {
  same_value("value", a.value, b.value, d);
  same_value("default_value", a.default_value, b.default_value, d);
  same_numeric("max_value", a.max_value, b.max_value, d);
  same_numeric("min_value", a.min_value, b.min_value, d);
  same_name(a.name_len, a.name, b.name_len, b.name, ParamGetSetResponse::kMaxNameLen, d);
}

}  // namespace quv::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace quv::fuzz;
  if (size < 1) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 8) {
    case 0: round_trip<GetNodeInfoRequest>(p, n, "GetNodeInfoRequest"); break;
    case 1: round_trip<GetNodeInfoResponse>(p, n, "GetNodeInfoResponse"); break;
    case 2: round_trip<RestartNodeRequest>(p, n, "RestartNodeRequest"); break;
    case 3: round_trip<RestartNodeResponse>(p, n, "RestartNodeResponse"); break;
    case 4: round_trip<ParamExecuteOpcodeRequest>(p, n, "ParamExecuteOpcodeRequest"); break;
    case 5: round_trip<ParamExecuteOpcodeResponse>(p, n, "ParamExecuteOpcodeResponse"); break;
    case 6: round_trip<ParamGetSetRequest>(p, n, "ParamGetSetRequest"); break;
    default: round_trip<ParamGetSetResponse>(p, n, "ParamGetSetResponse"); break;
  }
  return 0;
}
