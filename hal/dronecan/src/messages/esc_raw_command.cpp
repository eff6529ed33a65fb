#include "quv/dronecan/messages/esc_raw_command.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kBits = 14;
}

bool encode(const EscRawCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  if (msg.count > EscRawCommand::kMaxCommands) return false;
  BitWriter w(buf, capacity);
  for (std::size_t i = 0; i < msg.count; ++i) w.write_signed_saturated(msg.cmd[i], kBits);  // TAO: no length
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, EscRawCommand& msg) {
  const std::size_t count = len * 8 / kBits;
  if (count > EscRawCommand::kMaxCommands || (payload == nullptr && len > 0)) return false;
  BitReader r(payload, len);
  msg = EscRawCommand{};
  for (std::size_t i = 0; i < count; ++i) msg.cmd[i] = static_cast<std::int16_t>(r.read_signed(kBits));
  msg.count = static_cast<std::uint8_t>(count);
  return r.ok();
}

}  // namespace quv::dronecan
