#pragma once
// uint8 arrays of the service types, as characters: their bytes, and the tail array's count taken
// from what is left of the payload (DroneCAN spec ch. 3, "tail array optimization": the last field
// of the top-level type carries no length). Private to src/services.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan::detail {

inline void write_bytes(BitWriter& w, const char* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) w.write_unsigned(static_cast<std::uint8_t>(bytes[i]), 8);
}

inline void read_bytes(BitReader& r, char* bytes, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) bytes[i] = static_cast<char>(r.read_unsigned(8));
}

/// The tail array: every whole byte left (the padding of the last byte is under 8 bits). False if
/// the reader has failed already or more than `max` bytes are left.
inline bool read_tail_bytes(BitReader& r, char* bytes, std::size_t max, std::uint8_t& len) {
  if (!r.ok() || r.bits_remaining() / 8 > max) return false;
  len = static_cast<std::uint8_t>(r.bits_remaining() / 8);
  read_bytes(r, bytes, len);
  return r.ok();
}

}  // namespace quv::dronecan::detail
