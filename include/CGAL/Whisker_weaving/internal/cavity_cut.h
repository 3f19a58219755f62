// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_CUT_H
#define CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_CUT_H

// A solid with cavities, cut into balls (paper section 7: "cut the
// geometry until only balls remain"). A cut surface joining the outer shell
// and a cavity's wall must be an annulus (a disc has one boundary loop, on
// one shell); a plane through the cavity gives one:
//  1. on each shell, the loop of edges between the quads whose centres lie
//     above the plane and the others (one simple loop on each, or the plane
//     is refused);
//  2. a quad annulus between the two loops, of lengths k <= m (k + m even):
//     a first row of k cells, (m - k) / 2 of them 3-to-1 transition
//     templates (4 quads: 3 edges on the outer side, 1 on the inner), placed
//     where they leave no self-intersection of the loops on the annulus,
//     then rows of m quads up to the long loop, one row per edge length;
//  3. with several cavities, parallel planes, one through each cavity and
//     meeting no other, cut the solid into slabs: piece r holds the quads
//     above r planes and the annuli of the planes on either side of it. Each
//     piece is a ball (a bowl, or a slab with dents) and is meshed (loop
//     simplification, the weave, paper section 5) with its annuli frozen
//     (left as they are), so neighbouring pieces meet on the same quads;
//     their nodes are identified and the whole solid is finished (padding,
//     smoothing, untangling) with the annuli's inner nodes free.
// An earlier try joined each cavity to the outer shell by a tube (a column
// of hexes) and wove the solid without it, one ball: its sheets must be
// discs bounded by one loop each, so every sheet that would cross the shell
// as an annulus around the cavity must fold around it, and the weave's
// meshes of a structured box with a cavity kept inverted hexes. The pieces
// of a cut shell are bowls, whose natural sheets are discs (the layers
// along the walls, and sheets across the wall through the rim).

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

/// The Euler characteristic V - E + F of the quads, when every directed
/// edge is in one quad and its reverse in one (closed and consistently
/// oriented); false when not. V counts the nodes the quads use.
inline bool closed_oriented_euler(const std::vector<std::array<int, 4>>& quads, long& euler) {
  std::map<std::pair<int, int>, int> directed;
  std::vector<int> nodes;
  for (const auto& q : quads)
    for (int i = 0; i < 4; ++i) {
      ++directed[{q[std::size_t(i)], q[std::size_t((i + 1) % 4)]}];
      nodes.push_back(q[std::size_t(i)]);
    }
  for (const auto& e : directed)
    if (e.second != 1 || directed.count({e.first.second, e.first.first}) == 0) return false;
  std::sort(nodes.begin(), nodes.end());
  const long V = long(std::unique(nodes.begin(), nodes.end()) - nodes.begin());
  euler = V - long(directed.size() / 2) + long(quads.size());
  return true;
}

