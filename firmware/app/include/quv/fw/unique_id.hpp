#pragma once
// The 16-byte unique ID of GetNodeInfo's hardware_version, from what a board has that is its own:
// the host's /etc/machine-id (text), folded with the node ID so that two nodes on one machine
// differ. On the STM32 the 96-bit device UID would be used as it is (not done here).
#include <cstddef>
#include <cstdint>

namespace quv::fw {

inline constexpr std::size_t kUniqueIdLen = 16;

/// Two 64-bit FNV-1a hashes of `text` (different offset bases), each seeded with node_id, written
/// little-endian into out. Not a cryptographic hash: the ID only has to be stable and distinct.
void derive_unique_id(const char* text, std::size_t len, uint8_t node_id, uint8_t (&out)[kUniqueIdLen]);

}  // namespace quv::fw
