#include "geograd/spectral/operator_cache.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "geograd/core/error.h"

namespace geograd::spectral {

namespace {

constexpr const char* kFormat = "geograd.spectral_operators";
constexpr const char* kVersion = "1";  // bump when what is computed changes

template <class T>
Tensor tensor_of(const T* data, Shape shape) {
  return Tensor::from_vector(std::vector<T>(data, data + shape.numel()), shape);
}

// A column-major (Eigen's default) matrix as a row-major tensor, (rows, cols) unless reshaped.
Tensor rows_tensor(const Eigen::MatrixXd& m, Shape shape = {}) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  return tensor_of(row_major.data(), shape.rank() ? shape : Shape{m.rows(), m.cols()});
}

void put_sparse(io::TensorFile& file, const std::string& name, const SparseMatrix& m) {
  Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t> csr = m;
  csr.makeCompressed();
  file.tensors[name + ".row_offsets"] = tensor_of(csr.outerIndexPtr(), Shape{csr.rows() + 1});
  file.tensors[name + ".columns"] = tensor_of(csr.innerIndexPtr(), Shape{csr.nonZeros()});
  file.tensors[name + ".values"] = tensor_of(csr.valuePtr(), Shape{csr.nonZeros()});
}

struct Reader {
  const io::TensorFile& file;
  const std::string& name;

  const Tensor& get(const std::string& key, DType dtype, const Shape& shape) const {
    auto it = file.tensors.find(key);
    GEOGRAD_CHECK(it != file.tensors.end(), name, ": no tensor '", key, "'");
    GEOGRAD_CHECK(it->second.dtype() == dtype && it->second.shape() == shape, name, ": tensor '", key, "' is ",
                  dtype_name(it->second.dtype()), " ", it->second.shape().str(), ", expected ", dtype_name(dtype),
                  " ", shape.str());
    return it->second;
  }
  int64_t length(const std::string& key) const {
    auto it = file.tensors.find(key);
    GEOGRAD_CHECK(it != file.tensors.end() && it->second.dim() == 1, name, ": no vector '", key, "'");
    return it->second.numel();
  }
  Eigen::VectorXd vector(const std::string& key, int64_t n) const {
    return Eigen::Map<const Eigen::VectorXd>(get(key, DType::F64, Shape{n}).data<double>(), n);
  }
  // A row-major tensor of `shape` as an r x c matrix.
  Eigen::MatrixXd rows(const std::string& key, int64_t r, int64_t c, const Shape& shape) const {
    return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        get(key, DType::F64, shape).data<double>(), r, c);
  }
  SparseMatrix sparse(const std::string& key, int64_t n) const {
    const int32_t* offsets = get(key + ".row_offsets", DType::I32, Shape{n + 1}).data<int32_t>();
    const int64_t nnz = length(key + ".columns");
    const int32_t* columns = get(key + ".columns", DType::I32, Shape{nnz}).data<int32_t>();
    const double* values = get(key + ".values", DType::F64, Shape{nnz}).data<double>();
    GEOGRAD_CHECK(offsets[0] == 0 && offsets[n] == nnz, name, ": '", key, "' row offsets do not span its entries");
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<size_t>(nnz));
    for (int64_t r = 0; r < n; ++r) {
      GEOGRAD_CHECK(offsets[r] <= offsets[r + 1] && offsets[r + 1] <= nnz, name, ": '", key,
                    "' row offsets decrease or overrun its entries at row ", r);
      for (int32_t e = offsets[r]; e < offsets[r + 1]; ++e) {
        GEOGRAD_CHECK(columns[e] >= 0 && columns[e] < n, name, ": '", key, "' has column ", columns[e]);
        entries.emplace_back(static_cast<int>(r), columns[e], values[e]);
      }
    }
    SparseMatrix m(n, n);
    m.setFromTriplets(entries.begin(), entries.end());
    return m;
  }
};

