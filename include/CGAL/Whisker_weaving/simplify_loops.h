// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_SIMPLIFY_LOOPS_H
#define CGAL_WHISKER_WEAVING_SIMPLIFY_LOOPS_H

/// \file simplify_loops.h
/// Seed §3: modify a quad surface so that its loops (dual chords) are simple,
/// by collapsing quads of self-intersection and pillowing where needed.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/surface_stc.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Options of `simplify_loops()`.
struct Simplify_options {
  /// an edge whose two quads make a dihedral angle (between normals) above
  /// this is a feature-curve edge; a vertex with 3 or more feature edges (or
  /// exactly one) is a corner and never moves
  double feature_angle_deg = 35.0;
  /// a corner angle above this after a collapse is "nearly obtuse" (seed
  /// Figure 3), after a local smoothing could not open it: the quads around
  /// the opposite node are pillowed
  double large_angle_deg = 170.0;
  /// the same for a corner between two feature-curve edges of one quad (a
  /// quad with two consecutive edges on a rim): its angle is the curve's and
  /// no smoothing can open it, and the scaled Jacobian of the hex on the quad
  /// is at most sin(angle) there (160 degrees: 0.34; cylinder's rims: 167
  /// degrees, 0.22)
  double large_feature_angle_deg = 160.0;
  /// cost of each pillow a candidate collapse requires (pillow before because
  /// both nodes are on features or the collapse is not valid, pillow after
  /// for a doublet); the seed favours collapses needing no pillow
  double pillow_penalty = 6.0;
  /// weight of the later collapses a splitting collapse avoids (per avoided
  /// self-intersection quad: 1 + the valence cost its own collapse would have)
  double split_weight = 1.0;
  /// constrained Laplacian iterations on the modified nodes and their ring
  int smoothing_iterations = 10;
  /// after them, the surface nodes (off feature curves) of that ring with a
  /// quad corner within this angle of 0 or 180 degrees around them move on
  /// the surface to open it (the scaled Jacobian of the hex on a quad is at
  /// most the sine of its corner angles); 0: never
  double open_angles_below_deg = 20.0;
  /// maximum number of collapses; 0: number of self-intersections + 16
  int max_iterations = 0;
  /// with a frozen region (the cut discs of a handlebody, the annuli of a
  /// cavity cut): prefer collapses that leave no quad beside it with its four
  /// nodes frozen or a corner of 175 degrees or more at a frozen node (190
  /// elsewhere), since the frozen nodes never move again: a collapse that
  /// leaves one is not taken. (`make_hex_mesh_of_handlebody()` simplifies a
  /// cut ball again without this rule when no collapse is left with it.)
  bool frozen_rim_corners = true;
  /// the loops of an assembly's regions (`simplify_assembly_loops()`), when
  /// no collapse lowers the count: each collapse on an interface (on both
  /// regions) is tried followed by up to this many collapses away from the
  /// interfaces, and the one leaving the fewest self-intersections on them
  /// is taken; when none leaves fewer, each collapse away from the
  /// interfaces where a loop crossing itself on one meets another loop (the
  /// two merged, so that the collapses after it can cut them apart
  /// elsewhere) is tried the same way
  int lookahead_steps = 32;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `simplify_loops()` did. Angles are quad corner angles in degrees;
/// `mean_angle_*` is the mean over quads of each quad's smallest corner angle
/// (the mean of all corner angles is always about 90 and says nothing).
struct Simplify_report {
  bool modified = false;           ///< the surface was changed (reoriented or collapsed)
  std::size_t quads = 0;           ///< quads after
  std::size_t quads_before = 0;    ///< quads before
  int collapsed = 0;               ///< quads collapsed
  int pillowed_quads = 0;          ///< quads added by pillowing
  int pillows = 0;                 ///< pillow operations
  int self_intersection_quads_before = 0;  ///< quads crossed twice by the same loop, before
  int self_intersection_quads_after = 0;   ///< quads crossed twice by the same loop, after
  int loops_before = 0;            ///< loops of the surface before
  int loops_after = 0;             ///< loops of the surface after
  double min_angle_before = 0;     ///< smallest quad corner angle before
  double min_angle_after = 0;      ///< smallest quad corner angle after
  double mean_angle_before = 0;    ///< mean over quads of the smallest corner angle, before
  double mean_angle_after = 0;     ///< mean over quads of the smallest corner angle, after
  double max_angle_before = 0;     ///< largest quad corner angle before
  double max_angle_after = 0;      ///< largest quad corner angle after
  int feature_edges = 0;           ///< feature-curve edges of the input
  int corners = 0;                 ///< corner nodes of the input
  bool reoriented = false;         ///< quads were reoriented consistently
  /// nodes of the input in only two quads (doublets), each removed by a
  /// pillow around the two nodes opposite it (no hex mesh has a boundary
  /// with a doublet: the hexes on its two quads would share two edges)
  int doublets = 0;
  double seconds = 0;              ///< wall-clock time of the call
};

/// \ingroup PkgWhiskerWeavingRef
/// The nodes of `surface` used by exactly two quads (doublets), in
/// increasing order. No hex mesh has such a boundary (the hexes on the two
/// quads would share two edges and no face); `simplify_loops()` removes them.
inline std::vector<int> doublet_nodes(const Quad_surface& surface) {
  std::vector<int> count(surface.points.size(), 0), out;
  for (const auto& q : surface.quads)
    for (int v : q)
      if (v >= 0 && static_cast<std::size_t>(v) < count.size()) ++count[static_cast<std::size_t>(v)];
  for (std::size_t v = 0; v < count.size(); ++v)
    if (count[v] == 2) out.push_back(static_cast<int>(v));
  return out;
}

namespace internal {


/// corner angle (degrees, 0..360: above 180 at a reflex corner) of corner c of quad q
inline double corner_angle(const Quad_surface& s, const std::array<int, 4>& q, int c) {
  const Point_3d& p = s.points[q[c]];
  const Point_3d a = sub(s.points[q[(c + 1) % 4]], p), b = sub(s.points[q[(c + 3) % 4]], p);
  const double na = norm(a), nb = norm(b);
  if (na == 0 || nb == 0) return 0;
  double cs = dot(a, b) / (na * nb);
  cs = std::max(-1.0, std::min(1.0, cs));
  double ang = std::acos(cs) * 180.0 / 3.14159265358979323846;
  if (dot(cross(a, b), quad_normal(s.points, q)) < 0) ang = 360.0 - ang;
  return ang;
}

/// min, mean of per-quad min, max corner angle of a surface
inline std::array<double, 3> angle_statistics(const Quad_surface& s) {
  double mn = 360, mx = 0, sum = 0;
  for (const auto& q : s.quads) {
    double qmin = 360;
    for (int c = 0; c < 4; ++c) {
      const double a = corner_angle(s, q, c);
      qmin = std::min(qmin, a);
      mx = std::max(mx, a);
    }
    mn = std::min(mn, qmin);
    sum += qmin;
  }
  if (s.quads.empty()) return {{0, 0, 0}};
  return {{mn, sum / double(s.quads.size()), mx}};
}

/// Orients the quads of a closed manifold surface consistently (breadth first
/// from quad 0 of each component, keeping quad 0's orientation). Returns true
/// when some quad was flipped.
inline bool orient_consistently(Quad_surface& s) {
  Quad_adjacency adj = build_quad_adjacency(s);
  if (adj.is_consistently_oriented()) return false;
  const int n = int(s.quads.size());
  std::vector<int> state(n, -1);  // 0 keep, 1 flip
  bool flipped = false;
  for (int r = 0; r < n; ++r) {
    if (state[r] != -1) continue;
    state[r] = 0;
    std::vector<int> stack{r};
    while (!stack.empty()) {
      const int q = stack.back();
      stack.pop_back();
      for (int e = 0; e < 4; ++e) {
        const int nq = adj.neighbor[q][e];
        if (nq < 0 || state[nq] != -1) continue;
        const bool same_dir = s.quads[q][e] == s.quads[nq][adj.neighbor_edge[q][e]];
        state[nq] = state[q] ^ (same_dir ? 1 : 0);
        stack.push_back(nq);
      }
    }
  }
  for (int q = 0; q < n; ++q)
    if (state[q] == 1) {
      std::swap(s.quads[q][1], s.quads[q][3]);
      flipped = true;
    }
  return flipped;
}

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection).
inline Point_3d closest_on_triangle(const Point_3d& p, const Point_3d& a, const Point_3d& b,
                                    const Point_3d& c) {
  const Point_3d ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Point_3d bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, scale(ab, d1 / (d1 - d3)));
  const Point_3d cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return add(b, scale(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double den = 1.0 / (va + vb + vc);
  return add(a, add(scale(ab, vb * den), scale(ac, vc * den)));
}

inline Point_3d closest_on_segment(const Point_3d& p, const Point_3d& a, const Point_3d& b) {
  const Point_3d ab = sub(b, a);
  const double l2 = dot(ab, ab);
  if (l2 == 0) return a;
  const double t = std::max(0.0, std::min(1.0, dot(sub(p, a), ab) / l2));
  return add(a, scale(ab, t));
}

/// Closest-point queries on the input surface (its quads split into two
/// triangles) and on its feature curves; brute force on a bounding-box grid.
class Surface_projector {
 public:
  void build(const Quad_surface& s, const std::vector<std::array<int, 2>>& feature_edges) {
    tris_.clear();
    segs_.clear();
    for (const auto& q : s.quads) {
      tris_.push_back({{s.points[q[0]], s.points[q[1]], s.points[q[2]]}});
      tris_.push_back({{s.points[q[0]], s.points[q[2]], s.points[q[3]]}});
    }
    for (const auto& e : feature_edges) segs_.push_back({{s.points[e[0]], s.points[e[1]]}});
    build_grid(tri_grid_, tris_);
    build_grid(seg_grid_, segs_);
  }
  Point_3d on_surface(const Point_3d& p) const { return query(tri_grid_, tris_, p); }
  Point_3d on_curves(const Point_3d& p) const {
    if (segs_.empty()) return on_surface(p);
    return query(seg_grid_, segs_, p);
  }

 private:
  struct Grid {
    Point_3d lo{{0, 0, 0}};
    double h = 1;
    int n[3] = {1, 1, 1};
    std::vector<std::vector<int>> cells;
  };
  template <std::size_t K>
  static void bbox(const std::array<Point_3d, K>& e, Point_3d& lo, Point_3d& hi) {
    lo = hi = e[0];
    for (std::size_t i = 1; i < K; ++i)
      for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], e[i][d]); hi[d] = std::max(hi[d], e[i][d]); }
  }
  template <std::size_t K>
  static void build_grid(Grid& g, const std::vector<std::array<Point_3d, K>>& elems) {
    g = Grid();
    if (elems.empty()) return;
    Point_3d lo, hi, a, b;
    bbox(elems[0], lo, hi);
    for (const auto& e : elems) {
      bbox(e, a, b);
      for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], a[d]); hi[d] = std::max(hi[d], b[d]); }
    }
    double ext = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-12});
    const double target = std::cbrt(double(elems.size()) / 2.0) + 1.0;  // ~2 elements a cell
    g.h = ext / target;
    for (int d = 0; d < 3; ++d) g.n[d] = std::max(1, std::min(256, int((hi[d] - lo[d]) / g.h) + 1));
    g.lo = lo;
    g.cells.assign(std::size_t(g.n[0]) * g.n[1] * g.n[2], {});
    for (int i = 0; i < int(elems.size()); ++i) {
      bbox(elems[i], a, b);
      int c0[3], c1[3];
      for (int d = 0; d < 3; ++d) { c0[d] = cell_of(g, a[d], d); c1[d] = cell_of(g, b[d], d); }
      for (int x = c0[0]; x <= c1[0]; ++x)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int z = c0[2]; z <= c1[2]; ++z) g.cells[(std::size_t(x) * g.n[1] + y) * g.n[2] + z].push_back(i);
    }
  }
  static int cell_of(const Grid& g, double v, int d) {
    return std::max(0, std::min(g.n[d] - 1, int(std::floor((v - g.lo[d]) / g.h))));
  }
  static Point_3d closest(const std::array<Point_3d, 3>& t, const Point_3d& p) {
    return closest_on_triangle(p, t[0], t[1], t[2]);
  }
  static Point_3d closest(const std::array<Point_3d, 2>& s, const Point_3d& p) {
    return closest_on_segment(p, s[0], s[1]);
  }
  template <std::size_t K>
  static Point_3d query(const Grid& g, const std::vector<std::array<Point_3d, K>>& elems, const Point_3d& p) {
    if (elems.empty()) return p;
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = cell_of(g, p[d], d);
    double best = std::numeric_limits<double>::infinity();
    Point_3d res = p;
    std::vector<char> seen(elems.size(), 0);
    const int rmax = std::max({g.n[0], g.n[1], g.n[2]});
    for (int r = 0; r <= rmax; ++r) {
      // elements in the shell at Chebyshev distance r; stop once the shell is
      // farther than the best distance found
      for (int x = c[0] - r; x <= c[0] + r; ++x)
        for (int y = c[1] - r; y <= c[1] + r; ++y)
          for (int z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r) continue;
            if (x < 0 || y < 0 || z < 0 || x >= g.n[0] || y >= g.n[1] || z >= g.n[2]) continue;
            for (int i : g.cells[(std::size_t(x) * g.n[1] + y) * g.n[2] + z]) {
              if (seen[i]) continue;
              seen[i] = 1;
              const Point_3d q = closest(elems[i], p);
              const Point_3d dq = sub(q, p);
              const double d2 = dot(dq, dq);
              if (d2 < best) { best = d2; res = q; }
            }
          }
      // any element not yet seen is at least r*h away (p lies in cell c)
      const double reach = double(r) * g.h;
      if (best <= reach * reach) break;
    }
    return res;
  }

  std::vector<std::array<Point_3d, 3>> tris_;
  std::vector<std::array<Point_3d, 2>> segs_;
  Grid tri_grid_, seg_grid_;
};

