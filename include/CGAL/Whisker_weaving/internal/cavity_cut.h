// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_CUT_H
#define CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_CUT_H

// A solid with one cavity, cut into two balls (paper section 7: "cut the
// geometry until only balls remain"). A cut surface joining the outer shell
// and the cavity's wall must be an annulus (a disc has one boundary loop,
// on one shell); a plane through the cavity gives one:
//  1. on each shell, the loop of edges between the quads whose centres lie
//     above the plane and the others (one simple loop on each, or the plane
//     is refused);
//  2. a quad annulus between the two loops, of lengths k <= m (k + m even):
//     a first row of k cells, (m - k) / 2 of them 3-to-1 transition
//     templates (4 quads: 3 edges on the outer side, 1 on the inner), then
//     rows of m quads up to the long loop, one row per edge length;
//  3. the two balls: the quads above the plane and the annulus, the quads
//     below and the annulus reversed. Each is meshed (loop simplification,
//     the weave, paper section 5) with the annulus frozen (left as it is),
//     so the two meshes meet on the same quads; their nodes are identified
//     and the whole solid is finished (padding, smoothing, untangling) with
//     the annulus's inner nodes free.
// An earlier try joined the cavity to the outer shell by a tube (a column of
// hexes) and wove the solid without it, one ball: its sheets must be discs
// bounded by one loop each, so every sheet that would cross the shell as an
// annulus around the cavity must fold around it, and the weave's meshes of
// a structured box with a cavity kept inverted hexes. The halves of a cut
// shell are bowls, whose natural sheets are discs (the layers along the
// walls, and sheets across the wall through the rim).

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/handles.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// The closed components of `s` (quads sharing a node are in the same
/// component), numbered in the order of their first quad: component of each quad.
inline std::vector<int> quad_components(const Quad_surface& s, std::size_t& count) {
  std::vector<int> up(s.points.size());
  std::iota(up.begin(), up.end(), 0);
  auto find = [&](int x) {
    while (up[std::size_t(x)] != x) x = up[std::size_t(x)] = up[std::size_t(up[std::size_t(x)])];
    return x;
  };
  for (const auto& q : s.quads)
    for (int i = 1; i < 4; ++i) {
      const int a = find(q[0]), b = find(q[std::size_t(i)]);
      if (a != b) up[std::size_t((std::max)(a, b))] = (std::min)(a, b);
    }
  std::vector<int> id(s.points.size(), -1), out;
  count = 0;
  for (const auto& q : s.quads) {
    const int r = find(q[0]);
    if (id[std::size_t(r)] < 0) id[std::size_t(r)] = int(count++);
    out.push_back(id[std::size_t(r)]);
  }
  return out;
}

/// Six times the signed volume each component of `s` encloses (positive
/// when its quads face away from the volume), quads split along q0-q2.
inline std::vector<double> component_volumes6(const Quad_surface& s, const std::vector<int>& comp, std::size_t count) {
  std::vector<double> v(count, 0.0);
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    const auto& q = s.quads[k];
    const Point_3d &a = s.points[std::size_t(q[0])], &b = s.points[std::size_t(q[1])], &c = s.points[std::size_t(q[2])],
                   &d = s.points[std::size_t(q[3])];
    v[std::size_t(comp[k])] += dot(a, cross(b, c)) + dot(a, cross(c, d));
  }
  return v;
}

