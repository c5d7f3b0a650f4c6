// Inputs the readers once accepted silently or mishandled (issue 19): data
// beyond an OFF or PLY header's counts, a UTF-8 byte-order mark, OBJ indices
// past 2^31, non-regular files, header counts no file of that size can hold.
#include <sys/stat.h>

#include <chrono>
#include <cstring>
#include <future>

#include "geograd/io/mesh_io.h"
#include "geograd/io/point_io.h"
#include "io/io_test_util.h"

namespace geograd::io {
namespace {

using testing::expect_io_error;
using testing::ScratchDir;
using testing::write_bytes;

const std::string kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string binary_triangle_ply() {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int32_t corners[3] = {0, 1, 2};
  bytes.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bytes.push_back(3);
  bytes.append(reinterpret_cast<const char*>(corners), sizeof corners);
  return bytes;
}

TEST(ReaderInputChecks, OffDataBeyondTheDeclaredCountsIsAnError) {
  ScratchDir dir;
  const std::string path = dir.file("extra.off");
  write_bytes(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n");
  expect_io_error([&] { read_mesh(path); },
                  {path, "line 7", "declares 3 vertices and 1 faces but the file holds more"});
  // Blank lines and comments after the last face are not data.
  write_bytes(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n# end\n  \n");
  EXPECT_EQ(read_mesh(path).num_faces(), 1);
}

TEST(ReaderInputChecks, PlyDataBeyondTheDeclaredCountsIsAnError) {
  ScratchDir dir;
  const std::string ascii = dir.file("extra_ascii.ply"), binary = dir.file("extra_binary.ply");
  write_bytes(ascii, kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n");
  expect_io_error([&] { read_mesh(ascii); }, {ascii, "declares 3 vertex, 1 face rows but the file holds more"});
  write_bytes(binary, binary_triangle_ply() + std::string("\x03\x02\x01\x00", 4));
  expect_io_error([&] { read_mesh(binary); }, {binary, "3 vertex, 1 face rows", "holds more: 4 bytes"});
  expect_io_error([&] { read_point_cloud(binary); }, {binary, "holds more"});
  // Trailing whitespace after ascii data is not data.
  write_bytes(ascii, kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n \n");
  EXPECT_EQ(read_mesh(ascii).num_faces(), 1);
  write_bytes(binary, binary_triangle_ply());
  EXPECT_EQ(read_mesh(binary).num_faces(), 1);
}

TEST(ReaderInputChecks, EveryTextReaderSkipsAUtf8ByteOrderMark) {
  ScratchDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  const struct {
    const char* name;
    std::string text;
  } meshes[] = {
      {"bom.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"bom.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"bom.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"bom.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                  "endfacet\nendsolid t\n"},
  };
  for (const auto& m : meshes) {
    SCOPED_TRACE(m.name);
    write_bytes(dir.file(m.name), bom + m.text);
    const TriangleSoup s = read_mesh(dir.file(m.name));
    EXPECT_EQ(s.vertices, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
    EXPECT_EQ(s.faces, (std::vector<int32_t>{0, 1, 2}));
  }
  write_bytes(dir.file("bom.xyz"), bom + "1 2 3\n4 5 6\n");
  EXPECT_EQ(read_point_cloud(dir.file("bom.xyz")).xyz.to_vector<float>(), (std::vector<float>{1, 2, 3, 4, 5, 6}));
}

TEST(ReaderInputChecks, ObjIndicesPastInt32AreRangeErrorsWithTheirValue) {
  ScratchDir dir;
  const std::string path = dir.file("big_index.obj");
  for (const char* index : {"2147483648", "2147483649", "99999999999999999999", "-99999999999999999999"}) {
    SCOPED_TRACE(index);
    write_bytes(path, std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 ") + index + "\n");
    expect_io_error([&] { read_mesh(path); },
                    {path, "line 4", std::string("vertex index ") + index + " is out of range"});
  }
}

TEST(ReaderInputChecks, NonRegularFilesAreRefusedWithoutReading) {
  ScratchDir dir;
  const std::string fifo = dir.file("pipe.obj");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  auto message = std::async(std::launch::async, [&] {
    try {
      read_mesh(fifo);
      return std::string("no error");
    } catch (const IoError& e) {
      return std::string(e.what());
    }
  });
  if (message.wait_for(std::chrono::seconds(10)) == std::future_status::timeout) {
    std::ofstream{fifo};  // a writer lets the blocked open return
    FAIL() << "read_mesh blocked on a FIFO";
  }
  EXPECT_NE(message.get().find(fifo + ": is not a regular file"), std::string::npos);
  // A device behind a symlink is still a device; a symlink to a regular file reads as the file.
  std::filesystem::create_symlink("/dev/zero", dir.file("zero.obj"));
  std::filesystem::create_symlink("/dev/null", dir.file("null.xyz"));
  expect_io_error([&] { read_mesh(dir.file("zero.obj")); }, {dir.file("zero.obj"), "is not a regular file"});
  expect_io_error([&] { read_point_cloud(dir.file("null.xyz")); }, {dir.file("null.xyz"), "is not a regular file"});
  write_bytes(dir.file("real.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::filesystem::create_symlink(dir.file("real.obj"), dir.file("link.obj"));
  EXPECT_EQ(read_mesh(dir.file("link.obj")).num_faces(), 1);
}

TEST(ReaderInputChecks, HeaderCountsAreBoundedByTheFileSize) {
  ScratchDir dir;
  const std::string ply = dir.file("huge.ply"), off = dir.file("huge.off");
  write_bytes(ply, "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n" + std::string(1000, '\0'));
  expect_io_error([&] { read_point_cloud(ply); }, {ply, "declares 1000000000000 rows", "1000 bytes"});
  write_bytes(off, "OFF\n2000000000 2000000000 0\n" + std::string(1000, ' '));
  expect_io_error([&] { read_mesh(off); }, {off, "declares 2000000000 vertices and 2000000000 faces", "1028 bytes"});
}

// Found by fuzz_ply: a float list length or index beyond int64 (or NaN) was cast to
// an integer before its range was checked (undefined; UBSan stops the sanitized tests).
TEST(ReaderInputChecks, PlyListLengthsAndIndicesOutsideTheIntegersAreRefused) {
  ScratchDir dir;
  const std::string path = dir.file("float_list.ply");
  std::string header = kPlyHeader;
  header.replace(header.find("list uchar int"), 14, "list float int");
  for (const char* row : {"1e30 0 1 2", "nan 0 1 2", "-inf 0 1 2"}) {
    SCOPED_TRACE(row);
    write_bytes(path, header + "0 0 0\n1 0 0\n0 1 0\n" + row + "\n");
    expect_io_error([&] { read_mesh(path); }, {path, "element 'face' row 0: bad list length"});
  }
  for (const char* index : {"1e30", "nan", "-1e30", "2147483648"}) {
    SCOPED_TRACE(index);
    write_bytes(path, kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 " + index + "\n");
    expect_io_error([&] { read_mesh(path); }, {path, "face 0", "is not a vertex index"});
  }
}

}  // namespace
}  // namespace geograd::io