/// Vertex-to-(quad, corner) incidences.
inline std::vector<std::vector<std::pair<int, int>>> vertex_incidences(const Quad_surface& s) {
  std::vector<std::vector<std::pair<int, int>>> inc(s.points.size());
  for (int q = 0; q < int(s.quads.size()); ++q)
    for (int c = 0; c < 4; ++c) inc[s.quads[q][c]].push_back({q, c});
  return inc;
}

/// Removes unreferenced points; `keep_attr` arrays are remapped alongside.
inline std::vector<int> compact_points(Quad_surface& s) {
  std::vector<int> map(s.points.size(), -1);
  std::vector<Point_3d> pts;
  for (auto& q : s.quads)
    for (int& v : q) {
      if (map[v] < 0) { map[v] = int(pts.size()); pts.push_back(s.points[v]); }
      v = map[v];
    }
  s.points.swap(pts);
  return map;
}

/// Topological part of a quad collapse: the vertex `removed` (corner
/// `(d+2)%4` or `d` of quad q) is merged into `kept`, quad q is deleted
/// (the last quad takes its index). The points are not compacted.
inline void collapse_quad_topology(Quad_surface& s, int q, int kept, int removed) {
  for (auto& r : s.quads)
    for (int& v : r)
      if (v == removed) v = kept;
  s.quads[q] = s.quads.back();
  s.quads.pop_back();
}

/// Checks the link condition of merging the diagonal d of quad q: both
/// diagonal nodes share no other quad and no other neighbour, and the two
/// other nodes keep valence at least 2.
inline bool collapse_is_valid(const Quad_surface& s, const std::vector<std::vector<std::pair<int, int>>>& inc,
                              int q, int d) {
  const auto& Q = s.quads[q];
  const int A = Q[d], B = Q[(d + 1) % 4], C = Q[(d + 2) % 4], D = Q[(d + 3) % 4];
  if (inc[B].size() < 3 || inc[D].size() < 3 || inc[A].size() < 2 || inc[C].size() < 2) return false;
  std::vector<int> na;
  for (const auto& qc : inc[A]) {
    const auto& R = s.quads[qc.first];
    if (qc.first != q)
      for (int v : R)
        if (v == C) return false;
    na.push_back(R[(qc.second + 1) % 4]);
    na.push_back(R[(qc.second + 3) % 4]);
  }
  for (const auto& qc : inc[C]) {
    const auto& R = s.quads[qc.first];
    for (int k : {1, 3}) {
      const int w = R[(qc.second + k) % 4];
      if (w == B || w == D) continue;
      if (std::find(na.begin(), na.end(), w) != na.end()) return false;
    }
  }
  return true;
}

/// Pillowing of a set of quads (seed Figure 3): every node of the set's
/// boundary gets an inner copy per fan of set quads around it, the set's quads
/// use the copies, and one new quad joins each boundary edge to its copy.
/// Returns, for each new point, the original node it copies (for attributes),
/// and appends the new quads at the end. Requires a consistently oriented
/// closed manifold surface.
struct Pillow_result {
  std::vector<int> copied_from;        ///< per new point (index points.size() before + i)
  std::vector<int> interior_neighbor;  ///< per new point: node across the fan's inner edge if exactly one, else -1
  int first_new_point = 0;
  int new_quads = 0;
};

inline Pillow_result pillow_topology(Quad_surface& s, const std::vector<int>& set, double inset = 0.4) {
  Pillow_result res;
  res.first_new_point = int(s.points.size());
  const int n = int(s.quads.size());
  const Quad_adjacency adj = build_quad_adjacency(s);
  std::vector<char> in(n, 0);
  for (int q : set)
    if (q >= 0 && q < n) in[q] = 1;
  std::vector<std::array<int, 4>> cp(n, {{-1, -1, -1, -1}});
  std::vector<Point_3d> new_pos;
  for (int q0 = 0; q0 < n; ++q0) {
    if (!in[q0]) continue;
    for (int c0 = 0; c0 < 4; ++c0) {
      if (cp[q0][c0] != -1) continue;
      const int v = s.quads[q0][c0];
      int q = q0, c = c0;
      bool interior = false;
      // rewind to the start of the fan
      for (int guard = 0; guard <= n; ++guard) {
        const int e = (c + 3) % 4;
        const int nq = adj.neighbor[q][e];
        if (nq < 0 || !in[nq]) break;
        const int f = adj.neighbor_edge[q][e];
        q = nq; c = f;
        if (q == q0 && c == c0) { interior = true; break; }
      }
      if (interior) {
        // every quad around v is in the set: v is not duplicated
        for (int guard = 0; guard <= n; ++guard) {
          if (cp[q][c] != -1) break;
          cp[q][c] = v;
          const int nq = adj.neighbor[q][c];
          const int f = adj.neighbor_edge[q][c];
          q = nq; c = (f + 1) % 4;
        }
        continue;
      }
      // the fan from (q, c) forward
      const int nv = int(s.points.size()) + int(new_pos.size());
      Point_3d centroid{{0, 0, 0}};
      int count = 0, inner = -1, inner_count = 0;
      for (int guard = 0; guard <= n; ++guard) {
        cp[q][c] = nv;
        Point_3d qc{{0, 0, 0}};
        for (int k = 0; k < 4; ++k) qc = add(qc, s.points[s.quads[q][k]]);
        centroid = add(centroid, scale(qc, 0.25));
        ++count;
        const int nq = adj.neighbor[q][c];
        if (nq < 0 || !in[nq]) break;
        ++inner_count;
        inner = s.quads[q][(c + 1) % 4];
        const int f = adj.neighbor_edge[q][c];
        q = nq; c = (f + 1) % 4;
      }
      centroid = scale(centroid, 1.0 / count);
      const Point_3d& p = s.points[v];
      new_pos.push_back(add(p, scale(sub(centroid, p), inset)));
      res.copied_from.push_back(v);
      res.interior_neighbor.push_back(inner_count == 1 ? inner : -1);
    }
  }
  for (const auto& p : new_pos) s.points.push_back(p);
  for (int q = 0; q < n; ++q) {
    if (!in[q]) continue;
    for (int e = 0; e < 4; ++e) {
      const int nq = adj.neighbor[q][e];
      if (nq >= 0 && in[nq]) continue;
      const int u = s.quads[q][e], w = s.quads[q][(e + 1) % 4];
      s.quads.push_back({{u, w, cp[q][(e + 1) % 4], cp[q][e]}});
      ++res.new_quads;
    }
  }
  for (int q = 0; q < n; ++q)
    if (in[q]) s.quads[q] = cp[q];
  return res;
}

