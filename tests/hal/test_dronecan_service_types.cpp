// The service types (services/*.hpp): each request and response against a payload laid out by
// hand from the DSDL with the reference stream (dronecan_ref_stream.hpp) or written as bytes,
// encode -> decode round trips on random values (fixed seeds), and the bounds: arrays too long,
// payloads too short, union tags out of range.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dronecan_ref_stream.hpp"
#include "dronecan_test_util.hpp"
#include "quv/dronecan/bit_codec.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/param_value.hpp"
#include "quv/dronecan/services/restart_node.hpp"

namespace quv::dronecan {
namespace {

using test::hex;
using test::RefStream;

template <class T> std::vector<std::uint8_t> encoded(const T& msg) {
  std::vector<std::uint8_t> buf(T::kMaxPayloadLen + 8, 0xA5);
  std::size_t len = 0;
  EXPECT_TRUE(encode(msg, buf.data(), T::kMaxPayloadLen, len));
  EXPECT_LE(len, T::kMaxPayloadLen);
  for (std::size_t i = len; i < buf.size(); ++i) EXPECT_EQ(buf[i], 0xA5) << "wrote past the payload at " << i;
  buf.resize(len);
  return buf;
}

::testing::AssertionResult same_bytes(const std::vector<std::uint8_t>& got, const std::vector<std::uint8_t>& want) {
  if (got == want) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got [" << hex(got.data(), got.size()) << "] want ["
                                       << hex(want.data(), want.size()) << "]";
}

template <std::size_t N> void set_text(char (&dst)[N], std::uint8_t& len, const std::string& s) {
  ASSERT_LE(s.size(), N);
  std::memcpy(dst, s.data(), s.size());
  len = static_cast<std::uint8_t>(s.size());
}
std::string text_of(const char* p, std::size_t n) { return std::string(p, n); }

std::string random_text(std::mt19937& rng, std::size_t max) {
  std::string s(rng() % (max + 1), ' ');
  for (char& c : s) c = static_cast<char>(rng());  // any byte: uint8 arrays carry all 256 values
  return s;
}

// ---- uavcan.protocol.GetNodeInfo (1) -------------------------------------------------------------

TEST(DroneCanGetNodeInfo, RequestIsEmpty) {
  std::size_t len = 99;
  EXPECT_TRUE(encode(GetNodeInfoRequest{}, nullptr, 0, len));
  EXPECT_EQ(len, 0u);
  GetNodeInfoRequest r;
  EXPECT_TRUE(decode(nullptr, 0, r));
  const std::uint8_t extra[3] = {1, 2, 3};
  EXPECT_TRUE(decode(extra, sizeof extra, r));  // extra bytes are ignored, as for every type
  static_assert(GetNodeInfoRequest::kMaxPayloadLen == 0);
  static_assert(GetNodeInfoRequest::kKind == TransferKind::kServiceRequest);
  static_assert(GetNodeInfoResponse::kKind == TransferKind::kServiceResponse);
  static_assert(GetNodeInfoRequest::kDataTypeId == 1 && GetNodeInfoResponse::kDataTypeId == 1);
}

GetNodeInfoResponse sample_node_info() {
  GetNodeInfoResponse m;
  m.status.uptime_sec = 0x01020304;
  m.status.health = NodeStatus::kHealthWarning;
  m.status.mode = NodeStatus::kModeMaintenance;
  m.status.vendor_specific_status_code = 0xBEEF;
  m.software_version.major = 3;
  m.software_version.minor = 4;
  m.software_version.optional_field_flags =
      SoftwareVersion::kOptionalFieldFlagVcsCommit | SoftwareVersion::kOptionalFieldFlagImageCrc;
  m.software_version.vcs_commit = 0xDEADBEEF;
  m.software_version.image_crc = 0x1122334455667788ull;
  m.hardware_version.major = 5;
  m.hardware_version.minor = 6;
  for (std::uint8_t i = 0; i < 16; ++i) m.hardware_version.unique_id[i] = static_cast<std::uint8_t>(0xA0 + i);
  m.hardware_version.certificate_len = 3;
  std::memcpy(m.hardware_version.certificate_of_authenticity, "abc", 3);
  set_text(m.name, m.name_len, "org.quv.fc");
  return m;
}

// The response field by field, as the DSDL lists it; the certificate has its 8-bit length (it is
// not the last field), the name none (it is).
TEST(DroneCanGetNodeInfo, ResponseLayout) {
  const GetNodeInfoResponse m = sample_node_info();
  RefStream want;
  want.put(0x01020304, 32).put(1, 2).put(2, 3).put(0, 3).put(0xBEEF, 16);                       // NodeStatus
  want.put(3, 8).put(4, 8).put(3, 8).put(0xDEADBEEF, 32).put(0x1122334455667788ull, 64);        // SoftwareVersion
  want.put(5, 8).put(6, 8);                                                                     // HardwareVersion
  for (int i = 0; i < 16; ++i) want.put(static_cast<std::uint64_t>(0xA0 + i), 8);
  want.put(3, 8).text("abc");
  want.text("org.quv.fc");                                                                      // name, tail array
  const std::vector<std::uint8_t> got = encoded(m);
  EXPECT_TRUE(same_bytes(got, want.bytes()));
  // Spot checks by hand: uptime little-endian, health|mode|sub_mode = 01 010 000, the name at
  // 7 + 15 + 18 + 1 + 3 = 44.
  ASSERT_EQ(got.size(), 54u);
  EXPECT_EQ(got[0], 0x04);
  EXPECT_EQ(got[4], 0x50);
  EXPECT_EQ(got[40], 3);  // the certificate's length
  EXPECT_EQ(text_of(reinterpret_cast<const char*>(got.data()) + 44, 10), "org.quv.fc");

  GetNodeInfoResponse back;
  ASSERT_TRUE(decode(got.data(), got.size(), back));
  EXPECT_EQ(back.status.uptime_sec, 0x01020304u);
  EXPECT_EQ(back.status.health, NodeStatus::kHealthWarning);
  EXPECT_EQ(back.status.mode, NodeStatus::kModeMaintenance);
  EXPECT_EQ(back.status.vendor_specific_status_code, 0xBEEF);
  EXPECT_EQ(back.software_version.vcs_commit, 0xDEADBEEFu);
  EXPECT_EQ(back.software_version.image_crc, 0x1122334455667788ull);
  EXPECT_EQ(back.software_version.optional_field_flags, 3);
  EXPECT_EQ(back.hardware_version.unique_id[15], 0xAF);
  EXPECT_EQ(back.hardware_version.certificate_len, 3);
  EXPECT_EQ(std::memcmp(back.hardware_version.certificate_of_authenticity, "abc", 3), 0);
  EXPECT_EQ(text_of(back.name, back.name_len), "org.quv.fc");
}

TEST(DroneCanGetNodeInfo, ResponseRoundTripAndLongest) {
  std::mt19937 rng(1);
  for (int iter = 0; iter < 500; ++iter) {
    GetNodeInfoResponse m;
    m.status.uptime_sec = rng();
    m.status.health = static_cast<std::uint8_t>(rng() % 4);
    m.status.mode = static_cast<std::uint8_t>(rng() % 8);
    m.status.sub_mode = static_cast<std::uint8_t>(rng() % 8);
    m.status.vendor_specific_status_code = static_cast<std::uint16_t>(rng());
    m.software_version.major = static_cast<std::uint8_t>(rng());
    m.software_version.minor = static_cast<std::uint8_t>(rng());
    m.software_version.optional_field_flags = static_cast<std::uint8_t>(rng());
    m.software_version.vcs_commit = rng();
    m.software_version.image_crc = (std::uint64_t{rng()} << 32) | rng();
    m.hardware_version.major = static_cast<std::uint8_t>(rng());
    m.hardware_version.minor = static_cast<std::uint8_t>(rng());
    for (std::uint8_t& b : m.hardware_version.unique_id) b = static_cast<std::uint8_t>(rng());
    m.hardware_version.certificate_len = static_cast<std::uint8_t>(iter == 0 ? 255 : rng() % 256);
    for (std::size_t i = 0; i < m.hardware_version.certificate_len; ++i)
      m.hardware_version.certificate_of_authenticity[i] = static_cast<std::uint8_t>(rng());
    const std::string name = iter == 0 ? std::string(80, 'n') : random_text(rng, 80);
    set_text(m.name, m.name_len, name);
    const std::vector<std::uint8_t> p = encoded(m);
    ASSERT_EQ(p.size(), 7u + 15u + 19u + m.hardware_version.certificate_len + m.name_len);
    if (iter == 0) {
      EXPECT_EQ(p.size(), GetNodeInfoResponse::kMaxPayloadLen);  // 376: the longest
    }
    GetNodeInfoResponse b;
    ASSERT_TRUE(decode(p.data(), p.size(), b));
    ASSERT_EQ(b.status.uptime_sec, m.status.uptime_sec);
    ASSERT_EQ(b.status.sub_mode, m.status.sub_mode);
    ASSERT_EQ(b.software_version.image_crc, m.software_version.image_crc);
    ASSERT_EQ(b.hardware_version.certificate_len, m.hardware_version.certificate_len);
    ASSERT_EQ(std::memcmp(b.hardware_version.certificate_of_authenticity, m.hardware_version.certificate_of_authenticity,
                          m.hardware_version.certificate_len),
              0);
    ASSERT_EQ(std::memcmp(b.hardware_version.unique_id, m.hardware_version.unique_id, 16), 0);
    ASSERT_EQ(text_of(b.name, b.name_len), name);
  }
}

TEST(DroneCanGetNodeInfo, ResponseBounds) {
  GetNodeInfoResponse m = sample_node_info();
  std::uint8_t buf[GetNodeInfoResponse::kMaxPayloadLen + 1];
  std::size_t len = 0;
  m.name_len = 81;  // uint8[<=80]: refused, not cut
  EXPECT_FALSE(encode(m, buf, sizeof buf, len));
  m = sample_node_info();
  EXPECT_FALSE(encode(m, buf, 53, len));  // needs 54
  const std::vector<std::uint8_t> p = encoded(m);
  GetNodeInfoResponse b;
  b.name_len = 7;
  EXPECT_FALSE(decode(p.data(), 43, b));  // ends inside the certificate
  EXPECT_FALSE(decode(p.data(), 40, b));  // ends before the certificate's length
  EXPECT_EQ(b.name_len, 7);               // left as it was
  ASSERT_TRUE(decode(p.data(), 44, b));   // an empty name (the DSDL says invalid; the wire allows it)
  EXPECT_EQ(b.name_len, 0);
  // 81 bytes of name left: more than the array holds.
  std::vector<std::uint8_t> longer(p.begin(), p.begin() + 44);
  longer.resize(44 + 81, 'x');
  EXPECT_FALSE(decode(longer.data(), longer.size(), b));
  longer.resize(44 + 80);
  ASSERT_TRUE(decode(longer.data(), longer.size(), b));
  EXPECT_EQ(b.name_len, 80);
}

// The nested writers and readers work from wherever the stream is, not only from a byte boundary,
// and leave the value alone when they run out of room.
TEST(DroneCanGetNodeInfo, NestedTypesAtAnyOffset) {
  const GetNodeInfoResponse m = sample_node_info();
  std::uint8_t buf[80] = {};
  BitWriter w(buf, sizeof buf);
  w.write_unsigned(5, 3);
  ASSERT_TRUE(write_nested(w, m.status));
  ASSERT_TRUE(write_nested(w, m.software_version));
  ASSERT_TRUE(write_nested(w, m.hardware_version));
  RefStream want;
  want.put(5, 3).put(0x01020304, 32).put(1, 2).put(2, 3).put(0, 3).put(0xBEEF, 16);
  want.put(3, 8).put(4, 8).put(3, 8).put(0xDEADBEEF, 32).put(0x1122334455667788ull, 64);
  want.put(5, 8).put(6, 8);
  for (int i = 0; i < 16; ++i) want.put(static_cast<std::uint64_t>(0xA0 + i), 8);
  want.put(3, 8).text("abc");
  EXPECT_TRUE(same_bytes(std::vector<std::uint8_t>(buf, buf + w.byte_length()), want.bytes()));

  BitReader r(buf, w.byte_length());
  EXPECT_EQ(r.read_unsigned(3), 5u);
  NodeStatus st;
  SoftwareVersion sw;
  HardwareVersion hw;
  ASSERT_TRUE(read_nested(r, st) && read_nested(r, sw) && read_nested(r, hw));
  EXPECT_EQ(st.vendor_specific_status_code, 0xBEEF);
  EXPECT_EQ(sw.image_crc, 0x1122334455667788ull);
  EXPECT_EQ(hw.certificate_len, 3);
  EXPECT_EQ(hw.unique_id[0], 0xA0);

  // Out of room: false, and the value as it was.
  std::uint8_t small[6];
  BitWriter ws(small, sizeof small);
  EXPECT_FALSE(write_nested(ws, m.status));  // 7 bytes
  BitReader rs(buf, 6);
  st.uptime_sec = 99;
  EXPECT_FALSE(read_nested(rs, st));
  EXPECT_EQ(st.uptime_sec, 99u);
  BitReader rv(buf, 10);
  sw.major = 42;
  rv.skip(56);
  EXPECT_FALSE(read_nested(rv, sw));
  EXPECT_EQ(sw.major, 42);
}

// ---- uavcan.protocol.param.Value / NumericValue ----------------------------------------------------

std::vector<std::uint8_t> nested_bytes(const ParamValue& v, bool expect_ok = true) {
  std::uint8_t buf[140] = {};
  BitWriter w(buf, sizeof buf);
  EXPECT_EQ(write_nested(w, v), expect_ok);
  return std::vector<std::uint8_t>(buf, buf + w.byte_length());
}

TEST(DroneCanParamValue, EveryTagLayout) {
  ParamValue v;
  EXPECT_TRUE(same_bytes(nested_bytes(v), RefStream().put(0, 3).bytes()));  // 000 + padding
  v.tag = ParamValue::Tag::kInteger;
  v.integer_value = -2;
  EXPECT_TRUE(same_bytes(nested_bytes(v), RefStream().put(1, 3).put_signed(-2, 64).bytes()));
  v.tag = ParamValue::Tag::kReal;
  v.real_value = 1.5f;
  EXPECT_TRUE(same_bytes(nested_bytes(v), RefStream().put(2, 3).put_float32(1.5f).bytes()));
  v.tag = ParamValue::Tag::kBoolean;
  v.boolean_value = 1;
  EXPECT_TRUE(same_bytes(nested_bytes(v), RefStream().put(3, 3).put(1, 8).bytes()));
  v.tag = ParamValue::Tag::kString;
  std::memcpy(v.string_value, "hi", 2);
  v.string_len = 2;
  EXPECT_TRUE(same_bytes(nested_bytes(v), RefStream().put(4, 3).put(2, 8).text("hi").bytes()));
  // The 3-bit tag, then the length 0x02 and 'h' (0x68) from bit 11: 100 00000 | 010 01101 | ...
  const std::vector<std::uint8_t> s = nested_bytes(v);
  EXPECT_EQ(s[0], 0x80);
  EXPECT_EQ(s[1], 0x4D);

  ParamNumericValue n;
  std::uint8_t buf[10] = {};
  BitWriter w(buf, sizeof buf);
  n.tag = ParamNumericValue::Tag::kReal;
  n.real_value = -0.25f;
  ASSERT_TRUE(write_nested(w, n));
  const std::vector<std::uint8_t> want = RefStream().put(2, 2).put_float32(-0.25f).bytes();
  EXPECT_TRUE(same_bytes(std::vector<std::uint8_t>(buf, buf + w.byte_length()), want));
}

TEST(DroneCanParamValue, ReadBackAndRefusals) {
  ParamValue v;
  v.tag = ParamValue::Tag::kString;
  v.string_len = 128;
  for (int i = 0; i < 128; ++i) v.string_value[i] = static_cast<char>('a' + i % 26);
  const std::vector<std::uint8_t> p = nested_bytes(v);
  EXPECT_EQ(p.size() * 8, (ParamValue::kMaxBits + 7) / 8 * 8);
  BitReader r(p.data(), p.size());
  ParamValue back;
  back.integer_value = 5;  // fields the tag does not select come out zero
  ASSERT_TRUE(read_nested(r, back));
  EXPECT_EQ(back.tag, ParamValue::Tag::kString);
  EXPECT_EQ(text_of(back.string_value, back.string_len), text_of(v.string_value, 128));
  EXPECT_EQ(back.integer_value, 0);

  v.string_len = 129;  // uint8[<=128]
  nested_bytes(v, false);
  v.tag = static_cast<ParamValue::Tag>(5);
  nested_bytes(v, false);
  ParamNumericValue n;
  n.tag = static_cast<ParamNumericValue::Tag>(3);
  std::uint8_t buf[10];
  BitWriter w(buf, sizeof buf);
  EXPECT_FALSE(write_nested(w, n));

  // Tags beyond the last field, a string longer than 128, and a payload that ends early.
  for (unsigned tag = 5; tag < 8; ++tag) {
    const std::vector<std::uint8_t> bad = RefStream().put(tag, 3).pad(64).bytes();
    BitReader rb(bad.data(), bad.size());
    ParamValue x;
    EXPECT_FALSE(read_nested(rb, x)) << tag;
  }
  const std::vector<std::uint8_t> n3 = RefStream().put(3, 2).pad(64).bytes();
  BitReader rn(n3.data(), n3.size());
  EXPECT_FALSE(read_nested(rn, n));
  const std::vector<std::uint8_t> s129 = RefStream().put(4, 3).put(129, 8).text(std::string(129, 'x')).bytes();
  BitReader rs(s129.data(), s129.size());
  ParamValue x;
  x.tag = ParamValue::Tag::kBoolean;
  EXPECT_FALSE(read_nested(rs, x));
  EXPECT_EQ(x.tag, ParamValue::Tag::kBoolean);  // left as it was
  const std::vector<std::uint8_t> cut = RefStream().put(1, 3).put(0, 32).bytes();  // an int64 of 4 bytes
  BitReader rc(cut.data(), cut.size());
  EXPECT_FALSE(read_nested(rc, x));
}

// ---- uavcan.protocol.param.GetSet (11) -----------------------------------------------------------

TEST(DroneCanParamGetSet, RequestLayoutByHand) {
  // index 5 = 0x0005 in 13 bits: the low byte 00000101, then the top 5 bits 00000; the Value's
  // tag 001 (integer) ends the second byte: 00000 001 = 0x01; then -2 as int64, little-endian; then
  // the name's bytes, no length (the last field).
  ParamGetSetRequest m;
  m.index = 5;
  m.value.tag = ParamValue::Tag::kInteger;
  m.value.integer_value = -2;
  set_text(m.name, m.name_len, "x");
  const std::vector<std::uint8_t> want = {0x05, 0x01, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x78};
  EXPECT_TRUE(same_bytes(encoded(m), want));
  // index 0x1ABC: 0xBC, then 11010 and the string tag 100 = 0xD4; then the string's length.
  m.index = 0x1ABC;
  m.value.tag = ParamValue::Tag::kString;
  set_text(m.value.string_value, m.value.string_len, "hi");
  set_text(m.name, m.name_len, "gain");
  const std::vector<std::uint8_t> got = encoded(m);
  EXPECT_TRUE(same_bytes(got, RefStream().put(0x1ABC, 13).put(4, 3).put(2, 8).text("hi").text("gain").bytes()));
  EXPECT_EQ(got[1], 0xD4);
  ParamGetSetRequest back;
  ASSERT_TRUE(decode(got.data(), got.size(), back));
  EXPECT_EQ(back.index, 0x1ABC);
  EXPECT_EQ(text_of(back.value.string_value, back.value.string_len), "hi");
  EXPECT_EQ(text_of(back.name, back.name_len), "gain");
  // A read by name: empty value, index 0.
  ParamGetSetRequest read;
  set_text(read.name, read.name_len, "uavcan.node_id");
  EXPECT_TRUE(same_bytes(encoded(read), RefStream().put(0, 13).put(0, 3).text("uavcan.node_id").bytes()));
  // uint13 is saturated.
  read.index = 9000;
  const std::vector<std::uint8_t> sat = encoded(read);
  ASSERT_TRUE(decode(sat.data(), sat.size(), back));
  EXPECT_EQ(back.index, 8191);
}

TEST(DroneCanParamGetSet, ResponseLayoutByHand) {
  // void5 + tag 001 = 0x01, the int64; again for the default; void6 + tag 01 = 0x01 for each
  // NumericValue, its int64; the name.
  ParamGetSetResponse m;
  m.value.tag = m.default_value.tag = ParamValue::Tag::kInteger;
  m.value.integer_value = 42;
  m.default_value.integer_value = 10;
  m.max_value.tag = m.min_value.tag = ParamNumericValue::Tag::kInteger;
  m.max_value.integer_value = 100;
  m.min_value.integer_value = 0;
  set_text(m.name, m.name_len, "gain");
  std::vector<std::uint8_t> want = {0x01, 42, 0, 0, 0, 0, 0, 0, 0, 0x01, 10, 0, 0, 0, 0, 0, 0, 0,
                                    0x01, 100, 0, 0, 0, 0, 0, 0, 0, 0x01, 0, 0, 0, 0, 0, 0, 0, 0};
  for (char c : std::string("gain")) want.push_back(static_cast<std::uint8_t>(c));
  EXPECT_TRUE(same_bytes(encoded(m), want));
  // "No such parameter": everything empty, four bytes of padding and tags.
  EXPECT_TRUE(same_bytes(encoded(ParamGetSetResponse{}), std::vector<std::uint8_t>{0, 0, 0, 0}));
  // A real value with a real range, a boolean default.
  m.value.tag = ParamValue::Tag::kReal;
  m.value.real_value = 0.75f;
  m.default_value.tag = ParamValue::Tag::kBoolean;
  m.default_value.boolean_value = 1;
  m.max_value.tag = ParamNumericValue::Tag::kReal;
  m.max_value.real_value = 2.0f;
  m.min_value.tag = ParamNumericValue::Tag::kEmpty;
  const std::vector<std::uint8_t> got = encoded(m);
  EXPECT_TRUE(same_bytes(got, RefStream()
                                  .pad(5).put(2, 3).put_float32(0.75f)
                                  .pad(5).put(3, 3).put(1, 8)
                                  .pad(6).put(2, 2).put_float32(2.0f)
                                  .pad(6).put(0, 2)
                                  .text("gain")
                                  .bytes()));
  ParamGetSetResponse back;
  ASSERT_TRUE(decode(got.data(), got.size(), back));
  EXPECT_EQ(back.value.real_value, 0.75f);
  EXPECT_EQ(back.default_value.boolean_value, 1);
  EXPECT_EQ(back.max_value.real_value, 2.0f);
  EXPECT_EQ(back.min_value.tag, ParamNumericValue::Tag::kEmpty);
  EXPECT_EQ(text_of(back.name, back.name_len), "gain");
}

ParamValue random_value(std::mt19937& rng) {
  ParamValue v;
  v.tag = static_cast<ParamValue::Tag>(rng() % 5);
  v.integer_value = static_cast<std::int64_t>((std::uint64_t{rng()} << 32) | rng());
  const std::uint32_t u = rng();
  std::memcpy(&v.real_value, &u, 4);
  v.boolean_value = static_cast<std::uint8_t>(rng());
  set_text(v.string_value, v.string_len, random_text(rng, 128));
  return v;
}
ParamNumericValue random_numeric(std::mt19937& rng) {
  ParamNumericValue v;
  v.tag = static_cast<ParamNumericValue::Tag>(rng() % 3);
  v.integer_value = static_cast<std::int64_t>((std::uint64_t{rng()} << 32) | rng());
  v.real_value = static_cast<float>(static_cast<std::int32_t>(rng())) / 1024.0f;
  return v;
}
// What survives the wire: only the field the tag selects.
void expect_same_value(const ParamValue& a, const ParamValue& b) {
  ASSERT_EQ(a.tag, b.tag);
  switch (a.tag) {
    case ParamValue::Tag::kEmpty: break;
    case ParamValue::Tag::kInteger: EXPECT_EQ(a.integer_value, b.integer_value); break;
    case ParamValue::Tag::kReal: EXPECT_EQ(std::memcmp(&a.real_value, &b.real_value, 4), 0); break;
    case ParamValue::Tag::kBoolean: EXPECT_EQ(a.boolean_value, b.boolean_value); break;
    case ParamValue::Tag::kString:
      EXPECT_EQ(text_of(a.string_value, a.string_len), text_of(b.string_value, b.string_len));
      break;
  }
}
void expect_same_numeric(const ParamNumericValue& a, const ParamNumericValue& b) {
  ASSERT_EQ(a.tag, b.tag);
  if (a.tag == ParamNumericValue::Tag::kInteger) {
    EXPECT_EQ(a.integer_value, b.integer_value);
  }
  if (a.tag == ParamNumericValue::Tag::kReal) {
    EXPECT_EQ(a.real_value, b.real_value);
  }
}

TEST(DroneCanParamGetSet, RoundTripsAndLongest) {
  std::mt19937 rng(11);
  for (int iter = 0; iter < 1000; ++iter) {
    ParamGetSetRequest q;
    q.index = static_cast<std::uint16_t>(rng() % 8192);
    q.value = random_value(rng);
    set_text(q.name, q.name_len, random_text(rng, 92));
    const std::vector<std::uint8_t> pq = encoded(q);
    ParamGetSetRequest bq;
    ASSERT_TRUE(decode(pq.data(), pq.size(), bq));
    ASSERT_EQ(bq.index, q.index);
    expect_same_value(bq.value, q.value);
    ASSERT_EQ(text_of(bq.name, bq.name_len), text_of(q.name, q.name_len));

    ParamGetSetResponse s;
    s.value = random_value(rng);
    s.default_value = random_value(rng);
    s.max_value = random_numeric(rng);
    s.min_value = random_numeric(rng);
    set_text(s.name, s.name_len, random_text(rng, 92));
    const std::vector<std::uint8_t> ps = encoded(s);
    ParamGetSetResponse bs;
    ASSERT_TRUE(decode(ps.data(), ps.size(), bs));
    expect_same_value(bs.value, s.value);
    expect_same_value(bs.default_value, s.default_value);
    expect_same_numeric(bs.max_value, s.max_value);
    expect_same_numeric(bs.min_value, s.min_value);
    ASSERT_EQ(text_of(bs.name, bs.name_len), text_of(s.name, s.name_len));
  }
  // The longest of each: 128-byte strings, 64-bit numbers, 92-byte names.
  ParamGetSetRequest q;
  q.value.tag = ParamValue::Tag::kString;
  set_text(q.value.string_value, q.value.string_len, std::string(128, 's'));
  set_text(q.name, q.name_len, std::string(92, 'n'));
  EXPECT_EQ(encoded(q).size(), ParamGetSetRequest::kMaxPayloadLen);  // 223
  ParamGetSetResponse s;
  s.value = s.default_value = q.value;
  s.max_value.tag = s.min_value.tag = ParamNumericValue::Tag::kInteger;
  set_text(s.name, s.name_len, std::string(92, 'n'));
  EXPECT_EQ(encoded(s).size(), ParamGetSetResponse::kMaxPayloadLen);  // 370
}

TEST(DroneCanParamGetSet, Bounds) {
  std::uint8_t buf[400];
  std::size_t len = 0;
  ParamGetSetRequest q;
  q.name_len = 93;
  EXPECT_FALSE(encode(q, buf, sizeof buf, len));
  q.name_len = 0;
  q.value.tag = static_cast<ParamValue::Tag>(6);
  EXPECT_FALSE(encode(q, buf, sizeof buf, len));
  ParamGetSetResponse s;
  s.name_len = 93;
  EXPECT_FALSE(encode(s, buf, sizeof buf, len));
  s.name_len = 0;
  s.min_value.tag = static_cast<ParamNumericValue::Tag>(3);
  EXPECT_FALSE(encode(s, buf, sizeof buf, len));
  s.min_value.tag = ParamNumericValue::Tag::kEmpty;
  EXPECT_FALSE(encode(s, buf, 3, len));  // needs 4

  ParamGetSetRequest bq;
  const std::uint8_t one[1] = {0x05};
  EXPECT_FALSE(decode(one, 1, bq));  // 13 + 3 bits need two bytes
  const std::uint8_t empty_read[2] = {0x05, 0x00};
  ASSERT_TRUE(decode(empty_read, 2, bq));  // index 5, empty value, no name
  EXPECT_EQ(bq.index, 5);
  EXPECT_EQ(bq.name_len, 0);
  for (unsigned tag = 5; tag < 8; ++tag) {
    const std::vector<std::uint8_t> bad = RefStream().put(5, 13).put(tag, 3).text("name").bytes();
    EXPECT_FALSE(decode(bad.data(), bad.size(), bq)) << tag;
  }
  const std::vector<std::uint8_t> long_name = RefStream().put(0, 13).put(0, 3).text(std::string(93, 'n')).bytes();
  EXPECT_FALSE(decode(long_name.data(), long_name.size(), bq));
  const std::vector<std::uint8_t> cut = RefStream().put(0, 13).put(1, 3).put(7, 40).bytes();  // int64 of 5 bytes
  EXPECT_FALSE(decode(cut.data(), cut.size(), bq));

  ParamGetSetResponse bs;
  const std::uint8_t three[3] = {0, 0, 0};
  EXPECT_FALSE(decode(three, 3, bs));  // the min_value's tag is missing
  const std::vector<std::uint8_t> bad_numeric = RefStream().pad(5).put(0, 3).pad(5).put(0, 3).pad(6).put(3, 2).pad(6).put(0, 2).bytes();
  EXPECT_FALSE(decode(bad_numeric.data(), bad_numeric.size(), bs));
  const std::vector<std::uint8_t> bad_value = RefStream().pad(5).put(7, 3).pad(5).put(0, 3).pad(6).put(0, 2).pad(6).put(0, 2).bytes();
  EXPECT_FALSE(decode(bad_value.data(), bad_value.size(), bs));
  const std::vector<std::uint8_t> long_resp_name = RefStream().pad(32).text(std::string(93, 'n')).bytes();
  EXPECT_FALSE(decode(long_resp_name.data(), long_resp_name.size(), bs));
  // Non-zero void bits are skipped (a sender must send zeros; a reader does not judge).
  const std::vector<std::uint8_t> noisy = RefStream().put(31, 5).put(0, 3).put(31, 5).put(0, 3).put(63, 6).put(0, 2).put(63, 6).put(0, 2).text("p").bytes();
  ASSERT_TRUE(decode(noisy.data(), noisy.size(), bs));
  EXPECT_EQ(text_of(bs.name, bs.name_len), "p");
}

// ---- uavcan.protocol.param.ExecuteOpcode (10) ----------------------------------------------------

TEST(DroneCanParamExecuteOpcode, LayoutByHand) {
  ParamExecuteOpcodeRequest q;
  q.opcode = ParamExecuteOpcode::kOpcodeErase;
  EXPECT_TRUE(same_bytes(encoded(q), std::vector<std::uint8_t>{0x01, 0, 0, 0, 0, 0, 0}));
  q.opcode = ParamExecuteOpcode::kOpcodeSave;
  q.argument = -2;  // int48 little-endian
  EXPECT_TRUE(same_bytes(encoded(q), std::vector<std::uint8_t>{0x00, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  q.argument = std::int64_t{1} << 50;  // saturated to 2^47 - 1
  EXPECT_TRUE(same_bytes(encoded(q), std::vector<std::uint8_t>{0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F}));
  q.argument = -(std::int64_t{1} << 50);  // to -2^47
  const std::vector<std::uint8_t> low = encoded(q);
  EXPECT_TRUE(same_bytes(low, std::vector<std::uint8_t>{0x00, 0, 0, 0, 0, 0, 0x80}));
  ParamExecuteOpcodeRequest bq;
  ASSERT_TRUE(decode(low.data(), low.size(), bq));
  EXPECT_EQ(bq.argument, -(std::int64_t{1} << 47));

  ParamExecuteOpcodeResponse s;
  s.ok = true;  // 48 zero bits, then the bool in the top bit of the seventh byte
  EXPECT_TRUE(same_bytes(encoded(s), std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0x80}));
  s.ok = false;
  s.argument = -1;
  const std::vector<std::uint8_t> err = encoded(s);
  EXPECT_TRUE(same_bytes(err, std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x00}));
  ParamExecuteOpcodeResponse bs;
  bs.ok = true;
  ASSERT_TRUE(decode(err.data(), err.size(), bs));
  EXPECT_EQ(bs.argument, -1);
  EXPECT_FALSE(bs.ok);
}

TEST(DroneCanParamExecuteOpcode, RoundTripAndShortPayloads) {
  std::mt19937 rng(10);
  for (int iter = 0; iter < 1000; ++iter) {
    ParamExecuteOpcodeRequest q;
    q.opcode = static_cast<std::uint8_t>(rng());
    q.argument = static_cast<std::int64_t>((std::uint64_t{rng()} << 32) | rng()) >> 16;  // within int48
    const std::vector<std::uint8_t> p = encoded(q);
    ParamExecuteOpcodeRequest b;
    ASSERT_TRUE(decode(p.data(), p.size(), b));
    ASSERT_EQ(b.opcode, q.opcode);
    ASSERT_EQ(b.argument, q.argument);
    ParamExecuteOpcodeResponse s;
    s.argument = q.argument;
    s.ok = (rng() & 1) != 0;
    const std::vector<std::uint8_t> ps = encoded(s);
    ParamExecuteOpcodeResponse bs;
    ASSERT_TRUE(decode(ps.data(), ps.size(), bs));
    ASSERT_EQ(bs.argument, s.argument);
    ASSERT_EQ(bs.ok, s.ok);
  }
  const std::uint8_t six[6] = {};
  ParamExecuteOpcodeRequest q;
  ParamExecuteOpcodeResponse s;
  EXPECT_FALSE(decode(six, 6, q));
  EXPECT_FALSE(decode(six, 6, s));
  std::uint8_t buf[7];
  std::size_t len = 0;
  EXPECT_FALSE(encode(q, buf, 6, len));
  EXPECT_FALSE(encode(s, buf, 6, len));
}

// ---- uavcan.protocol.RestartNode (5) ---------------------------------------------------------------

TEST(DroneCanRestartNode, LayoutByHand) {
  RestartNodeRequest q;  // the magic number by default: 0xACCE551B1E, 40 bits little-endian
  EXPECT_TRUE(q.has_magic_number());
  const std::vector<std::uint8_t> p = encoded(q);
  EXPECT_TRUE(same_bytes(p, std::vector<std::uint8_t>{0x1E, 0x1B, 0x55, 0xCE, 0xAC}));
  RestartNodeRequest b;
  b.magic_number = 0;
  ASSERT_TRUE(decode(p.data(), p.size(), b));
  EXPECT_TRUE(b.has_magic_number());
  q.magic_number = std::uint64_t{1} << 41;  // saturated to 40 bits: not the magic number
  const std::vector<std::uint8_t> sat = encoded(q);
  EXPECT_TRUE(same_bytes(sat, std::vector<std::uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(decode(sat.data(), sat.size(), b));
  EXPECT_FALSE(b.has_magic_number());
  EXPECT_FALSE(decode(p.data(), 4, b));
  EXPECT_EQ(b.magic_number, 0xFFFFFFFFFFull);  // left as it was

  RestartNodeResponse s;
  s.ok = true;
  EXPECT_TRUE(same_bytes(encoded(s), std::vector<std::uint8_t>{0x80}));
  s.ok = false;
  EXPECT_TRUE(same_bytes(encoded(s), std::vector<std::uint8_t>{0x00}));
  RestartNodeResponse bs;
  const std::uint8_t yes[1] = {0x80};
  ASSERT_TRUE(decode(yes, 1, bs));
  EXPECT_TRUE(bs.ok);
  EXPECT_FALSE(decode(yes, 0, bs));
  std::size_t len = 0;
  EXPECT_FALSE(encode(s, nullptr, 1, len));
}

}  // namespace
}  // namespace quv::dronecan