/// The loop of edges of component `id` between its quads above the plane
/// (`above`) and the others, in the order of the above quads' edges (each
/// edge a -> b of the loop is an edge of an above quad). Empty unless the
/// edges form one simple loop.
inline std::vector<int> region_boundary_loop(const Quad_surface& s, const std::vector<int>& comp, int id,
                                             const std::vector<char>& above) {
  std::map<std::pair<int, int>, char> side;  // directed edge -> above?
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    if (comp[k] != id) continue;
    for (int i = 0; i < 4; ++i) side[{s.quads[k][std::size_t(i)], s.quads[k][std::size_t((i + 1) % 4)]}] = above[k];
  }
  std::map<int, int> next;
  for (const auto& e : side) {
    if (!e.second) continue;
    const auto r = side.find({e.first.second, e.first.first});
    if (r == side.end() || r->second) continue;
    if (next.count(e.first.first)) return {};  // two loop edges leave one node: not simple
    next[e.first.first] = e.first.second;
  }
  if (next.size() < 4) return {};
  std::vector<int> loop;
  int v = next.begin()->first;
  do {
    loop.push_back(v);
    const auto it = next.find(v);
    if (it == next.end() || loop.size() > next.size()) return {};
    v = it->second;
  } while (v != loop.front());
  if (loop.size() != next.size()) return {};  // several loops
  return loop;
}

/// A cut of a solid with one cavity into two balls along a quad annulus.
struct Cavity_cut {
  std::vector<Point_3d> points;  // the solid's surface nodes, then the annulus's inner nodes
  std::size_t surface_nodes = 0;
  std::vector<std::array<int, 4>> annulus;  // oriented as the above ball's boundary
  std::vector<char> above;                  // per quad of the solid's surface
  std::size_t outer_loop = 0, cavity_loop = 0, rows = 0, transitions = 0;
  std::array<std::vector<int>, 2> loop_nodes;  // the loops on the outer shell and on the cavity's wall
};

/// The annulus between `P` (the short loop, k nodes) and `Q` (m nodes),
/// both in the same turning sense around the plane's normal `n` at `c`:
/// rows[0] = P, a row of k cells (those `is_template`, (m - k) / 2 of them,
/// 3-to-1 templates) to a ring of m nodes, regular rows to Q; `layers` rows
/// in all. New nodes
/// are appended to `points`, quads to `quads` (orientation: each contains
/// the edges of P in P's direction). False when Q cannot be aligned.
inline bool annulus_between(const std::vector<int>& P, const std::vector<int>& Q, const Point_3d& c, const Point_3d& n,
                            std::size_t layers, const std::vector<char>& is_template, std::vector<Point_3d>& points,
                            std::vector<std::array<int, 4>>& quads, std::size_t& transitions) {
  const std::size_t k = P.size(), m = Q.size(), d = (m - k) / 2;
  if (m < k || (m - k) % 2 != 0 || d > k || layers < 1 || is_template.size() != k) return false;
  if (std::size_t(std::count(is_template.begin(), is_template.end(), char(1))) != d) return false;
  // angles around n
  Point_3d e1 = cross(n, std::abs(n[0]) < 0.9 ? Point_3d{{1, 0, 0}} : Point_3d{{0, 1, 0}});
  e1 = scale(e1, 1 / norm(e1));
  const Point_3d e2 = cross(n, e1);
  auto angle = [&](const Point_3d& p) {
    const Point_3d r = sub(p, c);
    return std::atan2(dot(r, e2), dot(r, e1));
  };
  auto wrap = [](double a) {
    while (a > 3.14159265358979323846) a -= 2 * 3.14159265358979323846;
    while (a < -3.14159265358979323846) a += 2 * 3.14159265358979323846;
    return a;
  };
  // the first row's outer ring: a base point on P per node, templates spread evenly
  std::vector<Point_3d> base;
  for (std::size_t i = 0; i < k; ++i) {
    const Point_3d &a = points[std::size_t(P[i])], &b = points[std::size_t(P[(i + 1) % k])];
    base.push_back(a);
    if (is_template[i]) {
      base.push_back(add(a, scale(sub(b, a), 1.0 / 3)));
      base.push_back(add(a, scale(sub(b, a), 2.0 / 3)));
    }
  }
  transitions = d;
  // Q rotated to the ring: the least total angle difference
  std::size_t off = 0;
  double best = HUGE_VAL;
  for (std::size_t o = 0; o < m; ++o) {
    double e = 0;
    for (std::size_t a = 0; a < m; ++a) e += std::abs(wrap(angle(base[a]) - angle(points[std::size_t(Q[(a + o) % m])])));
    if (e < best) {
      best = e;
      off = o;
    }
  }
  if (best > double(m) * 0.5) return false;  // not turning alike
  // the rings: 1..layers-1 new, `layers` is Q
  std::vector<std::vector<int>> ring(layers + 1);
  for (std::size_t j = 1; j <= layers; ++j) {
    for (std::size_t a = 0; a < m; ++a) {
      const int q = Q[(a + off) % m];
      if (j == layers) {
        ring[j].push_back(q);
      } else {
        ring[j].push_back(int(points.size()));
        points.push_back(add(base[a], scale(sub(points[std::size_t(q)], base[a]), double(j) / double(layers))));
      }
    }
  }
  // the first row
  std::size_t a = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const int p0 = P[i], p1 = P[(i + 1) % k];
    const std::size_t a1 = (a + (is_template[i] ? 3 : 1)) % m;
    const int r0 = ring[1][a], r1 = ring[1][a1];
    if (!is_template[i]) {
      quads.push_back({{p0, p1, r1, r0}});
    } else {
      const int t1 = ring[1][a + 1], t2 = ring[1][a + 2];
      const int m1 = int(points.size()), m2 = m1 + 1;
      points.push_back(add(base[a + 1], scale(sub(points[std::size_t(t1)], base[a + 1]), 0.45)));
      points.push_back(add(base[a + 2], scale(sub(points[std::size_t(t2)], base[a + 2]), 0.45)));
      quads.push_back({{p0, p1, m2, m1}});
      quads.push_back({{p0, m1, t1, r0}});
      quads.push_back({{m1, m2, t2, t1}});
      quads.push_back({{m2, p1, r1, t2}});
    }
    a = a1;
  }
  for (std::size_t j = 1; j < layers; ++j)
    for (std::size_t b = 0; b < m; ++b)
      quads.push_back({{ring[j][b], ring[j][(b + 1) % m], ring[j + 1][(b + 1) % m], ring[j + 1][b]}});
  return true;
}

