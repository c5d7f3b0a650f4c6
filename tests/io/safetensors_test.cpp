// Safetensors round trips (every dtype, rank 0..6, empty tensors, metadata), the
// reference writer's exact layout, atomic writes, and every malformed-file case
// the reader must refuse with a message naming the file and the problem.
#include "geograd/io/safetensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "io/io_test_util.h"

using namespace geograd;
using namespace geograd::io;
using geograd::testing::expect_io_error;
using geograd::testing::read_bytes;
using geograd::testing::ScratchDir;
using geograd::testing::write_bytes;

namespace {

std::string length_prefix(uint64_t n) {
  std::string s(8, '\0');
  for (int i = 0; i < 8; ++i) s[i] = static_cast<char>(n >> (8 * i));
  return s;
}

// A file from a hand-written header and data section.
std::string raw_file(const std::string& header, const std::string& data = "") {
  return length_prefix(header.size()) + header + data;
}

void expect_same_bits(const Tensor& a, const Tensor& b, const std::string& name) {
  ASSERT_TRUE(b.defined()) << name;
  EXPECT_EQ(a.dtype(), b.dtype()) << name;
  EXPECT_EQ(a.shape(), b.shape()) << name;
  ASSERT_EQ(a.nbytes(), b.nbytes()) << name;
  if (a.nbytes() > 0) {
    EXPECT_EQ(std::memcmp(a.raw_data(), b.raw_data(), a.nbytes()), 0) << name;
  }
}

void expect_round_trip(const TensorFile& f, const std::string& path) {
  write_safetensors(path, f);
  const TensorFile back = read_safetensors(path);
  EXPECT_EQ(back.metadata, f.metadata);
  ASSERT_EQ(back.tensors.size(), f.tensors.size());
  for (const auto& [name, t] : f.tensors) expect_same_bits(t, back.tensors.at(name), name);
}

class Safetensors : public ::testing::Test {
 protected:
  ScratchDir dir;
  std::string path = dir.file("t.safetensors");
  // Writes `bytes` and expects reading to fail naming the file and `problem`.
  void expect_refused(const std::string& bytes, const std::string& problem) {
    write_bytes(path, bytes);
    expect_io_error([&] { read_safetensors(path); }, {path, problem});
  }
};

}  // namespace

TEST_F(Safetensors, RoundTripsEveryDtypeBitForBit) {
  const float f32_special[] = {std::numeric_limits<float>::quiet_NaN(), INFINITY, -INFINITY, -0.0f, 1e-40f,
                               std::numeric_limits<float>::max()};
  TensorFile f;
  f.tensors["f32"] = Tensor::from_vector(std::vector<float>(std::begin(f32_special), std::end(f32_special)), {2, 3});
  f.tensors["f64"] = Tensor::from_vector(std::vector<double>{M_PI, -1e-310, 1e300, -0.0}, {4});
  f.tensors["i32"] = Tensor::from_vector(std::vector<int32_t>{INT32_MIN, -1, 0, INT32_MAX}, {2, 2});
  f.tensors["i64"] = Tensor::from_vector(std::vector<int64_t>{INT64_MIN, (int64_t{1} << 53) + 1, INT64_MAX}, {3});
  expect_round_trip(f, path);
}

TEST_F(Safetensors, RoundTripsRanksZeroToSix) {
  TensorFile f;
  std::vector<int64_t> dims;
  for (int rank = 0; rank <= Shape::kMaxRank; ++rank) {
    const Shape s(dims);
    f.tensors["rank" + std::to_string(rank)] = Tensor::uniform(s, -1, 1, rank % 2 ? DType::F64 : DType::F32);
    dims.push_back(rank % 3 + 1);
  }
  expect_round_trip(f, path);
  EXPECT_EQ(read_safetensors(path).tensors.at("rank6").shape(), Shape({1, 2, 3, 1, 2, 3}));
}

