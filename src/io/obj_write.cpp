#include "geograd/io/obj_write.h"

#include <cstdio>

#include "geograd/core/error.h"
#include "geograd/io/atomic_file.h"

namespace geograd::io {

void write_textured_obj(std::ostream& out, const TexturedMesh& m) {
  GEOGRAD_CHECK_AS(IoError,
                   m.vertices.size() % 3 == 0 && m.texcoords.size() % 2 == 0 && m.faces.size() % 3 == 0 &&
                       m.face_texcoords.size() == m.faces.size(),
                   "textured OBJ: ", m.vertices.size(), " vertex coordinates, ", m.texcoords.size(),
                   " texture coordinates, ", m.faces.size(), " face and ", m.face_texcoords.size(),
                   " face texcoord indices (expected V x 3, T x 2, F x 3, F x 3)");
  const int64_t V = static_cast<int64_t>(m.vertices.size() / 3), T = static_cast<int64_t>(m.texcoords.size() / 2);
  const size_t F = m.faces.size() / 3;
  for (size_t f = 0; f < F; ++f) {
    const int32_t* v = &m.faces[3 * f];
    const int32_t* t = &m.face_texcoords[3 * f];
    const bool untextured = t[0] == -1 && t[1] == -1 && t[2] == -1;
    for (int k = 0; k < 3; ++k)
      GEOGRAD_CHECK_AS(IoError, v[k] >= 0 && v[k] < V && (untextured || (t[k] >= 0 && t[k] < T)), "textured OBJ: face ",
                       f, " has vertex ", v[k], " / texcoord ", t[k], " out of range (", V, " vertices, ", T,
                       " texcoords)");
  }
  out << "# written by geograd\n";
  char buf[128];
  for (int64_t i = 0; i < V; ++i) {
    std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", m.vertices[3 * i], m.vertices[3 * i + 1],
                  m.vertices[3 * i + 2]);
    out << buf;
  }
  for (int64_t i = 0; i < T; ++i) {
    std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", m.texcoords[2 * i], m.texcoords[2 * i + 1]);
    out << buf;
  }
  for (size_t f = 0; f < F; ++f) {
    const int32_t* v = &m.faces[3 * f];
    const int32_t* t = &m.face_texcoords[3 * f];
    if (t[0] == -1)
      std::snprintf(buf, sizeof buf, "f %d %d %d\n", v[0] + 1, v[1] + 1, v[2] + 1);
    else
      std::snprintf(buf, sizeof buf, "f %d/%d %d/%d %d/%d\n", v[0] + 1, t[0] + 1, v[1] + 1, t[1] + 1, v[2] + 1,
                    t[2] + 1);
    out << buf;
  }
}

void write_textured_obj(const std::string& path, const TexturedMesh& mesh) {
  write_atomically(path, [&](std::ostream& out) { write_textured_obj(out, mesh); });
}

}  // namespace geograd::io
