#pragma once
// Plots are drawn by the Python scripts in tools/plot with matplotlib, run by an interpreter that
// can import it (Debian's /usr/bin/python3 first; $QUV_PYTHON overrides).
#include <string>

namespace quv::sim {

/// Runs tools/plot/<script> with `args`. Returns "" or the problem.
std::string run_plot_script(const std::string& script, const std::string& args);

}  // namespace quv::sim