TEST_F(Safetensors, RoundTripsEmptyTensorsBetweenOthers) {
  TensorFile f;
  f.tensors["a"] = Tensor::arange(3);
  f.tensors["b_empty"] = Tensor::zeros({0}, DType::F32);
  f.tensors["c_empty"] = Tensor::zeros({4, 0, 2}, DType::I32);
  f.tensors["d"] = Tensor::arange(2, DType::I32);
  expect_round_trip(f, path);
  const SafetensorsHeader h = read_safetensors_header(path);
  EXPECT_EQ(h.tensors.at("b_empty").begin, h.tensors.at("b_empty").end);
}

TEST_F(Safetensors, RoundTripsMetadataAndNoTensors) {
  TensorFile f;
  f.metadata = {{"config", R"({"k": 20, "classes": ["a", "b"]})"},
                {"unicode", "M\xC3\xB6" "bius \xE2\x9C\x93"},
                {"escapes", "tab\t \"quoted\" back\\slash\nnew line \x01"},
                {"", "empty key"}};
  expect_round_trip(f, path);
  expect_round_trip(TensorFile{}, dir.file("empty.safetensors"));
}

// The header the reference Python writer (safetensors 0.8) produces for the same
// tensors: widest dtype first (I64, F64, F32, I32), then by name; compact JSON.
TEST_F(Safetensors, MatchesTheReferenceWritersLayoutByteForByte) {
  TensorFile f;
  f.tensors["a"] = Tensor::zeros({3}, DType::I32);
  f.tensors["b"] = Tensor::zeros({2}, DType::F32);
  f.tensors["c"] = Tensor::zeros({1}, DType::F64);
  f.tensors["d"] = Tensor::zeros({1}, DType::I64);
  f.tensors["e"] = Tensor::zeros({}, DType::F32);
  write_safetensors(path, f);
  const std::string header =
      R"({"d":{"dtype":"I64","shape":[1],"data_offsets":[0,8]},"c":{"dtype":"F64","shape":[1],)"
      R"("data_offsets":[8,16]},"b":{"dtype":"F32","shape":[2],"data_offsets":[16,24]},)"
      R"("e":{"dtype":"F32","shape":[],"data_offsets":[24,28]},"a":{"dtype":"I32","shape":[3],)"
      R"("data_offsets":[28,40]}})";
  EXPECT_EQ(read_bytes(path), raw_file(header, std::string(40, '\0')));
}

TEST_F(Safetensors, PadsTheHeaderWithSpacesToEightBytes) {
  TensorFile f;
  f.tensors["x"] = Tensor::zeros({1}, DType::F32);
  f.metadata["m"] = "3";
  write_safetensors(path, f);
  const std::string bytes = read_bytes(path);
  const std::string header = R"({"__metadata__":{"m":"3"},"x":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})";
  const size_t padded = (header.size() + 7) / 8 * 8;
  ASSERT_GT(padded, header.size());  // the case must need padding to test it
  EXPECT_EQ(bytes, raw_file(header + std::string(padded - header.size(), ' '), std::string(4, '\0')));
}

TEST_F(Safetensors, WritesAreDeterministicAndReplaceAtomically) {
  TensorFile f;
  f.tensors["w"] = Tensor::uniform({5, 3}, -1, 1);
  write_safetensors(path, f);
  const std::string first = read_bytes(path);
  write_safetensors(path, f);
  EXPECT_EQ(read_bytes(path), first);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "t.safetensors") << "left behind: " << entry.path();
}

TEST_F(Safetensors, AFailedWriteLeavesTheOldFileAndNoTempFile) {
  TensorFile good;
  good.tensors["w"] = Tensor::arange(4);
  write_safetensors(path, good);
  const std::string before = read_bytes(path);

  TensorFile bad_utf8;
  bad_utf8.metadata["k"] = "\xFF\xFE";
  expect_io_error([&] { write_safetensors(path, bad_utf8); }, {path, "UTF-8"});
  TensorFile undefined;
  undefined.tensors["w"] = Tensor();
  expect_io_error([&] { write_safetensors(path, undefined); }, {path, "'w'", "undefined"});
  TensorFile reserved;
  reserved.tensors["__metadata__"] = Tensor::arange(1);
  expect_io_error([&] { write_safetensors(path, reserved); }, {path, "reserved"});

  EXPECT_EQ(read_bytes(path), before);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  expect_io_error([&] { write_safetensors(dir.file("no/such/dir/x.safetensors"), good); }, {"no/such/dir"});
}