/// The loop simplifier's working state.
class Loop_simplifier {
 public:
  enum Kind { surface_node = 0, curve_node = 1, corner_node = 2 };

  Loop_simplifier(Quad_surface& s, const Simplify_options& o) : s_(s), opt_(o) {}

  /// Leaves `quads` (each with its node order) and the nodes `nodes[v] != 0`
  /// as they are: no collapse merges or moves such a node, no pillow takes
  /// such a quad, smoothing skips the nodes (the two copies of a cut disc,
  /// handles.h). Other quads may gain or lose frozen nodes as corners.
  void freeze(const std::vector<char>& nodes, const std::vector<std::array<int, 4>>& quads,
              const std::vector<std::pair<int, int>>& twins = {}) {
    frozen_ = nodes;
    frozen_quads_ = quads;
    twin_.assign(s_.points.size(), -1);
    for (const auto& tw : twins) {
      twin_[std::size_t(tw.first)] = tw.second;
      twin_[std::size_t(tw.second)] = tw.first;
    }
    disc_node_.assign(s_.points.size(), 0);
    for (const auto& q : quads)
      for (int v : q) disc_node_[std::size_t(v)] = 1;
    {
      std::vector<char> in_surface(s_.points.size(), 0);
      std::vector<std::array<int, 4>> fq = quads;
      std::sort(fq.begin(), fq.end());
      for (const auto& q : s_.quads)
        if (!std::binary_search(fq.begin(), fq.end(), q))
          for (int v : q) in_surface[std::size_t(v)] = 1;
      // a disc node also in a quad of the solid's surface: a loop node
      for (std::size_t v = 0; v < disc_node_.size(); ++v)
        if (disc_node_[v] && in_surface[v]) disc_node_[v] = 2;
    }
    frozen_points_.clear();
    for (std::size_t v = 0; v < frozen_.size() && v < s_.points.size(); ++v)
      if (frozen_[v]) frozen_points_.push_back({v, s_.points[v]});
  }
  /// accept a closed surface of genus > 0 (its loops made simple; the
  /// quad count may stay odd)
  void allow_handles() { allow_handles_ = true; }
  /// accept a surface of `n` closed components (the regions of an
  /// assembly side by side, assemblies.h): an Euler characteristic of 2 `n`
  /// (of less with `allow_handles()`)
  void expect_components(int n) { components_ = (std::max)(n, 1); }
  /// with `freeze()`: a self-intersection on a frozen quad whose collapse
  /// needs a pillow first, or leaves a node in two quads, gets the same
  /// pillows on both copies (the twins of the new nodes are paired), and
  /// when no collapse lowers the count, a collapse of a frozen quad that
  /// lowers the count on the frozen quads is taken even when it raises the
  /// count elsewhere (the interfaces of an assembly, whose two copies bound
  /// different regions: a crossing of a loop with itself on one side may be
  /// one of two loops on the other)
  void allow_mirrored_pillows() { mirrored_pillows_ = true; }
  /// with `allow_mirrored_pillows()`: `group[v]` names the point of the
  /// complex node `v` is a copy of (the same for all its copies, -1: none),
  /// so that the twin of a frozen quad is found even when its corners are
  /// nodes of three regions or more (which have no twin)
  void set_node_groups(const std::vector<int>& group) {
    group_ = group;
    group_nodes_.clear();
    for (std::size_t v = 0; v < group_.size(); ++v) {
      if (group_[v] < 0) continue;
      if (std::size_t(group_[v]) >= group_nodes_.size()) group_nodes_.resize(std::size_t(group_[v]) + 1);
      group_nodes_[std::size_t(group_[v])].push_back(int(v));
    }
  }
  /// after `run()`: the final index of each input node (-1: removed)
  const std::vector<int>& node_map() const { return node_map_; }
  /// after `run()`: the frozen quads as they are now (input numbering:
  /// apply `node_map()`); mirrored collapses remove some
  const std::vector<std::array<int, 4>>& frozen_quads() const { return frozen_quads_; }

  Result<Simplify_report> run() {
    const auto t0 = std::chrono::steady_clock::now();
    Simplify_report rep;
    rep.quads_before = s_.quads.size();
    {
      Quad_adjacency adj = build_quad_adjacency(s_);
      if (adj.number_of_boundary_edges > 0)
        return Error(Error_kind::open_boundary, "simplify_loops: the surface has " +
                                                    std::to_string(adj.number_of_boundary_edges) + " boundary edges");
      if (adj.number_of_nonmanifold_edges > 0)
        return Error(Error_kind::non_manifold_edge, "simplify_loops: the surface has " +
                                                        std::to_string(adj.number_of_nonmanifold_edges) +
                                                        " non-manifold edges");
      const long long chi = count_used_vertices() - adj.number_of_edges + (long long)s_.quads.size();
      chi_ = chi;
      const long long spheres = 2LL * components_;
      if (chi != spheres && !(allow_handles_ && chi < spheres))
        return Error(Error_kind::genus_not_zero,
                     "simplify_loops: Euler characteristic " + std::to_string(chi) +
                         (components_ == 1 ? std::string(" (a sphere has 2)")
                                           : " (" + std::to_string(components_) + " spheres have " +
                                                 std::to_string(spheres) + ")"));
    }
    Surface_stc stc = compute_surface_stc(s_, false);
    rep.self_intersection_quads_before = int(stc.self_intersection_quads.size());
    rep.loops_before = int(stc.loops.size());
    const auto a0 = angle_statistics(s_);
    rep.min_angle_before = a0[0]; rep.mean_angle_before = a0[1]; rep.max_angle_before = a0[2];
    auto finish = [&](Simplify_report& r) {
      const auto a1 = angle_statistics(s_);
      r.min_angle_after = a1[0]; r.mean_angle_after = a1[1]; r.max_angle_after = a1[2];
      r.quads = s_.quads.size();
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    node_map_.resize(s_.points.size());
    for (std::size_t v = 0; v < node_map_.size(); ++v) node_map_[v] = int(v);
    if (stc.self_intersection_quads.empty() && s_.quads.size() % 2 == 0 && doublet_nodes(s_).empty()) {
      rep.self_intersection_quads_after = 0;
      rep.loops_after = rep.loops_before;
      finish(rep);
      return rep;
    }
    rep.reoriented = orient_consistently(s_);
    rep.modified = rep.reoriented;
    compute_features();
    rep.feature_edges = int(features_.size());
    for (int k : kind_) rep.corners += k == corner_node ? 1 : 0;
    {
      std::vector<std::array<int, 2>> fe;
      for (std::uint64_t k : features_) fe.push_back({{int(k >> 32), int(k & 0xffffffffu)}});
      projector_.build(s_, fe);
    }
    inc_ = vertex_incidences(s_);
    rep.doublets = remove_doublets();
    if (!frozen_intact())
      return Error(Error_kind::cannot_mesh, "simplify_loops: a node in only two quads next to a frozen region");
    if (rep.doublets > 0) {
      rep.modified = true;
      stc = compute_surface_stc(s_, false);
    }
    const int cap = opt_.max_iterations > 0 ? opt_.max_iterations
                                            : (mirrored_pillows_ ? 4 : 1) * int(stc.self_intersection_quads.size()) + 16;
    int previous = int(stc.self_intersection_quads.size());
    int previous_frozen = frozen_self_intersections(stc);
    for (int iter = 0;; ++iter) {
      if (stc.self_intersection_quads.empty()) break;
      if (iter >= cap)
        return Error(Error_kind::cannot_mesh, "simplify_loops: " +
                                                  std::to_string(stc.self_intersection_quads.size()) +
                                                  " self-intersection quads remain after " + std::to_string(iter) +
                                                  " collapses (iteration cap)");
      if (!step(stc)) return Error(Error_kind::cannot_mesh, "simplify_loops: no collapsible self-intersection quad");
      rep.modified = true;
      stc = compute_surface_stc(s_, false);
      const int now = int(stc.self_intersection_quads.size()), now_frozen = frozen_self_intersections(stc);
      const bool fewer_frozen = mirrored_pillows_ && now_frozen < previous_frozen;
      if (!fewer_frozen && (now > previous || (now == previous && now_frozen >= previous_frozen)))
        return Error(Error_kind::internal, "simplify_loops: a collapse did not reduce the self-intersections (" +
                                               std::to_string(previous) + " -> " + std::to_string(now) + ")");
      previous = now;
      previous_frozen = now_frozen;
    }
    smooth();
    // compact
    {
      std::vector<int> map = compact_points(s_);
      for (std::size_t v = 0; v < node_map_.size(); ++v) node_map_[v] = map[v];
      std::vector<int> kind(s_.points.size(), 0);
      for (std::size_t v = 0; v < map.size(); ++v)
        if (map[v] >= 0 && v < kind_.size()) kind[map[v]] = kind_[v];
      kind_.swap(kind);
    }
    rep.collapsed = collapsed_;
    rep.pillowed_quads = pillowed_quads_;
    rep.pillows = pillows_;
    stc = compute_surface_stc(s_, false);
    rep.self_intersection_quads_after = int(stc.self_intersection_quads.size());
    rep.loops_after = int(stc.loops.size());
    // the result must stay a closed, oriented, manifold sphere with an even count
    {
      Quad_adjacency adj = build_quad_adjacency(s_);
      const long long chi = (long long)s_.points.size() - adj.number_of_edges + (long long)s_.quads.size();
      if (!adj.is_closed_manifold() || !adj.is_consistently_oriented() || chi != chi_)
        return Error(Error_kind::internal, "simplify_loops: the modified surface is not a closed oriented sphere");
      for (const auto& q : s_.quads)
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j)
            if (q[i] == q[j]) return Error(Error_kind::internal, "simplify_loops: a quad with a repeated node");
      // on a sphere two simple closed loops cross an even number of times, so
      // no self-intersection implies an even quad count
      if (s_.quads.size() % 2 != 0 && chi_ == 2LL * components_)
        return Error(Error_kind::internal, "simplify_loops: odd quad count without self-intersections");
    }
    finish(rep);
    return rep;
  }

