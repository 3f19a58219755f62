// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_GENERATORS_H
#define CGAL_WHISKER_WEAVING_GENERATORS_H

/// \file generators.h
/// Closed quad surfaces for tests and benchmarks.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/surface_stc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// The regular quad surface of the box [0,nx]x[0,ny]x[0,nz] with unit quads,
/// outward oriented: 2(nx ny + ny nz + nz nx) quads, nx+ny+nz... loops.
inline Quad_surface make_box_surface(int nx, int ny, int nz) {
  Quad_surface s;
  std::map<std::tuple<int, int, int>, int> id;
  auto node = [&](int i, int j, int k) {
    auto key = std::make_tuple(i, j, k);
    auto it = id.find(key);
    if (it != id.end()) return it->second;
    int n = int(s.points.size());
    s.points.push_back({{double(i), double(j), double(k)}});
    id.emplace(key, n);
    return n;
  };
  const int n[3] = {nx, ny, nz};
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) is right-handed
      for (int a = 0; a < n[u]; ++a)
        for (int b = 0; b < n[v]; ++b) {
          std::array<int, 4> q;
          const int da[4] = {0, 1, 1, 0}, db[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            int p[3];
            p[axis] = side ? n[axis] : 0;
            p[u] = a + da[c];
            p[v] = b + db[c];
            q[c] = node(p[0], p[1], p[2]);
          }
          // (u,v) counter-clockwise has normal +axis: reverse on the low side
          if (!side) std::swap(q[1], q[3]);
          s.quads.push_back(q);
        }
    }
  return s;
}

/// \ingroup PkgWhiskerWeavingRef
/// Inserts a pillow (a ring of quads) around `set`, which must be a disc: its
/// boundary edges form one simple cycle. Every loop crossing the set's
/// boundary gains two points; the ring is one new simple loop. The set's
/// boundary vertices are duplicated and the copies moved a fraction `shrink`
/// towards the set. Returns false (surface untouched) when the set is not a disc.
inline bool pillow_disc(Quad_surface& s, const std::vector<int>& set, double shrink = 0.3) {
  if (set.empty() || set.size() >= s.quads.size()) return false;
  std::vector<char> in(s.quads.size(), 0);
  for (int q : set) in[q] = 1;
  std::map<std::pair<int, int>, int> owner;  // directed edge -> quad
  for (std::size_t q = 0; q < s.quads.size(); ++q)
    for (int i = 0; i < 4; ++i) owner[{s.quads[q][i], s.quads[q][(i + 1) & 3]}] = int(q);
  std::vector<std::pair<int, int>> bnd;  // boundary edges, oriented as in the set's quads
  std::set<std::pair<int, int>> edges;
  std::set<int> verts;
  for (int q : set)
    for (int i = 0; i < 4; ++i) {
      int a = s.quads[q][i], b = s.quads[q][(i + 1) & 3];
      verts.insert(a);
      edges.insert({std::min(a, b), std::max(a, b)});
      auto it = owner.find({b, a});
      if (it == owner.end()) return false;
      if (!in[it->second]) bnd.push_back({a, b});
    }
  // disc: Euler characteristic 1 and the boundary one simple cycle
  if (long(verts.size()) - long(edges.size()) + long(set.size()) != 1) return false;
  std::map<int, int> nxt;
  for (auto& e : bnd)
    if (!nxt.emplace(e.first, e.second).second) return false;
  {
    std::size_t n = 0;
    int v = bnd.front().first;
    do {
      auto it = nxt.find(v);
      if (it == nxt.end()) return false;
      v = it->second;
      ++n;
    } while (v != bnd.front().first && n <= bnd.size());
    if (n != bnd.size()) return false;
  }
  std::map<int, int> dup;
  for (auto& e : bnd) {
    for (int v : {e.first, e.second})
      if (!dup.count(v)) {
        dup[v] = int(s.points.size());
        s.points.push_back(s.points[v]);
      }
  }
  // move the copies towards the set
  for (auto& kv : dup) {
    Point_3d c{0, 0, 0};
    int n = 0;
    for (int q : set)
      for (int i = 0; i < 4; ++i)
        if (s.quads[q][i] == kv.first) {
          const auto& p = s.points[s.quads[q][(i + 2) & 3]];
          for (int d = 0; d < 3; ++d) c[d] += p[d];
          ++n;
        }
    for (int d = 0; d < 3; ++d)
      s.points[kv.second][d] += shrink * (c[d] / n - s.points[kv.first][d]);
  }
  for (int q : set)
    for (int i = 0; i < 4; ++i) {
      auto it = dup.find(s.quads[q][i]);
      if (it != dup.end()) s.quads[q][i] = it->second;
    }
  for (auto& e : bnd) s.quads.push_back({{e.first, e.second, dup[e.second], dup[e.first]}});
  return true;
}

