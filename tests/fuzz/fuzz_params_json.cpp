// The JSON parameter reader (sim_host params_json: load_params_file, as quv-sim --params and
// quv-plant --params call it) on any file content. Asserted: no exception escapes (libFuzzer
// reports one as a crash); a refused file leaves the parameters as they were (the defaults); an
// accepted one gives parameters that params_to_json writes as a document apply_params accepts
// again over the defaults, to the same parameters (what `quv-sim params` prints can be read back).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "quv/sim/params_json.hpp"
#include "temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace quv::sim;
  static quv::fuzz::TempFile file;
  static const nlohmann::json defaults = params_to_json(SimParams{});
  SimParams params;
  const std::string err = load_params_file(file.write(data, size), params);
  const nlohmann::json loaded = params_to_json(params);
  if (!err.empty()) {
    QUV_FUZZ_CHECK(loaded == defaults, "refused (%s), yet the parameters changed", err.c_str());
    return 0;
  }
  SimParams again;
  const std::string err2 = apply_params(loaded, again);
  QUV_FUZZ_CHECK(err2.empty(), "the accepted parameters, written out, are refused: %s (%s)", err2.c_str(),
                 loaded.dump().c_str());
  QUV_FUZZ_CHECK(params_to_json(again) == loaded, "written out and read again, the parameters differ");
  return 0;
}
