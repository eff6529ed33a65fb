#pragma once
// Reading numeric CSV files by column name: a header row, then rows of finite numbers. Used by
// `quv-sim replay` (t,U1,U2,U3) and `quv-cmd setpoints` (t,xi,eta,zeta,...).
#include <string>
#include <vector>

namespace quv::sim {

/// Reads the columns named in `required` (all must be in the header) and `optional` (NaN-free
/// zeros where absent) in that order into rows. The first column named must be a time that
/// strictly increases. Returns "" or the problem with its line number.
std::string read_csv_columns(const std::string& path, const std::vector<std::string>& required,
                             const std::vector<std::string>& optional, std::vector<std::vector<double>>& rows);

/// Splits on `sep`, trimming spaces and a trailing CR from each cell.
std::vector<std::string> split_cells(const std::string& line, char sep);

/// A whole cell as a finite number.
bool parse_finite(const std::string& cell, double& out);

}  // namespace quv::sim