TEST_F(Safetensors, HeaderOnlyReadGivesEntriesWithoutData) {
  TensorFile f;
  f.tensors["w"] = Tensor::zeros({2, 3});
  f.metadata["arch"] = "mlp";
  write_safetensors(path, f);
  const SafetensorsHeader h = read_safetensors_header(path);
  EXPECT_EQ(h.metadata.at("arch"), "mlp");
  EXPECT_EQ(h.tensors.at("w").shape, Shape({2, 3}));
  EXPECT_EQ(h.tensors.at("w").end, 24u);
  EXPECT_EQ(h.data_start % 8, 0u);
}

// --- files the reader must refuse --------------------------------------------

TEST_F(Safetensors, RefusesMissingAndNonRegularFiles) {
  expect_io_error([&] { read_safetensors(dir.file("absent.safetensors")); }, {"absent.safetensors", "no such file"});
  expect_io_error([&] { read_safetensors(dir.path().string()); }, {dir.path().string(), "not a regular file"});
}

TEST_F(Safetensors, RefusesAnEmptyFile) { expect_refused("", "empty file"); }

TEST_F(Safetensors, RefusesFilesTruncatedAtEveryKindOfCutPoint) {
  TensorFile f;
  f.tensors["a"] = Tensor::arange(6);
  f.tensors["b"] = Tensor::arange(5, DType::I64);
  f.metadata["k"] = "v";
  write_safetensors(path, f);
  const std::string full = read_bytes(path);
  const size_t header_end = read_safetensors_header(path).data_start;
  // inside the length, right after it, inside the JSON, at the end of the header,
  // inside the first tensor, between tensors, one byte short.
  for (size_t cut : {size_t{1}, size_t{7}, size_t{8}, size_t{9}, header_end / 2, header_end - 1, header_end,
                     header_end + 3, header_end + 40, full.size() - 1}) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(full.size()));
    expect_refused(full.substr(0, cut), "truncated");
  }
}

TEST_F(Safetensors, RefusesAHeaderLengthBeyondTheFile) {
  expect_refused(length_prefix(1000) + "{}", "truncated: the header length is 1000 bytes but only 2");
}

TEST_F(Safetensors, RefusesAHeaderLengthOverTheLimit) {
  expect_refused(length_prefix(kMaxSafetensorsHeader + 1) + "{}", "exceeds the limit");
  expect_refused(length_prefix(~uint64_t{0}) + "{}", "exceeds the limit");
}

TEST_F(Safetensors, RefusesBadJson) {
  expect_refused(raw_file(R"({"a": {"dtype": "F32", )"), "not valid UTF-8 JSON");
  expect_refused(raw_file("{} trailing"), "not valid UTF-8 JSON");
  expect_refused(raw_file("{\"a\xFF\": 1}"), "not valid UTF-8 JSON");
  expect_refused(raw_file("[1, 2]"), "does not start with '{'");
  expect_refused(raw_file(""), "does not start with '{'");
  expect_refused(raw_file(R"({"a": 3})"), "tensor 'a': entry must be a JSON object");
}

TEST_F(Safetensors, RefusesMissingOrMalformedEntryFields) {
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [1]}})", "1234"), "tensor 'w': missing \"data_offsets\"");
  expect_refused(raw_file(R"({"w": {"dtype": 7, "shape": [1], "data_offsets": [0, 4]}})", "1234"),
                 "dtype must be a string");
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [1], "data_offsets": [0]}})", "1234"),
                 "data_offsets must be [begin, end]");
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [0], "data_offsets": [4, 0]}})", "1234"),
                 "end before they begin");
}

TEST_F(Safetensors, RefusesBadShapes) {
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [-1], "data_offsets": [0, 4]}})", "1234"),
                 "must hold non-negative integers");
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [1.0], "data_offsets": [0, 4]}})", "1234"),
                 "must hold non-negative integers");
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [1,1,1,1,1,1,1], "data_offsets": [0, 4]}})", "1234"),
                 "tensor 'w' has rank 7; geograd supports at most 6");
  expect_refused(
      raw_file(R"({"w": {"dtype": "F32", "shape": [4294967296, 4294967296], "data_offsets": [0, 4]}})", "1234"),
      "shape is too large");
}

