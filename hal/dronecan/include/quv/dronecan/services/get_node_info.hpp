#pragma once
// uavcan.protocol.GetNodeInfo (service type 1): who a node is, "highly recommended" for every node
// (spec ch. 6, "Node discovery"). The request is empty; the response is byte-aligned throughout:
//   NodeStatus status                   7 bytes (messages/node_status.hpp)
//   SoftwareVersion software_version    15 bytes: uint8 major, uint8 minor, uint8 optional_field_flags,
//                                       uint32 vcs_commit, uint64 image_crc
//   HardwareVersion hardware_version    19 + n bytes: uint8 major, uint8 minor, uint8[16] unique_id,
//                                       uint8[<=255] certificate_of_authenticity (its 8-bit length
//                                       first: it is not the last field of the top-level type)
//   uint8[<=80] name                    the last field: a tail array, no length
// Up to 7 + 15 + 19 + 255 + 80 = 376 bytes, a 54-frame transfer (libcanard's 377 counts the tail
// array's 7-bit length, which the wire leaves out): LargeReceiver receives it, Receiver cannot.
// The name is "human readable non-empty ASCII", a reversed internet domain name such as
// "com.manufacturer.project.product"; neither rule is checked here.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/messages/node_status.hpp"

namespace quv::dronecan {

/// uavcan.protocol.SoftwareVersion (nested).
struct SoftwareVersion {
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.SoftwareVersion\n"
      "saturated uint8 major\n"
      "saturated uint8 minor\n"
      "saturated uint8 optional_field_flags\n"
      "saturated uint32 vcs_commit\n"
      "saturated uint64 image_crc";
  static constexpr std::uint64_t kSignature = 0xDD46FD376527FEA1ull;
  static constexpr std::uint8_t kOptionalFieldFlagVcsCommit = 1;
  static constexpr std::uint8_t kOptionalFieldFlagImageCrc = 2;

  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t optional_field_flags = 0;  // which of the two below are set
  std::uint32_t vcs_commit = 0;           // e.g. the git short hash
  std::uint64_t image_crc = 0;            // CRC-64-WE of the firmware image
};
static_assert(dsdl_signature(SoftwareVersion::kNormalizedDsdl) == SoftwareVersion::kSignature);

/// uavcan.protocol.HardwareVersion (nested).
struct HardwareVersion {
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.HardwareVersion\n"
      "saturated uint8 major\n"
      "saturated uint8 minor\n"
      "saturated uint8[16] unique_id\n"
      "saturated uint8[<=255] certificate_of_authenticity";
  static constexpr std::uint64_t kSignature = 0x0AD5C4C933F4A0C4ull;
  static constexpr std::size_t kUniqueIdLen = 16;
  static constexpr std::size_t kMaxCertificateLen = 255;

  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t unique_id[kUniqueIdLen] = {};  // all zeros: undefined
  std::uint8_t certificate_len = 0;
  std::uint8_t certificate_of_authenticity[kMaxCertificateLen] = {};
};
static_assert(dsdl_signature(HardwareVersion::kNormalizedDsdl) == HardwareVersion::kSignature);

struct GetNodeInfo {
  static constexpr std::uint8_t kServiceTypeId = 1;
  static constexpr std::uint64_t kSignature = 0xEE468A8121C46A9Eull;
  // The empty request leaves "---" right after the name (pydronecan folds the blank lines).
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.GetNodeInfo\n"
      "---\n"
      "uavcan.protocol.NodeStatus status\n"
      "uavcan.protocol.SoftwareVersion software_version\n"
      "uavcan.protocol.HardwareVersion hardware_version\n"
      "saturated uint8[<=80] name";
};
static_assert(dsdl_signature_extend(dsdl_signature_extend(dsdl_signature_extend(dsdl_signature(GetNodeInfo::kNormalizedDsdl),
                                                                                NodeStatus::kSignature),
                                                          SoftwareVersion::kSignature),
                                    HardwareVersion::kSignature) == GetNodeInfo::kSignature);

struct GetNodeInfoRequest {
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint16_t kDataTypeId = GetNodeInfo::kServiceTypeId;
  static constexpr std::uint64_t kSignature = GetNodeInfo::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 0;  // a single frame of only its tail byte
};

struct GetNodeInfoResponse {
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint16_t kDataTypeId = GetNodeInfo::kServiceTypeId;
  static constexpr std::uint64_t kSignature = GetNodeInfo::kSignature;
  static constexpr std::size_t kMaxNameLen = 80;
  static constexpr std::size_t kMaxPayloadLen = 376;

  NodeStatus status;
  SoftwareVersion software_version;
  HardwareVersion hardware_version;
  std::uint8_t name_len = 0;
  char name[kMaxNameLen] = {};
};

/// Always true with out_len 0 (the request has no fields; `buf` may be null).
bool encode(const GetNodeInfoRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// True for any payload: the request has no fields, extra bytes are ignored as for every type.
bool decode(const std::uint8_t* payload, std::size_t len, GetNodeInfoRequest& msg);
/// False if name_len > 80 or the buffer is too short.
bool encode(const GetNodeInfoResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload ends before the name (or inside the certificate), or more than 80 bytes
/// of name are left.
bool decode(const std::uint8_t* payload, std::size_t len, GetNodeInfoResponse& msg);

class BitWriter;
class BitReader;
/// The nested versions at the writer's (reader's) position; false once out of room.
bool write_nested(BitWriter& w, const SoftwareVersion& v);
bool read_nested(BitReader& r, SoftwareVersion& v);
bool write_nested(BitWriter& w, const HardwareVersion& v);
bool read_nested(BitReader& r, HardwareVersion& v);

}  // namespace quv::dronecan