/// The cut of the solid `s` (outer shell `outer`, cavity `cavity`: its
/// components) by the plane with normal `n` through the cavity's centre
/// (its nodes' mean) moved by `shift` times the cavity's half extent along n:
/// false (with `why`) when the plane does not split both shells along one
/// simple loop each, or the loops' lengths cannot be joined.
inline bool cut_cavity(const Quad_surface& s, const std::vector<int>& comp, int outer, int cavity, const Point_3d& n,
                       double shift, Cavity_cut& cut, std::string& why) {
  cut = Cavity_cut();
  Point_3d c{{0, 0, 0}};
  std::size_t cn = 0;
  std::vector<char> seen(s.points.size(), 0);
  for (std::size_t k = 0; k < s.quads.size(); ++k)
    if (comp[k] == cavity)
      for (int v : s.quads[k])
        if (!seen[std::size_t(v)]) {
          seen[std::size_t(v)] = 1;
          c = add(c, s.points[std::size_t(v)]);
          ++cn;
        }
  c = scale(c, 1.0 / double(cn));
  // the plane: through the centre moved by `shift` half extents of the cavity along n
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t v = 0; v < s.points.size(); ++v)
    if (seen[v]) {
      lo = (std::min)(lo, dot(sub(s.points[v], c), n));
      hi = (std::max)(hi, dot(sub(s.points[v], c), n));
    }
  c = add(c, scale(n, shift * (hi - lo) / 2));
  cut.above.assign(s.quads.size(), 0);
  double h = 0;
  std::size_t he = 0;
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    Point_3d m{{0, 0, 0}};
    for (int i = 0; i < 4; ++i) {
      m = add(m, s.points[std::size_t(s.quads[k][std::size_t(i)])]);
      h += norm(sub(s.points[std::size_t(s.quads[k][std::size_t((i + 1) % 4)])], s.points[std::size_t(s.quads[k][std::size_t(i)])]));
      ++he;
    }
    cut.above[k] = dot(sub(scale(m, 0.25), c), n) > 0;
  }
  h /= double(he);
  const std::vector<int> L = region_boundary_loop(s, comp, outer, cut.above);
  const std::vector<int> S = region_boundary_loop(s, comp, cavity, cut.above);
  if (L.empty() || S.empty()) {
    why = "the plane does not cut the outer shell and the cavity along one simple loop each";
    return false;
  }
  if ((L.size() + S.size()) % 2 != 0) {
    why = "the loops of the plane have an odd total length (" + std::to_string(L.size()) + " + " +
          std::to_string(S.size()) + ")";
    return false;
  }
  cut.points = s.points;
  cut.surface_nodes = s.points.size();
  cut.outer_loop = L.size();
  cut.cavity_loop = S.size();
  cut.loop_nodes = {{L, S}};
  // both in the turning sense of the outer loop (the cavity's loop, as its
  // above quads' edges, turns the other way)
  std::vector<int> Sr(S.rbegin(), S.rend());
  // the mean distance between the loops decides the rows
  double dist = 0;
  for (int v : Sr) {
    double best = HUGE_VAL;
    for (int w : L) best = (std::min)(best, norm(sub(s.points[std::size_t(v)], s.points[std::size_t(w)])));
    dist += best;
  }
  dist /= double(Sr.size());
  cut.rows = std::size_t((std::max)(1L, std::lround(dist / h)));
  const bool cavity_short = Sr.size() <= L.size();
  const std::vector<int>& P = cavity_short ? Sr : L;
  const std::vector<int>& Q = cavity_short ? L : Sr;
  // a template turns a loop back around the loop through its middle: of
  // the placements of the templates (spread evenly, turned by 0..15 cells,
  // then up to 240 drawn at random, reproducibly), the first leaving no
  // self-intersection on the annulus (frozen: loop simplification cannot
  // remove them there), else the one leaving the fewest, then in all
  const std::size_t k = P.size(), d = (Q.size() - (std::min)(Q.size(), k)) / 2;
  std::mt19937 draw(12345u);  // its outputs are fixed by the standard
  std::array<std::size_t, 2> best_score{{~std::size_t(0), ~std::size_t(0)}};
  Cavity_cut best;
  for (std::size_t attempt = 0; attempt < 256; ++attempt) {
    std::vector<char> pattern(k, 0);
    if (attempt < 16) {
      for (std::size_t i = 0; i < k; ++i) {
        const std::size_t ir = (i + attempt) % k;
        pattern[i] = ((ir + 1) * d) / k > (ir * d) / k;
      }
    } else {
      for (std::size_t placed = 0; placed < d;) {
        const std::size_t i = std::size_t(draw() % k);
        if (!pattern[i]) {
          pattern[i] = 1;
          ++placed;
        }
      }
    }
    Cavity_cut t = cut;
    if (!annulus_between(P, Q, c, n, t.rows, pattern, t.points, t.annulus, t.transitions)) {
      why = "no annulus joins the plane's loops (" + std::to_string(L.size()) + " and " + std::to_string(S.size()) +
            " edges)";
      return false;
    }
    // the above half's boundary holds each loop edge once each way
    bool same = false;  // the annulus holds L[0] -> L[1], as the above quads do: reverse it
    for (const auto& q : t.annulus)
      for (int i = 0; i < 4; ++i) same = same || (q[std::size_t(i)] == L[0] && q[std::size_t((i + 1) % 4)] == L[1]);
    if (same)
      for (auto& q : t.annulus) std::swap(q[1], q[3]);
    std::array<std::size_t, 2> score{{0, 0}};
    for (int u = 0; u < 2; ++u) {
      Quad_surface h;
      h.points = t.points;
      for (std::size_t k = 0; k < s.quads.size(); ++k)
        if (bool(t.above[k]) == (u == 0)) h.quads.push_back(s.quads[k]);
      const std::size_t first = h.quads.size();
      for (auto q : t.annulus) {
        if (u == 1) std::swap(q[1], q[3]);
        h.quads.push_back(q);
      }
      const Surface_stc stc = compute_surface_stc(h);
      for (int q : stc.self_intersection_quads) score[0] += std::size_t(q) >= first ? 1 : 0;
      score[1] += stc.self_intersection_quads.size();
    }
    if (score < best_score) {
      best_score = score;
      best = std::move(t);
    }
    if (best_score[0] == 0 || d == 0) break;
  }
  cut = std::move(best);
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t k = 0; k < s.quads.size(); ++k)
    if (cut.above[k])
      for (int i = 0; i < 4; ++i) ++directed[{s.quads[k][std::size_t(i)], s.quads[k][std::size_t((i + 1) % 4)]}];
  for (const auto& q : cut.annulus)
    for (int i = 0; i < 4; ++i) ++directed[{q[std::size_t(i)], q[std::size_t((i + 1) % 4)]}];
  for (const auto& e : directed)
    if (e.second != 1 || directed.count({e.first.second, e.first.first}) == 0) {
      why = "internal: the annulus does not close the half above the plane";
      return false;
    }
  // the annulus's inner nodes smoothed (Laplacian, its loops fixed)
  std::vector<std::vector<int>> nb(cut.points.size());
  for (const auto& q : cut.annulus)
    for (int i = 0; i < 4; ++i) {
      nb[std::size_t(q[std::size_t(i)])].push_back(q[std::size_t((i + 1) % 4)]);
      nb[std::size_t(q[std::size_t((i + 1) % 4)])].push_back(q[std::size_t(i)]);
    }
  for (int it = 0; it < 50; ++it)
    for (std::size_t v = cut.surface_nodes; v < cut.points.size(); ++v) {
      Point_3d m{{0, 0, 0}};
      for (int w : nb[v]) m = add(m, cut.points[std::size_t(w)]);
      cut.points[v] = scale(m, 1.0 / double(nb[v].size()));
    }
  return true;
}