  const std::vector<int>& kinds() const { return kind_; }

 private:
  static Surface_stc compute_surface_stc(const Quad_surface& s, bool cells) {
    return internal::compute_surface_stc(s, build_quad_adjacency(s), cells);
  }
  long long count_used_vertices() const {
    std::vector<char> used(s_.points.size(), 0);
    long long n = 0;
    for (const auto& q : s_.quads)
      for (int v : q)
        if (!used[v]) { used[v] = 1; ++n; }
    return n;
  }
  bool is_feature(int a, int b) const { return features_.count(edge_key(a, b)) != 0; }
  /// both edges of quad R at its corner k are feature-curve edges (a quad
  /// with two consecutive edges along one curve, e.g. a circular rim)
  bool on_feature_curve_corner(const std::array<int, 4>& R, int k) const {
    return is_feature(R[(k + 3) % 4], R[k]) && is_feature(R[k], R[(k + 1) % 4]);
  }
  void set_kind_from_features(int v) {
    int k = 0;
    for (const auto& qc : inc_[v]) if (is_feature(v, s_.quads[qc.first][(qc.second + 1) % 4])) ++k;
    kind_[v] = k == 0 ? surface_node : (k == 2 ? curve_node : corner_node);
  }

  void compute_features() {
    const Quad_adjacency adj = build_quad_adjacency(s_);
    const double lim = std::cos(opt_.feature_angle_deg * 3.14159265358979323846 / 180.0);
    features_.clear();
    for (int q = 0; q < int(s_.quads.size()); ++q)
      for (int e = 0; e < 4; ++e) {
        const int nq = adj.neighbor[q][e];
        if (nq < q) continue;
        Point_3d n1 = quad_normal(s_.points, s_.quads[q]), n2 = quad_normal(s_.points, s_.quads[nq]);
        const double l = norm(n1) * norm(n2);
        if (l == 0) continue;
        if (dot(n1, n2) / l < lim) features_.insert(edge_key(s_.quads[q][e], s_.quads[q][(e + 1) % 4]));
      }
    kind_.assign(s_.points.size(), surface_node);
    inc_ = vertex_incidences(s_);
    for (int v = 0; v < int(s_.points.size()); ++v) set_kind_from_features(v);
  }

  int valence(int v) const { return int(inc_[v].size()); }

  // valence cost of collapsing diagonal d of q directly
  double valence_cost(int q, int d) const {
    const auto& Q = s_.quads[q];
    const int vA = valence(Q[d]), vB = valence(Q[(d + 1) % 4]), vC = valence(Q[(d + 2) % 4]),
              vD = valence(Q[(d + 3) % 4]);
    return std::abs(vA + vC - 2 - 4) + std::abs(vB - 1 - 4) + std::abs(vD - 1 - 4);
  }

  struct Candidate {
    int quad = -1, diagonal = 0;
    bool pillow_first = false;
    double score = std::numeric_limits<double>::infinity();
  };

  bool step(const Surface_stc& stc) {
    inc_ = vertex_incidences(s_);
    std::vector<double> best_cost(s_.quads.size(), 0);
    for (int r : stc.self_intersection_quads) best_cost[r] = std::min(valence_cost(r, 0), valence_cost(r, 1));
    std::vector<Candidate> candidates;
    for (int q : stc.self_intersection_quads) {
      const int L = stc.quad_loops[q][0];
      const Surface_loop& loop = stc.loops[L];
      const int len = int(loop.quads.size());
      const int i = stc.quad_positions[q][0], j = stc.quad_positions[q][1];
      const int x0 = (loop.entry_edges[i] + 2) % 4, f_in = loop.entry_edges[j];
      for (int d = 0; d < 2; ++d) {
        const auto& Q = s_.quads[q];
        const int B = Q[(d + 1) % 4], D = Q[(d + 3) % 4];
        const bool pillow_first = needs_pillow_first(q, d);
        int pillows = 0;
        double cost = 0;
        if (pillow_first) {
          pillows = 3;  // the face, then the two nodes opposite the doublets
          cost = 1.0;
        } else {
          cost = valence_cost(q, d);
          pillows = (valence(B) == 3 ? 2 : 0) + (valence(D) == 3 ? 2 : 0);
        }
        // does the loop split? pair the segment ends at the merged edges
        const int paired = d == 0 ? (x0 ^ 1) : (x0 % 2 == 1 ? (x0 + 1) % 4 : (x0 + 3) % 4);
        double bonus = 0;
        if (paired == f_in) {
          const int span = ((j - i) % len + len) % len;
          for (int r : stc.self_intersection_quads) {
            if (r == q || stc.quad_loops[r][0] != L) continue;
            const int a = ((stc.quad_positions[r][0] - i) % len + len) % len;
            const int b = ((stc.quad_positions[r][1] - i) % len + len) % len;
            if ((a < span) != (b < span)) bonus += 1.0 + best_cost[r];
          }
        }
        const double score = opt_.pillow_penalty * pillows + cost - opt_.split_weight * bonus;
        Candidate c;
        c.quad = q; c.diagonal = d; c.pillow_first = pillow_first; c.score = score;
        candidates.push_back(c);
      }
    }
    // the lowest score first (the first of equals)
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    if (frozen_points_.empty()) {
      if (candidates.empty()) return false;
      perform(candidates.front());
      return true;
    }
    // with a frozen region: the best candidate that leaves it as it is
    const int before = int(stc.self_intersection_quads.size());
    const int frozen_before = frozen_self_intersections(stc);
    for (const Candidate& c : candidates) {
      const bool disc_quad = is_frozen_quad(s_.quads[c.quad]);
      if (disc_quad && free_steps_only_) continue;
      // a disc quad only with its twin on the other copy (mirrored)
      if (!disc_quad && !free_collapse_allowed(c)) continue;
      const State saved = save();
      bool ok = disc_quad ? perform_frozen(c) : perform_free(c);
      if (ok && disc_quad) {
        // fewer self-intersections, or as many with fewer on the discs (a
        // crossing moved off the discs, where the other collapses reach it)
        const Surface_stc now = compute_surface_stc(s_, false);
        const int after = int(now.self_intersection_quads.size());
        ok = after < before || (after == before && frozen_self_intersections(now) < frozen_before);
      }
      if (ok) return true;
      restore(saved);
    }
    if (mirrored_pillows_ && !free_steps_only_) {
      // No collapse lowers the count: a collapse on a frozen quad (on both
      // copies), followed by the collapses away from the frozen region that
      // it allows (those can split the loops it merged on the other copy);
      // the one leaving the fewest self-intersections on the frozen quads
      // (then the fewest in all) is taken when that is fewer than now. The
      // run's iteration cap bounds these steps.
      std::vector<Candidate> frozen;
      for (const Candidate& c : candidates)
        if (is_frozen_quad(s_.quads[c.quad])) frozen.push_back(c);
      if (take_best_lookahead(frozen, frozen_before, [this](const Candidate& c) { return perform_frozen(c); }))
        return true;
      if (reconnect(stc, frozen_before)) return true;
    }
    return false;
  }

  // the collapse of c (its diagonal) needs a pillow first: both ends on
  // feature curves, or the collapse itself would not be valid
  bool needs_pillow_first(int q, int d) const {
    const auto& Q = s_.quads[std::size_t(q)];
    return (kind_[Q[d]] != surface_node && kind_[Q[(d + 2) % 4]] != surface_node) ||
           !collapse_is_valid(s_, inc_, q, d);
  }
  // a collapse of a quad outside the frozen region may merge a node into a
  // frozen one (which stays in place), never two frozen ones, never a
  // frozen into another
  bool free_collapse_allowed(const Candidate& c) const {
    const auto& Q = s_.quads[std::size_t(c.quad)];
    const int A = Q[c.diagonal], C = Q[(c.diagonal + 2) % 4];
    return !((is_frozen(A) && is_frozen(C)) || (c.pillow_first && (is_frozen(A) || is_frozen(C))));
  }
  // perform(c) on a quad outside the frozen region; false (the caller
  // restores its state) when it moved the frozen region or left a quad
  // around A, B, D that rim_corners_open() refuses
  bool perform_free(const Candidate& c) {
    const auto Q = s_.quads[std::size_t(c.quad)];
    perform(c);
    return frozen_intact() &&
           (!opt_.frozen_rim_corners ||
            (rim_corners_open(Q[c.diagonal]) && rim_corners_open(Q[(c.diagonal + 1) % 4]) &&
             rim_corners_open(Q[(c.diagonal + 3) % 4])));
  }
  // perform_mirrored_with_pillow(c) on a frozen quad; false (the caller
  // restores its state) when it failed, moved the frozen region or (mirrored
  // pillows) left a corner rim_corners_open_since() refuses
  bool perform_frozen(const Candidate& c) {
    const std::size_t touched = modified_.size();
    return perform_mirrored_with_pillow(c) && frozen_intact() &&
           (!mirrored_pillows_ || rim_corners_open_since(touched));
  }
  // Each of `tries` made by `apply` (false: not possible) and followed by
  // up to lookahead_steps collapses away from the frozen region; the one
  // leaving the fewest self-intersections on the frozen quads (then the
  // fewest in all), when that is fewer than `frozen_before`, is made again
  // with its free steps. False (nothing changed) when none is.
  template <class Apply>
  bool take_best_lookahead(const std::vector<Candidate>& tries, int frozen_before, Apply apply) {
    int best = -1, best_frozen = frozen_before, best_total = 0;
    for (std::size_t i = 0; i < tries.size(); ++i) {
      const State saved = save();
      if (apply(tries[i])) {
        const Surface_stc now = free_steps(opt_.lookahead_steps);
        const int f = frozen_self_intersections(now), t = int(now.self_intersection_quads.size());
        if (f < best_frozen || (f == best_frozen && best >= 0 && t < best_total)) {
          best = int(i);
          best_frozen = f;
          best_total = t;
        }
      }
      restore(saved);
    }
    if (best < 0 || !apply(tries[std::size_t(best)])) return false;
    free_steps(opt_.lookahead_steps);
    return true;
  }

