// quv.CompactNavigationState: the wire layout by hand, the byte decoder against the bit writer,
// the unit conversions and their error bound, and what is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/transmit.hpp"

namespace {

using namespace quv::dronecan;
using Compact = CompactNavigationState;

// Little-endian field by field, int24 as three bytes two's complement (DSDL byte-aligned fields).
TEST(CompactNavigationState, LayoutByHand) {
  Compact m;
  m.timestamp_usec = 0x123456;
  m.xi_mm = -2;              // FE FF FF
  m.eta_mm = 0x7FFFFF;       // FF FF 7F, the largest
  m.zeta_mm = -0x800000;     // 00 00 80, the smallest
  m.phi_100urad = -1;        // FF FF
  m.theta_100urad = 0x1234;  // 34 12
  m.u_mm_s = -32768;         // 00 80
  m.v_mm_s = 32767;          // FF 7F
  m.w_mm_s = 1;
  m.p_mrad_s = -300;  // 0xFED4
  m.q_mrad_s = 0x0102;
  std::uint8_t buf[32];
  std::size_t len = 0;
  ASSERT_TRUE(encode(m, buf, sizeof buf, len));
  ASSERT_EQ(len, 26u);
  const std::uint8_t want[26] = {0x56, 0x34, 0x12, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x00, 0x00, 0x80, 0xFF,
                                 0xFF, 0x34, 0x12, 0x00, 0x80, 0xFF, 0x7F, 0x01, 0x00, 0xD4, 0xFE, 0x02, 0x01};
  for (int i = 0; i < 26; ++i) EXPECT_EQ(buf[i], want[i]) << "byte " << i;
  EXPECT_EQ(frame_count_for_payload(len), 4u) << "half the frames of quv.NavigationState";

  Compact back;
  ASSERT_TRUE(decode(buf, len, back));
  EXPECT_EQ(back.timestamp_usec, 0x123456u);
  EXPECT_EQ(back.xi_mm, -2);
  EXPECT_EQ(back.eta_mm, 0x7FFFFF);
  EXPECT_EQ(back.zeta_mm, -0x800000);
  EXPECT_EQ(back.phi_100urad, -1);
  EXPECT_EQ(back.u_mm_s, -32768);
  EXPECT_EQ(back.p_mrad_s, -300);
  EXPECT_EQ(back.q_mrad_s, 0x0102);
}

// The byte decoder reads what the bit writer wrote, for any values, through real frames.
TEST(CompactNavigationState, RandomRoundTripThroughTheBus) {
  std::mt19937 rng(20654);
  std::uniform_int_distribution<std::int32_t> pos(-0x800000, 0x7FFFFF), small(-32768, 32767);
  Receiver rx;
  ASSERT_TRUE(rx.register_type(registration_of<Compact>()));
  for (int iter = 0; iter < 2000; ++iter) {
    Compact m;
    m.timestamp_usec = rng() & Compact::kTimestampMask;
    m.xi_mm = pos(rng), m.eta_mm = pos(rng), m.zeta_mm = pos(rng);
    std::int16_t* f[] = {&m.phi_100urad, &m.theta_100urad, &m.u_mm_s, &m.v_mm_s, &m.w_mm_s, &m.p_mrad_s, &m.q_mrad_s};
    for (std::int16_t* p : f) *p = static_cast<std::int16_t>(small(rng));
    quv::hal::CanFrame frames[8];
    const TxResult tx = make_frames(m, kPriorityHigh, 20, static_cast<std::uint8_t>(iter & 31), frames, 8);
    ASSERT_TRUE(tx.ok());
    ASSERT_EQ(tx.frame_count, 4u);
    RxTransfer t;
    for (std::size_t i = 0; i < tx.frame_count; ++i) rx.on_frame(frames[i], 1000 + iter, t);
    Compact b;
    ASSERT_TRUE(decode_transfer(t, b));
    ASSERT_EQ(b.timestamp_usec, m.timestamp_usec);
    ASSERT_EQ(b.xi_mm, m.xi_mm);
    ASSERT_EQ(b.eta_mm, m.eta_mm);
    ASSERT_EQ(b.zeta_mm, m.zeta_mm);
    const std::int16_t* g[] = {&b.phi_100urad, &b.theta_100urad, &b.u_mm_s, &b.v_mm_s, &b.w_mm_s, &b.p_mrad_s, &b.q_mrad_s};
    for (int i = 0; i < 7; ++i) ASSERT_EQ(*g[i], *f[i]) << i;
  }
}

TEST(CompactNavigationState, ShortPayloadIsRefusedAndLeavesTheMessage) {
  std::uint8_t buf[26] = {};
  Compact got;
  got.xi_mm = 7;
  EXPECT_FALSE(decode(buf, 25, got));
  EXPECT_FALSE(decode(nullptr, 26, got));
  EXPECT_EQ(got.xi_mm, 7);
  EXPECT_TRUE(decode(buf, 26, got));
  EXPECT_EQ(got.xi_mm, 0);
}

TEST(CompactNavigationState, EncodeRefusesWhatTheWireCannotCarry) {
  std::uint8_t buf[26];
  std::size_t len = 0;
  Compact m;
  m.zeta_mm = 0x800000;  // one beyond int24: "saturated" would clamp it to a wrong position
  EXPECT_FALSE(encode(m, buf, sizeof buf, len));
  m.zeta_mm = -0x800001;
  EXPECT_FALSE(encode(m, buf, sizeof buf, len));
  m.zeta_mm = 0;
  m.timestamp_usec = 1u << 24;
  EXPECT_FALSE(encode(m, buf, sizeof buf, len));
  m.timestamp_usec = 0;
  EXPECT_FALSE(encode(m, buf, 25, len)) << "buffer too short";
  EXPECT_TRUE(encode(m, buf, 26, len));
}

// compact_from rounds to the nearest unit: back in SI units each field is within half a unit
// (plus the float rounding of the scaling, a few ulp), over the whole range.
TEST(CompactNavigationState, ConversionErrorIsHalfAUnit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-8388.0f, 8388.0f), ang(-3.2f, 3.2f), vel(-32.0f, 32.0f);
  for (int iter = 0; iter < 20000; ++iter) {
    NavigationState full;
    full.timestamp_usec = (static_cast<std::uint64_t>(rng()) << 20) ^ rng();
    full.xi = pos(rng), full.eta = pos(rng), full.zeta = pos(rng);
    full.phi = ang(rng), full.theta = ang(rng);
    full.u = vel(rng), full.v = vel(rng), full.w = vel(rng), full.p = vel(rng), full.q = vel(rng);
    Compact c;
    ASSERT_TRUE(compact_from(full, c));
    EXPECT_EQ(c.timestamp_usec, full.timestamp_usec & 0xFFFFFFu);
    const NavigationState back = expand(c, 99);
    EXPECT_EQ(back.timestamp_usec, 99u);
    const struct {
      float a, b, unit;
    } pairs[] = {{full.xi, back.xi, 1e-3f},  {full.eta, back.eta, 1e-3f}, {full.zeta, back.zeta, 1e-3f},
                 {full.phi, back.phi, 1e-4f}, {full.theta, back.theta, 1e-4f}, {full.u, back.u, 1e-3f},
                 {full.v, back.v, 1e-3f},     {full.w, back.w, 1e-3f},     {full.p, back.p, 1e-3f},
                 {full.q, back.q, 1e-3f}};
    for (const auto& p : pairs) {
      const float ulps = 4.0f * std::numeric_limits<float>::epsilon() * std::fabs(p.a);
      ASSERT_LE(std::fabs(p.a - p.b), 0.5f * p.unit + ulps) << p.a << " " << p.b;
    }
  }
  // Hand cases: rounding to nearest, half away from zero.
  NavigationState full;
  full.xi = 1.2344f, full.eta = -1.2346f, full.phi = 0.00015f, full.q = -0.0005f;
  Compact c;
  ASSERT_TRUE(compact_from(full, c));
  EXPECT_EQ(c.xi_mm, 1234);
  EXPECT_EQ(c.eta_mm, -1235);
  EXPECT_EQ(c.phi_100urad, 2);
  EXPECT_EQ(c.q_mrad_s, -1);
}

