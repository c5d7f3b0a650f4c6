#pragma once
// Spectral operators in safetensors files, and a cache of them on disk keyed by
// the mesh's content, so that training computes each mesh's operators once.
//
// Layout (all float64 but the indices): vertices (V, 3), faces (F, 3) I32, mass (V),
// evals (k), evecs (V, k), frames (V, 3, 3) (rows X, Y, normal), and each sparse
// matrix NAME in L, gradX, gradY as CSR: NAME.row_offsets (V + 1) I32,
// NAME.columns (nnz) I32, NAME.values (nnz). Metadata: format
// "geograd.spectral_operators", version, eigenpairs.
//
// The cache file is DIR/<64-bit hash of the vertices, faces and options>.safetensors.
// It holds the mesh itself, compared on load, so a hash collision is a miss. A
// file that cannot be read or does not match (truncated, corrupt, another mesh
// or version) is recomputed and replaced; files are written atomically.
#include <string>

#include "geograd/io/safetensors.h"
#include "geograd/spectral/operators.h"

namespace geograd::spectral {

io::TensorFile operators_file(const io::TriangleSoup& mesh, const Operators& ops);
// Throws geograd::Error (naming `name`) unless `file` holds operators of exactly
// this mesh with options.eigenpairs eigenpairs.
Operators operators_from_file(const io::TensorFile& file, const io::TriangleSoup& mesh,
                              const OperatorOptions& options, const std::string& name);

std::string operator_cache_path(const std::string& cache_dir, const io::TriangleSoup& mesh,
                                const OperatorOptions& options);

struct CachedOperators {
  Operators operators;
  bool hit = false;    // read from the cache
  std::string reason;  // why a present cache file was not used ("" on a hit or absent file)
};
// The operators from cache_dir when it holds them for this mesh, else computed and
// written there (the directory is created if missing).
CachedOperators cached_operators(const io::TriangleSoup& mesh, const OperatorOptions& options,
                                 const std::string& cache_dir);

}  // namespace geograd::spectral