uint64_t fnv1a(uint64_t h, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

io::TensorFile operators_file(const io::TriangleSoup& mesh, const Operators& ops) {
  const int64_t nv = mesh.num_vertices();
  io::TensorFile file;
  file.metadata = {{"format", kFormat}, {"version", kVersion},
                   {"eigenpairs", std::to_string(ops.basis.values.size())}};
  file.tensors["vertices"] = tensor_of(mesh.vertices.data(), Shape{nv, 3});
  file.tensors["faces"] = tensor_of(mesh.faces.data(), Shape{mesh.num_faces(), 3});
  file.tensors["mass"] = tensor_of(ops.mass.data(), Shape{nv});
  file.tensors["evals"] = tensor_of(ops.basis.values.data(), Shape{ops.basis.values.size()});
  file.tensors["evecs"] = rows_tensor(ops.basis.vectors);
  Eigen::MatrixXd frames(nv, 9);
  frames << ops.frames.x, ops.frames.y, ops.frames.normal;
  file.tensors["frames"] = rows_tensor(frames, Shape{nv, 3, 3});
  put_sparse(file, "L", ops.laplacian);
  put_sparse(file, "gradX", ops.gradient.x);
  put_sparse(file, "gradY", ops.gradient.y);
  return file;
}

Operators operators_from_file(const io::TensorFile& file, const io::TriangleSoup& mesh,
                              const OperatorOptions& options, const std::string& name) {
  auto meta = [&](const char* key) {
    auto it = file.metadata.find(key);
    return it == file.metadata.end() ? std::string() : it->second;
  };
  GEOGRAD_CHECK(meta("format") == kFormat && meta("version") == kVersion, name, ": not ", kFormat, " version ",
                kVersion, " (format '", meta("format"), "', version '", meta("version"), "')");
  GEOGRAD_CHECK(meta("eigenpairs") == std::to_string(options.eigenpairs), name, ": holds ", meta("eigenpairs"),
                " eigenpairs, ", options.eigenpairs, " asked");
  const Reader read{file, name};
  const int64_t nv = mesh.num_vertices(), nf = mesh.num_faces(), k = options.eigenpairs;
  const Tensor& vertices = read.get("vertices", DType::F64, Shape{nv, 3});
  const Tensor& faces = read.get("faces", DType::I32, Shape{nf, 3});
  GEOGRAD_CHECK(std::memcmp(vertices.raw_data(), mesh.vertices.data(), vertices.nbytes()) == 0 &&
                    std::memcmp(faces.raw_data(), mesh.faces.data(), faces.nbytes()) == 0,
                name, ": holds the operators of another mesh");
  Operators ops;
  ops.mass = read.vector("mass", nv);
  ops.basis.values = read.vector("evals", k);
  ops.basis.vectors = read.rows("evecs", nv, k, Shape{nv, k});
  const Eigen::MatrixXd frames = read.rows("frames", nv, 9, Shape{nv, 3, 3});
  ops.frames = {frames.leftCols(3), frames.middleCols(3, 3), frames.rightCols(3)};
  ops.laplacian = read.sparse("L", nv);
  ops.gradient = {read.sparse("gradX", nv), read.sparse("gradY", nv)};
  return ops;
}

std::string operator_cache_path(const std::string& cache_dir, const io::TriangleSoup& mesh,
                                const OperatorOptions& options) {
  uint64_t h = 0xcbf29ce484222325ull;
  const int64_t counts[3] = {mesh.num_vertices(), mesh.num_faces(), options.eigenpairs};
  h = fnv1a(h, counts, sizeof counts);
  h = fnv1a(h, kVersion, std::strlen(kVersion));
  h = fnv1a(h, mesh.vertices.data(), mesh.vertices.size() * sizeof(double));
  h = fnv1a(h, mesh.faces.data(), mesh.faces.size() * sizeof(int32_t));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return (std::filesystem::path(cache_dir) / (std::string(hex) + ".safetensors")).string();
}

CachedOperators cached_operators(const io::TriangleSoup& mesh, const OperatorOptions& options,
                                 const std::string& cache_dir) {
  const std::string path = operator_cache_path(cache_dir, mesh, options);
  CachedOperators out;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      out.operators = operators_from_file(io::read_safetensors(path), mesh, options, path);
      out.hit = true;
      return out;
    } catch (const Error& e) {
      out.reason = e.what();
    }
  }
  out.operators = compute_operators(mesh, options);
  std::filesystem::create_directories(cache_dir, ec);
  GEOGRAD_CHECK_AS(IoError, !ec, "spectral operator cache: cannot create directory ", cache_dir, ": ", ec.message());
  io::write_safetensors(path, operators_file(mesh, out.operators));
  return out;
}

}  // namespace geograd::spectral
