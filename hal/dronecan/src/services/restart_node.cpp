#include "quv/dronecan/services/restart_node.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kMagicNumberBits = 40;
}

bool encode(const RestartNodeRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned_saturated(msg.magic_number, kMagicNumberBits);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool encode(const RestartNodeResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_bool(msg.ok);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, RestartNodeRequest& msg) {
  BitReader r(payload, len);
  const std::uint64_t magic = r.read_unsigned(kMagicNumberBits);
  if (!r.ok()) return false;
  msg.magic_number = magic;
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, RestartNodeResponse& msg) {
  BitReader r(payload, len);
  const bool ok = r.read_bool();
  if (!r.ok()) return false;
  msg.ok = ok;
  return true;
}

}  // namespace quv::dronecan