TEST(CompactNavigationState, ConversionRefusesNonFiniteAndOutOfRange) {
  const struct {
    const char* what;
    void (*spoil)(NavigationState&);
  } cases[] = {{"NaN position", [](NavigationState& m) { m.eta = std::numeric_limits<float>::quiet_NaN(); }},
               {"position beyond 8388.607 m", [](NavigationState& m) { m.xi = 8388.7f; }},
               {"roll beyond 3.2767 rad", [](NavigationState& m) { m.phi = -3.3f; }},
               {"infinite rate", [](NavigationState& m) { m.q = std::numeric_limits<float>::infinity(); }},
               {"velocity beyond 32.767 m/s", [](NavigationState& m) { m.w = 33.0f; }}};
  for (const auto& k : cases) {
    NavigationState full;
    full.xi = 1.0f;
    k.spoil(full);
    Compact c;
    c.xi_mm = 42;
    EXPECT_FALSE(compact_from(full, c)) << k.what;
    EXPECT_EQ(c.xi_mm, 42) << k.what << ": left untouched";
  }
  NavigationState edge;
  edge.xi = -8388.6f, edge.phi = 3.14159265f, edge.u = -32.767f;
  Compact c;
  EXPECT_TRUE(compact_from(edge, c)) << "the range's own values fit";
  EXPECT_EQ(c.phi_100urad, 31416);
}

}  // namespace
