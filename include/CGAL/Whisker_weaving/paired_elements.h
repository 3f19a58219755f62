// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_PAIRED_ELEMENTS_H
#define CGAL_WHISKER_WEAVING_PAIRED_ELEMENTS_H

/// \file paired_elements.h
/// A fixed surface whose loops cross themselves: a layer of hexes on the
/// surface, built from a pairing of its quads, whose inner side (the front)
/// has only simple loops, so that the simple-curve weave (paper §4) meshes
/// the rest. The surface is not changed.
///
/// Why a pairing. A hex mesh's sheet crosses itself along chords of hexes
/// that join two quads where the sheet's loops cross themselves (or each
/// other); hexes attached to the surface one at a time never change the
/// parity of a loop's self-crossings, so a loop with an odd count needs a
/// chord that turns back to the surface. The construction puts one such
/// U-turn on every pair of adjacent quads (a perfect matching of the dual
/// graph, which an even count allows): after it, every loop of the front is
/// simple. The pairing idea is Carbonera and Shepherd's (paired elements);
/// their two hexes per pair share two faces (a degenerate pair whose front
/// has nodes in two quads only); the construction here uses five hexes per
/// pair and one per other edge, and is valid as it stands.
///
/// Per pair of quads R = (r0, a, b, r3) and L = (a, l1, l2, b) sharing the
/// edge (a, b) (the pair's axis):
///  - a standing hex on R and one on L (their tops are P and Q);
///  - an arch of two hexes from P to Q over the axis, so that a chord goes
///    from R through the standing hex, the arch and the other standing hex
///    back to L (the U-turn);
///  - a plug hex in the channel between the arch and the axis, with the
///    axis as an edge (without it the channel would be a handle).
///
/// Per edge of the surface between two pairs: a plug hex between the two
/// standing hexes on its sides (without it the front would touch the edge,
/// two of its quads folded onto each other there, and the weave would seam
/// them and identify nodes of different standing hexes).
///
/// The front then is a sphere of 8 quads per pair (the arch's ends and
/// outer faces, the pair's plug's ends) plus 4 per other edge (its plug's
/// tops and ends): for n quads, 4n + 4(2n - n/2) = 10n, with no node in two
/// quads and no loop crossing itself; each surface node is on it, in one
/// quad per edge around it (the ends of the plugs). The construction has
/// 5n/2 + 3n/2 = 4n hexes. The nodes are placed above the surface (along the inner normals,
/// a fraction of the local edge length); the weave of the front, §5 on it,
/// and the finish of the whole (padding, smoothing, untangling) place the
/// rest.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/max_cardinality_matching.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// What the paired-element route of a fixed surface did
/// (`Make_hex_mesh_result::fixed_surface`).
struct Paired_elements_report {
  std::size_t pairs = 0;               ///< pairs of adjacent quads (a perfect matching of the dual graph)
  std::size_t construction_hexes = 0;  ///< hexes of the layer on the surface: 5 per pair, 1 per other edge
  std::size_t front_quads = 0;         ///< quads of the layer's inner side, which the weave meshes
  std::size_t front_loops = 0;         ///< loops of the front (all simple)
  std::size_t inner_hexes = 0;         ///< hexes inside the front, after §5 on the front
};

