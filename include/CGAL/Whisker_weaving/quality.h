// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_QUALITY_H
#define CGAL_WHISKER_WEAVING_QUALITY_H

/// \file quality.h
/// Corner Jacobians and the scaled Jacobian of hexahedra, with the definitions
/// of Verdict (the library behind VTK's `vtkMeshQuality`, ParaView and Cubit),
/// and a quality report of a whole mesh.

#include <CGAL/Whisker_weaving/Hex_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

namespace internal {

// Verdict's constants (verdict.h): VERDICT_DBL_MIN and VERDICT_DBL_MAX.
constexpr double verdict_dbl_min = 1.0E-30;
constexpr double verdict_dbl_max = 1.0E+30;

struct Verdict_vector {
  double x, y, z;
};

inline Verdict_vector verdict_sub(const Point_3d& a, const Point_3d& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

// VerdictVector::operator* (cross product), same operand order.
inline Verdict_vector verdict_cross(const Verdict_vector& a, const Verdict_vector& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

inline double verdict_dot(const Verdict_vector& a, const Verdict_vector& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

inline double verdict_length_squared(const Verdict_vector& a) { return a.x * a.x + a.y * a.y + a.z * a.z; }

// Verdict's calc_hex_efg(1|2|3): the centre derivatives (times 4), same
// summation order so that the rounding is the same as VTK's.
inline Verdict_vector verdict_hex_efg(const std::array<Point_3d, 8>& p, int i0, int i1, int i2, int i3,
                              int j0, int j1, int j2, int j3) {
  Verdict_vector e;
  e.x = p[i0][0]; e.y = p[i0][1]; e.z = p[i0][2];
  const int plus[3] = {i1, i2, i3};
  for (int k : plus) { e.x += p[k][0]; e.y += p[k][1]; e.z += p[k][2]; }
  const int minus[4] = {j0, j1, j2, j3};
  for (int k : minus) { e.x -= p[k][0]; e.y -= p[k][1]; e.z -= p[k][2]; }
  return e;
}

inline std::array<Point_3d, 8> hex_points(const Hex_mesh& mesh, std::size_t hex) {
  std::array<Point_3d, 8> p;
  const auto& h = mesh.hexes[hex];
  for (int i = 0; i < 8; ++i) p[i] = mesh.points[static_cast<std::size_t>(h[i])];
  return p;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// The 8 corner Jacobians (determinants of the corner frames, not normalised)
/// of a hexahedron given by its 8 points in VTK order. Computed as Verdict
/// does: `e1 . (e2 x e3)`.
inline std::array<double, 8> corner_jacobians(const std::array<Point_3d, 8>& p) {
  std::array<double, 8> j;
  const auto& F = hex_corner_frames();
  for (int k = 0; k < 8; ++k) {
    const auto e1 = internal::verdict_sub(p[F[k][1]], p[F[k][0]]);
    const auto e2 = internal::verdict_sub(p[F[k][2]], p[F[k][0]]);
    const auto e3 = internal::verdict_sub(p[F[k][3]], p[F[k][0]]);
    j[k] = internal::verdict_dot(e1, internal::verdict_cross(e2, e3));
  }
  return j;
}

/// \ingroup PkgWhiskerWeavingRef
/// The 8 corner Jacobians of hex `hex` of `mesh` (see the overload on points).
/// \pre `hex < mesh.number_of_hexes()` and its node indices are valid.
inline std::array<double, 8> corner_jacobians(const Hex_mesh& mesh, std::size_t hex) {
  return corner_jacobians(internal::hex_points(mesh, hex));
}

namespace internal {
/// `corner_condition()` on 8 points in VTK order given as an array
inline double corner_condition_of(const Point_3d* p, int c) {
  const auto& F = hex_corner_frames();
  const auto a = verdict_sub(p[F[c][1]], p[F[c][0]]);
  const auto b = verdict_sub(p[F[c][2]], p[F[c][0]]);
  const auto d = verdict_sub(p[F[c][3]], p[F[c][0]]);
  const auto ca = verdict_cross(b, d), cb = verdict_cross(d, a), cd = verdict_cross(a, b);
  const double D = verdict_dot(a, ca);
  if (!(D > 0)) return std::numeric_limits<double>::infinity();
  const double nj = std::sqrt(verdict_length_squared(a) + verdict_length_squared(b) + verdict_length_squared(d));
  const double na = std::sqrt(verdict_length_squared(ca) + verdict_length_squared(cb) + verdict_length_squared(cd));
  return nj * na / (3.0 * D);
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// The condition number \f$|A|_F\,|A^{-1}|_F / 3\f$ of the edge matrix
/// \f$A\f$ of corner `c` (0..7, `hex_corner_frames()`) of a hexahedron given
/// by its 8 points in VTK order: 1 at a cube corner, growing without bound
/// as an edge at the corner shrinks or the corner flattens (the scaled
/// Jacobian sees only the angles). +infinity when the corner Jacobian is
/// not positive.
inline double corner_condition(const std::array<Point_3d, 8>& p, int c) {
  return internal::corner_condition_of(p.data(), c);
}

/// \ingroup PkgWhiskerWeavingRef
/// The largest `corner_condition()` of the 8 corners of a hexahedron (the
/// corner part of Verdict's hex condition metric); +infinity when a corner
/// Jacobian is not positive.
inline double hex_condition(const std::array<Point_3d, 8>& p) {
  double m = 0;
  for (int c = 0; c < 8; ++c) m = std::max(m, corner_condition(p, c));
  return m;
}

/// \ingroup PkgWhiskerWeavingRef
/// The scaled Jacobian of a hexahedron given by its 8 points in VTK order,
/// exactly as Verdict's `hex_scaled_jacobian` (and so VTK's `vtkMeshQuality`
/// `HexScaledJacobian`) defines it: the minimum, over the centre and the 8
/// corners, of the Jacobian determinant divided by the product of the lengths
/// of its three column vectors. In [-1, 1] for a hex with no zero-length
/// frame vector; 1 for a parallelepiped with right angles.
///
/// Verdict's special cases are kept: when any of the frame vectors (centre
/// first, then corners 0..7) has a squared length `<= 1e-30`, the result is
/// `1e30` (Verdict's `VERDICT_DBL_MAX`), even though such a hex is
/// degenerate; the result is clamped to [-1e30, 1e30]. Use
/// `corner_jacobians()` (any `<= 0`) to detect degenerate hexes.
inline double scaled_jacobian(const std::array<Point_3d, 8>& p) {
  using internal::verdict_dbl_max;
  using internal::verdict_dbl_min;
  double min_norm_jac = verdict_dbl_max;

  auto term = [&](const internal::Verdict_vector& xxi, const internal::Verdict_vector& xet,
                  const internal::Verdict_vector& xze) -> bool {
    const double jacobi = internal::verdict_dot(xxi, internal::verdict_cross(xet, xze));
    const double l1 = internal::verdict_length_squared(xxi);
    const double l2 = internal::verdict_length_squared(xet);
    const double l3 = internal::verdict_length_squared(xze);
    if (l1 <= verdict_dbl_min || l2 <= verdict_dbl_min || l3 <= verdict_dbl_min) return false;
    const double lengths = std::sqrt(l1 * l2 * l3);
    const double n = jacobi / lengths;
    if (n < min_norm_jac) min_norm_jac = n;
    return true;
  };

  // centre (Verdict's calc_hex_efg 1, 2, 3)
  const auto xxi = internal::verdict_hex_efg(p, 1, 2, 5, 6, 0, 3, 4, 7);
  const auto xet = internal::verdict_hex_efg(p, 2, 3, 6, 7, 0, 1, 4, 5);
  const auto xze = internal::verdict_hex_efg(p, 4, 5, 6, 7, 0, 1, 2, 3);
  if (!term(xxi, xet, xze)) return verdict_dbl_max;

  const auto& F = hex_corner_frames();
  for (int k = 0; k < 8; ++k) {
    if (!term(internal::verdict_sub(p[F[k][1]], p[F[k][0]]), internal::verdict_sub(p[F[k][2]], p[F[k][0]]),
              internal::verdict_sub(p[F[k][3]], p[F[k][0]])))
      return verdict_dbl_max;
  }
  if (min_norm_jac > 0) return std::min(min_norm_jac, verdict_dbl_max);
  return std::max(min_norm_jac, -verdict_dbl_max);
}

/// \ingroup PkgWhiskerWeavingRef
/// The scaled Jacobian (Verdict's definition, see the overload on points) of
/// hex `hex` of `mesh`.
/// \pre `hex < mesh.number_of_hexes()` and its node indices are valid.
inline double scaled_jacobian(const Hex_mesh& mesh, std::size_t hex) {
  return scaled_jacobian(internal::hex_points(mesh, hex));
}

/// \ingroup PkgWhiskerWeavingRef
/// true when a hex is inverted or degenerate: a corner Jacobian `<= 0` or a
/// scaled Jacobian `<= 0` (the criterion of `hexcheck.py`).
inline bool is_inverted(const std::array<Point_3d, 8>& p) {
  const auto j = corner_jacobians(p);
  for (double v : j)
    if (!(v > 0)) return true;  // also catches NaN
  const double sj = scaled_jacobian(p);
  return !(sj > 0);
}

/// \ingroup PkgWhiskerWeavingRef
/// The indices of the hexes of `mesh` that `is_inverted()`, in increasing order.
/// \pre all node indices of `mesh` are valid.
inline std::vector<int> inverted_hexes(const Hex_mesh& mesh) {
  std::vector<int> out;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    if (is_inverted(internal::hex_points(mesh, h))) out.push_back(static_cast<int>(h));
  return out;
}

/// \ingroup PkgWhiskerWeavingRef
/// Scaled Jacobian statistics before and after a call that moves nodes
/// (`smooth()`, `untangle()`, `optimize_quality()`; inverted: scaled
/// Jacobian not positive).
struct Quality_change {
  double sj_min_before = 0;         ///< minimum scaled Jacobian over the hexes, before
  double sj_min_after = 0;          ///< minimum scaled Jacobian over the hexes, after
  double sj_mean_before = 0;        ///< mean scaled Jacobian over the hexes, before
  double sj_mean_after = 0;         ///< mean scaled Jacobian over the hexes, after
  std::size_t inverted_before = 0;  ///< inverted hexes before
  std::size_t inverted_after = 0;   ///< inverted hexes after
};

/// \ingroup PkgWhiskerWeavingRef
/// Scaled Jacobian statistics of a hex mesh.
struct Quality_report {
  /// number of hexes
  std::size_t hexes = 0;
  /// minimum scaled Jacobian (Verdict's values, so a hex with a zero-length
  /// edge counts as 1e30 here: look at `inverted`); 0 for an empty mesh
  double sj_min = 0;
  /// mean scaled Jacobian, over the hexes whose value lies in [-1, 1]
  double sj_mean = 0;
  /// hexes with a corner Jacobian `<= 0` or a scaled Jacobian `<= 0`
  std::size_t inverted = 0;
  /// hexes with a scaled Jacobian `< 0.2` (inverted ones included)
  std::size_t below_0_2 = 0;
  /// hexes with a scaled Jacobian `< 0.5` (inverted ones included)
  std::size_t below_0_5 = 0;
  /// largest `hex_condition()` over the hexes that are not inverted (1 for
  /// a grid of cubes; large when an edge is much shorter than the others at
  /// its corner, which the scaled Jacobian does not show); 0 when every hex
  /// is inverted or the mesh is empty
  double condition_max = 0;
  /// the 21 bin edges -1, -0.9, ..., 1
  std::vector<double> histogram_edges;
  /// 20 counts: bin `i` holds values in [edges[i], edges[i+1]), the last bin
  /// also holds 1 (numpy.histogram's convention); values outside [-1, 1]
  /// (Verdict's 1e30 for degenerate hexes) are not counted
  std::vector<std::size_t> sj_histogram;
  /// the scaled Jacobian of every hex
  std::vector<double> sj;
};

/// \ingroup PkgWhiskerWeavingRef
/// Computes the scaled Jacobian of every hex and their statistics.
/// \pre all node indices of `mesh` are valid.
inline Quality_report compute_quality(const Hex_mesh& mesh) {
  Quality_report r;
  const int bins = 20;
  r.histogram_edges.resize(bins + 1);
  for (int i = 0; i <= bins; ++i) r.histogram_edges[i] = -1.0 + 2.0 * i / bins;
  r.sj_histogram.assign(bins, 0);
  r.hexes = mesh.number_of_hexes();
  r.sj.reserve(r.hexes);
  double sum = 0;
  std::size_t n_in_range = 0;
  r.sj_min = r.hexes ? std::numeric_limits<double>::infinity() : 0.0;
  for (std::size_t h = 0; h < r.hexes; ++h) {
    const auto p = internal::hex_points(mesh, h);
    const double sj = scaled_jacobian(p);
    r.sj.push_back(sj);
    r.sj_min = std::min(r.sj_min, sj);
    if (is_inverted(p))
      ++r.inverted;
    else
      r.condition_max = std::max(r.condition_max, hex_condition(p));
    if (sj < 0.2) ++r.below_0_2;
    if (sj < 0.5) ++r.below_0_5;
    if (sj >= -1.0 && sj <= 1.0) {
      sum += sj;
      ++n_in_range;
      int b = static_cast<int>(std::floor((sj + 1.0) * bins / 2.0));
      b = std::max(0, std::min(bins - 1, b));
      // floating point guard: keep bin b such that edges[b] <= sj < edges[b+1]
      if (b > 0 && sj < r.histogram_edges[b]) --b;
      if (b < bins - 1 && sj >= r.histogram_edges[b + 1]) ++b;
      ++r.sj_histogram[b];
    }
  }
  r.sj_mean = n_in_range ? sum / static_cast<double>(n_in_range) : 0.0;
  return r;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
