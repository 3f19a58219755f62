// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Test helper: structured block hex meshes and their boundary surfaces.
#ifndef CGAL_WHISKER_WEAVING_TEST_UTIL_BLOCKS_H
#define CGAL_WHISKER_WEAVING_TEST_UTIL_BLOCKS_H

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

namespace ww_test {

using CGAL::Whisker_weaving::Hex_mesh;
using CGAL::Whisker_weaving::Point_3d;
using CGAL::Whisker_weaving::Quad_surface;

/// index of the point of `points` within `tol` of (x, y, z) in every
/// coordinate (the last one when several are), or `points.size()` when none is
inline std::size_t point_at(const std::vector<Point_3d>& points, double x, double y, double z, double tol = 1e-9) {
  std::size_t found = points.size();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (std::abs(points[i][0] - x) < tol && std::abs(points[i][1] - y) < tol && std::abs(points[i][2] - z) < tol)
      found = i;
  return found;
}

/// node index of grid point (i,j,k) of an nx*ny*nz block
inline int block_node(int nx, int ny, int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); }

/// An nx*ny*nz block of hexes of size hx*hy*hz with its corner at the
/// origin, VTK node order, positive Jacobians; on_surface marks boundary nodes.
inline Hex_mesh make_block(int nx, int ny, int nz, double hx = 1, double hy = 1, double hz = 1) {
  Hex_mesh m;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        m.points.push_back({{i * hx, j * hy, k * hz}});
        const bool b = i == 0 || j == 0 || k == 0 || i == nx || j == ny || k == nz;
        m.on_surface.push_back(b ? 1 : 0);
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        auto n = [&](int a, int b, int c) { return block_node(nx, ny, i + a, j + b, k + c); };
        m.hexes.push_back({{n(0, 0, 0), n(1, 0, 0), n(1, 1, 0), n(0, 1, 0), n(0, 0, 1), n(1, 0, 1),
                            n(1, 1, 1), n(0, 1, 1)}});
      }
  return m;
}

/// The boundary of make_block(nx, ny, nz, ...) as a quad surface (same
/// points, outward quads).
inline Quad_surface block_surface(const Hex_mesh& block) {
  Quad_surface s;
  s.points = block.points;
  // boundary faces = faces in one hex; count by sorted node set
  std::vector<std::pair<std::array<int, 4>, std::array<int, 4>>> all;
  for (const auto& h : block.hexes)
    for (const auto& f : CGAL::Whisker_weaving::hex_faces()) {
      std::array<int, 4> q = {{h[f[0]], h[f[1]], h[f[2]], h[f[3]]}};
      std::array<int, 4> k = q;
      std::sort(k.begin(), k.end());
      all.push_back({k, q});
    }
  std::sort(all.begin(), all.end());
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    if (j - i == 1) s.quads.push_back(all[i].second);
    i = j;
  }
  return s;
}

/// Moves every node not on the boundary by a uniform random offset in
/// [-amplitude, amplitude]^3 (boundary nodes too when `boundary` is true).
inline void jitter(Hex_mesh& m, double amplitude, unsigned seed, bool boundary = false) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-amplitude, amplitude);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (!boundary && m.is_surface_node(i)) continue;
    for (int k = 0; k < 3; ++k) m.points[i][k] += d(gen);
  }
}

}  // namespace ww_test

#endif
