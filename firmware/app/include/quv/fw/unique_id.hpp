#pragma once
// The 16-byte unique ID of GetNodeInfo's hardware_version, from what a board has that is its own:
// the host's /etc/machine-id (text), folded with the node ID so that two nodes on one machine
// differ. On the STM32 the 96-bit device UID as it is (unique_id_from_mcu_uid), as AP_Periph
// does: 12 bytes, 4 zero bytes after them.
#include <cstddef>
#include <cstdint>

namespace quv::fw {

inline constexpr std::size_t kUniqueIdLen = 16;

/// Two 64-bit FNV-1a hashes of `text` (different offset bases), each seeded with node_id, written
/// little-endian into out. Not a cryptographic hash: the ID only has to be stable and distinct.
void derive_unique_id(const char* text, std::size_t len, uint8_t node_id, uint8_t (&out)[kUniqueIdLen]);

/// The STM32's 96-bit unique device ID (three words at 0x1FFF7A10 on the F2 and F4, RM0033
/// §32.2, RM0090 §39.1), the words in address order and each little-endian: the bytes as they lie
/// in memory, then four zeros.
void unique_id_from_mcu_uid(const uint32_t (&uid)[3], uint8_t (&out)[kUniqueIdLen]);

}  // namespace quv::fw
