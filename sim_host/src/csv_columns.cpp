#include "quv/sim/csv_columns.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace quv::sim {

std::vector<std::string> split_cells(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

bool parse_finite(const std::string& cell, double& out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(out);
}

std::string read_csv_columns(const std::string& path, const std::vector<std::string>& required,
                             const std::vector<std::string>& optional, std::vector<std::vector<double>>& rows) {
  std::ifstream in(path);
  if (!in) return "cannot open input file " + path;
  std::string line;
  std::string expected;
  for (const std::string& n : required) expected += (expected.empty() ? "" : ",") + n;
  if (!std::getline(in, line)) return path + " is empty (expected a header with " + expected + ")";
  const std::vector<std::string> header = split_cells(line, ',');
  std::vector<std::string> names = required;
  names.insert(names.end(), optional.begin(), optional.end());
  std::vector<int> col(names.size(), -1);
  for (size_t i = 0; i < header.size(); ++i)
    for (size_t k = 0; k < names.size(); ++k)
      if (header[i] == names[k]) col[k] = static_cast<int>(i);
  for (size_t k = 0; k < required.size(); ++k)
    if (col[k] < 0) return path + ": header has no column " + names[k] + " (expected " + expected + ")";

  rows.clear();
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_cells(line, ',');
    std::vector<double> v(names.size(), 0.0);
    for (size_t k = 0; k < names.size(); ++k) {
      if (col[k] < 0) continue;
      if (static_cast<size_t>(col[k]) >= cells.size() || !parse_finite(cells[col[k]], v[k])) {
        std::ostringstream s;
        s << path << " line " << line_no << ": column " << names[k] << " is not a finite number";
        return s.str();
      }
    }
    if (!rows.empty() && !(v[0] > rows.back()[0])) {
      std::ostringstream s;
      s << path << " line " << line_no << ": " << names[0] << " = " << v[0] << " does not increase";
      return s.str();
    }
    rows.push_back(std::move(v));
  }
  return "";
}

}  // namespace quv::sim
