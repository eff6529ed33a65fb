#include "quv/hal/local_bus_wire.hpp"

#include <cstring>

namespace quv::hal::local_bus {

namespace {
void put_u32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
}  // namespace

size_t encode(const CanFrame& f, uint32_t seq, uint8_t* out) {
  out[0] = kMagic0;
  out[1] = kMagic1;
  out[2] = kVersion;
  out[3] = uint8_t((f.extended ? kFlagExtended : 0) | (f.rtr ? kFlagRtr : 0) | (f.error ? kFlagError : 0) |
                   (f.fd ? kFlagFd : 0));
  put_u32(out + 4, seq);
  put_u32(out + 8, f.id);
  out[12] = f.len;
  if (f.len) std::memcpy(out + kHeaderBytes, f.data, f.len);
  return kHeaderBytes + f.len;
}

Decode decode(const uint8_t* in, size_t size, CanFrame& f, uint32_t& seq) {
  if (size < kHeaderBytes || size > kMaxPacketBytes) return Decode::kBadSize;
  if (in[0] != kMagic0 || in[1] != kMagic1) return Decode::kBadMagic;
  if (in[2] != kVersion) return Decode::kBadVersion;
  const uint8_t flags = in[3];
  if (flags & ~(kFlagExtended | kFlagRtr | kFlagError | kFlagFd)) return Decode::kBadFlags;
  f = CanFrame{};
  f.extended = flags & kFlagExtended;
  f.rtr = flags & kFlagRtr;
  f.error = flags & kFlagError;
  f.fd = flags & kFlagFd;
  f.len = in[12];
  // The length byte must agree with the packet's size, so a short write or a stray packet is
  // never read as a frame.
  if (f.len > (f.fd ? 64 : 8) || size != kHeaderBytes + f.len) return Decode::kBadLength;
  seq = get_u32(in + 4);
  f.id = get_u32(in + 8);
  // Error frames carry the error class in the ID (linux/can/error.h), up to the 29-bit mask too.
  if (f.id > (f.extended || f.error ? CanFrame::kExtendedIdMask : 0x7FFu)) return Decode::kBadId;
  if (f.len) std::memcpy(f.data, in + kHeaderBytes, f.len);
  return Decode::kOk;
}

}  // namespace quv::hal::local_bus
