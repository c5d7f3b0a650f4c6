// geograd: one binary, one subcommand per file (apps/cmd_*.cpp, listed in
// apps/commands.def). main() wires the global flags, parses, runs the chosen
// subcommand and turns every failure into an exit code (see cli.h).
#include <algorithm>
#include <iostream>
#include <limits>
#include <new>
#include <thread>
#include <string>
#include <vector>

#include "cli.h"
#include "geograd/core/build_info.h"
#include "geograd/core/parallel.h"
#include "geograd/tensor/gemm_bf16.h"

namespace geograd::cli {
#define GEOGRAD_COMMAND(name) Command add_##name##_command(CLI::App& app, const Globals& globals);
#include "commands.def"
#undef GEOGRAD_COMMAND
}  // namespace geograd::cli

namespace {

using namespace geograd::cli;

std::string version_text() {
  const auto info = geograd::build_info();
  std::string s = "geograd " + info.front().second + "\nbuilt with:";
  for (size_t i = 1; i < info.size(); ++i) {
    std::string name = info[i].first;
    name.resize(std::max<size_t>(name.size() + 1, 10), ' ');
    s += "\n  " + name + info[i].second;
  }
  return s;
}

const char* const kFooter =
    "Exit codes:\n"
    "  0  success\n"
    "  1  runtime failure (bad or missing file, shape mismatch, ...): one line\n"
    "     'geograd: error: <message>' on stderr\n"
    "  2  usage error (unknown flag, missing argument, bad value)\n"
    "Results go to stdout; logs and progress go to stderr.";

// Error messages are printed on one line, whatever the library put in them.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// --threads beyond a few per core only costs memory (each worker keeps its
// buffers); more than kMaxThreadsPerCore per core is capped, with a warning.
constexpr int kMaxThreadsPerCore = 4;

int thread_count(const Globals& globals) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int cap = kMaxThreadsPerCore * cores;
  if (globals.threads <= cap) return globals.threads;
  warn(globals, {"--threads " + std::to_string(globals.threads) + " is more than " +
                 std::to_string(kMaxThreadsPerCore) + " per core on these " + std::to_string(cores) +
                 " cores; using " + std::to_string(cap)});
  return cap;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"geograd: geometric deep learning on the CPU", "geograd"};
  Globals globals;
  app.set_version_flag("--version", version_text, "Print the versions of geograd and the libraries it was built with");
  app.add_option("--threads", globals.threads, "Worker threads (default: GEOGRAD_NUM_THREADS, else all cores)")
      ->check(number_in(1, std::numeric_limits<double>::infinity()));
  app.add_option("--precision", globals.precision,
                 "Float32 matrix products: fp32, or bf16 (inputs rounded to bfloat16, float32 sums, on Intel AMX; "
                 "about 2-5x faster, ~3 significant digits per product input; default: GEOGRAD_MATMUL_PRECISION, "
                 "else fp32)")
      ->check(CLI::IsMember({"fp32", "bf16"}));
  app.add_flag("-q,--quiet", globals.quiet, "No logs or progress on stderr");
  app.require_subcommand(1);
  app.fallthrough();  // global flags may come after the subcommand
  app.footer(kFooter);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "geograd: usage error: " + one_line(e.what()) + "\nRun 'geograd --help' for usage.\n";
  });

  const std::vector<Command> commands = {
#define GEOGRAD_COMMAND(name) add_##name##_command(app, globals),
#include "commands.def"
#undef GEOGRAD_COMMAND
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here too, with exit code 0 (printed on stdout).
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  try {
    if (globals.threads > 0) geograd::set_num_threads(thread_count(globals));
    if (!globals.precision.empty())
      geograd::set_matmul_precision(globals.precision == "bf16" ? geograd::MatmulPrecision::bf16
                                                                : geograd::MatmulPrecision::fp32);
    for (const Command& c : commands)
      if (*c.app) c.run();
    finish_output();
    return kExitOk;
  } catch (const UsageError& e) {
    std::cerr << "geograd: usage error: " << one_line(e.what()) << "\nRun 'geograd --help' for usage.\n";
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "geograd: error: out of memory (the input or the model needs more than this machine has)\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "geograd: error: " << one_line(e.what()) << "\n";
    return kExitFailure;
  }
}
