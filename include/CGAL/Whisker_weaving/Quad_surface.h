// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_QUAD_SURFACE_H
#define CGAL_WHISKER_WEAVING_QUAD_SURFACE_H

/// \file Quad_surface.h
/// Index-based surfaces: `Polygon_soup` (what a reader gives, unchecked) and
/// `Quad_surface` (a validated closed quad surface, the engine's input).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// A 3D point as plain coordinates.
using Point_3d = std::array<double, 3>;

/// \ingroup PkgWhiskerWeavingRef
/// Points and faces exactly as read from a file, nothing checked yet:
/// indices may be out of range, faces may have any number of vertices.
struct Polygon_soup {
  std::vector<Point_3d> points;               ///< vertex coordinates
  std::vector<std::vector<long long>> faces;  ///< vertex indices of each face (0-based, unchecked)
};

/// \ingroup PkgWhiskerWeavingRef
/// A closed quadrilateral surface as index arrays. Quads are oriented outward
/// (counter-clockwise seen from outside) once validated.
struct Quad_surface {
  std::vector<Point_3d> points;           ///< vertex coordinates
  std::vector<std::array<int, 4>> quads;  ///< 4 vertex indices (into `points`) per quad
  /// number of quads (size of `quads`)
  std::size_t number_of_quads() const { return quads.size(); }
  /// number of vertices (size of `points`)
  std::size_t number_of_vertices() const { return points.size(); }
};

namespace internal {

/// key of the undirected edge (a, b): the smaller index in the high 32 bits
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

/// the 4 indices of a quad in increasing order: the key of its node set
inline std::array<int, 4> sorted_quad(std::array<int, 4> f) {
  std::sort(f.begin(), f.end());
  return f;
}

/// hash of a fixed-size array of node indices (a face key from
/// `sorted_quad()`, a sorted hex), for unordered containers
struct Index_array_hash {
  template <std::size_t K>
  std::size_t operator()(const std::array<int, K>& a) const noexcept {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (int x : a) {
      h ^= std::uint64_t(std::uint32_t(x)) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

}  // namespace internal

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
