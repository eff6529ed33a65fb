#include "quv/dronecan/services/param_execute_opcode.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kArgumentBits = 48;
}

bool encode(const ParamExecuteOpcodeRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.opcode, 8);
  w.write_signed_saturated(msg.argument, kArgumentBits);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool encode(const ParamExecuteOpcodeResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_signed_saturated(msg.argument, kArgumentBits);
  w.write_bool(msg.ok);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, ParamExecuteOpcodeRequest& msg) {
  BitReader r(payload, len);
  ParamExecuteOpcodeRequest m;
  m.opcode = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.argument = r.read_signed(kArgumentBits);
  if (!r.ok()) return false;
  msg = m;
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, ParamExecuteOpcodeResponse& msg) {
  BitReader r(payload, len);
  ParamExecuteOpcodeResponse m;
  m.argument = r.read_signed(kArgumentBits);
  m.ok = r.read_bool();
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
