#pragma once
// The host's ParamStore: quv-fc --params FILE keeps the flight controller's parameters
// (fc_params.hpp) in a JSON object of name -> number, read at the start and written by
// uavcan.protocol.param.ExecuteOpcode SAVE. The file is the DroneCAN names, not the simulator's
// nested layout, so that what a tool lists is what the file says.
#include <string>

#include "quv/dronecan/services/param_value.hpp"
#include "quv/fw/fc_config.hpp"
#include "quv/fw/param_store.hpp"

namespace quv::fwhost {

/// Sets the parameters FILE names in `cfg` (the others keep their values). Returns "" or one line
/// naming the problem ("FILE: ..."): not readable, not a JSON object, an unknown name, a value of
/// the wrong type or out of range. `cfg` is changed only when the whole file is good.
std::string load_param_file(const std::string& path, fw::FcConfig& cfg);

/// Every parameter of `cfg`, as load_param_file reads them (reals to float's shortest round trip).
std::string param_file_text(const fw::FcConfig& cfg);

/// A parameter value as the file writes it and quv-cmd shows it: a real as the shortest text that
/// reads back as the same float, an integer in decimal, a boolean as true/false, a string quoted,
/// an empty value as "(empty)".
std::string param_value_text(const dronecan::ParamValue& v);

class ParamFile final : public fw::ParamStore {
 public:
  explicit ParamFile(std::string path) : path_(std::move(path)) {}
  /// Writes a new file beside the old one and renames it over it: a crash mid-save leaves the old
  /// file whole.
  bool save(const fw::FcConfig& cfg) override;
  /// Removes the file (already gone is fine).
  bool erase() override;
  /// Why the last save or erase failed (one line), or "".
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string error_;
};

}  // namespace quv::fwhost
