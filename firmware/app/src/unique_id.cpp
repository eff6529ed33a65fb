#include "quv/fw/unique_id.hpp"

namespace quv::fw {

namespace {

constexpr uint64_t kFnvPrime = 0x100000001B3ull;

uint64_t fnv1a(uint64_t h, uint8_t node_id, const char* text, std::size_t len) {
  h = (h ^ node_id) * kFnvPrime;
  for (std::size_t i = 0; i < len; ++i) h = (h ^ static_cast<uint8_t>(text[i])) * kFnvPrime;
  return h;
}

}  // namespace

void derive_unique_id(const char* text, std::size_t len, uint8_t node_id, uint8_t (&out)[kUniqueIdLen]) {
  // The standard FNV-1a 64 offset basis, and a second one so the halves are not equal.
  const uint64_t halves[2] = {fnv1a(0xCBF29CE484222325ull, node_id, text, len),
                              fnv1a(0x84222325CBF29CE4ull, node_id, text, len)};
  for (std::size_t i = 0; i < kUniqueIdLen; ++i) out[i] = static_cast<uint8_t>(halves[i / 8] >> (8 * (i % 8)));
}

void unique_id_from_mcu_uid(const uint32_t (&uid)[3], uint8_t (&out)[kUniqueIdLen]) {
  for (std::size_t i = 0; i < kUniqueIdLen; ++i) out[i] = i < 12 ? static_cast<uint8_t>(uid[i / 4] >> (8 * (i % 4))) : 0;
}

}  // namespace quv::fw
