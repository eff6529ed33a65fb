#pragma once
// The 29-bit CAN ID of DroneCAN frames and the tail byte (spec ch. 4.1 "ID field", "Payload";
// facts §1.3, §1.4).
//
//   message:    prio[28..24] | data type ID[23..8]                          | 0[7] | src[6..0]
//   anonymous:  prio[28..24] | discriminator[23..10] | dtid & 3 [9..8]      | 0[7] | 0
//   service:    prio[28..24] | service type ID[23..16] | request[15] | dest[14..8] | 1[7] | src[6..0]
//   tail byte:  SOT[7] | EOT[6] | toggle[5] | transfer ID[4..0]
//
// The builders mask each argument to its field width; validating it is the caller's job (the
// transmitter does). The ID is the bare 29-bit number; hal::CanFrame::extended carries the flag.
#include <cstdint>

namespace quv::dronecan {

inline constexpr std::uint8_t kPriorityHighest = 0;
inline constexpr std::uint8_t kPriorityHigh = 8;
inline constexpr std::uint8_t kPriorityMedium = 16;
inline constexpr std::uint8_t kPriorityLow = 24;
inline constexpr std::uint8_t kPriorityLowest = 31;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kTransferIdMask = 31;

enum class TransferKind : std::uint8_t {
  kMessage,
  kAnonymousMessage,  // source node 0; only single-frame, used by dynamic node ID allocation
  kServiceRequest,
  kServiceResponse,
};

struct CanIdFields {
  TransferKind kind = TransferKind::kMessage;
  std::uint8_t priority = 0;
  std::uint16_t data_type_id = 0;     // message type ID; for anonymous frames only its low 2 bits;
                                      // for services the 8-bit service type ID
  std::uint8_t source_node_id = 0;    // 0 for anonymous messages
  std::uint8_t destination_node_id = 0;  // services only
  std::uint16_t discriminator = 0;    // anonymous messages only (14 bits)
};

constexpr std::uint32_t make_message_can_id(std::uint8_t priority, std::uint16_t data_type_id,
                                            std::uint8_t source_node_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) | (static_cast<std::uint32_t>(data_type_id) << 8) |
         (source_node_id & 0x7Fu);
}

constexpr std::uint32_t make_anonymous_can_id(std::uint8_t priority, std::uint16_t discriminator,
                                              std::uint16_t data_type_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) |
         (static_cast<std::uint32_t>(discriminator & 0x3FFFu) << 10) |
         (static_cast<std::uint32_t>(data_type_id & 0x3u) << 8);
}

constexpr std::uint32_t make_service_can_id(std::uint8_t priority, std::uint8_t service_type_id, bool request,
                                            std::uint8_t destination_node_id, std::uint8_t source_node_id) {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) | (static_cast<std::uint32_t>(service_type_id) << 16) |
         (request ? (1u << 15) : 0u) | (static_cast<std::uint32_t>(destination_node_id & 0x7Fu) << 8) | (1u << 7) |
         (source_node_id & 0x7Fu);
}

inline constexpr std::uint8_t kMaxServiceTypeId = 255;  // service type IDs are 8 bits

/// The service bit (1 for service frames) and, in a service frame, the request bit.
inline constexpr std::uint32_t kCanIdServiceBit = 1u << 7;
inline constexpr std::uint32_t kCanIdRequestBit = 1u << 15;

constexpr bool is_service(TransferKind kind) {
  return kind == TransferKind::kServiceRequest || kind == TransferKind::kServiceResponse;
}

