#pragma once
// CsrGraph: a directed graph on N nodes, or a sparse N x N matrix, in compressed
// sparse row form. Row i holds the edges into node i: entry e in
// [offsets[i], offsets[i + 1]) is the edge columns[e] -> i, so A x sums over each
// node's incoming edges (PyTorch Geometric's source_to_target flow). Columns are
// ascending within a row, without duplicates. Indices are int32 tensors.
//
// The transpose's order (the entries of each column, by ascending row) is built with
// the graph, so a backward that needs A^T g sums each of its rows in a fixed order on
// one thread: deterministic and free of atomics. The index arrays are immutable and
// shared between copies; only the optional edge values differ (with_values).
#include <memory>
#include <utility>
#include <vector>

#include "geograd/tensor/tensor.h"

namespace geograd::graph {

class CsrGraph {
 public:
  CsrGraph() = default;
  // Checks the arrays (offsets (N + 1) non-decreasing from 0 to E, columns in
  // [0, N) and strictly ascending within a row, values (E) or (E, H) floats or
  // undefined) and throws geograd::ShapeError naming the problem.
  CsrGraph(int64_t num_nodes, std::vector<int32_t> offsets, std::vector<int32_t> columns, Tensor values = Tensor());

  int64_t num_nodes() const { return index_ ? index_->num_nodes : 0; }
  int64_t num_edges() const { return index_ ? index_->columns.numel() : 0; }
  const Tensor& offsets() const { return index_->offsets; }  // int32 (N + 1)
  const Tensor& columns() const { return index_->columns; }  // int32 (E): the source of each entry
  const Tensor& rows() const { return index_->rows; }        // int32 (E): the target of each entry
  // The entries of column j are transpose_entries[transpose_offsets[j] ..
  // transpose_offsets[j + 1]), by ascending row.
  const Tensor& transpose_offsets() const { return index_->transpose_offsets; }
  const Tensor& transpose_entries() const { return index_->transpose_entries; }
  const Tensor& values() const { return values_; }  // (E) or (E, H), or undefined (all ones)

  // The same edges with other values ((E) or (E, H), or undefined).
  CsrGraph with_values(Tensor values) const;
  // Entries (row, column) as pairs in CSR order, e.g. for tests and conversions.
  std::vector<std::pair<int32_t, int32_t>> edge_list() const;

 private:
  struct Index {
    int64_t num_nodes = 0;
    Tensor offsets, columns, rows, transpose_offsets, transpose_entries;
  };
  std::shared_ptr<const Index> index_;
  Tensor values_;
};

// The edge list (targets[e] <- sources[e]) as a CsrGraph, entries sorted by
// (target, source); values (E) or (E, H) follow their edges. A repeated edge
// throws (summing or dropping weights is the caller's choice to make).
CsrGraph from_edges(int64_t num_nodes, const std::vector<int32_t>& targets, const std::vector<int32_t>& sources,
                    Tensor values = Tensor());

// The vertex graph of a triangle mesh: i -> j and j -> i for every edge of every
// face, once each (symmetric, no duplicates, no self loops; a repeated corner of a
// degenerate face adds no loop). triangles: F x 3 vertex indices in [0, num_vertices).
CsrGraph mesh_vertex_graph(int64_t num_vertices, const std::vector<int32_t>& triangles);

// The graph of kNN lists: index (N, K) int32, row i the neighbours of point i, gives
// the edges index[i, k] -> i (PyTorch Geometric's knn_graph flow). The point itself,
// usually its own first neighbour, is dropped unless keep_self; a neighbour listed
// twice (a cloud of fewer than K points) gives one edge. Not symmetrised.
CsrGraph knn_graph(const Tensor& index, bool keep_self = false);

// Graphs batched as one block-diagonal CsrGraph: graph b's nodes are renumbered
// from node_offsets[b]; graph_id (N) int32 names each node's graph (PyG's `batch`).
// Values are concatenated; either every graph has values (of one dtype and width)
// or none.
struct GraphBatch {
  CsrGraph graph;
  Tensor graph_id;
  std::vector<int64_t> node_offsets;  // B + 1
};
GraphBatch batch(const std::vector<CsrGraph>& graphs);

}  // namespace geograd::graph
