#pragma once
// Compile-time limits of the DroneCAN codec. Everything is sized from these: no heap anywhere.
#include <cstddef>
#include <cstdint>

namespace quv::dronecan {

/// Largest transfer payload the receiver buffers (bytes). Our largest type is quv.NavigationState
/// (48 bytes); RawCommand with 20 elements is 36. Longer transfers are rejected as overflow.
inline constexpr std::size_t kMaxPayloadBytes = 64;

/// Receiver state slots, one per (data type ID, source node) being received.
inline constexpr std::size_t kRxSlotCount = 24;

/// Data types the application can register with one receiver.
inline constexpr std::size_t kMaxRegisteredTypes = 16;

/// Transfer-ID timeout (facts §1.8, libcanard TRANSFER_TIMEOUT_USEC).
inline constexpr std::uint64_t kTransferTimeoutUs = 2'000'000;

/// Classic CAN: 8 data bytes per frame, the last one being the tail byte.
inline constexpr std::size_t kClassicFrameDataBytes = 8;
inline constexpr std::size_t kPayloadBytesPerFrame = kClassicFrameDataBytes - 1;

/// Transfer CRC bytes prepended to a multi-frame transfer.
inline constexpr std::size_t kTransferCrcBytes = 2;

/// Frames of the longest transfer the receiver accepts: ceil((64 + 2) / 7) = 10.
inline constexpr std::size_t kMaxFramesPerTransfer =
    (kMaxPayloadBytes + kTransferCrcBytes + kPayloadBytesPerFrame - 1) / kPayloadBytesPerFrame;

}  // namespace quv::dronecan
