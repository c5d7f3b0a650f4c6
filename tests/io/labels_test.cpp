// .eseg / .seseg label files: what the writers write, that the readers give it
// back, and the readers' errors.
#include "geograd/io/labels.h"

#include "io/io_test_util.h"

namespace geograd::io {
namespace {

using geograd::testing::expect_io_error;
using geograd::testing::read_bytes;
using geograd::testing::ScratchDir;
using geograd::testing::write_bytes;

TEST(Labels, EsegWritesTheNamesAndReadsBackWithTheOffset) {
  ScratchDir dir;
  const std::string path = dir.file("m.eseg");
  const std::vector<int32_t> labels = {0, 2, 2, 1, 3};
  write_eseg(path, labels, {"1", "2", "3", "4"});
  EXPECT_EQ(read_bytes(path), "1\n3\n3\n2\n4\n");
  EXPECT_EQ(read_eseg(path, 1, 4), labels);
  EXPECT_EQ(read_label_values(path), (std::vector<int64_t>{1, 3, 3, 2, 4}));
  write_eseg(path, {}, {"1"});
  EXPECT_EQ(read_bytes(path), "");
}

TEST(Labels, SesegRoundTripsRowsOfFractions) {
  ScratchDir dir;
  const std::string path = dir.file("m.seseg");
  const std::vector<float> soft = {0, 0.5f, 0.5f, 1, 0, 0, 0.25f, 0.125f, 0.625f};
  write_seseg(path, soft, 3);
  EXPECT_EQ(read_bytes(path).substr(0, 27), "0.000000 0.500000 0.500000\n");
  int64_t columns = 0;
  EXPECT_EQ(read_seseg(path, columns), soft);
  EXPECT_EQ(columns, 3);
}

TEST(Labels, ReaderErrorsNameTheFileAndTheLine) {
  ScratchDir dir;
  struct Case {
    std::string file, text, first, second;  // the message holds the file name, first and second
  };
  const Case cases[] = {
      {"bad.eseg", "1\n2\nx\n", "line 3", "'x'"},
      {"half.eseg", "1\n2.5\n", "line 2", "whole-number"},
      {"range.eseg", "1\n9\n", "edge 1: label 9", "4 classes starting at 1"},
      {"ragged.seseg", "0 1\n0 1 0\n", "line 2", "3 values, earlier lines have 2"},
      {"nan.seseg", "0 1\nnan 0\n", "line 2", "not a float32 number"},
      {"huge.seseg", "0 1\n1e39 0\n", "line 2", "'1e39' is not a float32 number"},  // was read as inf
      {"blank.seseg", "\n\n", "has no labels", ""},
  };
  for (const Case& c : cases) {
    const std::string path = dir.file(c.file);
    write_bytes(path, c.text);
    int64_t columns = 0;
    const bool eseg = c.file.find(".eseg") != std::string::npos;
    expect_io_error([&] { eseg ? (void)read_eseg(path, 1, 4) : (void)read_seseg(path, columns); },
                    {c.file, c.first, c.second});
  }
  // The offset moves the range: with 2..9, the 1 on the first line is out.
  expect_io_error([&] { read_eseg(dir.file("range.eseg"), 2, 8); }, {"range.eseg", "edge 0", "label 1"});
  expect_io_error([&] { read_eseg(dir.file("missing.eseg"), 1, 4); }, {"missing.eseg", "no such file"});
}

TEST(Labels, WriterErrors) {
  ScratchDir dir;
  expect_io_error([&] { write_eseg(dir.file("a.eseg"), {0, 2}, {"1", "2"}); }, {"a.eseg", "edge 1", "label 2"});
  expect_io_error([&] { write_eseg(dir.file("a.eseg"), {-1}, {"1"}); }, {"a.eseg", "edge 0"});
  expect_io_error([&] { write_seseg(dir.file("a.seseg"), {0, 1, 0}, 2); }, {"a.seseg", "rows of 2"});
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.eseg")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.seseg")));
}

}  // namespace
}  // namespace geograd::io
