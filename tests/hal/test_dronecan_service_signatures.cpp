// The service types' signatures from their DSDL: each definition below (the field lines of the
// dronecan/DSDL files as the spec lists them, comments left out, constants kept) normalised by
// dsdl_normalize must give the header's kNormalizedDsdl, and with its nested types' signatures the
// 64-bit constant of the generated headers (dronecan_dsdlc, libcanard users; written here, not
// taken from our headers). A service's signature covers the request, "---" and the response.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/dsdl_normalize.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/param_value.hpp"
#include "quv/dronecan/services/restart_node.hpp"

namespace quv::dronecan {
namespace {

// The constants of the generated headers (UAVCAN_PROTOCOL_..._SIGNATURE).
constexpr std::uint64_t kGetNodeInfoSignature = 0xEE468A8121C46A9Eull;
constexpr std::uint64_t kGetSetSignature = 0xA7B622F939D1A4D5ull;
constexpr std::uint64_t kExecuteOpcodeSignature = 0x3B131AC5EB69D2CDull;
constexpr std::uint64_t kRestartNodeSignature = 0x569E05394A3017F0ull;
constexpr std::uint64_t kValueSignature = 0x29F14BF484727267ull;

struct Normalized {
  bool ok = false;
  std::string text;
  std::size_t nested = 0;
  bool service = false;
};

Normalized normalize(const char* full_name, const char* source) {
  char out[2048];
  const DsdlNormalizeResult r = dsdl_normalize(full_name, std::strlen(full_name), source, std::strlen(source), out, sizeof out);
  Normalized n;
  n.ok = r.ok;
  if (r.ok) n.text.assign(out, r.length);
  n.nested = r.nested_fields;
  n.service = r.is_service;
  return n;
}

constexpr char kEmptySource[] = "";
constexpr char kValueSource[] =
    "@union\n"
    "Empty empty\n"
    "int64        integer_value\n"
    "float32      real_value\n"
    "uint8        boolean_value\n"
    "uint8[<=128] string_value\n";
constexpr char kNumericValueSource[] =
    "@union\n"
    "Empty empty\n"
    "int64   integer_value\n"
    "float32 real_value\n";
constexpr char kGetSetSource[] =
    "uint13 index\n"
    "Value value\n"
    "uint8[<=92] name\n"
    "---\n"
    "void5\n"
    "Value value\n"
    "void5\n"
    "Value default_value\n"
    "void6\n"
    "NumericValue max_value\n"
    "void6\n"
    "NumericValue min_value\n"
    "uint8[<=92] name\n";
constexpr char kExecuteOpcodeSource[] =
    "uint8 OPCODE_SAVE  = 0\n"
    "uint8 OPCODE_ERASE = 1\n"
    "uint8 opcode\n"
    "int48 argument\n"
    "---\n"
    "int48 argument\n"
    "bool ok\n";
constexpr char kRestartNodeSource[] =
    "uint40 MAGIC_NUMBER = 0xACCE551B1E\n"
    "uint40 magic_number\n"
    "---\n"
    "bool ok\n";
constexpr char kSoftwareVersionSource[] =
    "uint8 major\n"
    "uint8 minor\n"
    "uint8 OPTIONAL_FIELD_FLAG_VCS_COMMIT = 1\n"
    "uint8 OPTIONAL_FIELD_FLAG_IMAGE_CRC  = 2\n"
    "uint8 optional_field_flags\n"
    "uint32 vcs_commit\n"
    "uint64 image_crc\n";
constexpr char kHardwareVersionSource[] =
    "uint8 major\n"
    "uint8 minor\n"
    "uint8[16] unique_id\n"
    "uint8[<=255] certificate_of_authenticity\n";
constexpr char kGetNodeInfoSource[] =
    "#\n# Full node info request.\n#\n"
    "---\n"
    "NodeStatus status\n"
    "SoftwareVersion software_version\n"
    "HardwareVersion hardware_version\n"
    "uint8[<=80] name\n";

TEST(DroneCanServiceSignatures, NestedParamTypes) {
  const Normalized empty = normalize("uavcan.protocol.param.Empty", kEmptySource);
  ASSERT_TRUE(empty.ok);
  EXPECT_EQ(empty.text, ParamEmpty::kNormalizedDsdl);
  const Normalized value = normalize("uavcan.protocol.param.Value", kValueSource);
  ASSERT_TRUE(value.ok);
  EXPECT_EQ(value.text, ParamValue::kNormalizedDsdl);
  EXPECT_EQ(value.nested, 1u);
  const std::uint64_t empty_sig = dsdl_signature(empty.text.data(), empty.text.size());
  EXPECT_EQ(dsdl_signature_extend(dsdl_signature(value.text.data(), value.text.size()), empty_sig), kValueSignature);
  EXPECT_EQ(ParamValue::kSignature, kValueSignature);
  const Normalized numeric = normalize("uavcan.protocol.param.NumericValue", kNumericValueSource);
  ASSERT_TRUE(numeric.ok);
  EXPECT_EQ(numeric.text, ParamNumericValue::kNormalizedDsdl);
  EXPECT_EQ(dsdl_signature_extend(dsdl_signature(numeric.text.data(), numeric.text.size()), empty_sig),
            ParamNumericValue::kSignature);
}

TEST(DroneCanServiceSignatures, GetSet) {
  const Normalized n = normalize("uavcan.protocol.param.GetSet", kGetSetSource);
  ASSERT_TRUE(n.ok);
  EXPECT_TRUE(n.service);
  EXPECT_EQ(n.text, ParamGetSet::kNormalizedDsdl);
  ASSERT_EQ(n.nested, 5u);  // value; value, default_value, max_value, min_value
  std::uint64_t sig = dsdl_signature(n.text.data(), n.text.size());
  for (std::uint64_t nested : {kValueSignature, kValueSignature, kValueSignature, ParamNumericValue::kSignature,
                               ParamNumericValue::kSignature})
    sig = dsdl_signature_extend(sig, nested);
  EXPECT_EQ(sig, kGetSetSignature);
  EXPECT_EQ(ParamGetSetRequest::kSignature, kGetSetSignature);
  EXPECT_EQ(ParamGetSetResponse::kSignature, kGetSetSignature);
  EXPECT_EQ(ParamGetSetRequest::kDataTypeId, 11);
}

TEST(DroneCanServiceSignatures, ExecuteOpcodeAndRestartNode) {
  const Normalized e = normalize("uavcan.protocol.param.ExecuteOpcode", kExecuteOpcodeSource);
  ASSERT_TRUE(e.ok);
  EXPECT_EQ(e.text, ParamExecuteOpcode::kNormalizedDsdl);
  EXPECT_EQ(e.nested, 0u);
  EXPECT_EQ(dsdl_signature(e.text.data(), e.text.size()), kExecuteOpcodeSignature);
  EXPECT_EQ(ParamExecuteOpcodeRequest::kSignature, kExecuteOpcodeSignature);
  EXPECT_EQ(ParamExecuteOpcodeResponse::kDataTypeId, 10);
  const Normalized r = normalize("uavcan.protocol.RestartNode", kRestartNodeSource);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.text, RestartNode::kNormalizedDsdl);
  EXPECT_EQ(dsdl_signature(r.text.data(), r.text.size()), kRestartNodeSignature);
  EXPECT_EQ(RestartNodeResponse::kSignature, kRestartNodeSignature);
  EXPECT_EQ(RestartNodeRequest::kDataTypeId, 5);
}

TEST(DroneCanServiceSignatures, GetNodeInfo) {
  const Normalized sw = normalize("uavcan.protocol.SoftwareVersion", kSoftwareVersionSource);
  const Normalized hw = normalize("uavcan.protocol.HardwareVersion", kHardwareVersionSource);
  ASSERT_TRUE(sw.ok && hw.ok);
  EXPECT_EQ(sw.text, SoftwareVersion::kNormalizedDsdl);
  EXPECT_EQ(hw.text, HardwareVersion::kNormalizedDsdl);
  const Normalized g = normalize("uavcan.protocol.GetNodeInfo", kGetNodeInfoSource);
  ASSERT_TRUE(g.ok);
  EXPECT_TRUE(g.service);
  // The empty request: the name, then "---" (pydronecan folds the blank lines between them).
  EXPECT_EQ(g.text, GetNodeInfo::kNormalizedDsdl);
  ASSERT_EQ(g.nested, 3u);
  std::uint64_t sig = dsdl_signature(g.text.data(), g.text.size());
  sig = dsdl_signature_extend(sig, NodeStatus::kSignature);
  sig = dsdl_signature_extend(sig, dsdl_signature(sw.text.data(), sw.text.size()));
  sig = dsdl_signature_extend(sig, dsdl_signature(hw.text.data(), hw.text.size()));
  EXPECT_EQ(sig, kGetNodeInfoSignature);
  EXPECT_EQ(GetNodeInfoResponse::kSignature, kGetNodeInfoSignature);
  // dronecan_dsdljs's getDsdlSignature() of GetNodeInfo: the CRC of the text alone.
  EXPECT_EQ(dsdl_signature(GetNodeInfo::kNormalizedDsdl), 12109555533872359045ull);
}

}  // namespace
}  // namespace quv::dronecan
