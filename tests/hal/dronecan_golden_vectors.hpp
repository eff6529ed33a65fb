#pragma once
// Golden vectors for the DroneCAN codec tests.
//
// Source: DroneCAN facts file (/work/shared/facts/dronecan.md), vectors generated with pydronecan
// (transport.Transfer.to_frames() on the DSDL snapshot, cross-checked there by a second encoder
// and, for the last row of §1.7, by a real trace in the spec). Every vector of §1.6 and §1.7 is
// here, plus the signature/seed table of §1.2, the CRC check values of §1.5 and the worked CAN
// IDs of §1.3. Copied by hand; do not "fix" a value here to make a test pass.
#include <cstddef>
#include <cstdint>

namespace quv::dronecan::golden {

struct Frame {
  std::uint32_t can_id;
  std::uint8_t len;
  std::uint8_t data[8];
};

// ---- §1.5 CRC check values (CRC-16-CCITT-FALSE) -----------------------------------------------
inline constexpr char kCrcCheckInput[] = "123456789";
inline constexpr std::uint16_t kCrcCheck123456789 = 0x29B1;
inline constexpr char kCrcPartialInput[] = "123";
inline constexpr std::uint16_t kCrcAfter123 = 0x5BCE;

// ---- §1.2 signatures and CRC seeds -------------------------------------------------------------
struct SignatureRow {
  const char* full_name;
  std::uint16_t data_type_id;
  std::uint64_t signature;
  std::uint16_t crc_seed;
  unsigned max_bits;
};
inline constexpr SignatureRow kSignatureTable[] = {
    {"uavcan.equipment.esc.RawCommand", 1030, 0x217F5C87D7EC951Dull, 0xE4B8, 285},
    {"uavcan.equipment.esc.RPMCommand", 1031, 0xCE0F9F621CF7E70Bull, 0xF8B4, 365},
    {"uavcan.equipment.esc.Status", 1034, 0xA9AF28AEA2FBB254ull, 0x1591, 110},
    {"uavcan.equipment.esc.StatusExtended", 1036, 0x02DC203C50960EDCull, 0xE786, 56},
    {"uavcan.protocol.NodeStatus", 341, 0x0F0868D0C1A7C6F1ull, 0xBE5F, 56},
    {"uavcan.equipment.actuator.ArrayCommand", 1010, 0xD8A7486238EC3AF3ull, 0x5E37, 484},
};
// §1.1: the normalised text given for RawCommand.
inline constexpr char kRawCommandNormalized[] = "uavcan.equipment.esc.RawCommand\nsaturated int14[<=20] cmd";

// ---- §1.3 worked CAN IDs -----------------------------------------------------------------------
inline constexpr std::uint32_t kIdRawCommandPrio0Node1 = 0x00040601;
inline constexpr std::uint32_t kIdRawCommandPrio7Node10 = 0x0704060A;
inline constexpr std::uint32_t kIdNodeStatusPrio31Node1 = 0x1F015501;

// ---- §1.6 bit packing --------------------------------------------------------------------------
// "Byte-aligned multiples of 8 bits are plain little-endian (uint32 0x12345678 gives 78 56 34 12)."
inline constexpr std::uint32_t kUint32Value = 0x12345678;
inline constexpr std::uint8_t kUint32Bytes[4] = {0x78, 0x56, 0x34, 0x12};
// "NodeStatus byte 4, health(2) | mode(3) | sub_mode(3): WARNING + INITIALIZATION gives 0x48."
inline constexpr std::uint8_t kNodeStatusWarningInitByte4 = 0x48;
// Worked derivation: RawCommand cmd = [0, 1000, -1000, 8191] -> 00 03 A0 31 8F 3F DF.
inline constexpr std::int16_t kRawDerivationCmd[4] = {0, 1000, -1000, 8191};
inline constexpr std::uint8_t kRawDerivationPayload[7] = {0x00, 0x03, 0xA0, 0x31, 0x8F, 0x3F, 0xDF};
// The 14-bit two's complement of -1000 given there.
inline constexpr std::uint16_t kMinus1000As14Bit = 0x3C18;

// ---- §1.7 frames -------------------------------------------------------------------------------
// RawCommand, prio 0, src 1.
struct RawCommandRow {
  std::int16_t cmd[4];
  std::uint8_t transfer_id;
  Frame frame;
};
inline constexpr RawCommandRow kRawCommandRows[] = {
    {{0, 1000, -1000, 8191}, 0, {0x00040601, 8, {0x00, 0x03, 0xA0, 0x31, 0x8F, 0x3F, 0xDF, 0xC0}}},
    {{8191, 8191, 8191, 8191}, 5, {0x00040601, 8, {0xFF, 0x7F, 0xFD, 0xFF, 0xF7, 0xFF, 0xDF, 0xC5}}},
    {{1, 2, 3, 4}, 1, {0x00040601, 8, {0x01, 0x00, 0x08, 0x00, 0x30, 0x01, 0x00, 0xC1}}},
    {{-8192, 0, 0, 0}, 1, {0x00040601, 8, {0x00, 0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC1}}},
};
inline constexpr std::uint8_t kRawCommandPriority = 0;
inline constexpr std::uint8_t kRawCommandSource = 1;

// RPMCommand [1000, 2000, -1500, 0], prio 0, src 1, TID 2.
inline constexpr std::uint16_t kRpmDataTypeId = 1031;
inline constexpr std::uint64_t kRpmSignature = 0xCE0F9F621CF7E70Bull;
inline constexpr std::uint16_t kRpmCrcSeed = 0xF8B4;
inline constexpr std::int32_t kRpmValues[4] = {1000, 2000, -1500, 0};
inline constexpr std::uint8_t kRpmPayload[9] = {0xE8, 0x03, 0x34, 0x01, 0xC2, 0x4F, 0xAC, 0x00, 0x00};
inline constexpr std::uint16_t kRpmCrc = 0xF7E4;
inline constexpr std::uint8_t kRpmPriority = 0;
inline constexpr std::uint8_t kRpmSource = 1;
inline constexpr std::uint8_t kRpmTransferId = 2;
inline constexpr Frame kRpmFrames[2] = {
    {0x00040701, 8, {0xE4, 0xF7, 0xE8, 0x03, 0x34, 0x01, 0xC2, 0x82}},
    {0x00040701, 5, {0x4F, 0xAC, 0x00, 0x00, 0x62}},
};

// NodeStatus, prio 16, src 1, TID 3 (both rows).
struct NodeStatusRow {
  std::uint32_t uptime_sec;
  std::uint8_t health;
  std::uint8_t mode;
  std::uint8_t sub_mode;
  std::uint16_t vendor_specific_status_code;
  Frame frame;
};
inline constexpr NodeStatusRow kNodeStatusRows[] = {
    {1, 0 /*OK*/, 0 /*OPERATIONAL*/, 0, 0, {0x10015501, 8, {0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC3}}},
    {0x12345678, 1 /*WARNING*/, 1 /*INITIALIZATION*/, 0, 0xABCD,
     {0x10015501, 8, {0x78, 0x56, 0x34, 0x12, 0x48, 0xCD, 0xAB, 0xC3}}},
};
inline constexpr std::uint8_t kNodeStatusPriority = 16;
inline constexpr std::uint8_t kNodeStatusSource = 1;
inline constexpr std::uint8_t kNodeStatusTransferId = 3;

// ESC Status err=0, V=16.0, I=2.5, T=300 K, rpm=1200, pwr=10 %, idx=2, prio 16, src 20, TID 7.
inline constexpr std::uint32_t kEscStatusErrorCount = 0;
inline constexpr float kEscStatusVoltage = 16.0f;
inline constexpr float kEscStatusCurrent = 2.5f;
inline constexpr float kEscStatusTemperature = 300.0f;
inline constexpr std::int32_t kEscStatusRpm = 1200;
inline constexpr std::uint8_t kEscStatusPowerPct = 10;
inline constexpr std::uint8_t kEscStatusIndex = 2;
inline constexpr std::uint8_t kEscStatusPayload[14] = {0x00, 0x00, 0x00, 0x00, 0x00, 0x4C, 0x00,
                                                       0x41, 0xB0, 0x5C, 0xB0, 0x04, 0x05, 0x08};
inline constexpr std::uint16_t kEscStatusCrc = 0x1F59;
inline constexpr std::uint8_t kEscStatusPriority = 16;
inline constexpr std::uint8_t kEscStatusSource = 20;
inline constexpr std::uint8_t kEscStatusTransferId = 7;
inline constexpr Frame kEscStatusFrames[3] = {
    {0x10040A14, 8, {0x59, 0x1F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x87}},
    {0x10040A14, 8, {0x4C, 0x00, 0x41, 0xB0, 0x5C, 0xB0, 0x04, 0x27}},
    {0x10040A14, 3, {0x05, 0x08, 0x47}},
};

// Spec trace (ch. 6 dynamic node ID log, t = 2.684 s): uavcan.protocol.dynamic_node_id.Allocation
// (DTID 1), prio 30, src 1. The facts file recomputed CRC16(seed(sig), payload) = 0xEF5C.
inline constexpr std::uint16_t kAllocationDataTypeId = 1;
inline constexpr std::uint64_t kAllocationSignature = 0x0B2A812620A11D40ull;
inline constexpr std::uint8_t kAllocationPriority = 30;
inline constexpr std::uint8_t kAllocationSource = 1;
inline constexpr std::uint8_t kAllocationPayload[13] = {0x00, 0x44, 0xC0, 0x8B, 0x63, 0x5E, 0x05,
                                                        0xF4, 0xBC, 0x83, 0x3B, 0x3A, 0x88};
inline constexpr std::uint16_t kAllocationCrc = 0xEF5C;
inline constexpr Frame kAllocationFrames[3] = {
    {0x1E000101, 8, {0x5C, 0xEF, 0x00, 0x44, 0xC0, 0x8B, 0x63, 0x81}},
    {0x1E000101, 8, {0x5E, 0x05, 0xF4, 0xBC, 0x83, 0x3B, 0x3A, 0x21}},
    {0x1E000101, 2, {0x88, 0x41}},
};
// Its transfer ID, as the tail bytes 0x81 / 0x21 / 0x41 carry it.
inline constexpr std::uint8_t kAllocationTransferId = 1;

}  // namespace quv::dronecan::golden
