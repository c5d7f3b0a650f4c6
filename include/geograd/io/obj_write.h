#pragma once
// A textured OBJ: positions (`v`), texture coordinates (`vt`) and faces whose
// corners name both (`f v/vt v/vt v/vt`; a face without texture coordinates is
// written as `f v v v`), 1-based as OBJ counts. Blender, MeshLab and every
// texture painter read it. Written atomically (io/atomic_file.h) when given a path.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace geograd::io {

struct TexturedMesh {
  std::vector<double> vertices;         // V x 3
  std::vector<double> texcoords;        // T x 2
  std::vector<int32_t> faces;           // F x 3 vertex ids
  std::vector<int32_t> face_texcoords;  // F x 3 texcoord ids, or -1 -1 -1 for a face without
};

// Throws IoError for sizes that do not match or an index out of range (the
// message names the face), and for a failed write.
void write_textured_obj(std::ostream& out, const TexturedMesh& mesh);
void write_textured_obj(const std::string& path, const TexturedMesh& mesh);

}  // namespace geograd::io
