#pragma once
// Paths to the mesh fixtures (tests/data/mesh) and the shared datasets, and a
// check that a call throws a given error type whose message has given parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "geograd/core/error.h"

namespace geograd::testing {

inline std::string mesh_fixture(const std::string& name) { return std::string(GEOGRAD_TEST_DATA) + "/mesh/" + name; }

// "" when the shared data folder is absent (tests then GTEST_SKIP).
inline std::string shared_dataset(const std::string& name) {
  const std::string path = std::string(GEOGRAD_SHARED_DATA) + "/" + name;
  return std::filesystem::is_directory(path) ? path : std::string();
}

// The alphabetically first file in dir.
inline std::string first_file(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file()) names.push_back(e.path().string());
  }
  std::sort(names.begin(), names.end());
  return names.empty() ? std::string() : names.front();
}

template <class ErrorType, class F>
void expect_error(const F& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << (parts.empty() ? "" : parts[0]) << "'";
  } catch (const ErrorType& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  }
}

}  // namespace geograd::testing
