#include "quv/dronecan/services/get_node_info.hpp"

#include "byte_arrays.hpp"
#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kCertificateLenBits = 8;  // ceil(log2(255 + 1))
}

bool write_nested(BitWriter& w, const SoftwareVersion& v) {
  w.write_unsigned(v.major, 8);
  w.write_unsigned(v.minor, 8);
  w.write_unsigned(v.optional_field_flags, 8);
  w.write_unsigned(v.vcs_commit, 32);
  w.write_unsigned(v.image_crc, 64);
  return w.ok();
}

bool read_nested(BitReader& r, SoftwareVersion& v) {
  SoftwareVersion m;
  m.major = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.minor = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.optional_field_flags = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.vcs_commit = static_cast<std::uint32_t>(r.read_unsigned(32));
  m.image_crc = r.read_unsigned(64);
  if (!r.ok()) return false;
  v = m;
  return true;
}

bool write_nested(BitWriter& w, const HardwareVersion& v) {
  w.write_unsigned(v.major, 8);
  w.write_unsigned(v.minor, 8);
  for (std::uint8_t b : v.unique_id) w.write_unsigned(b, 8);
  w.write_unsigned(v.certificate_len, kCertificateLenBits);
  for (std::size_t i = 0; i < v.certificate_len; ++i) w.write_unsigned(v.certificate_of_authenticity[i], 8);
  return w.ok();
}

bool read_nested(BitReader& r, HardwareVersion& v) {
  HardwareVersion m;
  m.major = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.minor = static_cast<std::uint8_t>(r.read_unsigned(8));
  for (std::uint8_t& b : m.unique_id) b = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.certificate_len = static_cast<std::uint8_t>(r.read_unsigned(kCertificateLenBits));
  for (std::size_t i = 0; i < m.certificate_len; ++i)
    m.certificate_of_authenticity[i] = static_cast<std::uint8_t>(r.read_unsigned(8));
  if (!r.ok()) return false;
  v = m;
  return true;
}

bool encode(const GetNodeInfoRequest&, std::uint8_t*, std::size_t, std::size_t& out_len) {
  out_len = 0;
  return true;
}

bool decode(const std::uint8_t*, std::size_t, GetNodeInfoRequest&) { return true; }

bool encode(const GetNodeInfoResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  if (msg.name_len > GetNodeInfoResponse::kMaxNameLen) return false;
  BitWriter w(buf, capacity);
  if (!write_nested(w, msg.status) || !write_nested(w, msg.software_version) ||
      !write_nested(w, msg.hardware_version))
    return false;
  detail::write_bytes(w, msg.name, msg.name_len);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, GetNodeInfoResponse& msg) {
  BitReader r(payload, len);
  GetNodeInfoResponse m;
  if (!read_nested(r, m.status) || !read_nested(r, m.software_version) || !read_nested(r, m.hardware_version))
    return false;
  if (!detail::read_tail_bytes(r, m.name, GetNodeInfoResponse::kMaxNameLen, m.name_len)) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