// Keys the receiver compares instead of parsed fields: one 32-bit compare per slot or type.
//  * The transfer descriptor (data type, kind, source, destination; spec ch. 4.1) of a frame is its
//    CAN ID without the priority: message: dtid | 0 | src; service: stid | request | dest | 1 | src.
//    The service bit keeps the two forms apart, and it is never 0 (a message has a source).
//  * The data type key is the descriptor without the nodes: the type ID, the service bit and, for a
//    service, the request bit; data_type_key() makes the same key from a registration.
inline constexpr std::uint32_t kDescriptorKeyMask = 0x00FFFFFFu;
inline constexpr std::uint32_t kMessageTypeKeyMask = 0x00FFFF00u;  // bit 7 is 0 in a message frame
inline constexpr std::uint32_t kServiceTypeKeyMask = 0x00FF8080u;

constexpr std::uint32_t transfer_descriptor_key(std::uint32_t can_id) { return can_id & kDescriptorKeyMask; }

constexpr std::uint32_t frame_data_type_key(std::uint32_t can_id) {
  return (can_id & kCanIdServiceBit) != 0 ? can_id & kServiceTypeKeyMask : can_id & kMessageTypeKeyMask;
}

/// The key of a message type or of one direction of a service type (the ID masked to its field).
constexpr std::uint32_t data_type_key(TransferKind kind, std::uint16_t data_type_id) {
  if (!is_service(kind)) return static_cast<std::uint32_t>(data_type_id) << 8;
  return (static_cast<std::uint32_t>(data_type_id & 0xFFu) << 16) |
         (kind == TransferKind::kServiceRequest ? kCanIdRequestBit : 0u) | kCanIdServiceBit;
}

constexpr CanIdFields parse_can_id(std::uint32_t can_id) {
  CanIdFields f;
  f.priority = static_cast<std::uint8_t>((can_id >> 24) & 0x1Fu);
  f.source_node_id = static_cast<std::uint8_t>(can_id & 0x7Fu);
  if ((can_id & kCanIdServiceBit) != 0) {
    f.kind = (can_id & kCanIdRequestBit) != 0 ? TransferKind::kServiceRequest : TransferKind::kServiceResponse;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 16) & 0xFFu);
    f.destination_node_id = static_cast<std::uint8_t>((can_id >> 8) & 0x7Fu);
  } else if (f.source_node_id == 0) {
    f.kind = TransferKind::kAnonymousMessage;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 8) & 0x3u);
    f.discriminator = static_cast<std::uint16_t>((can_id >> 10) & 0x3FFFu);
  } else {
    f.kind = TransferKind::kMessage;
    f.data_type_id = static_cast<std::uint16_t>((can_id >> 8) & 0xFFFFu);
  }
  return f;
}

// The tail byte: start of transfer, end of transfer, toggle, then the 5-bit transfer ID.
inline constexpr std::uint8_t kTailStartBit = 0x80u;
inline constexpr std::uint8_t kTailEndBit = 0x40u;
inline constexpr std::uint8_t kTailToggleBit = 0x20u;

struct TailByte {
  bool start_of_transfer = false;
  bool end_of_transfer = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;
};

constexpr std::uint8_t make_tail_byte(bool start_of_transfer, bool end_of_transfer, bool toggle,
                                      std::uint8_t transfer_id) {
  return static_cast<std::uint8_t>((start_of_transfer ? kTailStartBit : 0u) | (end_of_transfer ? kTailEndBit : 0u) |
                                   (toggle ? kTailToggleBit : 0u) | (transfer_id & kTransferIdMask));
}

constexpr TailByte parse_tail_byte(std::uint8_t tail) {
  TailByte t;
  t.start_of_transfer = (tail & kTailStartBit) != 0;
  t.end_of_transfer = (tail & kTailEndBit) != 0;
  t.toggle = (tail & kTailToggleBit) != 0;
  t.transfer_id = static_cast<std::uint8_t>(tail & kTransferIdMask);
  return t;
}

/// How far `to` is ahead of `from` on the 5-bit transfer-ID circle, 0..31.
constexpr std::uint8_t transfer_id_forward_distance(std::uint8_t from, std::uint8_t to) {
  return static_cast<std::uint8_t>((to - from) & kTransferIdMask);
}

}  // namespace quv::dronecan
