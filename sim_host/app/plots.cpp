#include "plots.hpp"

#include <cstdlib>
#include <vector>

namespace quv::sim {

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool imports_matplotlib(const std::string& python) {
  const std::string cmd = shell_quote(python) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

std::string find_python() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("QUV_PYTHON")) candidates.emplace_back(env);
  candidates.insert(candidates.end(), {"/usr/bin/python3", "python3"});
  for (const std::string& p : candidates)
    if (imports_matplotlib(p)) return p;
  return "";
}

}  // namespace

std::string run_plot_script(const std::string& script, const std::string& args) {
  static const std::string python = find_python();
  if (python.empty())
    return "no Python interpreter with matplotlib found (install python3-matplotlib, set QUV_PYTHON, or pass --no-plots)";
  const std::string cmd = shell_quote(python) + " " + shell_quote(std::string(QUV_PLOT_DIR) + "/" + script) + " " + args;
  const int rc = std::system(cmd.c_str());
  return rc == 0 ? "" : "plot script " + script + " failed (exit status " + std::to_string(rc) + ")";
}

}  // namespace quv::sim
