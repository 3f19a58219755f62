// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_VALIDATE_SURFACE_MANIFOLDNESS_H
#define CGAL_WHISKER_WEAVING_INTERNAL_VALIDATE_SURFACE_MANIFOLDNESS_H

// The stages of `validate_surface()` on the quads as a surface, once the
// soup's own checks passed (soup.h): the used vertices renumbered
// (`Surface_topology`), the edges, each of exactly two quads (no
// non-manifold edge, no open boundary), the neighbours across them, and a
// single fan of quads around every vertex.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/internal/union_find.h>
#include <CGAL/Whisker_weaving/internal/validate_surface/soup.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// One use of an edge by a quad: the quad lists `lo -> hi` when `forward`.
struct Edge_use {
  int lo, hi;
  int quad;
  int position;  // the quad's edge from corner `position` to corner `position + 1`
  bool forward;
  bool operator<(const Edge_use& o) const {
    if (lo != o.lo) return lo < o.lo;
    if (hi != o.hi) return hi < o.hi;
    return quad < o.quad;
  }
};

/// The quads on the used vertices, renumbered in order, and what the
/// stages find of their edges: the state passed from stage to stage.
struct Surface_topology {
  std::vector<std::size_t> old_index;       ///< the input index of each (used) vertex
  std::vector<std::array<int, 4>> quads;    ///< the quads, on the new indices
  std::vector<Edge_use> uses;               ///< every quad's four edges, sorted by edge
  /// the edges: [begin, end) in `uses` of the uses of each
  std::vector<std::pair<std::size_t, std::size_t>> groups;
  /// per quad edge `4 * quad + position`: the quad across it
  std::vector<int> neighbour;
  /// per quad edge: whether the quad across it lists it in the same direction
  std::vector<char> same_direction;
};

/// Drops the unused vertices (noted in `notes`) and renumbers the others in
/// order: the quads of the result are on the new indices.
inline Surface_topology renumber_used_vertices(const Polygon_soup& soup, const std::vector<int>& first_user,
                                               std::vector<std::string>& notes) {
  const std::size_t nv_in = soup.points.size();
  const std::size_t nf = soup.faces.size();
  Surface_topology t;
  std::vector<int> new_index(nv_in, -1);
  std::vector<std::size_t>& old_index = t.old_index;
  old_index.reserve(nv_in);
  std::vector<std::size_t> unused;
  for (std::size_t v = 0; v < nv_in; ++v) {
    if (first_user[v] >= 0) {
      new_index[v] = static_cast<int>(old_index.size());
      old_index.push_back(v);
    } else {
      unused.push_back(v);
    }
  }
  if (!unused.empty())
    notes.push_back(plural(unused.size(), "unused vertex was", "unused vertices were") +
                    " dropped (input vertices " + format_list(unused) + ")");
  t.quads.resize(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 4; ++k) t.quads[f][k] = new_index[static_cast<std::size_t>(soup.faces[f][k])];
  return t;
}

/// The edge between new vertices a and b, named by its input vertices.
inline std::string old_edge(const Surface_topology& t, int a, int b) {
  std::size_t x = t.old_index[a], y = t.old_index[b];
  if (x > y) std::swap(x, y);
  return "(" + std::to_string(x) + "," + std::to_string(y) + ")";
}

/// The edges: every quad's four, sorted into `t.uses`, and `t.groups`, the
/// uses of each edge.
inline void collect_edges(Surface_topology& t) {
  const std::size_t nf = t.quads.size();
  std::vector<Edge_use>& uses = t.uses;
  uses.reserve(4 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 4; ++k) {
      int a = t.quads[f][k], b = t.quads[f][(k + 1) % 4];
      uses.push_back(Edge_use{(std::min)(a, b), (std::max)(a, b), static_cast<int>(f), k, a < b});
    }
  std::sort(uses.begin(), uses.end());
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    t.groups.emplace_back(i, j);
    i = j;
  }
}

/// Stage 5, manifold edges (`non_manifold_edge`): no edge of three or more
/// quads. Checked over all the edges before the open boundary, so that such
/// an edge is reported first.
inline Status check_manifold_edges(const Surface_topology& t) {
  const std::vector<Edge_use>& uses = t.uses;
  for (const auto& g : t.groups)
    if (g.second - g.first >= 3) {
      std::vector<int> qs;
      for (std::size_t i = g.first; i < g.second; ++i) qs.push_back(uses[i].quad);
      std::size_t count = 0;
      for (const auto& h : t.groups) count += (h.second - h.first >= 3) ? 1 : 0;
      return Error(Error_kind::non_manifold_edge,
                   "edge " + old_edge(t, uses[g.first].lo, uses[g.first].hi) + " is used by " +
                       std::to_string(g.second - g.first) + " quads (quads " + format_list(qs) +
                       "): a non-manifold edge, where at most 2 quads may meet" +
                       (count > 1 ? " (" + std::to_string(count) + " such edges)" : std::string()));
    }
  return Status();
}

