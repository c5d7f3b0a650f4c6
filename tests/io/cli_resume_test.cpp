// A training run killed at any point resumes into the same bits as a run never
// killed. strace kills the process at the Nth rename (the instant each output
// file would appear), for every N the run has; the run is then resumed from
// MODEL.last.safetensors (or started again when it died before the first one)
// and its files compared with the uninterrupted run's.
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "geograd/io/safetensors.h"
#include "io/cli_fixture.h"
#include "models/points_test_data.h"

using geograd::testing::read_bytes;
namespace fs = std::filesystem;

namespace {

class CliResume : public geograd::testing::CliFixture {
 protected:
  std::string train_args(const std::string& out) {
    return "-q --threads 1 train --preset pointnet-cls --data '" + dir.file("toy") +
           "' --points 32 --epochs 2 --batch 4 --seed 3 --out '" + out + "'";
  }
  // strace's command line for `args` to geograd. LeakSanitizer cannot run under
  // ptrace (in the --sanitize build a traced run would end in its "fatal error",
  // exit 1, whether or not it was killed), so traced runs go without it; the
  // untraced runs keep it.
  std::string traced(const std::string& strace_args, const std::string& args) {
    return "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" strace -f -qq " + strace_args + " '" +
           geograd::testing::kGeogradBinary + "' " + args;
  }
  int shell(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

// The metrics without the wall-clock seconds.
std::string metrics_without_time(const std::string& path) {
  std::string out;
  std::istringstream in(read_bytes(path));
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("seconds");
    out += j.dump() + "\n";
  }
  return out;
}

void expect_same_tensors(const std::string& a, const std::string& b, const std::string& what) {
  const geograd::io::TensorFile x = geograd::io::read_safetensors(a), y = geograd::io::read_safetensors(b);
  ASSERT_EQ(x.tensors.size(), y.tensors.size()) << what;
  for (const auto& [name, t] : x.tensors) {
    ASSERT_TRUE(y.tensors.count(name)) << what << ": " << name;
    const geograd::Tensor& u = y.tensors.at(name);
    ASSERT_EQ(t.nbytes(), u.nbytes()) << what << ": " << name;
    EXPECT_EQ(std::memcmp(t.raw_data(), u.raw_data(), t.nbytes()), 0) << what << ": " << name;
  }
}

}  // namespace

TEST_F(CliResume, KilledAtEveryFileResumesToTheSameBits) {
  if (shell("strace -qq -o /dev/null true >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace cannot trace here";
  geograd::testing::write_toy_dataset(dir.path() / "toy", 8, 4, 48);
  const std::string full = dir.file("full.safetensors");
  ASSERT_EQ(shell("'" + geograd::testing::kGeogradBinary + "' " + train_args(full)), 0);
  const std::string count = dir.file("renames.txt");
  ASSERT_EQ(shell(traced("-e trace=rename -o '" + count + "'", train_args(dir.file("counted.safetensors")))), 0);
  const std::string trace = read_bytes(count);
  const int renames = static_cast<int>(std::count(trace.begin(), trace.end(), '\n'));
  ASSERT_GE(renames, 7) << "two epochs write at least best, last, metrics and curves, then last, metrics and curves";

  for (int n = 1; n <= renames; ++n) {
    const fs::path run_dir = dir.path() / ("kill_" + std::to_string(n));
    fs::create_directories(run_dir);
    const std::string out = (run_dir / "m.safetensors").string();
    const int killed = shell(traced("-o /dev/null -e trace=rename -e inject=rename:signal=KILL:when=" + std::to_string(n),
                                    train_args(out) + " 2>/dev/null"));
    EXPECT_NE(killed, 0) << "the run was not killed at rename " << n;
    const std::string last = (run_dir / "m.last.safetensors").string();
    const std::string resume = fs::exists(last) ? " --resume '" + last + "'" : "";
    const std::string what = "killed at rename " + std::to_string(n);
    // Killed after its final checkpoint, the run has nothing left to train but still remakes its side files.
    const geograd::testing::Outcome r = run(train_args(out) + resume);
    ASSERT_TRUE(r.exit_code == 0 || geograd::testing::contains(r.err, "nothing to train")) << what << ": " << r.err;
    expect_same_tensors(full, out, what + ", best");
    expect_same_tensors(dir.file("full.last.safetensors"), last, what + ", last");
    EXPECT_EQ(metrics_without_time(dir.file("full.metrics.jsonl")), metrics_without_time((run_dir / "m.metrics.jsonl").string()))
        << what;
    for (const auto& e : fs::directory_iterator(run_dir))
      EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << what << ": " << e.path();
  }
}
