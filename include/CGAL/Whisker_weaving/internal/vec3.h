// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_VEC3_H
#define CGAL_WHISKER_WEAVING_INTERNAL_VEC3_H

// The few vector operations on Point_3d (std::array<double, 3>) that the
// surface validation, the loop simplification and the hex geometry share.

#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <cmath>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

inline Point_3d sub(const Point_3d& a, const Point_3d& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
inline Point_3d add(const Point_3d& a, const Point_3d& b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}}; }
inline Point_3d scale(const Point_3d& a, double s) { return {{a[0] * s, a[1] * s, a[2] * s}}; }
inline double dot(const Point_3d& a, const Point_3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Point_3d cross(const Point_3d& a, const Point_3d& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
inline double det3(const Point_3d& a, const Point_3d& b, const Point_3d& c) { return dot(a, cross(b, c)); }
inline double norm2(const Point_3d& a) { return dot(a, a); }
inline double norm(const Point_3d& a) { return std::sqrt(dot(a, a)); }

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
