// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
/// \file coordinate_frame.h
/// The frame the pipeline computes in: the input surface translated to its
/// bounding-box centre and divided by a power of two near its size, so that
/// every tolerance of the pipeline is relative and the result does not
/// depend on the units (a part in metres or in nanometres, or 10^50 of them,
/// gives the same mesh up to the scale) nor on where the part sits. The
/// mesh and surface given back are in the user's units, and every node of
/// the input keeps its coordinates bit for bit.

#ifndef CGAL_WHISKER_WEAVING_COORDINATE_FRAME_H
#define CGAL_WHISKER_WEAVING_COORDINATE_FRAME_H

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// A similarity p -> (p - `centre`) / `scale` from the user's coordinates to
/// the pipeline's, with `scale` a power of two (so that dividing and
/// multiplying by it are exact: a surface scaled by a power of two gives the
/// same mesh, scaled, bit for bit).
struct Coordinate_frame {
  /// the bounding-box centre of the surface, in the user's coordinates
  Point_3d centre{{0, 0, 0}};
  /// a power of two, the largest half-extent of the bounding box rounded up (1 for an empty surface)
  double scale = 1;

  /// user coordinates -> the pipeline's
  Point_3d to_internal(const Point_3d& p) const {
    return {{(p[0] - centre[0]) / scale, (p[1] - centre[1]) / scale, (p[2] - centre[2]) / scale}};
  }
  /// the pipeline's coordinates -> the user's
  Point_3d to_user(const Point_3d& q) const {
    return {{centre[0] + q[0] * scale, centre[1] + q[1] * scale, centre[2] + q[2] * scale}};
  }
};

/// \ingroup PkgWhiskerWeavingRef
/// The frame of `surface` (`Coordinate_frame`): its bounding-box centre and
/// the power of two at or above its largest half-extent, so that the
/// surface fits in [-1, 1]^3. The centre is computed as lo/2 + hi/2, which
/// cannot overflow. Non-finite coordinates are ignored (validation rejects
/// them before).
inline Coordinate_frame unit_frame(const Quad_surface& surface) {
  Coordinate_frame f;
  std::array<double, 3> lo{{0, 0, 0}}, hi{{0, 0, 0}};
  bool any = false;
  for (const Point_3d& p : surface.points) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = any ? (std::min)(lo[a], p[a]) : p[a];
      hi[a] = any ? (std::max)(hi[a], p[a]) : p[a];
    }
    any = true;
  }
  if (!any) return f;
  double half = 0;
  for (int a = 0; a < 3; ++a) {
    f.centre[a] = lo[a] / 2 + hi[a] / 2;
    half = (std::max)(half, (std::max)(hi[a] - f.centre[a], f.centre[a] - lo[a]));
  }
  if (!(half > 0) || !std::isfinite(half)) return f;
  int e = 0;
  const double m = std::frexp(half, &e);  // half = m * 2^e, m in [0.5, 1)
  f.scale = std::ldexp(1.0, m == 0.5 ? e - 1 : e);
  return f;
}

/// \ingroup PkgWhiskerWeavingRef
/// Moves `surface` into `frame` (`Coordinate_frame::to_internal()` on every point).
inline void to_internal(Quad_surface& surface, const Coordinate_frame& frame) {
  for (Point_3d& p : surface.points) p = frame.to_internal(p);
}

namespace internal {
/// bit pattern of a point, a key for exact coordinate matches
inline std::array<std::uint64_t, 3> point_bits(const Point_3d& p) {
  std::array<std::uint64_t, 3> k;
  std::memcpy(k.data(), p.data(), sizeof k);
  return k;
}
struct Point_bits_hash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint64_t x : k) h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Brings the pipeline's results back to the user's coordinates: `surface`
/// (the surface the mesh conforms to, possibly modified by loop
/// simplification) and `mesh`, both in `frame`. A node whose pipeline
/// coordinates are exactly those of a point of `original` (the input
/// surface's points in the user's coordinates, before `to_internal()`) gets
/// that point's coordinates bit for bit; every other node gets
/// `frame.to_user()`. Mesh nodes at a node of `surface` get the same
/// coordinates as that node, so the mesh's boundary matches the surface
/// exactly. `mesh` may be null.
inline void to_user(Quad_surface& surface, Hex_mesh* mesh, const Coordinate_frame& frame,
                    const std::vector<Point_3d>& original) {
  using Key = std::array<std::uint64_t, 3>;
  std::unordered_map<Key, Point_3d, internal::Point_bits_hash> user_of;
  user_of.reserve(original.size() + surface.points.size());
  for (const Point_3d& p : original) user_of.emplace(internal::point_bits(frame.to_internal(p)), p);
  for (Point_3d& q : surface.points) {
    const Key k = internal::point_bits(q);
    auto it = user_of.find(k);
    if (it == user_of.end()) it = user_of.emplace(k, frame.to_user(q)).first;
    q = it->second;
  }
  if (!mesh) return;
  // every node is looked up (not only those flagged `on_surface`): in a
  // valid mesh no interior node has a surface node's coordinates
  for (Point_3d& q : mesh->points) {
    const auto it = user_of.find(internal::point_bits(q));
    q = it != user_of.end() ? it->second : frame.to_user(q);
  }
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
