#pragma once
// A CAN frame as anything a driver can hand up: any 29-bit ID, any flags (11-bit, remote, error,
// CAN FD), a length of 0..8, or for CAN FD and now and then for a classic frame 0..64 (a bad
// length only a buggy driver gives). The frame targets read theirs the same way, so their seeds
// (tests/fuzz/make_corpus.py: op, u32 ID, flags 0, length, 8 bytes) mean the same to both.
#include <cstdint>

#include "fuzz_bytes.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::fuzz {

inline hal::CanFrame raw_frame(FuzzBytes& in) {
  hal::CanFrame f;
  f.id = in.u32() & hal::CanFrame::kExtendedIdMask;
  const std::uint8_t flags = in.u8();
  f.len = static_cast<std::uint8_t>(in.u8() % 9);
  f.extended = (flags & 1u) == 0;
  f.rtr = (flags & 0x0Eu) == 0x02u;
  f.error = (flags & 0x0Eu) == 0x04u;
  f.fd = (flags & 0x0Eu) == 0x06u;
  if (f.fd || (flags & 0x0Eu) == 0x08u) f.len = static_cast<std::uint8_t>(in.u8() % 65);
  in.bytes(f.data, f.len <= 8 ? 8 : f.len);
  return f;
}

}  // namespace quv::fuzz
