#pragma once
// One CAN frame as a packet between the processes of a local bus (hal/local_bus/README.md,
// "The packet"). Pure functions: the port (local_bus_port.hpp) moves the bytes.
#include <cstddef>
#include <cstdint>

#include "quv/hal/can_frame.hpp"

namespace quv::hal::local_bus {

inline constexpr uint8_t kMagic0 = 'Q', kMagic1 = 'L', kVersion = 1;
inline constexpr size_t kHeaderBytes = 13;
inline constexpr size_t kMaxPacketBytes = kHeaderBytes + 64;

// Flag bits of byte 3, one per CanFrame flag.
inline constexpr uint8_t kFlagExtended = 0x01, kFlagRtr = 0x02, kFlagError = 0x04, kFlagFd = 0x08;

enum class Decode { kOk, kBadSize, kBadMagic, kBadVersion, kBadFlags, kBadLength, kBadId };

/// Writes `f` with sequence number `seq` into out (kMaxPacketBytes at least); returns the size.
/// The caller has checked f.len (at most 8, or 64 for FD) and masked the ID.
size_t encode(const CanFrame& f, uint32_t seq, uint8_t* out);

/// Reads one packet of `size` bytes. On kOk, f and seq are set; otherwise they are unspecified.
Decode decode(const uint8_t* in, size_t size, CanFrame& f, uint32_t& seq);

}  // namespace quv::hal::local_bus
