#pragma once
// What one triangle mesh is like, for judging a reconstruction or a remesh:
// the shape of its triangles and its topology.
//
// Triangle shape, over the faces of non-zero area:
//   min_angle_deg  the smallest corner angle, in degrees;
//   angles_30_90   the share of corner angles in [30, 90] degrees (all of them for
//                  a mesh of equilateral or right isosceles triangles);
//   radius_ratio   the mean of 2 r / R (inradius over circumradius): 1 for an
//                  equilateral triangle, towards 0 for a sliver.
// Topology, over the faces with three distinct corners:
//   an edge is non-manifold when more than two faces use it; a vertex when its
//   faces form more than one fan (faces around it linked through edges used by
//   exactly two faces), as where two cones touch at their tips (the ends of a
//   non-manifold edge usually count too: its faces are not linked across it);
//   boundary edges are used by one face; boundary_loops counts the groups of
//   boundary edges linked through shared vertices (on a manifold mesh, each such
//   group is one closed loop);
//   components are faces linked through shared vertices (vertices in no face are
//   not counted);
//   genus sums, over the components, g = (2 - chi - b) / 2 with chi = V - E + F
//   and b the component's boundary loops (0 for a sphere or a disc, 1 for a
//   torus). It is defined for manifold meshes only: has_genus is false for a mesh
//   with a non-manifold edge or vertex, or a component whose 2 - chi - b is odd
//   (which a manifold orientable surface never has). Orientation is not checked:
//   a Klein bottle reports what a torus would.
//   self_intersections: the pairs of faces that intersect other than in a shared
//   edge or vertex (CGAL Polygon_mesh_processing::self_intersections, exact
//   predicates), with faces with a repeated corner left out and boundary edges
//   at the same positions glued; CGAL needs a manifold graph, so the vertices of
//   a non-manifold edge or vertex are split apart first, and the faces that met
//   only there count as intersecting, as do faces meeting at two vertices that
//   share a position.
// Degenerate faces (a repeated corner, or zero area) are counted, never a crash.
#include <cstdint>

#include "geograd/io/mesh_io.h"

namespace geograd::recon {

struct MeshQuality {
  int64_t vertices = 0;
  int64_t faces = 0;
  int64_t degenerate_faces = 0;  // zero area: a repeated corner, two corners at one position, or collinear
  double min_angle_deg = 0;      // 0 when no face has area
  double angles_30_90 = 0;
  double radius_ratio = 0;
  int64_t non_manifold_edges = 0;
  int64_t non_manifold_vertices = 0;
  int64_t boundary_edges = 0;
  int64_t boundary_loops = 0;
  int64_t components = 0;
  bool has_genus = false;
  int64_t genus = 0;  // meaningful when has_genus
  int64_t self_intersections = 0;

  bool edge_manifold() const { return non_manifold_edges == 0; }
  bool vertex_manifold() const { return non_manifold_vertices == 0; }
  bool manifold() const { return edge_manifold() && vertex_manifold(); }
  bool closed() const { return boundary_edges == 0; }
};

// Errors: face indices out of range, NaN or infinite vertices (naming
// mesh.source).
MeshQuality mesh_quality(const io::TriangleSoup& mesh);

// The length of the diagonal of the mesh's axis-aligned bounding box (0 without vertices).
double bbox_diagonal(const io::TriangleSoup& mesh);

}  // namespace geograd::recon
