#pragma once
// What every `geograd` subcommand shares: global options, exit codes, where
// output goes, and how a subcommand plugs in.
//
// Adding a subcommand `foo`: write apps/cmd_foo.cpp defining
//   cli::Command add_foo_command(CLI::App& app, const cli::Globals& globals);
// (add_subcommand + its options, returning the function to run once parsing has
// succeeded), and add the line GEOGRAD_COMMAND(foo) to apps/commands.def.
// Library errors thrown from the run function become exit code 1; option errors
// are caught by CLI11 before anything runs and become exit code 2.
#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace geograd::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  // runtime failure: bad file, shape mismatch, ...
  kExitUsage = 2,    // bad command line
};

// A bad command line found after parsing (exit code 2, like CLI11's own errors).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Filled by the global flags before any command runs.
struct Globals {
  int threads = 0;  // 0: keep the default (GEOGRAD_NUM_THREADS or all cores)
  std::string precision;  // "fp32" or "bf16"; empty: keep the default (GEOGRAD_MATMUL_PRECISION or fp32)
  bool quiet = false;
};

struct Command {
  CLI::App* app = nullptr;    // the subcommand, to see whether it was chosen
  std::function<void()> run;  // runs after a successful parse
};

// Results go to stdout; logs and progress go to stderr, silenced by --quiet.
std::ostream& out();
std::ostream& log(const Globals& globals);
// Each as "geograd: warning: <w>" on the log (what reading an input repaired).
void warn(const Globals& globals, const std::vector<std::string>& warnings);
void print_json(const nlohmann::ordered_json& j);
// Text from files (class names, metadata) as one printable line: newlines and
// tabs as C escapes, other control characters as '?'.
std::string printable(const std::string& s);
// Flushes stdout; throws geograd::IoError when the results could not be
// written (a full disk, a closed pipe): a command is done only once they are out.
void finish_output();

// Numbers a flag accepts: finite, in [min, max] (either side may be open:
// +-infinity), with a message that says so.
CLI::Validator number_in(double min, double max);
CLI::Validator positive_number();
// An output file name: it must end in `extension` (any case), so that a file
// is never written in a format its name does not say. A device or FIFO
// (/dev/null) passes only with `devices` (commands that write one file; those
// writing files beside it would write them into /dev).
CLI::Validator output_named(const std::string& extension, bool devices = false);
// Throws UsageError when `output` is one of `inputs` (the same file, by any
// path), which writing it would destroy.
void check_not_input(const std::string& output, const std::vector<std::string>& inputs);
// A seed: a decimal whole number from 0 to 2^64 - 1 (no sign, no wrap-around).
CLI::Validator seed_value();

}  // namespace geograd::cli