  // No collapse on a frozen quad helps: a crossing on a frozen quad of a
  // loop with itself stays unless the loop is cut elsewhere. A collapse of
  // a free quad where that loop crosses another one merges the two, and the
  // collapses that follow (the free steps) may split the merged loop
  // elsewhere, leaving the two passes of the frozen quad on different
  // loops. Each such first collapse is tried; the one leaving the fewest
  // self-intersections on the frozen quads (then the fewest in all) is
  // taken when that is fewer than now.
  bool reconnect(const Surface_stc& stc, int frozen_before) {
    std::vector<char> loop_at_frozen(stc.loops.size(), 0);
    for (int q : stc.self_intersection_quads)
      if (is_frozen_quad(s_.quads[std::size_t(q)])) loop_at_frozen[std::size_t(stc.quad_loops[q][0])] = 1;
    std::vector<Candidate> tries;
    for (int q = 0; q < int(s_.quads.size()); ++q) {
      const int l0 = stc.quad_loops[q][0], l1 = stc.quad_loops[q][1];
      if (l0 == l1 || !(loop_at_frozen[std::size_t(l0)] || loop_at_frozen[std::size_t(l1)])) continue;
      if (is_frozen_quad(s_.quads[std::size_t(q)])) continue;
      for (int d = 0; d < 2; ++d) {
        Candidate c;
        c.quad = q;
        c.diagonal = d;
        c.pillow_first = needs_pillow_first(q, d);
        if (free_collapse_allowed(c)) tries.push_back(c);
      }
    }
    return take_best_lookahead(tries, frozen_before, [this](const Candidate& c) { return perform_free(c); });
  }

  // up to `n` steps away from the frozen region; the surface's loops after them
  Surface_stc free_steps(int n) {
    free_steps_only_ = true;
    Surface_stc stc = compute_surface_stc(s_, false);
    for (int k = 0; k < n && !stc.self_intersection_quads.empty(); ++k) {
      if (!step(stc)) break;
      stc = compute_surface_stc(s_, false);
    }
    free_steps_only_ = false;
    return stc;
  }

  // ---- the frozen region (handles.h: the two copies of a cut disc)
  // after a collapse that kept node A: no quad of the surface around A
  // (outside the frozen region) has its four nodes frozen or a corner at
  // a frozen node of 175 degrees or more (a hex on it cannot be valid:
  // the frozen nodes never move again)
  bool rim_corners_open(int A) const {
    if (A < 0 || std::size_t(A) >= inc_.size()) return true;
    for (const auto& qc : inc_[std::size_t(A)]) {
      const auto& R = s_.quads[qc.first];
      if (is_frozen_quad(R)) continue;
      if (is_frozen(R[0]) && is_frozen(R[1]) && is_frozen(R[2]) && is_frozen(R[3])) return false;
      for (int k = 0; k < 4; ++k)
        if (corner_angle(s_, R, k) >= (is_frozen(R[k]) ? 175.0 : 190.0)) return false;
    }
    return true;
  }
  // after a mirrored collapse or pillow (the nodes `modified_` got from
  // index `since` on): no quad around those nodes has a corner of 175
  // degrees or more at a node that never moves again (on the rim of the
  // frozen region, or frozen without a twin): a quad with two edges along a
  // straight rim there would carry a flat hex on both regions
  bool rim_corners_open_since(std::size_t since) const {
    for (std::size_t i = since; i < modified_.size(); ++i) {
      const int v = modified_[i];
      if (v < 0 || std::size_t(v) >= inc_.size()) continue;
      for (const auto& qc : inc_[std::size_t(v)]) {
        const auto& R = s_.quads[qc.first];
        for (int k = 0; k < 4; ++k) {
          const std::size_t w = std::size_t(R[std::size_t(k)]);
          const bool fixed = (w < disc_node_.size() && disc_node_[w] == 2) ||
                             (is_frozen(int(w)) && (w >= twin_.size() || twin_[w] < 0));
          if (fixed && corner_angle(s_, R, k) >= 175.0) return false;
        }
      }
    }
    return true;
  }
  int frozen_self_intersections(const Surface_stc& stc) const {
    int n = 0;
    for (int q : stc.self_intersection_quads) n += is_frozen_quad(s_.quads[std::size_t(q)]) ? 1 : 0;
    return n;
  }
  bool is_frozen(int v) const { return v >= 0 && std::size_t(v) < frozen_.size() && frozen_[std::size_t(v)]; }
  bool is_frozen_quad(const std::array<int, 4>& q) const {
    return is_frozen(q[0]) && is_frozen(q[1]) && is_frozen(q[2]) && is_frozen(q[3]) &&
           std::find(frozen_quads_.begin(), frozen_quads_.end(), q) != frozen_quads_.end();
  }
  // every frozen quad still there, every frozen node still in place
  bool frozen_intact() const {
    if (frozen_points_.empty()) return true;
    for (const auto& vp : frozen_points_)
      if (!(s_.points[vp.first] == vp.second)) return false;
    std::vector<std::array<int, 4>> now = s_.quads, want = frozen_quads_;
    std::sort(now.begin(), now.end());
    std::sort(want.begin(), want.end());
    return std::includes(now.begin(), now.end(), want.begin(), want.end());
  }
  struct State {
    Quad_surface s;
    std::vector<int> kind, modified;
    std::unordered_set<std::uint64_t> features;
    int collapsed, pillowed_quads, pillows;
    std::vector<std::array<int, 4>> frozen_quads;
    std::vector<std::pair<std::size_t, Point_3d>> frozen_points;
    // what a mirrored pillow changes (allow_mirrored_pillows())
    std::vector<char> frozen, disc_node;
    std::vector<int> twin;
    std::vector<int> group;
    std::vector<std::vector<int>> group_nodes;
  };
  State save() const {
    return State{s_,           kind_,         modified_, features_, collapsed_, pillowed_quads_, pillows_,
                 frozen_quads_, frozen_points_, frozen_,   disc_node_, twin_,    group_,     group_nodes_};
  }
  void restore(const State& st) {
    group_ = st.group;
    group_nodes_ = st.group_nodes;
    frozen_quads_ = st.frozen_quads;
    frozen_points_ = st.frozen_points;
    frozen_ = st.frozen;
    disc_node_ = st.disc_node;
    twin_ = st.twin;
    s_ = st.s;
    kind_ = st.kind;
    modified_ = st.modified;
    features_ = st.features;
    collapsed_ = st.collapsed;
    pillowed_quads_ = st.pillowed_quads;
    pillows_ = st.pillows;
    inc_ = vertex_incidences(s_);
  }

  // pillow a quad set and carry the attributes to the new nodes
  void pillow(const std::vector<int>& set) {
    Pillow_result pr = pillow_topology(s_, set);
    kind_.resize(s_.points.size(), surface_node);
    for (std::size_t k = 0; k < pr.copied_from.size(); ++k) {
      const int nv = pr.first_new_point + int(k), v = pr.copied_from[k], w = pr.interior_neighbor[k];
      modified_.push_back(nv);
      if (kind_[v] != surface_node && w >= 0 && is_feature(v, w)) {
        // the fan contains a feature edge (v, w): the copy lies on that curve
        features_.erase(edge_key(v, w));
        features_.insert(edge_key(nv, w));
        features_.insert(edge_key(v, nv));
        kind_[nv] = curve_node;
        s_.points[nv] = add(s_.points[v], scale(sub(s_.points[w], s_.points[v]), 0.4));
      } else {
        kind_[nv] = surface_node;
        s_.points[nv] = projector_.on_surface(s_.points[nv]);
      }
    }
    pillowed_quads_ += pr.new_quads;
    ++pillows_;
    inc_ = vertex_incidences(s_);
  }

  // a valence-2 node X (a doublet): pillow around each node face-opposite
  // it, which raises X's valence to 4; returns whether X was one
  bool pillow_if_doublet(int X) {
    if (valence(X) != 2) return false;
    std::vector<int> opposite;
    for (const auto& qc : inc_[X]) opposite.push_back(s_.quads[qc.first][(qc.second + 2) % 4]);
    for (int Y : opposite) pillow_star(Y);  // twice when both quads have the same opposite node
    return true;
  }

  // the doublets of the input, as after a collapse; returns how many there were
  int remove_doublets() {
    int n = 0;
    for (int X = 0; X < int(inc_.size()); ++X)
      if (pillow_if_doublet(X)) ++n;
    return n;
  }