/// One ball of the cut meshed with the annulus frozen: its surface (as
/// simplified), the node map from the ball as made, the mesh and its
/// surface node map.
struct Meshed_ball {
  Quad_surface ball;
  std::vector<int> local;     // per node of the cut: its node in the ball as made (-1: not in it)
  std::vector<int> ball_map;  // ball as made -> simplified ball
  std::vector<int> mesh_of;   // simplified ball -> mesh node
  std::vector<std::array<int, 4>> annulus;  // the frozen quads (simplified ball's numbering)
  Hex_mesh mesh;
  Degeneracy_report degeneracies;
  Simplify_report simplify;
  Weave_report weave;
};

template <class WeavingPolicy, class Visitor>
Result<Meshed_ball> mesh_half(const Quad_surface& s, const Cavity_cut& cut, bool upper, const WeavingPolicy& policy,
                              const Make_hex_mesh_options& options, Visitor& visitor, bool& cheap) {
  Meshed_ball b;
  b.local.assign(cut.points.size(), -1);
  auto id = [&](int v) {
    if (b.local[std::size_t(v)] < 0) {
      b.local[std::size_t(v)] = int(b.ball.points.size());
      b.ball.points.push_back(cut.points[std::size_t(v)]);
    }
    return b.local[std::size_t(v)];
  };
  for (std::size_t k = 0; k < s.quads.size(); ++k)
    if (bool(cut.above[k]) == upper) {
      std::array<int, 4> q;
      for (int i = 0; i < 4; ++i) q[std::size_t(i)] = id(s.quads[k][std::size_t(i)]);
      b.ball.quads.push_back(q);
    }
  std::vector<char> frozen;
  for (auto q : cut.annulus) {
    if (!upper) std::swap(q[1], q[3]);
    for (int& v : q) v = id(v);
    b.ball.quads.push_back(q);
    b.annulus.push_back(q);
  }
  frozen.assign(b.ball.points.size(), 0);
  for (const auto& q : b.annulus)
    for (int v : q) frozen[std::size_t(v)] = 1;
  b.ball_map.resize(b.ball.points.size());
  std::iota(b.ball_map.begin(), b.ball_map.end(), 0);
  const std::string half = upper ? "the half above the cut" : "the half below the cut";
  const Surface_stc stc = compute_surface_stc(b.ball);
  if (!stc.self_intersection_quads.empty() || b.ball.quads.size() % 2 != 0 || !doublet_nodes(b.ball).empty()) {
    if (options.fixed_surface)
      return Error(Error_kind::cannot_mesh, "cannot mesh the fixed surface: the loops of " + half +
                                                " self-intersect, its quad count is odd or it has a node in only two quads");
    Result<Simplify_report> r = simplify_loops_frozen(b.ball, options.simplify, frozen, b.annulus, {}, b.ball_map);
    if (!r) return Error(r.error().kind, half + ": " + r.error().message);
    b.simplify = r.value();
  }
  cheap = false;
  Weave_result w = weave(b.ball, policy, options.weave, visitor);
  b.weave = w.report;
  b.degeneracies = w.degeneracies;
  if (!w.report.complete) return Error(Error_kind::cannot_mesh, "the weave of " + half + " did not complete: " + w.report.message);
  b.mesh = std::move(w.mesh);
  b.mesh_of = w.surface_node_map;
  if (w.degeneracies.total() > 0) {
    if (options.finish.progress)
      options.finish.progress("resolving " + std::to_string(w.degeneracies.total()) + " degeneracies of " + half + "\n");
    Resolve_options ro;
    ro.surface_node_map = &b.mesh_of;
    ro.max_pillows = options.finish.max_pillows;
    ro.progress = options.finish.progress;
    Result<Resolve_report> res = resolve_degeneracies(b.mesh, b.ball, ro);
    if (!res) return Error(res.error().kind, "resolving the degeneracies of " + half + ": " + res.error().message);
    if (!res.value().valid)
      return Error(Error_kind::cannot_mesh, "the degeneracies of " + half + " were not all resolved" +
                                                (res.value().notes.empty() ? std::string() : ": " + res.value().notes.front()));
    b.mesh_of = res.value().surface_node_map;
  }
  return b;
}

