// geograd features MESH --out F.safetensors [--eigen K] [--hks S] [--normalize] [--json]:
// DiffusionNet's spectral operators of a mesh (cotan Laplacian, mass, the K smallest
// eigenpairs, tangent frames, gradient operators) and its heat kernel signatures at
// S times, in one safetensors file (spectral/features.h).
#include <chrono>
#include <memory>
#include <ostream>

#include "cli.h"
#include "geograd/io/atomic_file.h"
#include "geograd/io/mesh_io.h"
#include "geograd/spectral/features.h"
#include "geograd/spectral/heat_kernel.h"

namespace geograd::cli {

namespace {

constexpr int kMaxEigenpairs = 10000;
constexpr int kMaxHksTimes = 1000;

const char* const kLayout =
    "The file holds vertices (V, 3), faces (F, 3) int32, mass (V), evals (K), evecs (V, K), frames (V, 3, 3) "
    "(rows X, Y, normal), L, gradX and gradY as CSR (NAME.row_offsets int32, NAME.columns int32, NAME.values) and "
    "hks (V, S), all float64 but the indices; metadata hks_times. --json prints {mesh, out, vertices, faces, "
    "eigenpairs, evals, hks_times, normalized, seconds}.\n";

}  // namespace

Command add_features_command(CLI::App& app, const Globals& globals) {
  struct Options {
    std::string mesh, out;
    spectral::FeatureOptions features;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("features", "Write a mesh's spectral operators and heat kernel signatures");
  sub->add_option("mesh", opt->mesh, "The mesh (.obj .off .ply .stl)")->required();
  sub->add_option("--out", opt->out, "The safetensors file to write")->required()->check(output_named(".safetensors", true));
  sub->add_option("--eigen", opt->features.operators.eigenpairs, "Eigenpairs of the Laplacian (default 128)")
      ->check(number_in(1, kMaxEigenpairs));
  sub->add_option("--hks", opt->features.hks_times, "HKS times, log-spaced in [0.01, 1] (default 16; 0: none)")
      ->check(number_in(0, kMaxHksTimes));
  sub->add_flag("--normalize", opt->features.normalize,
                "Centre the mesh and scale it to unit radius first, as DiffusionNet's datasets do");
  sub->add_flag("--json", opt->json, "Print a summary as JSON");
  sub->footer(kLayout);
  return {sub, [opt, &globals] {
            check_not_input(opt->out, {opt->mesh});
            const io::TriangleSoup mesh = io::read_mesh(opt->mesh, {io::PolygonPolicy::FanTriangulate});
            warn(globals, mesh.warnings);
            io::check_writable(opt->out);
            const auto start = std::chrono::steady_clock::now();
            const io::TensorFile file = spectral::mesh_features(mesh, opt->features);
            io::write_safetensors(opt->out, file);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const std::vector<double> evals = file.tensors.at("evals").to_vector<double>();
            const int hks = opt->features.hks_times;
            if (opt->json) {
              print_json({{"mesh", opt->mesh},
                          {"out", opt->out},
                          {"vertices", mesh.num_vertices()},
                          {"faces", mesh.num_faces()},
                          {"eigenpairs", evals.size()},
                          {"evals", evals},
                          {"hks_times", hks ? spectral::hks_times(hks) : std::vector<double>{}},
                          {"normalized", opt->features.normalize},
                          {"seconds", seconds}});
              return;
            }
            out() << printable(opt->mesh) << ": " << mesh.num_vertices() << " vertices, " << mesh.num_faces()
                  << " faces\n  " << evals.size() << " eigenpairs, eigenvalues " << evals.front() << " to "
                  << evals.back() << "\n  " << hks << " HKS times\n  wrote " << printable(opt->out) << " in "
                  << seconds << " s\n";
          }};
}

}  // namespace geograd::cli
