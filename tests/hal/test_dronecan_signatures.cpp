// The project's own data types: each .uavcan file under tools/dsdl/quv (read at run time) must
// normalise to the text kept in its C++ header, and give the signature, ID and size kept there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/dsdl_normalize.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"

#ifndef QUV_DSDL_DIR
#error "QUV_DSDL_DIR must point at tools/dsdl"
#endif

namespace quv::dronecan {
namespace {

namespace fs = std::filesystem;

struct Parsed {
  bool ok = false;
  std::uint16_t dtid = 0;
  std::string full_name;
  std::string normalized;
  std::size_t nested = 0;
};

Parsed parse_file(const fs::path& path) {
  Parsed p;
  std::ifstream in(path, std::ios::binary);
  if (!in) return p;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string src = ss.str();
  const std::string file = path.filename().string();
  const DsdlFileName fn = parse_dsdl_file_name(file.data(), file.size());
  if (!fn.ok || !fn.has_default_id) return p;
  // The namespace is the directory under tools/dsdl: quv/<file> -> "quv".
  p.full_name = path.parent_path().filename().string() + "." + std::string(fn.short_name, fn.short_name_len);
  char out[2048];
  const DsdlNormalizeResult r = dsdl_normalize(p.full_name.data(), p.full_name.size(), src.data(), src.size(), out, sizeof out);
  if (!r.ok) {
    ADD_FAILURE() << file << ": DSDL error at line " << r.error_line;
    return p;
  }
  p.ok = true;
  p.dtid = fn.default_id;
  p.normalized.assign(out, r.length);
  p.nested = r.nested_fields;
  return p;
}

// Serialised bit length of a normalised definition made of primitive scalars, static arrays and
// voids (what our own types use).
std::size_t fixed_bit_length(const std::string& normalized) {
  std::istringstream lines(normalized);
  std::string line;
  std::getline(lines, line);  // the type name
  std::size_t bits = 0;
  while (std::getline(lines, line)) {
    std::istringstream tok(line);
    std::string first, type;
    tok >> first;
    if (first.rfind("void", 0) == 0) {
      bits += std::stoul(first.substr(4));
      continue;
    }
    tok >> type;
    std::size_t count = 1;
    const auto br = type.find('[');
    if (br != std::string::npos) {
      EXPECT_NE(type[br + 1], '<') << "dynamic array in " << line;
      count = std::stoul(type.substr(br + 1));
      type = type.substr(0, br);
    }
    std::size_t width = 0;
    if (type == "bool") width = 1;
    else width = std::stoul(type.substr(type.find_first_of("0123456789")));
    bits += width * count;
  }
  return bits;
}

template <class T> void check_type(const char* file_name) {
  SCOPED_TRACE(file_name);
  const Parsed p = parse_file(fs::path(QUV_DSDL_DIR) / "quv" / file_name);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.normalized, std::string(T::kNormalizedDsdl));
  EXPECT_EQ(p.nested, 0u);
  EXPECT_EQ(dsdl_signature(p.normalized.data(), p.normalized.size()), T::kSignature)
      << "the wire format changed: update kSignature (and every node on the bus)";
  EXPECT_EQ(p.dtid, T::kDataTypeId);
  EXPECT_EQ(T::kMaxPayloadLen, (fixed_bit_length(p.normalized) + 7) / 8);
}

TEST(DroneCanOwnTypes, TrajectorySetpoint) { check_type<TrajectorySetpoint>("20650.TrajectorySetpoint.uavcan"); }
TEST(DroneCanOwnTypes, TrajectoryCommand) { check_type<TrajectoryCommand>("20651.TrajectoryCommand.uavcan"); }
TEST(DroneCanOwnTypes, ArmCommand) { check_type<ArmCommand>("20652.ArmCommand.uavcan"); }
TEST(DroneCanOwnTypes, NavigationState) { check_type<NavigationState>("20653.NavigationState.uavcan"); }
TEST(DroneCanOwnTypes, CompactNavigationState) {
  check_type<CompactNavigationState>("20654.CompactNavigationState.uavcan");
}

TEST(DroneCanOwnTypes, EveryFileIsCoveredAndInTheVendorRange) {
  const std::set<std::string> covered = {"20650.TrajectorySetpoint.uavcan", "20651.TrajectoryCommand.uavcan",
                                         "20652.ArmCommand.uavcan", "20653.NavigationState.uavcan",
                                         "20654.CompactNavigationState.uavcan"};
  std::set<std::string> found;
  std::set<std::uint16_t> ids;
  for (const auto& e : fs::directory_iterator(fs::path(QUV_DSDL_DIR) / "quv")) {
    if (e.path().extension() != ".uavcan") continue;
    found.insert(e.path().filename().string());
    const Parsed p = parse_file(e.path());
    ASSERT_TRUE(p.ok) << e.path();
    // dronecan/DSDL README: [20000, 21000) are the vendor-specific message type IDs.
    EXPECT_GE(p.dtid, 20000) << e.path();
    EXPECT_LT(p.dtid, 21000) << e.path();
    EXPECT_TRUE(ids.insert(p.dtid).second) << "duplicate ID " << p.dtid;
    // ASCII only, so every DSDL tool reads it.
    std::ifstream in(e.path(), std::ios::binary);
    for (char c; in.get(c);) ASSERT_TRUE(static_cast<unsigned char>(c) < 0x80) << e.path();
  }
  EXPECT_EQ(found, covered);
}

}  // namespace
}  // namespace quv::dronecan
