#pragma once
// Runs the `geograd` binary as a user would, in a scratch directory, and collects
// its exit code, stdout and stderr. Needs the geograd target built
// (GEOGRAD_BINARY_DIR/apps/geograd).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/io_test_util.h"

namespace geograd::testing {

inline const std::string kGeogradBinary = std::string(GEOGRAD_BINARY_DIR) + "/apps/geograd";

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kGeogradBinary))
        << kGeogradBinary << " is missing: build the geograd target first";
  }
  // `global_flags` go before `args` (e.g. "--threads 1": tiny runs only slow down
  // with spinning workers on a busy machine).
  Outcome run(const std::string& args, const std::string& global_flags = "") {
    const std::string out = dir.file("stdout"), err = dir.file("stderr");
    const std::string cmd = "'" + kGeogradBinary + "' " + global_flags + " " + args + " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    Outcome r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_bytes(out);
    r.err = read_bytes(err);
    return r;
  }
  ScratchDir dir;
};

}  // namespace geograd::testing
