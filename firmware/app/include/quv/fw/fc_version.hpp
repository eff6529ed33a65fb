#pragma once
// What the flight controller says it is in uavcan.protocol.GetNodeInfo: its name, the project's
// version, and the git commit it was built from (set by CMake at configure time, fc_version.cmake).
#include <cstdint>

namespace quv::fw {

/// DroneCAN node names are reverse-domain.
inline constexpr char kFcNodeName[] = "org.quv.fc";

struct FcVersion {
  uint8_t major = 0;
  uint8_t minor = 0;
  bool vcs_commit_known = false;  // false outside a git checkout
  uint32_t vcs_commit = 0;        // the first 8 hex digits of the commit, as a number
};

/// The version of this build (the project's VERSION in the top CMakeLists.txt, and its commit).
FcVersion fc_version();

}  // namespace quv::fw
