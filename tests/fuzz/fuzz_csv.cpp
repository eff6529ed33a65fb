// The CSV readers (sim_host csv_columns): the replay input of `quv-sim replay` (read_input_csv:
// t,U1,U2,U3) and the setpoint stream of `quv-cmd setpoints` (read_csv_columns with its columns),
// on any file content. Asserted: no exception escapes; what is accepted is finite with the time
// strictly increasing (the readers' contract), the replay has at least two rows; and the rows,
// written back as CSV with every digit (%.17g), read back to the same numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "quv/sim/csv_columns.hpp"
#include "quv/sim/replay.hpp"
#include "temp_file.hpp"

namespace {

using namespace quv::sim;

const std::vector<std::string> kSetpointRequired = {"t", "xi", "eta", "zeta"};
const std::vector<std::string> kSetpointOptional = {"v_xi", "v_eta", "v_zeta", "a_xi", "a_eta", "a_zeta"};

void check_rows(const std::vector<std::vector<double>>& rows, std::size_t width, const char* what) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    QUV_FUZZ_CHECK(rows[i].size() == width, "%s row %zu has %zu values", what, i, rows[i].size());
    for (double v : rows[i]) QUV_FUZZ_CHECK(std::isfinite(v), "%s row %zu: a value not finite", what, i);
    if (i) QUV_FUZZ_CHECK(rows[i][0] > rows[i - 1][0], "%s row %zu: time does not increase", what, i);
  }
}

std::string as_csv(const std::vector<std::string>& names, const std::vector<std::vector<double>>& rows) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? "," : "") + names[k];
  s += '\n';
  char cell[40];
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      std::snprintf(cell, sizeof cell, "%s%.17g", k ? "," : "", r[k]);
      s += cell;
    }
    s += '\n';
  }
  return s;
}

void read_back(quv::fuzz::TempFile& file, const std::vector<std::string>& names,
               const std::vector<std::vector<double>>& rows, const std::vector<std::string>& optional, const char* what) {
  const std::string text = as_csv(names, rows);
  const std::string& path = file.write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  std::vector<std::string> required(names.begin(), names.end() - optional.size());
  std::vector<std::vector<double>> again;
  const std::string err = read_csv_columns(path, required, optional, again);
  QUV_FUZZ_CHECK(err.empty(), "%s: its rows written back are refused: %s", what, err.c_str());
  QUV_FUZZ_CHECK(again == rows, "%s: its rows written back read as other numbers", what);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static quv::fuzz::TempFile file;
  const std::string& path = file.write(data, size);

  std::vector<InputRow> inputs;
  const bool replay_ok = read_input_csv(path, inputs).empty();
  std::vector<std::vector<double>> setpoints;
  const bool setpoints_ok = read_csv_columns(path, kSetpointRequired, kSetpointOptional, setpoints).empty();

  if (replay_ok) {
    QUV_FUZZ_CHECK(inputs.size() >= 2, "a replay of %zu rows accepted", inputs.size());
    std::vector<std::vector<double>> rows;
    for (const InputRow& r : inputs) rows.push_back({r.t_s, r.U.U1, r.U.U2, r.U.U3});
    check_rows(rows, 4, "replay");
    read_back(file, {"t", "U1", "U2", "U3"}, rows, {}, "replay");
  }
  if (setpoints_ok) {
    check_rows(setpoints, kSetpointRequired.size() + kSetpointOptional.size(), "setpoints");
    std::vector<std::string> names = kSetpointRequired;
    names.insert(names.end(), kSetpointOptional.begin(), kSetpointOptional.end());
    read_back(file, names, setpoints, kSetpointOptional, "setpoints");
  }
  return 0;
}