  void pillow_star(int v) {
    std::vector<int> set;
    for (const auto& qc : inc_[v]) set.push_back(qc.first);
    std::sort(set.begin(), set.end());
    set.erase(std::unique(set.begin(), set.end()), set.end());
    if (!set.empty()) pillow(set);
  }

  void perform(const Candidate& c) {
    int q = c.quad;
    if (c.pillow_first) pillow({q});  // q keeps its index, now with fresh inner nodes
    const auto Q = s_.quads[q];
    const int d = c.diagonal;
    int A = Q[d], C = Q[(d + 2) % 4];
    const int B = Q[(d + 1) % 4], D = Q[(d + 3) % 4];
    if (kind_[C] > kind_[A]) std::swap(A, C);
    if (is_frozen(C)) std::swap(A, C);  // a frozen node stays (and in place)
    Point_3d pos;
    if (kind_[A] != surface_node || is_frozen(A)) pos = s_.points[A];  // a feature node never leaves its place
    else pos = projector_.on_surface(scale(add(s_.points[A], s_.points[C]), 0.5));
    collapse_quad_topology(s_, q, A, C);
    s_.points[A] = pos;
    ++collapsed_;
    modified_.push_back(A);
    modified_.push_back(B);
    modified_.push_back(D);
    inc_ = vertex_incidences(s_);
    // doublets: pillow around the nodes face-opposite a valence-2 node
    for (int X : {B, D}) pillow_if_doublet(X);
    // nearly obtuse angles around the touched nodes that smoothing cannot
    // open: pillow the node opposite the large angle
    smooth_around({A, B, D}, 3);
    std::vector<int> opposite;
    for (int X : {A, B, D})
      for (const auto& qc : inc_[X]) {
        const auto& R = s_.quads[qc.first];
        for (int k = 0; k < 4; ++k)
          if (corner_angle(s_, R, k) > (on_feature_curve_corner(R, k) ? opt_.large_feature_angle_deg
                                                                       : opt_.large_angle_deg))
            opposite.push_back(R[(k + 2) % 4]);
      }
    std::sort(opposite.begin(), opposite.end());
    opposite.erase(std::unique(opposite.begin(), opposite.end()), opposite.end());
    for (int Y : opposite)
      if (!is_frozen(Y)) pillow_star(Y);  // a frozen node's quads stay
  }

  // A disc quad and its twin on the other copy collapsed alike (the copies
  // stay the same disc): a loop node is kept where it is, two inner nodes
  // meet at their midpoint. False when a collapse is not valid.
  bool perform_mirrored(const Candidate& c) {
    if (c.pillow_first) return false;
    const auto Q = s_.quads[c.quad];
    const int d = c.diagonal;
    // the twin quad and the copy there of each corner
    const std::pair<int, std::array<int, 4>> twin = twin_corners(c.quad);
    const int qm = twin.first;
    if (qm < 0) return false;
    int iA = d, iC = (d + 2) % 4, iB = (d + 1) % 4, iD = (d + 3) % 4;
    // a node that stays: on the rim of the frozen region, or one of three
    // regions or more (frozen without a twin: its copies elsewhere stay)
    const auto stays = [&](int v) {
      return disc_node_[std::size_t(v)] == 2 || std::size_t(v) >= twin_.size() || twin_[std::size_t(v)] < 0;
    };
    if (stays(Q[iA]) && stays(Q[iC])) return false;
    if (stays(Q[iC])) {
      // A, B, C, D stay in the quad's cyclic order
      std::swap(iA, iC);
      std::swap(iB, iD);
    }
    const int A = Q[iA], C = Q[iC], B = Q[iB], D = Q[iD];
    const int tA = twin.second[std::size_t(iA)], tC = twin.second[std::size_t(iC)],
              tB = twin.second[std::size_t(iB)], tD = twin.second[std::size_t(iD)];
    if (!collapse_is_valid(s_, inc_, c.quad, d)) return false;
    int dm = 0;
    while (s_.quads[std::size_t(qm)][std::size_t(dm)] != tA && s_.quads[std::size_t(qm)][std::size_t(dm)] != tC) ++dm;
    if (!collapse_is_valid(s_, inc_, qm, dm % 2)) return false;
    const bool keep_a = stays(A);
    const Point_3d pa = keep_a ? s_.points[A] : scale(add(s_.points[A], s_.points[C]), 0.5);
    const Point_3d pm = keep_a ? s_.points[tA] : scale(add(s_.points[tA], s_.points[tC]), 0.5);
    const std::array<int, 4> Qt = s_.quads[c.quad], Mt = s_.quads[std::size_t(qm)];
    // the first collapse moves the last quad into c.quad: find the twin again after it
    collapse_quad_topology(s_, c.quad, A, C);
    int qm2 = -1;
    for (std::size_t q = 0; q < s_.quads.size(); ++q)
      if (s_.quads[q] == Mt) qm2 = int(q);
    if (qm2 < 0) return false;
    collapse_quad_topology(s_, qm2, tA, tC);
    s_.points[A] = pa;
    s_.points[tA] = pm;
    collapsed_ += 2;
    if (mirrored_pillows_)
      for (int X : {A, B, D, tA, tB, tD}) modified_.push_back(X);
    // the frozen bookkeeping: the two quads go, C and tC are merged away
    std::vector<std::array<int, 4>> fq;
    for (auto q : frozen_quads_) {
      if (q == Qt || q == Mt) continue;
      for (int& v : q) v = v == C ? A : (v == tC ? tA : v);
      fq.push_back(q);
    }
    frozen_quads_.swap(fq);
    std::vector<std::pair<std::size_t, Point_3d>> fp;
    for (auto vp : frozen_points_) {
      if (int(vp.first) == C || int(vp.first) == tC) continue;
      if (int(vp.first) == A) vp.second = pa;
      if (int(vp.first) == tA) vp.second = pm;
      fp.push_back(vp);
    }
    frozen_points_.swap(fp);
    inc_ = vertex_incidences(s_);
    if (mirrored_pillows_) {
      // a doublet on a frozen region: the pillows around the nodes opposite
      // it, on both copies
      for (int X : {B, D}) {
        if (valence(X) != 2) continue;
        std::vector<int> opposite;
        for (const auto& qc : inc_[std::size_t(X)]) opposite.push_back(s_.quads[qc.first][(qc.second + 2) % 4]);
        for (int Y : opposite) {
          // the frozen quads around Y (all of them, unless Y is on the
          // rim of the frozen region)
          std::vector<int> star;
          for (const auto& qc : inc_[std::size_t(Y)])
            if (is_frozen_quad(s_.quads[qc.first])) star.push_back(qc.first);
          std::sort(star.begin(), star.end());
          star.erase(std::unique(star.begin(), star.end()), star.end());
          if (!pillow_mirrored(star)) return false;
        }
      }
    }
    for (int X : {B, D, tB, tD})
      if (valence(X) == 2) return false;  // a doublet on a disc: not mended here
    return true;
  }

  /// `perform_mirrored()`, with a candidate that needs a pillow first (when
  /// `allow_mirrored_pillows()`): the quad and its twin pillowed, then their
  /// inner copies collapsed
  bool perform_mirrored_with_pillow(const Candidate& c) {
    if (!c.pillow_first) return perform_mirrored(c);
    if (!mirrored_pillows_ || !pillow_mirrored({c.quad})) return false;
    Candidate inner = c;
    inner.pillow_first = false;
    return perform_mirrored(inner);
  }

  /// the twin of quad q (the reversed quad of its nodes' twins), or -1
  int twin_quad(int q) const { return twin_corners(q).first; }

  /// The twin of quad q (the reversed quad of its nodes' twins) and, for
  /// each corner of q, the twin's node at it; {-1, ...} when there is none.
  /// With `allow_mirrored_pillows()`, a frozen corner without a twin (a node
  /// of three regions or more of an assembly, whose copies are not paired)
  /// matches a frozen node without a twin at its place in the twin, when two
  /// corners or more have twins.
  std::pair<int, std::array<int, 4>> twin_corners(int q) const {
    const std::pair<int, std::array<int, 4>> none{-1, {{-1, -1, -1, -1}}};
    const auto& Q = s_.quads[std::size_t(q)];
    if (mirrored_pillows_ && !group_.empty()) {
      // the other frozen quad on the same complex points, in reversed order
      const auto group_of = [&](int v) { return std::size_t(v) < group_.size() ? group_[std::size_t(v)] : -1; };
      std::array<int, 4> g{};
      for (int k = 0; k < 4; ++k)
        if ((g[std::size_t(k)] = group_of(Q[std::size_t(k)])) < 0) return none;
      for (int u : group_nodes_[std::size_t(g[0])]) {
        if (u == Q[0] || std::size_t(u) >= inc_.size()) continue;
        for (const auto& qc : inc_[std::size_t(u)]) {
          const auto& R = s_.quads[qc.first];
          const int r = qc.second;  // R[r] == u: corner 0 of q
          std::array<int, 4> corners{};
          bool match = true;
          for (int k = 0; k < 4 && match; ++k) {
            corners[std::size_t(k)] = R[std::size_t((r - k + 4) % 4)];
            match = group_of(corners[std::size_t(k)]) == g[std::size_t(k)];
          }
          if (match && is_frozen_quad(R)) return {int(qc.first), corners};
        }
      }
      return none;
    }
    const auto twin_of = [&](int v) { return std::size_t(v) < twin_.size() ? twin_[std::size_t(v)] : -1; };
    std::array<int, 4> t{};
    int known = 0, first = -1;
    for (int k = 0; k < 4; ++k) {
      const int v = Q[std::size_t(k)];
      t[std::size_t(k)] = twin_of(v);
      if (t[std::size_t(k)] >= 0) {
        ++known;
        if (first < 0) first = k;
      } else if (!(mirrored_pillows_ && is_frozen(v))) {
        return none;
      }
    }
    if (known < (mirrored_pillows_ ? 2 : 4)) return none;
    // corner k of q meets corner (r - k) mod 4 of the twin (the reversed order)
    for (const auto& qc : inc_[std::size_t(t[std::size_t(first)])]) {
      const auto& R = s_.quads[qc.first];
      for (int r = 0; r < 4; ++r) {
        bool match = true;
        std::array<int, 4> corners{};
        for (int k = 0; k < 4 && match; ++k) {
          const int w = R[std::size_t((r - k + 4) % 4)];
          corners[std::size_t(k)] = w;
          match = t[std::size_t(k)] >= 0 ? w == t[std::size_t(k)] : (is_frozen(w) && twin_of(w) < 0 && w != Q[std::size_t(k)]);
        }
        if (match) return {int(qc.first), corners};
      }
    }
    return none;
  }

