#pragma once
// What every command-line program of the project does the same way (README, "Conventions"):
//   - bad usage exits with status 2 and one line "PROG: error: WHAT" on stderr (CLI11's own
//     statuses, 105, 106, 109, ..., are folded into it);
//   - numbers are checked for NaN and infinity as well as for their range: CLI11's Range lets a
//     NaN through, since every comparison with it is false;
//   - standard output is checked when the program ends: a full disk or a closed pipe is an
//     error (exit 1), not a success.
#include <CLI/CLI.hpp>

namespace quv::cli {

inline constexpr int kExitBadUsage = 2;

/// Parses the command line. Returns -1 when the program should go on; otherwise the status to
/// exit with: 0 after --help, kExitBadUsage after one error line.
int parse(CLI::App& app, int argc, char** argv, const char* prog);

/// A finite number within [lo, hi].
CLI::Validator finite_range(double lo, double hi);
/// A finite number > 0.
CLI::Validator positive_finite();
/// A finite number >= 0.
CLI::Validator non_negative_finite();

/// Prints "PROG: error: WHAT" and returns kExitBadUsage, for checks after parsing.
int bad_usage(const char* prog, const std::string& what);

/// The program's exit: flushes and closes standard output; if anything written to it was lost,
/// one error line and status 1 (unless `status` is already an error).
int finish(int status, const char* prog);

}  // namespace quv::cli
