#pragma once
// Small helpers shared by the DroneCAN tests.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "dronecan_golden_vectors.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::dronecan::test {

inline hal::CanFrame to_can_frame(const golden::Frame& g) {
  hal::CanFrame f;
  f.id = g.can_id;
  f.len = g.len;
  f.extended = true;
  for (int i = 0; i < g.len; ++i) f.data[i] = g.data[i];
  return f;
}

inline std::string hex(const std::uint8_t* p, std::size_t n) {
  std::string s;
  char b[4];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02X", p[i]);
    if (i) s += ' ';
    s += b;
  }
  return s;
}

inline ::testing::AssertionResult frame_matches(const hal::CanFrame& f, const golden::Frame& g) {
  bool same = f.id == g.can_id && f.len == g.len && f.extended && !f.rtr && !f.error && !f.fd;
  for (int i = 0; same && i < g.len; ++i) same = f.data[i] == g.data[i];
  if (same) return ::testing::AssertionSuccess();
  char id[32];
  std::snprintf(id, sizeof id, "0x%08X vs 0x%08X", static_cast<unsigned>(f.id), static_cast<unsigned>(g.can_id));
  return ::testing::AssertionFailure() << "id " << id << ", got [" << hex(f.data, f.len) << "] want ["
                                       << hex(g.data, g.len) << "]";
}

}  // namespace quv::dronecan::test
