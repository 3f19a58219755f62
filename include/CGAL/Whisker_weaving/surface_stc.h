// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_SURFACE_STC_H
#define CGAL_WHISKER_WEAVING_SURFACE_STC_H

/// \file surface_stc.h
/// The spatial twist continuum (STC) of a quad surface (seed §2): its loops
/// (dual chords), their intersection points (= quads), self-intersections
/// and cells (= vertices).
///
/// Conventions. Local edge `e` of quad `q` is the edge from `q[e]` to
/// `q[(e+1)%4]`. A loop *pass* through a quad enters through local edge `e`
/// and leaves through the opposite edge `(e+2)%4`; pass 0 uses edges 0/2,
/// pass 1 uses edges 1/3. For an outward oriented surface seen from outside,
/// a pass entering through edge `e` has `q[e]` and `q[(e+3)%4]` on its left and
/// `q[(e+1)%4]`, `q[(e+2)%4]` on its right.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

namespace internal {

/// Edge-to-edge adjacency of the quads of a surface.
/// `neighbor[q][e]` is the quad across local edge `e` of `q` and
/// `neighbor_edge[q][e]` the local index of that edge in the neighbour;
/// both are -1 on a boundary edge or on a non-manifold edge (3+ quads).
struct Quad_adjacency {
  std::vector<std::array<int, 4>> neighbor;
  std::vector<std::array<int, 4>> neighbor_edge;
  int number_of_edges = 0;           ///< distinct undirected edges
  int number_of_boundary_edges = 0;  ///< edges used by one quad
  int number_of_nonmanifold_edges = 0;  ///< edges used by three or more quads
  int number_of_misoriented_edges = 0;  ///< edges traversed in the same direction by both quads
  bool is_closed_manifold() const {
    return number_of_boundary_edges == 0 && number_of_nonmanifold_edges == 0;
  }
  bool is_consistently_oriented() const { return number_of_misoriented_edges == 0; }
};


/// Builds the quad adjacency of `s` (linear time, hash map on edges).
inline Quad_adjacency build_quad_adjacency(const Quad_surface& s) {
  Quad_adjacency adj;
  const int n = int(s.quads.size());
  adj.neighbor.assign(n, {{-1, -1, -1, -1}});
  adj.neighbor_edge.assign(n, {{-1, -1, -1, -1}});
  // first use and count of each edge
  struct Use { int q0, e0, q1, e1, count; };
  std::unordered_map<std::uint64_t, Use> edges;
  edges.reserve(std::size_t(n) * 4);
  for (int q = 0; q < n; ++q)
    for (int e = 0; e < 4; ++e) {
      const std::uint64_t k = edge_key(s.quads[q][e], s.quads[q][(e + 1) % 4]);
      auto it = edges.find(k);
      if (it == edges.end()) {
        edges.emplace(k, Use{q, e, -1, -1, 1});
      } else {
        Use& u = it->second;
        if (u.count == 1) { u.q1 = q; u.e1 = e; }
        ++u.count;
      }
    }
  adj.number_of_edges = int(edges.size());
  for (const auto& kv : edges) {
    const Use& u = kv.second;
    if (u.count == 1) { ++adj.number_of_boundary_edges; continue; }
    if (u.count > 2) { ++adj.number_of_nonmanifold_edges; continue; }
    adj.neighbor[u.q0][u.e0] = u.q1;
    adj.neighbor_edge[u.q0][u.e0] = u.e1;
    adj.neighbor[u.q1][u.e1] = u.q0;
    adj.neighbor_edge[u.q1][u.e1] = u.e0;
    if (s.quads[u.q0][u.e0] == s.quads[u.q1][u.e1]) ++adj.number_of_misoriented_edges;
  }
  return adj;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// One loop (dual chord) of a quad surface: the quads it passes through, in
/// order, and for each pass the local edge (0..3) through which it enters.
/// A quad appears twice when the loop crosses itself there.
struct Surface_loop {
  std::vector<int> quads;        ///< the quads the loop passes through, in order
  std::vector<int> entry_edges;  ///< for each pass, the local edge (0..3) of `quads[i]` through which it enters
  /// false for an open chord (only on surfaces with a boundary)
  bool closed = true;
  /// number of passes (size of `quads`)
  std::size_t size() const { return quads.size(); }
};

/// \ingroup PkgWhiskerWeavingRef
/// The cell of the loop arrangement around one vertex: the quads around the
/// vertex in counter-clockwise order seen from outside, the corner of the
/// vertex in each of them, and the loop forming each side of the cell.
/// Side `i` is the dual edge from `quads[i]` to `quads[i+1]`; it crosses the
/// surface edge from the vertex to `quads[i][(corners[i]+1)%4]` and belongs to
/// loop `side_loops[i]`. The number of sides is the vertex valence.
struct Surface_cell {
  std::vector<int> quads;       ///< the quads around the vertex, counter-clockwise seen from outside
  std::vector<int> corners;     ///< `corners[i]`: the local index (0..3) of the vertex in `quads[i]`
  std::vector<int> side_loops;  ///< `side_loops[i]`: the loop of side `i`
  /// false when the ring could not be closed (boundary, non-manifold or
  /// inconsistently oriented neighbourhood); then `quads` is a partial fan
  bool closed = true;
  /// number of sides (the vertex valence for a closed cell)
  std::size_t number_of_sides() const { return side_loops.size(); }
};

/// \ingroup PkgWhiskerWeavingRef
/// The STC of a quad surface, following the conventions of `STCArrangement`.
/// It is the package's one data type for a loop arrangement: no function
/// takes an arrangement type as a template parameter (`STCArrangement`
/// documents these members, it is not a requirement on a user's type).
struct Surface_stc {
  /// the loops; loop ids index this vector
  std::vector<Surface_loop> loops;
  /// quads crossed twice by the same loop, increasing
  std::vector<int> self_intersection_quads;
  /// `quad_loops[q][0]`: loop of the pass through edges 0/2 of quad `q`;
  /// `quad_loops[q][1]`: loop of the pass through edges 1/3
  std::vector<std::array<int, 2>> quad_loops;
  /// `quad_positions[q][p]`: index of pass `p` of quad `q` in its loop
  std::vector<std::array<int, 2>> quad_positions;
  /// number of loops times number of loops: `intersections[a*L+b]` is the
  /// number of quads where loops a and b meet (a != b); the diagonal holds the
  /// number of self-intersection quads of each loop
  std::vector<int> intersections;
  /// `cells[v]`: the cell of vertex v (empty for unused vertices)
  std::vector<Surface_cell> cells;

  /// number of loops
  std::size_t number_of_loops() const { return loops.size(); }
  /// number of quads crossed twice by the same loop (size of `self_intersection_quads`)
  std::size_t number_of_self_intersections() const { return self_intersection_quads.size(); }
  /// number of quads where loops a and b meet (self-intersections when a == b)
  int intersection_count(int a, int b) const {
    return intersections[std::size_t(a) * loops.size() + std::size_t(b)];
  }
  /// true when both passes of quad `q` belong to the same loop
  bool is_self_intersection(int q) const { return quad_loops[q][0] == quad_loops[q][1]; }
  /// the two corners of a quad on the left of a pass entering through local edge `entry`
  static std::array<int, 2> left_corners(int entry) { return {{entry, (entry + 3) % 4}}; }
  /// the two corners of a quad on the right of a pass entering through local edge `entry`
  static std::array<int, 2> right_corners(int entry) { return {{(entry + 1) % 4, (entry + 2) % 4}}; }
};

namespace internal {

/// The STC from a precomputed adjacency (see `compute_surface_stc()`).
inline Surface_stc compute_surface_stc(const Quad_surface& s, const Quad_adjacency& adj,
                                       bool with_cells = true) {
  Surface_stc stc;
  const int n = int(s.quads.size());
  stc.quad_loops.assign(n, {{-1, -1}});
  stc.quad_positions.assign(n, {{-1, -1}});
  for (int q0 = 0; q0 < n; ++q0)
    for (int d = 0; d < 2; ++d) {
      if (stc.quad_loops[q0][d] != -1) continue;
      // walk backward to find the start of an open chord (or come back to q0)
      int q = q0, entry = d;
      bool closed = true;
      for (long long guard = 0; guard <= 2LL * n + 2; ++guard) {
        const int nq = adj.neighbor[q][entry];
        if (nq < 0) { closed = false; break; }
        const int f = adj.neighbor_edge[q][entry];
        q = nq;
        entry = (f + 2) % 4;
        if (q == q0 && entry % 2 == d) break;
      }
      if (closed) { q = q0; entry = d; }
      const int id = int(stc.loops.size());
      stc.loops.emplace_back();
      Surface_loop& loop = stc.loops.back();
      loop.closed = closed;
      while (true) {
        if (stc.quad_loops[q][entry % 2] != -1) break;  // back at the start
        stc.quad_loops[q][entry % 2] = id;
        stc.quad_positions[q][entry % 2] = int(loop.quads.size());
        loop.quads.push_back(q);
        loop.entry_edges.push_back(entry);
        const int exit = (entry + 2) % 4;
        const int nq = adj.neighbor[q][exit];
        if (nq < 0) break;  // open chord ends at the boundary
        entry = adj.neighbor_edge[q][exit];
        q = nq;
      }
    }
  const std::size_t L = stc.loops.size();
  stc.intersections.assign(L * L, 0);
  for (int q = 0; q < n; ++q) {
    const int a = stc.quad_loops[q][0], b = stc.quad_loops[q][1];
    if (a == b) {
      stc.self_intersection_quads.push_back(q);
      ++stc.intersections[std::size_t(a) * L + std::size_t(a)];
    } else {
      ++stc.intersections[std::size_t(a) * L + std::size_t(b)];
      ++stc.intersections[std::size_t(b) * L + std::size_t(a)];
    }
  }
  if (!with_cells) return stc;
  // cells: rotate around each vertex through the out-edges
  stc.cells.assign(s.points.size(), Surface_cell());
  std::vector<char> done(std::size_t(n) * 4, 0);
  for (int q0 = 0; q0 < n; ++q0)
    for (int c0 = 0; c0 < 4; ++c0) {
      const int v = s.quads[q0][c0];
      if (v < 0 || v >= int(s.points.size()) || done[std::size_t(q0) * 4 + c0]) continue;
      if (!stc.cells[v].quads.empty()) continue;  // second fan of a non-manifold vertex
      // rewind through in-edges to the start of an open fan
      int q = q0, c = c0;
      bool closed = true;
      for (int guard = 0; guard <= n; ++guard) {
        const int in = (c + 3) % 4;
        const int nq = adj.neighbor[q][in];
        if (nq < 0) { closed = false; break; }
        const int f = adj.neighbor_edge[q][in];  // edge f of nq is (v, q[in]) when oriented
        if (s.quads[nq][f] != v) { closed = false; break; }
        q = nq; c = f;
        if (q == q0 && c == c0) break;
      }
      if (closed) { q = q0; c = c0; }
      Surface_cell& cell = stc.cells[v];
      cell.closed = closed;
      for (int guard = 0; guard <= n; ++guard) {
        if (done[std::size_t(q) * 4 + c]) break;
        done[std::size_t(q) * 4 + c] = 1;
        cell.quads.push_back(q);
        cell.corners.push_back(c);
        const int nq = adj.neighbor[q][c];
        const int f = nq < 0 ? -1 : adj.neighbor_edge[q][c];
        if (nq < 0 || s.quads[nq][(f + 1) % 4] != v) { cell.closed = false; break; }
        cell.side_loops.push_back(stc.quad_loops[q][c % 2]);
        q = nq; c = (f + 1) % 4;
      }
    }
  return stc;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Computes the loops of `surface`, their intersections, self-intersection
/// quads and the cells around vertices. Linear time. On a surface with a
/// boundary or non-manifold edges the loops stop there (`closed == false`).
inline Surface_stc compute_surface_stc(const Quad_surface& surface) {
  return internal::compute_surface_stc(surface, internal::build_quad_adjacency(surface));
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