/// One try on the unit-frame `surface` (outer shell and one cavity) with
/// the cutting plane's normal `n`: the two halves meshed, identified on
/// the annulus, finished. On success `surface` is the mesh's boundary.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_cut_cavity(Quad_surface& surface, const std::vector<int>& comp, int outer, int cavity,
                                             const Point_3d& n, double shift, const WeavingPolicy& policy,
                                             const Make_hex_mesh_options& options, Visitor& visitor, bool& cheap) {
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  cheap = true;
  Cavity_cut cut;
  std::string why;
  if (!cut_cavity(surface, comp, outer, cavity, n, shift, cut, why)) return Error(Error_kind::cannot_mesh, why);
  say("cut along an annulus: loops of " + std::to_string(cut.outer_loop) + " and " + std::to_string(cut.cavity_loop) +
      " edges, " + std::to_string(cut.annulus.size()) + " quads in " + std::to_string(cut.rows) + " rows\n");
  std::array<Result<Meshed_ball>, 2> half{{Error(), Error()}};
  for (int u = 0; u < 2; ++u) {
    half[std::size_t(u)] = mesh_half(surface, cut, u == 0, policy, options, visitor, cheap);
    if (!half[std::size_t(u)]) return half[std::size_t(u)].error();
  }
  Meshed_ball &A = half[0].value(), &B = half[1].value();
  // one mesh: B's nodes after A's, the annulus's copies identified
  Make_hex_mesh_result r;
  Hex_mesh& mesh = r.mesh;
  mesh = A.mesh;
  const int off = int(mesh.points.size());
  mesh.points.insert(mesh.points.end(), B.mesh.points.begin(), B.mesh.points.end());
  const bool flags = A.mesh.on_surface.size() == A.mesh.points.size() && B.mesh.on_surface.size() == B.mesh.points.size();
  if (flags)
    mesh.on_surface.insert(mesh.on_surface.end(), B.mesh.on_surface.begin(), B.mesh.on_surface.end());
  else
    mesh.on_surface.clear();
  for (auto h : B.mesh.hexes) {
    for (int& v : h) v += off;
    mesh.hexes.push_back(h);
  }
  std::vector<int> up(mesh.points.size());
  std::iota(up.begin(), up.end(), 0);
  std::function<int(int)> find = [&](int x) {
    while (up[std::size_t(x)] != x) x = up[std::size_t(x)] = up[std::size_t(up[std::size_t(x)])];
    return x;
  };
  auto node_in = [&](const Meshed_ball& b, int v) {
    const int l = b.local[std::size_t(v)];
    if (l < 0) return -1;
    const int s = b.ball_map[std::size_t(l)];
    return s < 0 ? -1 : b.mesh_of[std::size_t(s)];
  };
  std::vector<char> in_annulus(cut.points.size(), 0);
  for (const auto& q : cut.annulus)
    for (int v : q) in_annulus[std::size_t(v)] = 1;
  for (std::size_t v = 0; v < cut.points.size(); ++v) {
    if (!in_annulus[v]) continue;
    const int a = node_in(A, int(v)), b = node_in(B, int(v));
    if (a < 0 || b < 0) return Error(Error_kind::internal, "mesh_cut_cavity: a node of the annulus was removed");
    const int ra = find(a), rb = find(b + off);
    if (ra != rb) up[std::size_t((std::max)(ra, rb))] = (std::min)(ra, rb);
  }
  for (auto& h : mesh.hexes)
    for (int& v : h) v = find(v);
  for (std::size_t v = cut.surface_nodes; v < cut.points.size(); ++v)
    if (flags) mesh.on_surface[std::size_t(find(node_in(A, int(v))))] = 0;
  // the solid's surface: both halves' quads but the annulus
  Quad_surface solid;
  std::vector<int> solid_map, sid(mesh.points.size(), -1);
  for (int u = 0; u < 2; ++u) {
    const Meshed_ball& b = u == 0 ? A : B;
    std::vector<std::array<int, 4>> ann = b.annulus;
    for (auto& q : ann)
      for (int& v : q) v = b.ball_map[std::size_t(v)];
    std::sort(ann.begin(), ann.end());
    for (const auto& q : b.ball.quads) {
      if (std::binary_search(ann.begin(), ann.end(), q)) continue;
      std::array<int, 4> o;
      for (int i = 0; i < 4; ++i) {
        const int m = find(b.mesh_of[std::size_t(q[std::size_t(i)])] + (u == 0 ? 0 : off));
        if (sid[std::size_t(m)] < 0) {
          sid[std::size_t(m)] = int(solid.points.size());
          solid.points.push_back(b.ball.points[std::size_t(q[std::size_t(i)])]);
          solid_map.push_back(m);
        }
        o[std::size_t(i)] = sid[std::size_t(m)];
      }
      solid.quads.push_back(o);
    }
  }
  surface = solid;
  r.simplify = A.simplify.modified ? A.simplify : B.simplify;
  if (A.simplify.modified && B.simplify.modified) {
    r.simplify.collapsed += B.simplify.collapsed;
    r.simplify.pillows += B.simplify.pillows;
    r.simplify.pillowed_quads += B.simplify.pillowed_quads;
    r.simplify.doublets += B.simplify.doublets;
    r.simplify.seconds += B.simplify.seconds;
  }
  r.simplify.quads = surface.quads.size();
  r.weave = A.weave;
  {
    Cut_disc c;
    c.loop_edges = cut.outer_loop + cut.cavity_loop;
    c.disc_quads = cut.annulus.size();
    Quad_surface ann;
    ann.points = cut.points;
    ann.quads = cut.annulus;
    for (std::size_t i = 0; i < cut.loop_nodes.size(); ++i) {
      const std::vector<int>& L = cut.loop_nodes[i];
      for (std::size_t j = 0; j < L.size(); ++j)
        c.loop_length += norm(sub(cut.points[std::size_t(L[(j + 1) % L.size()])], cut.points[std::size_t(L[j])]));
    }
    c.disc_min_angle_deg = disc_min_angle(ann);
    r.cuts.push_back(c);
  }
  // the padding follows the degeneracies of the half that had more
  r.degeneracies = A.degeneracies.total() >= B.degeneracies.total() ? A.degeneracies : B.degeneracies;
  r.finish = finish_hex_mesh(mesh, surface, r.degeneracies, solid_map, options.finish);
  drop_unused_nodes(mesh);
  r.quality = compute_quality(mesh);
  r.validity = check_hex_mesh(mesh, &surface, false);
  return r;
}