/// A cut of a solid with one cavity into two balls along a quad annulus.
struct Cavity_cut {
  std::vector<Point_3d> points;  // the solid's surface nodes, then the annulus's inner nodes
  std::size_t surface_nodes = 0;
  std::vector<std::array<int, 4>> annulus;  // oriented as the above ball's boundary
  std::vector<char> above;                  // per quad of the solid's surface
  std::size_t outer_loop = 0, cavity_loop = 0, rows = 0, transitions = 0;
  std::array<std::vector<int>, 2> loop_nodes;  // the loops on the outer shell and on the cavity's wall
  Point_3d plane_point{{0, 0, 0}};             // the plane: through this point, normal n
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

/// The point of the cutting plane with normal `n` of cavity `cavity` (a
/// component of `s`): its nodes' mean, moved by `shift` times its half
/// extent along n.
inline Point_3d cavity_plane_point(const Quad_surface& s, const std::vector<int>& comp, int cavity, const Point_3d& n,
                                   double shift) {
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
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (std::size_t v = 0; v < s.points.size(); ++v)
    if (seen[v]) {
      lo = (std::min)(lo, dot(sub(s.points[v], c), n));
      hi = (std::max)(hi, dot(sub(s.points[v], c), n));
    }
  return add(c, scale(n, shift * (hi - lo) / 2));
}

/// The cut of the solid `s` (outer shell `outer`, cavity `cavity`: its
/// components) by the plane with normal `n` through the cavity's centre
/// (its nodes' mean) moved by `shift` times the cavity's half extent along n:
/// false (with `why`) when the plane does not split both shells along one
/// simple loop each, or the loops' lengths cannot be joined.
inline bool cut_cavity(const Quad_surface& s, const std::vector<int>& comp, int outer, int cavity, const Point_3d& n,
                       double shift, Cavity_cut& cut, std::string& why) {
  cut = Cavity_cut();
  const Point_3d c = cavity_plane_point(s, comp, cavity, n, shift);
  cut.plane_point = c;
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
  if (d > k) {  // a template per short-loop edge at most: 3 k long-loop edges (else no placement could be drawn)
    why = "the plane's loops are too different in length for an annulus (" + std::to_string(L.size()) + " and " +
          std::to_string(S.size()) + " edges)";
    return false;
  }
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
    if (!annulus_between(P, Q, c, n, t.rows, pattern, t.points, t.annulus, t.transitions)) continue;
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
  if (best.annulus.empty()) {
    why = "no annulus joins the plane's loops (" + std::to_string(L.size()) + " and " + std::to_string(S.size()) +
          " edges)";
    return false;
  }
  cut = std::move(best);
  std::vector<std::array<int, 4>> upper = cut.annulus;
  for (std::size_t k = 0; k < s.quads.size(); ++k)
    if (cut.above[k]) upper.push_back(s.quads[k]);
  long euler = 0;
  if (!closed_oriented_euler(upper, euler)) {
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

/// A solid with cavities cut by parallel planes, one through each cavity
/// (and no other), into pieces: piece r holds the quads above r planes,
/// the annulus of the plane below it (as its boundary there) and that of
/// the plane above it reversed. Annulus j lies between pieces j and j + 1.
struct Slab_cut {
  std::vector<Point_3d> points;  // the solid's surface nodes, then the annuli's inner nodes
  std::size_t surface_nodes = 0;
  std::vector<int> piece;        // per quad of the solid's surface
  std::vector<std::vector<std::array<int, 4>>> annuli;
  std::vector<Cut_disc> cuts;    // per annulus: both loops' edges and length, its quads, its smallest angle
  std::vector<std::size_t> rows;
};

/// The planes with normal `n` through the cavities (`shift`: see
/// `cut_cavity()`), sorted along n: false (with `why`) when a plane meets
/// another cavity or a piece is not a closed sphere.
inline bool cut_into_slabs(const Quad_surface& s, const std::vector<int>& comp, int outer, std::vector<int> cavities,
                           const Point_3d& n, double shift, Slab_cut& out, std::string& why) {
  out = Slab_cut();
  std::vector<Point_3d> at;
  for (int c : cavities) at.push_back(cavity_plane_point(s, comp, c, n, shift));
  // every other cavity on one side of each plane
  for (std::size_t j = 0; j < cavities.size(); ++j)
    for (std::size_t i = 0; i < cavities.size(); ++i) {
      if (i == j) continue;
      bool up = false, down = false;
      for (std::size_t k = 0; k < s.quads.size(); ++k)
        if (comp[k] == cavities[i])
          for (int v : s.quads[k]) {
            const double h = dot(sub(s.points[std::size_t(v)], at[j]), n);
            up = up || h >= 0;
            down = down || h <= 0;
          }
      if (up && down) {
        why = "the plane through cavity (component " + std::to_string(cavities[j] + 1) + ") also meets cavity (component " +
              std::to_string(cavities[i] + 1) + ")";
        return false;
      }
    }
  std::vector<Cavity_cut> planes;
  for (int c : cavities) {
    Cavity_cut cut;
    if (!cut_cavity(s, comp, outer, c, n, shift, cut, why)) return false;
    planes.push_back(std::move(cut));
  }
  // along n
  std::vector<std::size_t> order(planes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return dot(planes[a].plane_point, n) < dot(planes[b].plane_point, n);
  });
  const std::size_t N = s.points.size();
  out.points = s.points;
  out.surface_nodes = N;
  out.piece.assign(s.quads.size(), 0);
  for (std::size_t o : order) {
    const Cavity_cut& c = planes[o];
    const int off = int(out.points.size()) - int(N);
    out.points.insert(out.points.end(), c.points.begin() + std::ptrdiff_t(N), c.points.end());
    std::vector<std::array<int, 4>> ann = c.annulus;
    for (auto& q : ann)
      for (int& v : q)
        if (v >= int(N)) v += off;
    out.annuli.push_back(ann);
    for (std::size_t k = 0; k < s.quads.size(); ++k) out.piece[k] += c.above[k] ? 1 : 0;
    Cut_disc d;
    d.loop_edges = c.outer_loop + c.cavity_loop;
    d.disc_quads = c.annulus.size();
    Quad_surface a;
    a.points = c.points;
    a.quads = c.annulus;
    for (const std::vector<int>& L : c.loop_nodes)
      for (std::size_t j = 0; j < L.size(); ++j)
        d.loop_length += norm(sub(c.points[std::size_t(L[(j + 1) % L.size()])], c.points[std::size_t(L[j])]));
    d.disc_min_angle_deg = disc_min_angle(a);
    out.cuts.push_back(d);
    out.rows.push_back(c.rows);
  }
  // every piece a closed sphere
  for (std::size_t r = 0; r <= out.annuli.size(); ++r) {
    std::vector<std::array<int, 4>> quads;
    for (std::size_t k = 0; k < s.quads.size(); ++k)
      if (std::size_t(out.piece[k]) == r) quads.push_back(s.quads[k]);
    if (r > 0) quads.insert(quads.end(), out.annuli[r - 1].begin(), out.annuli[r - 1].end());
    if (r < out.annuli.size())
      for (auto q : out.annuli[r]) {
        std::swap(q[1], q[3]);
        quads.push_back(q);
      }
    long euler = 0;
    if (quads.empty() || !closed_oriented_euler(quads, euler) || euler != 2) {
      why = "the planes do not cut the solid into balls (piece " + std::to_string(r + 1) + ")";
      return false;
    }
  }
  return true;
}

/// One piece of the cut meshed with its annuli frozen: its surface (as
/// simplified), the node map from the piece as made, the mesh and its
/// surface node map.
struct Meshed_ball {
  Quad_surface ball;
  std::vector<int> local;     // per node of the cut: its node in the piece as made (-1: not in it)
  std::vector<int> ball_map;  // piece as made -> simplified piece
  std::vector<int> mesh_of;   // simplified piece -> mesh node
  std::vector<std::array<int, 4>> annulus;  // the frozen quads (the piece's numbering as made)
  Hex_mesh mesh;
  Degeneracy_report degeneracies;
  Simplify_report simplify;
  Weave_report weave;
  bool paired = false;  // meshed by the layer of paired elements (fixed surface, loops crossing themselves)
  std::string name;     // "piece r of the cut", for messages
};

/// Piece `r` of the cut made (its quads and its annuli), its loops
/// simplified with the annuli frozen, and checked for a flat corner: all
/// that comes before its weave, so that a plane whose pieces cannot all be
/// simplified fails before any piece is woven (a cheap try)
inline Result<Meshed_ball> prepare_piece(const Quad_surface& s, const Slab_cut& cut, std::size_t r,
                                         const Make_hex_mesh_options& options) {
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
    if (std::size_t(cut.piece[k]) == r) {
      std::array<int, 4> q;
      for (int i = 0; i < 4; ++i) q[std::size_t(i)] = id(s.quads[k][std::size_t(i)]);
      b.ball.quads.push_back(q);
    }
  auto add_annulus = [&](const std::vector<std::array<int, 4>>& ann, bool reversed) {
    for (auto q : ann) {
      if (reversed) std::swap(q[1], q[3]);
      for (int& v : q) v = id(v);
      b.ball.quads.push_back(q);
      b.annulus.push_back(q);
    }
  };
  if (r > 0) add_annulus(cut.annuli[r - 1], false);
  if (r < cut.annuli.size()) add_annulus(cut.annuli[r], true);
  std::vector<char> frozen(b.ball.points.size(), 0);
  for (const auto& q : b.annulus)
    for (int v : q) frozen[std::size_t(v)] = 1;
  b.ball_map.resize(b.ball.points.size());
  std::iota(b.ball_map.begin(), b.ball_map.end(), 0);
  const std::string piece = "piece " + std::to_string(r + 1) + " of the cut";
  b.name = piece;
  const Surface_stc stc = compute_surface_stc(b.ball);
  const bool paired = needs_paired_elements(b.ball, stc, options);
  b.paired = paired;
  if (!paired && (!stc.self_intersection_quads.empty() || b.ball.quads.size() % 2 != 0 || !doublet_nodes(b.ball).empty())) {
    if (options.fixed_surface)
      return Error(Error_kind::cannot_mesh, "cannot mesh the fixed surface: the loops of " + piece +
                                                " self-intersect, its quad count is odd or it has a node in only two quads");
    std::vector<std::array<int, 4>> frozen_quads = b.annulus;
    Result<Simplify_report> sr = simplify_loops_frozen(b.ball, options.simplify, frozen, frozen_quads, {}, b.ball_map);
    if (!sr) return Error(sr.error().kind, piece + ": " + sr.error().message);
    b.simplify = sr.value();
  }
  // a flat or reflex corner left by the simplification (most often beside
  // the frozen annulus): cheap, the next plane is tried
  std::vector<std::array<int, 4>> annulus_now = b.annulus;
  for (auto& q : annulus_now)
    for (int& v : q) v = b.ball_map[std::size_t(v)];
  const std::string flat = flat_surface_corner(b.ball, annulus_now);
  if (!flat.empty())
    return Error(Error_kind::cannot_mesh, "the loop simplification of " + piece + " left a flat corner: " + flat);
  return b;
}

/// The weave of a piece made by `prepare_piece()` and paper section 5 on it
template <class WeavingPolicy, class Visitor>
Status weave_piece(Meshed_ball& b, const WeavingPolicy& policy, const Make_hex_mesh_options& options,
                   Visitor& visitor) {
  Paired_elements_report paired_report;
  Result<Woven_ball> woven = b.paired
                                 ? paired_weave_and_resolve(b.ball, b.name, policy, options, visitor, paired_report)
                                 : weave_and_resolve(b.ball, b.name, policy, options, visitor);
  if (!woven) return woven.error();
  b.weave = woven.value().weave;
  b.degeneracies = woven.value().degeneracies;
  b.mesh = std::move(woven.value().mesh);
  b.mesh_of = std::move(woven.value().mesh_of);
  return Status();
}

/// One try on the unit-frame `surface` (an outer shell and its cavities)
/// with the cutting planes' normal `n`: the pieces meshed, identified on the
/// annuli, finished. On success `surface` is the mesh's boundary.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_slabs(Quad_surface& surface, const std::vector<int>& comp, int outer,
                                        const std::vector<int>& cavities, const Point_3d& n, double shift,
                                        const WeavingPolicy& policy, const Make_hex_mesh_options& options,
                                        Visitor& visitor, bool& cheap) {
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  cheap = true;
  Slab_cut cut;
  std::string why;
  if (!cut_into_slabs(surface, comp, outer, cavities, n, shift, cut, why)) return Error(Error_kind::cannot_mesh, why);
  for (std::size_t j = 0; j < cut.annuli.size(); ++j)
    say("cut along an annulus: loops of " + std::to_string(cut.cuts[j].loop_edges) + " edges in all, " +
        std::to_string(cut.annuli[j].size()) + " quads in " + std::to_string(cut.rows[j]) + " rows\n");
  // every piece made and simplified first: a plane one of whose pieces
  // cannot be simplified fails before any weave (cheap)
  std::vector<Meshed_ball> pieces;
  for (std::size_t r = 0; r <= cut.annuli.size(); ++r) {
    Result<Meshed_ball> m = prepare_piece(surface, cut, r, options);
    if (!m) return m.error();
    pieces.push_back(std::move(m.value()));
  }
  cheap = false;
  for (Meshed_ball& b : pieces) {
    const Status st = weave_piece(b, policy, options, visitor);
    if (!st.ok()) return st;
  }
  // one mesh: the pieces' nodes in turn, each annulus's two copies identified
  Make_hex_mesh_result r;
  Hex_mesh& mesh = r.mesh;
  std::vector<int> first;
  bool flags = true;
  for (const Meshed_ball& b : pieces) flags = flags && b.mesh.on_surface.size() == b.mesh.points.size();
  for (const Meshed_ball& b : pieces) {
    const int off = int(mesh.points.size());
    first.push_back(off);
    mesh.points.insert(mesh.points.end(), b.mesh.points.begin(), b.mesh.points.end());
    if (flags) mesh.on_surface.insert(mesh.on_surface.end(), b.mesh.on_surface.begin(), b.mesh.on_surface.end());
    for (auto h : b.mesh.hexes) {
      for (int& v : h) v += off;
      mesh.hexes.push_back(h);
    }
    if (b.mesh.origin.size() == b.mesh.hexes.size())
      mesh.origin.insert(mesh.origin.end(), b.mesh.origin.begin(), b.mesh.origin.end());
    else
      mesh.origin.resize(mesh.hexes.size(), static_cast<std::uint8_t>(Hex_origin::weave));
  }
  std::vector<int> up(mesh.points.size());
  std::iota(up.begin(), up.end(), 0);
  std::function<int(int)> find = [&](int x) {
    while (up[std::size_t(x)] != x) x = up[std::size_t(x)] = up[std::size_t(up[std::size_t(x)])];
    return x;
  };
  // the node of cut node v in piece p's mesh (-1: not there)
  auto node_in = [&](std::size_t p, int v) {
    const Meshed_ball& b = pieces[p];
    const int l = b.local[std::size_t(v)];
    if (l < 0) return -1;
    const int sn = b.ball_map[std::size_t(l)];
    return sn < 0 ? -1 : b.mesh_of[std::size_t(sn)] + first[p];
  };
  for (std::size_t j = 0; j < cut.annuli.size(); ++j) {
    std::vector<char> in(cut.points.size(), 0);
    for (const auto& q : cut.annuli[j])
      for (int v : q) in[std::size_t(v)] = 1;
    for (std::size_t v = 0; v < in.size(); ++v) {
      if (!in[v]) continue;
      const int a = node_in(j, int(v)), b = node_in(j + 1, int(v));
      if (a < 0 || b < 0) return Error(Error_kind::internal, "mesh_slabs: a node of an annulus was removed");
      const int ra = find(a), rb = find(b);
      if (ra != rb) up[std::size_t((std::max)(ra, rb))] = (std::min)(ra, rb);
    }
  }
  for (auto& h : mesh.hexes)
    for (int& v : h) v = find(v);
  if (!flags) mesh.on_surface.clear();
  for (std::size_t j = 0; j < cut.annuli.size() && flags; ++j)
    for (const auto& q : cut.annuli[j])
      for (int v : q)
        if (std::size_t(v) >= cut.surface_nodes) mesh.on_surface[std::size_t(find(node_in(j, v)))] = 0;
  // the solid's surface: the pieces' quads but the annuli
  Quad_surface solid;
  std::vector<int> solid_map, sid(mesh.points.size(), -1);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const Meshed_ball& b = pieces[p];
    std::vector<std::array<int, 4>> ann = b.annulus;
    for (auto& q : ann)
      for (int& v : q) v = b.ball_map[std::size_t(v)];
    std::sort(ann.begin(), ann.end());
    for (const auto& q : b.ball.quads) {
      if (std::binary_search(ann.begin(), ann.end(), q)) continue;
      std::array<int, 4> o;
      for (int i = 0; i < 4; ++i) {
        const int m = find(b.mesh_of[std::size_t(q[std::size_t(i)])] + first[p]);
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
  for (const Meshed_ball& b : pieces) {
    if (!b.simplify.modified) continue;
    if (!r.simplify.modified) {
      r.simplify = b.simplify;
      continue;
    }
    r.simplify.collapsed += b.simplify.collapsed;
    r.simplify.pillows += b.simplify.pillows;
    r.simplify.pillowed_quads += b.simplify.pillowed_quads;
    r.simplify.doublets += b.simplify.doublets;
    r.simplify.seconds += b.simplify.seconds;
  }
  r.simplify.quads = surface.quads.size();
  r.weave = pieces.front().weave;
  r.cuts = cut.cuts;
  // the padding follows the degeneracies of the piece that had the most
  r.degeneracies = pieces.front().degeneracies;
  for (const Meshed_ball& b : pieces)
    if (b.degeneracies.total() > r.degeneracies.total()) r.degeneracies = b.degeneracies;
  r.finish = finish_hex_mesh(mesh, surface, r.degeneracies, solid_map, options.finish);
  drop_unused_nodes(mesh);
  r.quality = compute_quality(mesh);
  r.validity = check_hex_mesh(mesh, &surface, false);
  return r;
}

/// `make_hex_mesh()` for a solid with cavities: `surface` has several
/// closed genus-0 components, the outer shell facing away from the solid
/// (a positive enclosed volume) and the cavities' walls facing into their
/// cavities (negative), as `decompose_into_solids()` gives a solid's shells.
/// The solid is cut into balls by parallel planes, one through each cavity
/// and no other (see above): normal along each coordinate axis of the unit
/// frame in turn, then the planes moved 0.3, 0.15, 0.45 and 0.6 of their
/// cavity's half extent off its centre each way (27 planes at most), until a
/// try gives a valid mesh. Every piece of a try is made and simplified before
/// any is woven, and a try that fails there costs little; at most 3 tries
/// reach the weave. The best mesh (fewest inverted hexes) is kept.
/// `surface` comes back as the mesh's boundary. Everything is computed in
/// the surface's unit frame, as in `make_hex_mesh()`.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_solid_with_cavities(Quad_surface& surface, const WeavingPolicy& policy,
                                                      const Make_hex_mesh_options& options, Visitor& visitor) {
  const std::vector<Point_3d> original = surface.points;
  const Coordinate_frame frame = unit_frame(surface);
  to_internal(surface, frame);
  auto fail = [&](const Error& e) {
    to_user(surface, nullptr, frame, original);
    return Error(e.kind, "mesh_solid_with_cavities: " + e.message);
  };
  std::size_t count = 0;
  const std::vector<int> comp = quad_components(surface, count);
  const std::vector<double> vol = component_volumes6(surface, comp, count);
  int outer = -1;
  std::vector<int> cavities;
  for (std::size_t c = 0; c < count; ++c) {
    if (vol[c] > 0 && outer < 0)
      outer = int(c);
    else if (vol[c] > 0)
      outer = -2;
    else
      cavities.push_back(int(c));
  }
  if (outer < 0 || cavities.empty())
    return fail(Error(Error_kind::cannot_mesh, "the surface must have one outer shell (a positive enclosed volume) and "
                                               "cavities (negative ones)"));
  std::unique_ptr<Make_hex_mesh_result> best;
  Quad_surface best_surface;
  Error last;
  // planes along each axis through the cavities' centres, then moved off
  // them (by 0.3, 0.15, 0.45 and 0.6 of a cavity's half extent, either way):
  // a try that fails before the weave (a piece whose loops cannot be
  // simplified away from the frozen annuli) is cheap; at most 3 full tries.
  // (A box with a cylindrical cavity of unstructured quads,
  // data/genus/cylinder_cavity.off: of its first 26 planes, 20 leave a piece
  // that cannot be simplified, 4 give loops too different for an annulus, 1
  // a flat corner, 1 a mesh with inverted hexes; the 27th, the last, a valid mesh.)
  const Point_3d normals[3] = {{{0, 0, 1}}, {{1, 0, 0}}, {{0, 1, 0}}};
  const double shifts[9] = {0.0, 0.3, -0.3, 0.15, -0.15, 0.45, -0.45, 0.6, -0.6};
  int full = 0;
  for (int k = 0; k < 27 && full < 3; ++k) {
    Quad_surface s = surface;
    bool cheap = true;
    Result<Make_hex_mesh_result> r =
        mesh_slabs(s, comp, outer, cavities, normals[k % 3], shifts[k / 3], policy, options, visitor, cheap);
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
    if (options.finish.progress) options.finish.progress("the mesh has inverted hexes: cutting along other planes\n");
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