namespace internal {

/// The layer of paired elements on a surface: `mesh` holds the surface's
/// nodes first (node i of the surface is node i) and the construction hexes;
/// `front` is the layer's inner side, outward oriented for the volume it
/// encloses, its node i being node `front_to_mesh[i]` of `mesh`.
struct Paired_layer {
  Hex_mesh mesh;
  Quad_surface front;
  std::vector<int> front_to_mesh;
  std::size_t pairs = 0;
};

/// `h` with the opposite orientation (bottom and top traversed backwards)
inline std::array<int, 8> pe_mirrored(const std::array<int, 8>& h) {
  return {{h[0], h[3], h[2], h[1], h[4], h[7], h[6], h[5]}};
}

/// The face of hex `h` (outward, `hex_faces()` order of nodes) whose node set is `nodes`
inline std::array<int, 4> pe_face_with(const std::array<int, 8>& h, const std::array<int, 4>& nodes) {
  const std::array<int, 4> key = sorted_quad(nodes);
  for (int lf = 0; lf < 6; ++lf) {
    const std::array<int, 4> f = hex_face_nodes(h, lf);
    if (sorted_quad(f) == key) return f;
  }
  return {{-1, -1, -1, -1}};
}

/// Builds the layer of paired elements on `surface` (closed, outward
/// oriented, an even number of quads). Fails when the dual graph has no
/// perfect matching (then no pairing of adjacent quads exists; no part of
/// the corpus or the held-out parts is such a surface).
inline Result<Paired_layer> paired_layer(const Quad_surface& surface) {
  const std::vector<std::array<int, 4>>& Q = surface.quads;
  const std::size_t n = Q.size();
  Paired_layer out;
  Hex_mesh& M = out.mesh;
  M.points = surface.points;
  // edges: key -> (quad, position of the edge in it); in key order (deterministic)
  std::map<std::uint64_t, std::vector<std::pair<int, int>>> edges;
  for (std::size_t qi = 0; qi < n; ++qi)
    for (int k = 0; k < 4; ++k)
      edges[edge_key(Q[qi][std::size_t(k)], Q[qi][std::size_t((k + 1) % 4)])].push_back({int(qi), k});
  typedef boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS> Dual_graph;
  Dual_graph g(n);
  for (const auto& kv : edges) {
    if (kv.second.size() != 2)
      return Error(Error_kind::internal, "paired_layer: edge (" + std::to_string(kv.first >> 32) + ", " +
                                             std::to_string(kv.first & 0xffffffffu) + ") is not in two quads");
    boost::add_edge(std::size_t(kv.second[0].first), std::size_t(kv.second[1].first), g);
  }
  std::vector<boost::graph_traits<Dual_graph>::vertex_descriptor> mate(n);
  boost::edmonds_maximum_cardinality_matching(g, &mate[0]);
  for (std::size_t i = 0; i < n; ++i)
    if (mate[i] == boost::graph_traits<Dual_graph>::null_vertex())
      return Error(Error_kind::cannot_mesh,
                   "the quads cannot all be paired with a neighbour (quad " + std::to_string(i) +
                       " is left over by a maximum matching of the dual graph): the paired-element layer "
                       "of a fixed surface needs such a pairing");

  std::vector<Point_3d> vnormal(M.points.size(), Point_3d{{0, 0, 0}});
  for (const auto& q : Q) {
    const Point_3d nq = unit_or_zero(newell_normal(M.points, q));
    for (int v : q) vnormal[std::size_t(v)] = add(vnormal[std::size_t(v)], nq);
  }
  for (auto& v : vnormal) v = unit_or_zero(v);
  auto new_node = [&](const Point_3d& p) {
    M.points.push_back(p);
    return int(M.points.size()) - 1;
  };
  // the standing hex of each quad, and its node above each corner
  std::vector<int> standing(n, -1);
  std::vector<std::array<std::pair<int, int>, 4>> above(n);
  auto node_above = [&](std::size_t q, int v) {
    for (const auto& kv : above[q])
      if (kv.first == v) return kv.second;
    return -1;
  };
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t l = std::size_t(mate[r]);
    if (l < r) continue;
    const std::array<int, 4> R = Q[r], L = Q[l];
    int j = -1, i = -1;
    for (int jj = 0; jj < 4 && j < 0; ++jj)
      for (int ii = 0; ii < 4; ++ii)
        if (L[std::size_t(ii)] == R[std::size_t((jj + 1) % 4)] && L[std::size_t((ii + 1) % 4)] == R[std::size_t(jj)]) {
          j = jj;
          i = ii;
          break;
        }
    if (j < 0) return Error(Error_kind::internal, "paired_layer: paired quads share no edge");
    // R = (r0, a, b, r3) and L = (a, l1, l2, b), the axis (a, b)
    const int a = R[std::size_t(j)], b = R[std::size_t((j + 1) % 4)];
    const int r0 = R[std::size_t((j + 3) % 4)], r3 = R[std::size_t((j + 2) % 4)];
    const int l1 = L[std::size_t((i + 2) % 4)], l2 = L[std::size_t((i + 3) % 4)];
    const Point_3d up = scale(unit_or_zero(add(newell_normal(M.points, R), newell_normal(M.points, L))), -1.0);
    const double len = norm(sub(M.points[std::size_t(a)], M.points[std::size_t(b)]));
    // a node of the cross-section at `base` (a or b): s of the way toward
    // `side`, h edge lengths above the surface
    auto at = [&](int base, int side, double s, double h) {
      const Point_3d o = M.points[std::size_t(base)];
      const Point_3d u = side >= 0 ? sub(M.points[std::size_t(side)], o) : Point_3d{{0, 0, 0}};
      return new_node(add(add(o, scale(u, s)), scale(up, h * len)));
    };
    const int p[4] = {at(a, r0, 0.9, 0.55), at(a, r0, 0.35, 0.35), at(b, r3, 0.35, 0.35), at(b, r3, 0.9, 0.55)};
    const int q[4] = {at(a, l1, 0.35, 0.35), at(a, l1, 0.9, 0.55), at(b, l2, 0.9, 0.55), at(b, l2, 0.35, 0.35)};
    const int m[4] = {at(a, -1, 0, 1.1), at(a, -1, 0, 0.6), at(b, -1, 0, 0.6), at(b, -1, 0, 1.1)};
    // written with the surface quads as bottoms traversed inward, then
    // mirrored: the surface is outward oriented
    standing[r] = int(M.hexes.size());
    M.hexes.push_back(pe_mirrored({{r0, a, b, r3, p[0], p[1], p[2], p[3]}}));
    standing[l] = int(M.hexes.size());
    M.hexes.push_back(pe_mirrored({{a, l1, l2, b, q[0], q[1], q[2], q[3]}}));
    M.hexes.push_back(pe_mirrored({{p[0], p[1], p[2], p[3], m[0], m[1], m[2], m[3]}}));
    M.hexes.push_back(pe_mirrored({{m[0], m[1], m[2], m[3], q[1], q[0], q[3], q[2]}}));
    M.hexes.push_back(pe_mirrored({{a, p[1], m[1], q[0], b, p[2], m[2], q[3]}}));
    above[r] = {{{r0, p[0]}, {a, p[1]}, {b, p[2]}, {r3, p[3]}}};
    above[l] = {{{a, q[0]}, {l1, q[1]}, {l2, q[2]}, {b, q[3]}}};
    ++out.pairs;
  }
  // a plug on every edge between two pairs
  for (const auto& kv : edges) {
    const std::size_t qa = std::size_t(kv.second[0].first), qb = std::size_t(kv.second[1].first);
    if (std::size_t(mate[qa]) == qb) continue;
    const int ka = kv.second[0].second;
    const int x = Q[qa][std::size_t(ka)], y = Q[qa][std::size_t((ka + 1) % 4)];
    const double len = norm(sub(M.points[std::size_t(x)], M.points[std::size_t(y)]));
    const int zx = new_node(sub(M.points[std::size_t(x)], scale(vnormal[std::size_t(x)], 0.5 * len)));
    const int zy = new_node(sub(M.points[std::size_t(y)], scale(vnormal[std::size_t(y)], 0.5 * len)));
    const int ax = node_above(qa, x), ay = node_above(qa, y), bx = node_above(qb, x), by = node_above(qb, y);
    std::array<int, 8> h{{x, ax, zx, bx, y, ay, zy, by}};
    // orient it against the standing hex on qa (a shared face is traversed
    // both ways)
    const std::array<int, 4> shared{{x, y, ax, ay}};
    if (validity_same_orientation(pe_face_with(M.hexes[std::size_t(standing[qa])], shared), pe_face_with(h, shared)))
      h = pe_mirrored(h);
    M.hexes.push_back(h);
  }
  // the front: the faces of the construction in one hex only, and not on
  // the surface, reversed (outward for the volume inside)
  std::map<std::array<int, 4>, std::pair<int, std::array<int, 4>>> faces;
  for (const auto& h : M.hexes)
    for (int lf = 0; lf < 6; ++lf) {
      const std::array<int, 4> ff = hex_face_nodes(h, lf);
      auto& e = faces[sorted_quad(ff)];
      ++e.first;
      e.second = ff;
    }
  for (const auto& q : Q) faces[sorted_quad(q)].first += 2;
  std::vector<int> front_index(M.points.size(), -1);
  for (const auto& kv : faces) {
    if (kv.second.first != 1) continue;
    const std::array<int, 4>& ff = kv.second.second;
    std::array<int, 4> fq;
    for (int k = 0; k < 4; ++k) {
      const int v = ff[std::size_t(3 - k)];
      if (front_index[std::size_t(v)] < 0) {
        front_index[std::size_t(v)] = int(out.front.points.size());
        out.front.points.push_back(M.points[std::size_t(v)]);
        out.front_to_mesh.push_back(v);
      }
      fq[std::size_t(k)] = front_index[std::size_t(v)];
    }
    out.front.quads.push_back(fq);
  }
  return out;
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
