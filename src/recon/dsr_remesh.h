#pragma once
// recon::remesh with RemeshMethod::Dsr (private to recon): charts, their shared
// boundaries sampled once, each chart remeshed by recon::remesh_chart (charts in
// parallel, one thread each), and the pieces stitched along the shared samples.
#include "geograd/io/mesh_io.h"
#include "geograd/recon/remesh.h"

namespace geograd::recon {

// options already checked; target_edge > 0 resolved by the caller.
RemeshResult dsr_remesh(const io::TriangleSoup& mesh, const RemeshOptions& options, double target_edge);

}  // namespace geograd::recon
