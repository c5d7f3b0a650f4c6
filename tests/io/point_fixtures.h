#pragma once
// The point-cloud reader fixtures (tests/data/points): their paths and the five
// points (with normals) the small ones hold.
#include <string>
#include <vector>

namespace geograd::testing {

inline std::string point_fixture(const std::string& name) { return std::string(GEOGRAD_TEST_DATA) + "/points/" + name; }

inline const std::vector<float> kFixtureXyz = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0.5f, 0.25f, -1.5f};
inline const std::vector<float> kFixtureNormals = {0, 0, 1, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, 0, -1};

}  // namespace geograd::testing
