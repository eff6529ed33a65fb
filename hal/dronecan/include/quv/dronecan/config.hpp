#pragma once
// Compile-time limits of the DroneCAN codec. Everything is sized from these: no heap anywhere.
#include <cstddef>
#include <cstdint>

namespace quv::dronecan {

/// Largest transfer payload the receiver buffers (bytes). Our largest type is quv.NavigationState
/// (48 bytes); RawCommand with 20 elements is 36. Longer transfers are rejected as overflow.
inline constexpr std::size_t kMaxPayloadBytes = 64;

/// The payload capacity of the large receiver (receive.hpp, LargeReceiver), for the host's tools.
/// The buffer is a template parameter of the receiver rather than this one constant raised for
/// all, because every one of its kRxSlotCount slots carries a whole buffer: at 64 bytes the flight
/// controller's receiver is 2,784 bytes of its 128 KB of RAM, at 400 bytes it would be 10,848, for
/// transfers the flight controller never receives (it only sends GetNodeInfo's response). A tool
/// that asks nodes who they are needs the large one: GetNodeInfo's response is up to 376 bytes
/// (libcanard's 377 counts the length of the tail array, which the wire leaves out), GetSet's 370.
/// A multiple of 8, as every capacity (the receiver copies whole 8-byte blocks).
inline constexpr std::size_t kLargeMaxPayloadBytes = 400;

/// Receiver state slots, one per transfer descriptor (data type, kind, source node) being received.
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

/// Frames of the longest transfer the large receiver accepts: ceil((400 + 2) / 7) = 58.
inline constexpr std::size_t kLargeMaxFramesPerTransfer =
    (kLargeMaxPayloadBytes + kTransferCrcBytes + kPayloadBytesPerFrame - 1) / kPayloadBytesPerFrame;

}  // namespace quv::dronecan