TEST_F(Safetensors, RefusesASizeThatIsNotDtypeTimesShape) {
  expect_refused(raw_file(R"({"w": {"dtype": "F32", "shape": [2, 3], "data_offsets": [0, 20]}})", std::string(20, 'x')),
                 "tensor 'w': data_offsets span 20 bytes but F32 (2, 3) needs 24");
}

TEST_F(Safetensors, RefusesUnsupportedDtypesNamingTheTensor) {
  expect_refused(raw_file(R"({"half": {"dtype": "F16", "shape": [2], "data_offsets": [0, 4]}})", "1234"),
                 "tensor 'half' has unsupported dtype F16; geograd reads F32, F64, I32 and I64 only");
  expect_refused(raw_file(R"({"q": {"dtype": "Q7", "shape": [1], "data_offsets": [0, 1]}})", "1"),
                 "tensor 'q' has unsupported dtype Q7");
}

TEST_F(Safetensors, RefusesOverlappingOffsets) {
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "shape": [2], "data_offsets": [0, 8]},)"
                          R"( "b": {"dtype": "F32", "shape": [2], "data_offsets": [4, 12]}})",
                          std::string(12, 'x')),
                 "tensor 'b' (bytes 4..12) overlaps tensor 'a'");
}

TEST_F(Safetensors, RefusesGapsAndUncoveredBytes) {
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "shape": [2], "data_offsets": [0, 8]},)"
                          R"( "b": {"dtype": "F32", "shape": [2], "data_offsets": [12, 20]}})",
                          std::string(20, 'x')),
                 "gap in the data section: tensor 'b' begins at byte 12 but tensor 'a' ends at byte 8");
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [4, 8]}})", std::string(8, 'x')),
                 "gap in the data section: tensor 'a' begins at byte 4 but the start of the data section");
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}})", std::string(6, 'x')),
                 "2 trailing bytes");
}

TEST_F(Safetensors, RefusesDuplicateNames) {
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]},)"
                          R"( "a": {"dtype": "F32", "shape": [1], "data_offsets": [4, 8]}})",
                          std::string(8, 'x')),
                 "duplicate tensor name 'a'");
  expect_refused(raw_file(R"({"a": {"dtype": "F32", "dtype": "F64", "shape": [1], "data_offsets": [0, 4]}})", "1234"),
                 "duplicate key 'dtype' inside header entry 'a'");
  expect_refused(raw_file(R"({"__metadata__": {"k": "1", "k": "2"}})"), "duplicate key 'k' inside header entry '__metadata__'");
}

// Flipped bytes anywhere (length, JSON, data): the reader either loads the file or
// throws IoError; nothing else escapes and nothing crashes (run under ASan too).
TEST_F(Safetensors, RandomCorruptionsFailCleanly) {
  TensorFile f;
  f.tensors["a"] = Tensor::arange(6);
  f.tensors["b"] = Tensor::arange(3, DType::I64);
  f.metadata["k"] = "v";
  write_safetensors(path, f);
  const std::string good = read_bytes(path);
  std::mt19937 gen(7);  // the engine's output sequence is fixed by the standard
  int refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bad = good;
    for (int k = 0; k < 1 + trial % 3; ++k) bad[gen() % bad.size()] = static_cast<char>(gen() % 256);
    // A new file each time: truncating one in place makes ext4 flush it to disk.
    const std::string trial_path = dir.file("trial" + std::to_string(trial));
    write_bytes(trial_path, bad);
    try {
      read_safetensors(trial_path);
    } catch (const IoError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not an IoError: " << e.what();
    }
    std::filesystem::remove(trial_path);
  }
  EXPECT_GT(refused, 500);  // the corruptions must mostly hit structure, or the test tests nothing
}

TEST_F(Safetensors, RefusesNonStringMetadata) {
  expect_refused(raw_file(R"({"__metadata__": {"epochs": 3}})"), "__metadata__ value for key 'epochs' is not a string");
  expect_refused(raw_file(R"({"__metadata__": ["x"]})"), "__metadata__ must be a JSON object");
}