/// \ingroup PkgWhiskerWeavingRef
/// Number of quads crossed twice by the same loop (0: every loop is simple).
inline std::size_t count_self_intersection_quads(const Quad_surface& s) {
  return compute_surface_stc(s).number_of_self_intersections();
}

/// \ingroup PkgWhiskerWeavingRef
/// A random closed quad surface whose loops are all simple: a box of random
/// size (1..`max_n` per side) with up to `pillows` pillows inserted around
/// random rectangles of its faces, and random vertex jitter. Deterministic
/// in `seed`. The loops are simple by construction (a pillow around a disc
/// adds one simple loop and two points to every loop crossing it), and this
/// is checked: surfaces that fail the check are not returned.
inline Quad_surface make_random_simple_surface(std::uint32_t seed, int max_n = 5, int pillows = 3,
                                               double jitter = 0.1) {
  std::mt19937 rng(seed);
  auto uni = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  int n[3] = {uni(1, max_n), uni(1, max_n), uni(1, max_n)};
  Quad_surface s = make_box_surface(n[0], n[1], n[2]);
  int np = uni(0, pillows);
  for (int k = 0; k < np; ++k) {
    int axis = uni(0, 2), side = uni(0, 1);
    int u = (axis + 1) % 3, v = (axis + 2) % 3;
    double u0 = uni(0, n[u] - 1), u1 = uni(int(u0) + 1, n[u]);
    double v0 = uni(0, n[v] - 1), v1 = uni(int(v0) + 1, n[v]);
    std::vector<int> set;
    for (std::size_t q = 0; q < s.quads.size(); ++q) {
      Point_3d c{0, 0, 0};
      for (int i = 0; i < 4; ++i)
        for (int d = 0; d < 3; ++d) c[d] += 0.25 * s.points[s.quads[q][i]][d];
      double plane = side ? n[axis] : 0;
      if (std::abs(c[axis] - plane) < 1e-9 && c[u] > u0 && c[u] < u1 && c[v] > v0 && c[v] < v1)
        set.push_back(int(q));
    }
    Quad_surface before = s;
    if (!pillow_disc(s, set) || count_self_intersection_quads(s) != 0) s = before;
  }
  std::uniform_real_distribution<double> j(-jitter, jitter);
  for (auto& p : s.points)
    for (double& x : p) x += j(rng);
  return s;
}

/// \ingroup PkgWhiskerWeavingRef
/// A structured block of `nx` × `ny` × `nz` hexes: grid node (i, j, k) is
/// placed at `map(i / nx, j / ny, k / nz)` (a callable from three doubles in
/// [0, 1] to a `Point_3d`), nodes of the block's boundary are flagged in
/// `on_surface`, and the hexes are in VTK order, reversed as a whole when
/// `map` turns them inside out. Test meshes for `smooth()` and `untangle()`.
template <class Map>
Hex_mesh make_block_mesh(int nx, int ny, int nz, const Map& map) {
  Hex_mesh m;
  auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.points.push_back(map(double(i) / nx, double(j) / ny, double(k) / nz));
        m.on_surface.push_back(i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.hexes.push_back({{id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                            id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)}});
  if (!m.hexes.empty() && scaled_jacobian(m, 0) < 0)
    for (auto& h : m.hexes) h = {{h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]}};
  return m;
}

/// \ingroup PkgWhiskerWeavingRef
/// Moves every node not flagged in `mesh.on_surface` by a uniform random
/// vector in [-a, a]^3, a = `amplitude` times the node's shortest incident
/// edge (std::mt19937 seeded with `seed`, so runs are reproducible): many
/// hexes invert for amplitudes of 0.5 and more. Test input for `untangle()`.
inline void scramble_interior_nodes(Hex_mesh& mesh, double amplitude, unsigned seed) {
  std::vector<double> h(mesh.points.size(), 1e300);
  for (const auto& hx : mesh.hexes)
    for (const auto& e : hex_edges()) {
      const Point_3d& p = mesh.points[std::size_t(hx[e[0]])];
      const Point_3d& q = mesh.points[std::size_t(hx[e[1]])];
      const double l = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      h[std::size_t(hx[e[0]])] = std::min(h[std::size_t(hx[e[0]])], l);
      h[std::size_t(hx[e[1]])] = std::min(h[std::size_t(hx[e[1]])], l);
    }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    if (!mesh.is_surface_node(i))
      for (int a = 0; a < 3; ++a) mesh.points[i][a] += amplitude * h[i] * U(rng);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
