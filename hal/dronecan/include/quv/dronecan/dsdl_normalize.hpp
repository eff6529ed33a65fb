#pragma once
// The normalised DSDL definition a data type signature is computed from (DroneCAN spec ch. 3
// "Signature"; pydronecan dsdl/parser.py CompoundType.get_dsdl_signature_source_definition):
//   * the first line is the full type name, e.g. "uavcan.equipment.esc.RawCommand";
//   * then one line per field, in order: "<cast mode> <type>[<array>] <name>", the cast mode
//     written out even where the source leaves it to the default ("saturated"); void fields as
//     "voidN"; compound fields as "<full type name>[<array>] <name>" with no cast mode;
//     "[<N]" is written "[<=N-1]";
//   * "@union" and the service request/response mark "---" keep their own lines;
//   * comments, constants, blank lines and extra whitespace are dropped; lines are joined with
//     "\n" and there is no trailing newline.
// This is host tooling (tests, tools): the firmware only keeps the resulting constants.
#include <cstddef>
#include <cstdint>

namespace quv::dronecan {

struct DsdlNormalizeResult {
  bool ok = false;
  std::size_t length = 0;         // characters written to out (no NUL is written)
  std::size_t error_line = 0;     // 1-based source line of the first error, 0 if none
  std::size_t nested_fields = 0;  // compound-typed fields: the signature must be extended for each
  bool is_service = false;
};

/// Normalises `source` (the text of a .uavcan file) of the type `full_name` into out.
DsdlNormalizeResult dsdl_normalize(const char* full_name, std::size_t full_name_len, const char* source,
                                   std::size_t source_len, char* out, std::size_t out_capacity);

struct DsdlFileName {
  bool ok = false;
  bool has_default_id = false;
  std::uint16_t default_id = 0;
  const char* short_name = nullptr;  // points into the given name
  std::size_t short_name_len = 0;
};

/// Splits "<default ID>.<ShortName>.uavcan" or "<ShortName>.uavcan" (no directories).
DsdlFileName parse_dsdl_file_name(const char* file_name, std::size_t len);

}  // namespace quv::dronecan
