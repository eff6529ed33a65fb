#include "quv/cli/cli_support.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace quv::cli {

int parse(CLI::App& app, int argc, char** argv, const char* prog) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --version and the like
    std::string what = e.what();
    // CLI11 writes some messages over several lines ("... Run with --help"): keep the first.
    const size_t nl = what.find('\n');
    if (nl != std::string::npos) what.resize(nl);
    return bad_usage(prog, what);
  }
  return -1;
}

namespace {
bool read_number(const std::string& text, double& v) {
  try {
    size_t used = 0;
    v = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

// A validator that takes finite numbers for which `ok` holds; `want` completes "is not a ...".
template <class Ok> CLI::Validator finite_number(Ok ok, const std::string& want, const std::string& name) {
  return CLI::Validator(
      [ok, want](std::string& text) -> std::string {
        double v = 0;
        if (!read_number(text, v) || !std::isfinite(v) || !ok(v)) return "'" + text + "' is not a " + want;
        return {};
      },
      name);
}

}  // namespace

CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "[" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
  return finite_number([lo, hi](double v) { return v >= lo && v <= hi; }, "finite number in " + range,
                       "FINITE in " + range);
}

CLI::Validator positive_finite() {
  return finite_number([](double v) { return v > 0; }, "finite positive number", "POSITIVE");
}

CLI::Validator non_negative_finite() {
  return finite_number([](double v) { return v >= 0; }, "finite number >= 0", "NON-NEGATIVE");
}

int bad_usage(const char* prog, const std::string& what) {
  std::fprintf(stderr, "%s: error: %s\n", prog, what.c_str());
  return kExitBadUsage;
}

int finish(int status, const char* prog) {
  errno = 0;
  const bool lost = std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  const int err = errno;
  const bool close_failed = std::fclose(stdout) != 0;
  if (lost || close_failed) {
    std::fprintf(stderr, "%s: error: cannot write standard output: %s\n", prog,
                 std::strerror(err != 0 ? err : errno));
    return status != 0 ? status : 1;
  }
  return status;
}

}  // namespace quv::cli