  /// The same pillow on a set of frozen quads and on their twins (when
  /// `allow_mirrored_pillows()`): the new nodes of the two copies are
  /// paired as twins, frozen, and placed alike; the ring quads are frozen.
  /// False (the caller restores its state) when a quad of the set has no
  /// twin or the copies do not match. On the rim of the frozen region (an
  /// edge of a frozen and a free quad) the ring quads are frozen quads: the
  /// rim stays where it was on both copies.
  bool pillow_mirrored(const std::vector<int>& set) {
    if (!mirrored_pillows_ || set.empty()) return false;
    std::vector<int> twins_q;
    std::vector<std::array<int, 4>> at;  // position in the twin of each corner
    for (int q : set) {
      const auto Q = s_.quads[std::size_t(q)];
      if (!is_frozen_quad(Q)) return false;
      const std::pair<int, std::array<int, 4>> twin = twin_corners(q);
      const int m = twin.first;
      if (m < 0 || std::find(set.begin(), set.end(), m) != set.end() ||
          std::find(twins_q.begin(), twins_q.end(), m) != twins_q.end())
        return false;
      twins_q.push_back(m);
      std::array<int, 4> a{};
      const auto& M = s_.quads[std::size_t(m)];
      for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 4; ++j)
          if (M[std::size_t(j)] == twin.second[std::size_t(k)]) a[std::size_t(k)] = j;
      at.push_back(a);
    }
    std::vector<std::array<int, 4>> before;
    for (int q : set) before.push_back(s_.quads[std::size_t(q)]);
    for (int m : twins_q) before.push_back(s_.quads[std::size_t(m)]);
    const std::size_t p0 = s_.points.size(), n0 = s_.quads.size();
    std::vector<int> all = set;
    all.insert(all.end(), twins_q.begin(), twins_q.end());
    pillow(all);
    const std::size_t P = s_.points.size();
    twin_.resize(P, -1);
    frozen_.resize(P, 0);
    disc_node_.resize(P, 0);
    for (std::size_t i = 0; i < set.size(); ++i) {
      const auto& Qn = s_.quads[std::size_t(set[i])];
      const auto& Mn = s_.quads[std::size_t(twins_q[i])];
      for (int k = 0; k < 4; ++k) {
        const int a = Qn[std::size_t(k)], b = Mn[std::size_t(at[i][std::size_t(k)])];
        const bool na = std::size_t(a) >= p0, nb = std::size_t(b) >= p0;
        if (na != nb) return false;
        if (!na) continue;
        if (twin_[std::size_t(a)] >= 0 && twin_[std::size_t(a)] != b) return false;
        twin_[std::size_t(a)] = b;
        twin_[std::size_t(b)] = a;
        if (!group_.empty()) {
          group_.resize(P, -1);
          group_[std::size_t(a)] = group_[std::size_t(b)] = int(group_nodes_.size());
          group_nodes_.push_back({a, b});
        }
        frozen_[std::size_t(a)] = frozen_[std::size_t(b)] = 1;
        disc_node_[std::size_t(a)] = disc_node_[std::size_t(b)] = 1;
        s_.points[std::size_t(b)] = s_.points[std::size_t(a)];
        kind_[std::size_t(b)] = kind_[std::size_t(a)];
      }
    }
    for (std::size_t v = p0; v < P; ++v)
      if (twin_[v] < 0) return false;
    // the frozen quads: the set's new versions and the ring quads
    std::vector<std::array<int, 4>> fq;
    for (const auto& q : frozen_quads_)
      if (std::find(before.begin(), before.end(), q) == before.end()) fq.push_back(q);
    for (int q : all) fq.push_back(s_.quads[std::size_t(q)]);
    for (std::size_t q = n0; q < s_.quads.size(); ++q) fq.push_back(s_.quads[q]);
    frozen_quads_.swap(fq);
    for (std::size_t q = n0; q < s_.quads.size(); ++q)
      if (twin_quad(int(q)) < 0) return false;
    for (std::size_t v = p0; v < P; ++v) frozen_points_.push_back({v, s_.points[v]});
    return true;
  }

  // constrained smart Laplacian on the modified nodes and their ring
  void smooth() {
    if (opt_.smoothing_iterations <= 0 || modified_.empty()) return;
    inc_ = vertex_incidences(s_);
    smooth_around(modified_, opt_.smoothing_iterations);
    open_angles_around(modified_, opt_.smoothing_iterations);
    if (mirrored_pillows_) smooth_mirrored(opt_.smoothing_iterations);
  }

  // The frozen nodes around the modified ones that have a twin and are
  // inside their frozen region (not on its rim, not on a feature curve):
  // the same Laplacian moves on both copies (with allow_mirrored_pillows(),
  // the nodes of an interface that mirrored collapses and pillows changed,
  // which would otherwise keep the corners those leave, reflex ones too). A
  // move is kept when it lowers the smallest min(angle, 180 - angle) around
  // neither copy.
  void smooth_mirrored(int iterations) {
    std::vector<char> in(s_.points.size(), 0);
    std::vector<int> nodes;
    auto take = [&](int w) {
      if (in[std::size_t(w)]) return;
      in[std::size_t(w)] = 1;
      if (!is_frozen(w) || std::size_t(w) >= twin_.size() || twin_[std::size_t(w)] < 0) return;
      const int t = twin_[std::size_t(w)];
      if (disc_node_[std::size_t(w)] != 1 || kind_[std::size_t(w)] != surface_node || in[std::size_t(t)]) return;
      in[std::size_t(t)] = 1;
      nodes.push_back(w);
    };
    for (int v : modified_)
      if (v < int(in.size()) && !inc_[std::size_t(v)].empty())
        for (const auto& qc : inc_[std::size_t(v)])
          for (int w : s_.quads[qc.first]) take(w);
    if (nodes.empty()) return;
    std::vector<std::size_t> slot(s_.points.size(), std::size_t(-1));
    for (std::size_t i = 0; i < frozen_points_.size(); ++i) slot[frozen_points_[i].first] = i;
    for (int it = 0; it < iterations; ++it)
      for (int v : nodes) {
        const int t = twin_[std::size_t(v)];
        Point_3d target{{0, 0, 0}};
        int n = 0;
        for (const auto& qc : inc_[std::size_t(v)]) {
          target = add(target, s_.points[s_.quads[qc.first][(qc.second + 1) % 4]]);
          ++n;
        }
        if (n == 0) continue;
        target = projector_.on_surface(scale(target, 1.0 / n));
        const Point_3d old = s_.points[std::size_t(v)];
        const double before_v = star_quality(v), before_t = star_quality(t);
        s_.points[std::size_t(v)] = s_.points[std::size_t(t)] = target;
        if (star_quality(v) < before_v || star_quality(t) < before_t) {
          s_.points[std::size_t(v)] = s_.points[std::size_t(t)] = old;
          continue;
        }
        for (int x : {v, t})
          if (slot[std::size_t(x)] != std::size_t(-1)) frozen_points_[slot[std::size_t(x)]].second = target;
      }
  }

  // `seeds` and the nodes of their quads, each once, in that order, without
  // the corners (never moving) and, with `surface_only`, without the
  // feature-curve nodes
  std::vector<int> ring_nodes(const std::vector<int>& seeds, bool surface_only) const {
    std::vector<char> in(s_.points.size(), 0);
    std::vector<int> nodes;
    auto take = [&](int w) {
      if (in[w]) return;
      in[w] = 1;
      if (is_frozen(w)) return;
      if (surface_only ? kind_[w] == surface_node : kind_[w] != corner_node) nodes.push_back(w);
    };
    for (int v : seeds)
      if (v < int(in.size()) && !inc_[v].empty()) {
        take(v);
        for (const auto& qc : inc_[v])
          for (int w : s_.quads[qc.first]) take(w);
      }
    return nodes;
  }

  // the smallest min(angle, 180 - angle) of the corners of the quads around v
  double star_quality(int v) const {
    double qmin = 180;
    for (const auto& qc : inc_[v]) {
      const auto& R = s_.quads[qc.first];
      for (int k = 0; k < 4; ++k) {
        const double a = corner_angle(s_, R, k);
        qmin = std::min(qmin, std::min(a, 180.0 - a));
      }
    }
    return qmin;
  }

  // The Laplacian leaves some corners near 0 or 180 degrees (the scaled
  // Jacobian of the hex on a quad is at most the sine of its corner angles;
  // l_bracket kept one of 168 degrees at a corner of its L). A compass
  // search on the surface nodes (not on feature curves) of `seeds` and
  // their 1-ring: a move, projected back on the input surface, is kept when
  // it raises the smallest min(angle, 180 - angle) around the node and
  // tilts none of its quads by more than 5 degrees (it stays on its face
  // beside a feature curve).
  void open_angles_around(const std::vector<int>& seeds, int passes) {
    const std::vector<int> nodes = ring_nodes(seeds, true);
    const double cos_tilt = std::cos(5.0 * 3.14159265358979323846 / 180.0);
    std::vector<Point_3d> normals;
    for (int pass = 0; pass < passes; ++pass) {
      bool any = false;
      for (int v : nodes) {
        double best = star_quality(v);
        if (inc_[v].empty() || best >= opt_.open_angles_below_deg) continue;
        double h = 0;
        normals.clear();
        for (const auto& qc : inc_[v]) {
          h += norm(sub(s_.points[s_.quads[qc.first][(qc.second + 1) % 4]], s_.points[v]));
          const Point_3d n = quad_normal(s_.points, s_.quads[qc.first]);
          const double l = norm(n);
          normals.push_back(l > 0 ? scale(n, 1.0 / l) : n);
        }
        if (!(h > 0)) continue;
        h /= double(inc_[v].size());
        const Point_3d start = s_.points[v];
        Point_3d best_p = start;
        for (double step : {0.2 * h, 0.1 * h, 0.05 * h, 0.02 * h})
          for (int a = 0; a < 3; ++a)
            for (double sgn : {1.0, -1.0}) {
              Point_3d c = best_p;
              c[a] += sgn * step;
              s_.points[v] = projector_.on_surface(c);
              bool flat = true;
              for (std::size_t i = 0; i < inc_[v].size() && flat; ++i) {
                const Point_3d n = quad_normal(s_.points, s_.quads[inc_[v][i].first]);
                const double l = norm(n);
                flat = l > 0 && dot(n, normals[i]) >= cos_tilt * l;
              }
              const double q = flat ? star_quality(v) : -1.0;
              if (q > best + 1e-9) {
                best = q;
                best_p = s_.points[v];
              }
              s_.points[v] = best_p;
            }
        if (!(best_p == start)) any = true;
        s_.points[v] = best_p;
      }
      if (!any) break;
    }
  }

  // smooths `seeds` and their 1-ring (corners never move, curve nodes slide
  // on their curve); a move is kept only when it does not lower the smallest
  // min(angle, 180 - angle) of the quads around the node
  void smooth_around(const std::vector<int>& seeds, int iterations) {
    const std::vector<int> nodes = ring_nodes(seeds, false);
    for (int it = 0; it < iterations; ++it)
      for (int v : nodes) {
        Point_3d target{{0, 0, 0}};
        int n = 0;
        for (const auto& qc : inc_[v]) {
          const int w = s_.quads[qc.first][(qc.second + 1) % 4];
          if (kind_[v] == curve_node && !is_feature(v, w)) continue;
          target = add(target, s_.points[w]);
          ++n;
        }
        if (n == 0 || (kind_[v] == curve_node && n != 2)) continue;
        target = scale(target, 1.0 / n);
        target = kind_[v] == curve_node ? projector_.on_curves(target) : projector_.on_surface(target);
        const Point_3d old = s_.points[v];
        const double before = star_quality(v);
        s_.points[v] = target;
        if (star_quality(v) < before) s_.points[v] = old;
      }
  }

  Quad_surface& s_;
  Simplify_options opt_;
  std::unordered_set<std::uint64_t> features_;
  std::vector<int> kind_;
  std::vector<std::vector<std::pair<int, int>>> inc_;
  std::vector<int> modified_;
  std::vector<char> frozen_;
  std::vector<int> twin_;
  std::vector<int> group_;                     // set_node_groups(): the complex point of each node
  std::vector<std::vector<int>> group_nodes_;  // the nodes of each group
  std::vector<char> disc_node_;  // 1: a disc node inside its loop, 2: a loop node
  std::vector<std::array<int, 4>> frozen_quads_;
  std::vector<std::pair<std::size_t, Point_3d>> frozen_points_;
  std::vector<int> node_map_;
  bool allow_handles_ = false;
  int components_ = 1;
  bool mirrored_pillows_ = false;
  bool free_steps_only_ = false;  // step() takes no collapse on a frozen quad (free_steps())
  long long chi_ = 2;
  Surface_projector projector_;
  int collapsed_ = 0, pillowed_quads_ = 0, pillows_ = 0;
};

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Collapses quad `quad` into two edges by merging its nodes `diagonal` and
/// `diagonal+2` (0: nodes 0 and 2, 1: nodes 1 and 3) at `position` (default:
/// their midpoint). The quad is removed (the last quad takes its index) and
/// the removed node's point is erased (indices above it shift down by one).
/// Fails, leaving the surface unchanged, when the collapse would make the
/// surface non-manifold or degenerate: the two nodes share another quad or
/// another neighbour, or one of the two other nodes would be left with fewer
/// than two edges.
inline Status collapse_quad(Quad_surface& s, int quad, int diagonal, const Point_3d* position = nullptr) {
  if (quad < 0 || quad >= int(s.quads.size()))
    return Error(Error_kind::index_out_of_range, "collapse_quad: no quad " + std::to_string(quad));
  if (diagonal != 0 && diagonal != 1)
    return Error(Error_kind::index_out_of_range, "collapse_quad: diagonal must be 0 or 1");
  const auto inc = internal::vertex_incidences(s);
  if (!internal::collapse_is_valid(s, inc, quad, diagonal))
    return Error(Error_kind::cannot_mesh, "collapse_quad: collapsing quad " + std::to_string(quad) +
                                              " would make the surface non-manifold or degenerate");
  const int A = s.quads[quad][diagonal], C = s.quads[quad][diagonal + 2];
  const Point_3d p = position ? *position : internal::scale(internal::add(s.points[A], s.points[C]), 0.5);
  internal::collapse_quad_topology(s, quad, A, C);
  s.points[A] = p;
  s.points.erase(s.points.begin() + C);
  for (auto& q : s.quads)
    for (int& v : q)
      if (v > C) --v;
  return Status();
}