/// Stage 6, closed (`open_boundary`): no edge of a single quad. The message
/// tells an unmerged seam (two boundary vertices at the same point, at most
/// `max_same_point_distance` diagonal apart) from a hole.
inline Status check_closed(const Polygon_soup& soup, const Soup_frame& frame, const Surface_topology& t) {
  const std::vector<Edge_use>& uses = t.uses;
  const std::vector<std::size_t>& old_index = t.old_index;
  const std::size_t nv = old_index.size();
  std::size_t boundary = 0;
  const Edge_use* first = nullptr;
  std::vector<char> on_boundary(nv, 0);
  for (const auto& g : t.groups)
    if (g.second - g.first == 1) {
      ++boundary;
      if (first == nullptr) first = &uses[g.first];
      on_boundary[uses[g.first].lo] = on_boundary[uses[g.first].hi] = 1;
    }
  if (first != nullptr) {
    std::string msg = "edge " + old_edge(t, first->lo, first->hi) + " is used by only one quad (quad " +
                      std::to_string(first->quad) +
                      "): the surface has a hole or an unmerged seam (" +
                      plural(boundary, "edge is", "edges are") + " on the boundary)";
    // an unmerged seam: two boundary vertices at the same point
    std::vector<int> bv;
    for (std::size_t v = 0; v < nv; ++v)
      if (on_boundary[v]) bv.push_back(static_cast<int>(v));
    const Point_3d* P = nullptr;
    std::vector<Point_3d> pts(nv);
    for (std::size_t v = 0; v < nv; ++v) pts[v] = soup.points[old_index[v]];
    P = pts.data();
    std::sort(bv.begin(), bv.end(), [&](int a, int b) { return P[a] < P[b] || (P[a] == P[b] && a < b); });
    std::size_t seams = 0;
    std::string seam;
    for (std::size_t i = 0; i + 1 < bv.size(); ++i)
      if (norm(sub(frame.unit[old_index[bv[i]]], frame.unit[old_index[bv[i + 1]]])) <= max_same_point_distance) {
        if (seams == 0) {
          std::size_t x = old_index[bv[i]], y = old_index[bv[i + 1]];
          seam = "vertices " + std::to_string((std::min)(x, y)) + " and " + std::to_string((std::max)(x, y)) +
                 " are at the same point " + format_point(P[bv[i]]) + " but are not merged";
        }
        ++seams;
      }
    if (seams > 0) {
      msg += "; it is an unmerged seam: " + seam;
      if (seams > 1) msg += " (" + std::to_string(seams) + " such pairs)";
    }
    return Error(Error_kind::open_boundary, msg);
  }
  return Status();
}

/// The neighbours: every quad edge now has exactly one other quad, set in
/// `t.neighbour` and `t.same_direction`.
inline void connect_neighbours(Surface_topology& t) {
  const std::size_t nf = t.quads.size();
  t.neighbour.assign(4 * nf, -1);
  t.same_direction.assign(4 * nf, 0);
  for (const auto& g : t.groups) {
    const Edge_use& u = t.uses[g.first];
    const Edge_use& w = t.uses[g.first + 1];
    t.neighbour[4 * u.quad + u.position] = w.quad;
    t.neighbour[4 * w.quad + w.position] = u.quad;
    t.same_direction[4 * u.quad + u.position] = t.same_direction[4 * w.quad + w.position] = (u.forward == w.forward);
  }
}

/// Stage 7, manifold vertices (`non_manifold_vertex`): the corners at a
/// vertex form one fan (joined across the edges), not several parts of the
/// surface touching at a point.
inline Status check_manifold_vertices(const Polygon_soup& soup, const Surface_topology& t) {
  const std::vector<std::array<int, 4>>& quads = t.quads;
  const std::vector<Edge_use>& uses = t.uses;
  const std::vector<std::size_t>& old_index = t.old_index;
  const std::size_t nf = quads.size();
  const std::size_t nv = old_index.size();
  Union_find corners(4 * nf);
  auto corner_at = [&](const Edge_use& u, int v) {  // corner of quad u.quad at v (an end of edge u)
    int k = quads[u.quad][u.position] == v ? u.position : (u.position + 1) % 4;
    return static_cast<std::size_t>(4 * u.quad + k);
  };
  for (const auto& g : t.groups) {
    const Edge_use& u = uses[g.first];
    const Edge_use& w = uses[g.first + 1];
    corners.unite(corner_at(u, u.lo), corner_at(w, u.lo));
    corners.unite(corner_at(u, u.hi), corner_at(w, u.hi));
  }
  std::vector<std::size_t> fan_root(nv, std::numeric_limits<std::size_t>::max());
  std::vector<int> fans(nv, 0), around(nv, 0);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 4; ++k) {
      int v = quads[f][k];
      ++around[v];
      std::size_t r = corners.find(4 * f + k);
      if (fan_root[v] == std::numeric_limits<std::size_t>::max()) {
        fan_root[v] = r;
        fans[v] = 1;
      } else if (fan_root[v] != r) {
        fans[v] = 2;  // at least
      }
    }
  for (std::size_t v = 0; v < nv; ++v)
    if (fans[v] > 1) {
      std::vector<std::size_t> roots;
      for (std::size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 4; ++k)
          if (quads[f][k] == static_cast<int>(v)) roots.push_back(corners.find(4 * f + k));
      std::sort(roots.begin(), roots.end());
      roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
      return Error(Error_kind::non_manifold_vertex,
                   "vertex " + std::to_string(old_index[v]) + " at " + format_point(soup.points[old_index[v]]) +
                       " is shared by " + std::to_string(roots.size()) + " separate fans of quads (" +
                       plural(static_cast<std::size_t>(around[v]), "quad", "quads") +
                       "): a non-manifold vertex, where parts of the surface touch at a point");
    }
  return Status();
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