/// `make_hex_mesh()` for a solid with one cavity: `surface` has two closed
/// genus-0 components, the outer shell facing away from the solid (a
/// positive enclosed volume) and the cavity's wall facing into the cavity
/// (negative), as `decompose_into_solids()` gives a solid's shells. The
/// solid is cut into two balls by a plane through the cavity's centre, see
/// above: normal along each coordinate axis of the unit frame in turn, then
/// the planes moved 0.3 of the cavity's half extent off the centre each way,
/// until a try gives a valid mesh (at most 3 tries that reach the weave; the
/// best mesh, fewest inverted hexes, is kept). `surface` comes
/// back as the mesh's boundary. Everything is computed in the surface's
/// unit frame, as in `make_hex_mesh()`.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_solid_with_cavity(Quad_surface& surface, const WeavingPolicy& policy,
                                                    const Make_hex_mesh_options& options, Visitor& visitor) {
  const std::vector<Point_3d> original = surface.points;
  const Coordinate_frame frame = unit_frame(surface);
  to_internal(surface, frame);
  auto fail = [&](const Error& e) {
    to_user(surface, nullptr, frame, original);
    return Error(e.kind, "mesh_solid_with_cavity: " + e.message);
  };
  std::size_t count = 0;
  const std::vector<int> comp = quad_components(surface, count);
  const std::vector<double> vol = component_volumes6(surface, comp, count);
  if (count != 2 || (vol[0] > 0) == (vol[1] > 0))
    return fail(Error(Error_kind::cannot_mesh, "the surface must have two components, an outer shell (positive "
                                               "enclosed volume) and a cavity (negative)"));
  const int outer = vol[0] > 0 ? 0 : 1, cavity = 1 - outer;
  std::unique_ptr<Make_hex_mesh_result> best;
  Quad_surface best_surface;
  Error last;
  // planes along each axis through the cavity's centre, then moved off it:
  // a try that fails before the weave (loops that cannot be simplified
  // away from the frozen annulus) is cheap; at most 3 full tries
  const Point_3d normals[3] = {{{0, 0, 1}}, {{1, 0, 0}}, {{0, 1, 0}}};
  const double shifts[3] = {0.0, 0.3, -0.3};
  int full = 0;
  for (int k = 0; k < 9 && full < 3; ++k) {
    const Point_3d& n = normals[k % 3];
    const double shift = shifts[k / 3];
    Quad_surface s = surface;
    bool cheap = true;
    Result<Make_hex_mesh_result> r = mesh_cut_cavity(s, comp, outer, cavity, n, shift, policy, options, visitor, cheap);
    if (!cheap) ++full;
    if (!r) {
      last = r.error();
      if (options.finish.progress) options.finish.progress("this cut gave no mesh (" + last.message + ")\n");
      continue;
    }
    const bool valid = r.value().validity.valid;
    if (valid || !best || r.value().quality.inverted < best->quality.inverted) {
      best.reset(new Make_hex_mesh_result(std::move(r.value())));
      best_surface = std::move(s);
    }
    if (valid) break;
    if (options.finish.progress) options.finish.progress("the mesh has inverted hexes: cutting along another plane\n");
  }
  if (!best) return fail(last);
  Make_hex_mesh_result r = std::move(*best);
  surface = std::move(best_surface);
  to_user(surface, &r.mesh, frame, original);
  return r;
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_CUT_H