/// \ingroup PkgWhiskerWeavingRef
/// Inserts a pillow (a ring of quads) around the quads `quad_set`: every node
/// on the set's boundary gets an inner copy (one per fan of set quads around
/// it) placed towards the fan, the set's quads use the copies, and one new
/// quad joins each boundary edge of the set to its copy. The new quads are
/// appended, the new points too. Nodes inside the set are kept. Needs a
/// closed, consistently oriented manifold surface. Returns the number of quads
/// added (the number of boundary edges of the set, always even).
inline Result<int> pillow_quads(Quad_surface& s, const std::vector<int>& quad_set) {
  const internal::Quad_adjacency adj = internal::build_quad_adjacency(s);
  if (!adj.is_closed_manifold())
    return Error(Error_kind::open_boundary, "pillow_quads: the surface is not a closed manifold");
  if (!adj.is_consistently_oriented())
    return Error(Error_kind::inconsistent_orientation, "pillow_quads: the quads are not consistently oriented");
  for (int q : quad_set)
    if (q < 0 || q >= int(s.quads.size()))
      return Error(Error_kind::index_out_of_range, "pillow_quads: no quad " + std::to_string(q));
  return internal::pillow_topology(s, quad_set).new_quads;
}

/// \ingroup PkgWhiskerWeavingRef
/// Removes every self-intersection of the loops of a closed genus-0 quad
/// surface (seed §3), in place. Greedy: at each step the self-intersection
/// quad and diagonal of lowest cost are collapsed, where the cost favours
/// collapses needing no pillow, resulting node valences close to 4, and
/// collapses splitting a loop in two (the self-intersections between the two
/// parts, and the collapses they would have needed, are avoided). A collapse
/// never moves a corner, keeps curve nodes on their curve (the merged node
/// takes the feature node's place) and, when both nodes are on features or the
/// collapse would not be valid, pillows the quad first and collapses its inner
/// copy. Valence-2 nodes left by a collapse get a pillow around each
/// face-opposite node; corner angles above `large_angle_deg` (between two
/// feature-curve edges: `large_feature_angle_deg`) a pillow around
/// the opposite node. Moved and new nodes are projected onto the input
/// surface (curve nodes onto its feature curves), then smoothed with a
/// constrained Laplacian that never lowers the local angle quality.
///
/// The surface stays closed, manifold, oriented and of genus 0, and ends with
/// an even quad count: each collapse changes the parity, and on a sphere
/// loops without self-intersections always cross an even number of times.
/// Always terminates: at most `max_iterations` collapses, each of which must
/// lower the number of self-intersection quads; returns
/// `Error_kind::cannot_mesh` if they do not all go. Nodes of the input in
/// only two quads (`doublet_nodes()`) first get the same pillows as the
/// valence-2 nodes left by a collapse (`Simplify_report::doublets`). A
/// surface whose loops are already simple, with an even quad count and no
/// doublet, is returned unchanged (`modified == false`).
inline Result<Simplify_report> simplify_loops(Quad_surface& surface, const Simplify_options& options = {}) {
  internal::Loop_simplifier simplifier(surface, options);
  return simplifier.run();
}

namespace internal {
/// `simplify_loops()` leaving the quads `frozen_quads` and the nodes
/// `frozen_nodes[v] != 0` untouched (handles.h: the two copies of a cut
/// disc must stay identical); `node_map[v]` receives the final index of
/// input node v (-1: removed). A self-intersection on a frozen quad is
/// collapsed together with its twin (`twins`: node pairs of the two copies;
/// the quad's twin is the reversed quad of the twins), so that the copies
/// stay alike; `frozen_quads` receives what is left of them (input
/// numbering). Fails (`cannot_mesh`) when a self-intersection cannot be
/// removed that way.
inline Result<Simplify_report> simplify_loops_frozen(Quad_surface& surface, const Simplify_options& options,
                                                     const std::vector<char>& frozen_nodes,
                                                     std::vector<std::array<int, 4>>& frozen_quads,
                                                     const std::vector<std::pair<int, int>>& twins,
                                                     std::vector<int>& node_map) {
  Loop_simplifier simplifier(surface, options);
  simplifier.freeze(frozen_nodes, frozen_quads, twins);
  Result<Simplify_report> r = simplifier.run();
  node_map = simplifier.node_map();
  frozen_quads = simplifier.frozen_quads();
  return r;
}
}  // namespace internal

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
