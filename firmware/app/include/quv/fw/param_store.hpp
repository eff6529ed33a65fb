#pragma once
// Where the flight controller keeps its parameters across restarts
// (uavcan.protocol.param.ExecuteOpcode): a file on the host (firmware/host/param_file.hpp), flash
// on the MCU later. The app only asks; the board decides how, and how long it may take (a flash
// erase stalls the core, which is one reason both opcodes are refused while armed).
#include "quv/fw/fc_config.hpp"

namespace quv::fw {

class ParamStore {
 public:
  /// OPCODE_SAVE: keep `cfg`'s parameters (fc_params.hpp) for the next start. False if they could
  /// not be kept (the old ones then still stand).
  virtual bool save(const FcConfig& cfg) = 0;
  /// OPCODE_ERASE: forget what was saved, so the next start takes the build's defaults. The
  /// running values stay as they are until then, as DroneCAN describes it.
  virtual bool erase() = 0;

 protected:
  ~ParamStore() = default;
};

}  // namespace quv::fw
