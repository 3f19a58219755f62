// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_VALIDATE_SURFACE_H
#define CGAL_WHISKER_WEAVING_VALIDATE_SURFACE_H

/// \file validate_surface.h
/// From a `Polygon_soup` to a `Quad_surface`: checks that the soup is a
/// closed, manifold, connected, genus-0 quad surface and orients it outward.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Options of `validate_surface()`.
struct Validation_options {
  /// When true (the default), quads listed against the orientation of their
  /// neighbours are reversed. When false, such a surface is rejected with
  /// `Error_kind::inconsistent_orientation`. A consistently oriented surface
  /// whose quads all face inward is reversed as a whole in both cases.
  bool repair_orientation = true;
  /// When true, a surface of genus g > 0 (a solid with g through-holes) is
  /// accepted (`Surface_report::genus` says g); when false (the default) it
  /// is rejected with `Error_kind::genus_not_zero`.
  bool allow_handles = false;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `validate_surface()` found and did.
struct Surface_report {
  std::size_t quads = 0;              ///< number of quads
  std::size_t vertices = 0;           ///< number of vertices (unused input vertices dropped)
  int genus = 0;                      ///< genus of the surface (0 unless `Validation_options::allow_handles`)
  bool even = true;                   ///< whether the number of quads is even (see `check_even()`)
  bool repaired_orientation = false;  ///< whether some quads were reversed to agree with their neighbours
  std::size_t flipped_quads = 0;      ///< how many quads were reversed to agree with their neighbours
  bool was_inward = false;            ///< whether the (majority) orientation of the input was inward
  double enclosed_volume = 0;         ///< the volume the surface encloses (positive: once oriented outward)
  std::vector<std::string> notes;     ///< what was repaired or ignored, in words
};

/// \ingroup PkgWhiskerWeavingRef
/// A validated surface and its report.
struct Validated_surface {
  Quad_surface surface;   ///< closed genus-0 quad surface, quads oriented outward
  Surface_report report;  ///< what was found and done
};

namespace internal {

/// Coordinates beyond this magnitude are refused: products of three of them
/// (volumes) would overflow.
constexpr double max_coordinate_magnitude = 1e100;
/// An enclosed volume at most this fraction of the bounding box diagonal cubed is zero.
constexpr double max_zero_volume = 1e-12;

inline std::string format_number(double x) {
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

inline std::string format_point(const Point_3d& p) {
  return "(" + format_number(p[0]) + ", " + format_number(p[1]) + ", " + format_number(p[2]) + ")";
}

template <class Range>
std::string format_list(const Range& r, std::size_t max_items = 10) {
  std::string s;
  std::size_t i = 0;
  for (const auto& x : r) {
    if (i == max_items) {
      s += ", ...";
      break;
    }
    if (i > 0) s += ", ";
    s += std::to_string(x);
    ++i;
  }
  return s;
}

inline std::string plural(std::size_t n, const std::string& word, const std::string& words) {
  return std::to_string(n) + " " + (n == 1 ? word : words);
}

class Union_find {
 public:
  explicit Union_find(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t(0)); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[(std::max)(a, b)] = (std::min)(a, b);
  }

 private:
  std::vector<std::size_t> parent_;
};

/// twice the area of the quad (a,b,c,d) split along diagonal a-c, as the sum of its triangles' areas
inline double split_area(const Point_3d& a, const Point_3d& b, const Point_3d& c, const Point_3d& d) {
  return norm(cross(sub(b, a), sub(c, a))) + norm(cross(sub(c, a), sub(d, a)));
}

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

inline std::string quad_vertices(const std::vector<long long>& f) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += (i ? " " : "") + std::to_string(f[i]);
  return s;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Checks that `soup` is a closed, manifold, connected, genus-0 quad surface
/// (of any genus with `Validation_options::allow_handles`), and makes its
/// orientation consistent and outward (counter-clockwise seen from outside,
/// positive enclosed volume).
///
/// The checks, in this order, each fail with its own `Error_kind` and a
/// message naming the defect and where it is (face, vertex indices of the
/// input, coordinates):
/// `unreadable_file` (no vertices or no faces), `index_out_of_range`,
/// `non_finite_coordinate` (of a vertex used by a face: NaN, infinite, or of
/// a magnitude beyond 1e100, where areas and volumes overflow), `non_quad_face`,
/// `degenerate_quad` (a repeated vertex, zero area, two corners at the same
/// point, or two quads on the same four vertices), `non_manifold_edge`
/// (an edge of three or more quads), `open_boundary` (an edge of one quad: a
/// hole or an unmerged seam), `non_manifold_vertex`, `several_components`,
/// `genus_not_zero` (unless `allow_handles`), `inconsistent_orientation` (a non-orientable surface,
/// or quads to reverse when `options.repair_orientation` is false), and last
/// `degenerate_quad` for a surface that encloses no volume (a flat one).
/// A non-manifold edge is reported before an open boundary elsewhere.
/// The geometric tests are relative to the bounding box (zero area: at most
/// 1e-14 diagonal^2; same point: 1e-10 diagonal; zero volume: 1e-12
/// diagonal^3), so a uniformly scaled surface is accepted at any scale.
///
/// Unused vertices are dropped (the others are renumbered in order) and noted.
/// An odd number of quads is not an error here: `report.even` is false and
/// `check_even()` turns it into one.
inline Result<Validated_surface> validate_surface(const Polygon_soup& soup, const Validation_options& options = {}) {
  using namespace internal;
  const std::size_t nv_in = soup.points.size();
  const std::size_t nf = soup.faces.size();

  // ---- empty input
  if (nv_in == 0 || nf == 0)
    return Error(Error_kind::unreadable_file, "the surface is empty (" + plural(nv_in, "vertex", "vertices") + ", " +
                                                  plural(nf, "face", "faces") + ")");
  if (nv_in > static_cast<std::size_t>((std::numeric_limits<int>::max)()) ||
      nf > static_cast<std::size_t>((std::numeric_limits<int>::max)() / 4))
    return Error(Error_kind::index_out_of_range, "the surface is too large (" + plural(nv_in, "vertex", "vertices") +
                                                     ", " + plural(nf, "face", "faces") + ")");

  // ---- indices in range
  for (std::size_t f = 0; f < nf; ++f)
    for (long long v : soup.faces[f])
      if (v < 0 || static_cast<unsigned long long>(v) >= nv_in)
        return Error(Error_kind::index_out_of_range,
                     "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but there are only " +
                         plural(nv_in, "vertex", "vertices") +
                         (nv_in > 0 ? " (indices 0 to " + std::to_string(nv_in - 1) + ")" : std::string()));

  // ---- used vertices, finite coordinates
  std::vector<int> first_user(nv_in, -1);
  for (std::size_t f = 0; f < nf; ++f)
    for (long long v : soup.faces[f])
      if (first_user[static_cast<std::size_t>(v)] < 0) first_user[static_cast<std::size_t>(v)] = static_cast<int>(f);
  for (std::size_t v = 0; v < nv_in; ++v) {
    if (first_user[v] < 0) continue;
    const Point_3d& p = soup.points[v];
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p[k])) {
        const std::size_t f = static_cast<std::size_t>(first_user[v]);
        return Error(Error_kind::non_finite_coordinate,
                     "vertex " + std::to_string(v) + " has " + (std::isnan(p[k]) ? "a NaN" : "an infinite") + " " +
                         (k == 0 ? "x" : k == 1 ? "y" : "z") + " coordinate (used by " +
                         (soup.faces[f].size() == 4 ? "quad " : "face ") + std::to_string(f) + ")");
      }
  }
  // ---- coordinates too large for double arithmetic of areas and volumes:
  // beyond +-1e100, products of three coordinates overflow, and a sum of
  // squares of two; such a value is an outlier or a unit error. (Below it,
  // any uniform scale is fine: the tests below are relative to the bounding
  // box, computed on coordinates divided by its diagonal.)
  for (std::size_t v = 0; v < nv_in; ++v) {
    if (first_user[v] < 0) continue;
    const Point_3d& p = soup.points[v];
    for (int k = 0; k < 3; ++k)
      if (std::abs(p[k]) > max_coordinate_magnitude) {
        const std::size_t f = static_cast<std::size_t>(first_user[v]);
        return Error(Error_kind::non_finite_coordinate,
                     "vertex " + std::to_string(v) + " at " + format_point(p) + " has " +
                         (k == 0 ? "an x" : k == 1 ? "a y" : "a z") + " coordinate of " + format_number(p[k]) +
                         " (used by " + (soup.faces[f].size() == 4 ? "quad " : "face ") + std::to_string(f) +
                         "): coordinates beyond +-" + format_number(max_coordinate_magnitude) +
                         " make areas and volumes overflow double arithmetic (an outlier or a unit error?)");
      }
  }

  // ---- quads only
  {
    std::size_t bad = 0, first = 0;
    for (std::size_t f = 0; f < nf; ++f)
      if (soup.faces[f].size() != 4) {
        if (bad == 0) first = f;
        ++bad;
      }
    if (bad > 0)
      return Error(Error_kind::non_quad_face,
                   "face " + std::to_string(first) + " has " + plural(soup.faces[first].size(), "vertex", "vertices") +
                       "; " + (bad == 1 ? std::string("1 face is not a quad") : std::to_string(bad) + " faces are not quads") +
                       " (only quadrilaterals are supported)");
  }

  // ---- degenerate quads
  Point_3d lo{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity()}};
  Point_3d hi{{-lo[0], -lo[1], -lo[2]}};
  for (std::size_t v = 0; v < nv_in; ++v)
    if (first_user[v] >= 0)
      for (int k = 0; k < 3; ++k) {
        lo[k] = (std::min)(lo[k], soup.points[v][k]);
        hi[k] = (std::max)(hi[k], soup.points[v][k]);
      }
  // the bounding box diagonal, without overflow or underflow of its squares,
  // and the coordinates centred and divided by it (|unit| <= 1): the
  // geometric tests are relative to the bounding box, whatever the scale
  double diag = 0;
  {
    double span = 0;
    for (int k = 0; k < 3; ++k) span = (std::max)(span, hi[k] - lo[k]);
    if (span > 0) {
      double s2 = 0;
      for (int k = 0; k < 3; ++k) s2 += ((hi[k] - lo[k]) / span) * ((hi[k] - lo[k]) / span);
      diag = span * std::sqrt(s2);
    }
  }
  const Point_3d centre{{0.5 * lo[0] + 0.5 * hi[0], 0.5 * lo[1] + 0.5 * hi[1], 0.5 * lo[2] + 0.5 * hi[2]}};
  std::vector<Point_3d> unit(nv_in, Point_3d{{0, 0, 0}});
  if (diag > 0)
    for (std::size_t v = 0; v < nv_in; ++v)
      if (first_user[v] >= 0)
        for (int k = 0; k < 3; ++k) unit[v][k] = (soup.points[v][k] - centre[k]) / diag;
  const double area_tolerance = 1e-14;    // of diag^2
  const double length_tolerance = 1e-10;  // of diag
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& q = soup.faces[f];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (q[i] == q[j])
          return Error(Error_kind::degenerate_quad, "quad " + std::to_string(f) + " (vertices " + quad_vertices(q) +
                                                        ") uses vertex " + std::to_string(q[i]) + " twice");
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& q = soup.faces[f];
    const Point_3d& a = unit[q[0]];
    const Point_3d& b = unit[q[1]];
    const Point_3d& c = unit[q[2]];
    const Point_3d& d = unit[q[3]];
    double area = 0.5 * (std::max)(split_area(a, b, c, d), split_area(b, c, d, a));  // of diag^2
    if (!(area > area_tolerance))
      return Error(Error_kind::degenerate_quad,
                   "quad " + std::to_string(f) + " (vertices " + quad_vertices(q) + ", first corner at " +
                       format_point(soup.points[q[0]]) + ") has zero area" +
                       (area > 0 ? " relative to the bounding box (area / diagonal^2 = " + format_number(area) +
                                       ", bounding box " + format_point(lo) + " to " + format_point(hi) + ")"
                                 : std::string()));
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const auto& q = soup.faces[f];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (!(norm(sub(unit[q[i]], unit[q[j]])) > length_tolerance))
          return Error(Error_kind::degenerate_quad,
                       "quad " + std::to_string(f) + " (vertices " + quad_vertices(q) + ") has two corners at the same point " +
                           format_point(soup.points[q[i]]) + ": vertices " + std::to_string(q[i]) + " and " +
                           std::to_string(q[j]));
  }
  {
    std::vector<std::pair<std::array<long long, 4>, std::size_t>> keys(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      std::array<long long, 4> k{{soup.faces[f][0], soup.faces[f][1], soup.faces[f][2], soup.faces[f][3]}};
      std::sort(k.begin(), k.end());
      keys[f] = {k, f};
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 0; i + 1 < nf; ++i)
      if (keys[i].first == keys[i + 1].first)
        return Error(Error_kind::degenerate_quad, "quads " + std::to_string(keys[i].second) + " and " +
                                                      std::to_string(keys[i + 1].second) +
                                                      " use the same four vertices (a duplicated quad)");
  }

  // ---- drop unused vertices, renumber
  Validated_surface out;
  Surface_report& report = out.report;
  std::vector<int> new_index(nv_in, -1);
  std::vector<std::size_t> old_index;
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
    report.notes.push_back(plural(unused.size(), "unused vertex was", "unused vertices were") +
                           " dropped (input vertices " + format_list(unused) + ")");
  const std::size_t nv = old_index.size();
  std::vector<std::array<int, 4>> quads(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 4; ++k) quads[f][k] = new_index[static_cast<std::size_t>(soup.faces[f][k])];
  auto old_edge = [&](int a, int b) {
    std::size_t x = old_index[a], y = old_index[b];
    if (x > y) std::swap(x, y);
    return "(" + std::to_string(x) + "," + std::to_string(y) + ")";
  };

  // ---- edges
  std::vector<Edge_use> uses;
  uses.reserve(4 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 4; ++k) {
      int a = quads[f][k], b = quads[f][(k + 1) % 4];
      uses.push_back(Edge_use{(std::min)(a, b), (std::max)(a, b), static_cast<int>(f), k, a < b});
    }
  std::sort(uses.begin(), uses.end());
  std::vector<std::pair<std::size_t, std::size_t>> groups;  // [begin, end) in `uses`
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    groups.emplace_back(i, j);
    i = j;
  }
  for (const auto& g : groups)
    if (g.second - g.first >= 3) {
      std::vector<int> qs;
      for (std::size_t i = g.first; i < g.second; ++i) qs.push_back(uses[i].quad);
      std::size_t count = 0;
      for (const auto& h : groups) count += (h.second - h.first >= 3) ? 1 : 0;
      return Error(Error_kind::non_manifold_edge,
                   "edge " + old_edge(uses[g.first].lo, uses[g.first].hi) + " is used by " +
                       std::to_string(g.second - g.first) + " quads (quads " + format_list(qs) +
                       "): a non-manifold edge, where at most 2 quads may meet" +
                       (count > 1 ? " (" + std::to_string(count) + " such edges)" : std::string()));
    }
  {
    std::size_t boundary = 0;
    const Edge_use* first = nullptr;
    std::vector<char> on_boundary(nv, 0);
    for (const auto& g : groups)
      if (g.second - g.first == 1) {
        ++boundary;
        if (first == nullptr) first = &uses[g.first];
        on_boundary[uses[g.first].lo] = on_boundary[uses[g.first].hi] = 1;
      }
    if (first != nullptr) {
      std::string msg = "edge " + old_edge(first->lo, first->hi) + " is used by only one quad (quad " +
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
        if (norm(sub(unit[old_index[bv[i]]], unit[old_index[bv[i + 1]]])) <= length_tolerance) {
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
  }

  // ---- neighbours: every quad edge now has exactly one other quad
  std::vector<int> neighbour(4 * nf, -1);
  std::vector<char> same_direction(4 * nf, 0);
  for (const auto& g : groups) {
    const Edge_use& u = uses[g.first];
    const Edge_use& w = uses[g.first + 1];
    neighbour[4 * u.quad + u.position] = w.quad;
    neighbour[4 * w.quad + w.position] = u.quad;
    same_direction[4 * u.quad + u.position] = same_direction[4 * w.quad + w.position] = (u.forward == w.forward);
  }

  // ---- manifold vertices: the corners at a vertex form one fan
  {
    Union_find corners(4 * nf);
    auto corner_at = [&](const Edge_use& u, int v) {  // corner of quad u.quad at v (an end of edge u)
      int k = quads[u.quad][u.position] == v ? u.position : (u.position + 1) % 4;
      return static_cast<std::size_t>(4 * u.quad + k);
    };
    for (const auto& g : groups) {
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
  }

  // ---- connected components
  {
    Union_find comp(nf);
    for (std::size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 4; ++k) comp.unite(f, static_cast<std::size_t>(neighbour[4 * f + k]));
    std::vector<std::size_t> size(nf, 0);
    for (std::size_t f = 0; f < nf; ++f) ++size[comp.find(f)];
    std::vector<std::size_t> sizes;
    for (std::size_t f = 0; f < nf; ++f)
      if (size[f] > 0) sizes.push_back(size[f]);
    if (sizes.size() > 1) {
      std::sort(sizes.rbegin(), sizes.rend());
      std::string list;
      for (std::size_t i = 0; i < sizes.size() && i < 10; ++i)
        list += (i == 0 ? "" : (i + 1 == sizes.size() ? " and " : ", ")) + std::to_string(sizes[i]);
      if (sizes.size() > 10) list += ", ...";
      return Error(Error_kind::several_components,
                   std::to_string(sizes.size()) + " components (" + list +
                       " quads): the surface must be a single connected closed surface");
    }
  }

  // ---- orientability (consistent orientation by propagation from quad 0)
  std::vector<signed char> flip(nf, -1);
  {
    std::vector<int> stack{0};
    flip[0] = 0;
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 4; ++k) {
        int g = neighbour[4 * f + k];
        signed char want = static_cast<signed char>(flip[f] ^ same_direction[4 * f + k]);
        if (flip[g] < 0) {
          flip[g] = want;
          stack.push_back(g);
        } else if (flip[g] != want) {
          return Error(Error_kind::inconsistent_orientation,
                       "the surface is not orientable (like a Moebius strip or a Klein bottle): quads " +
                           std::to_string(f) + " and " + std::to_string(g) +
                           " cannot be oriented consistently");
        }
      }
    }
  }

  // ---- genus from the Euler characteristic
  const long long V = static_cast<long long>(nv), E = static_cast<long long>(groups.size()),
                  F = static_cast<long long>(nf);
  const long long chi = V - E + F;
  if (chi != 2 && !(options.allow_handles && chi < 2 && chi % 2 == 0)) {
    long long genus = (2 - chi) / 2;
    return Error(Error_kind::genus_not_zero,
                 "the surface has genus " + std::to_string(genus) + " (V - E + F = " + std::to_string(V) + " - " +
                     std::to_string(E) + " + " + std::to_string(F) + " = " + std::to_string(chi) +
                     ", a sphere has 2): it has " + plural(static_cast<std::size_t>(genus), "handle", "handles") +
                     " (a hole through it); only topological spheres (genus 0) are supported");
  }

  // ---- orientation: the minority is flipped
  std::size_t ones = 0;
  for (std::size_t f = 0; f < nf; ++f) ones += flip[f] ? 1 : 0;
  const signed char minority = (ones * 2 <= nf) ? 1 : 0;
  std::vector<int> flipped;
  for (std::size_t f = 0; f < nf; ++f)
    if (flip[f] == minority) flipped.push_back(static_cast<int>(f));
  if (!flipped.empty() && !options.repair_orientation)
    return Error(Error_kind::inconsistent_orientation,
                 plural(flipped.size(), "quad is", "quads are") + " oriented against " +
                     (flipped.size() == 1 ? "its" : "their") + " neighbours (quads " + format_list(flipped) +
                     ") and orientation repair is disabled");
  for (int f : flipped) std::swap(quads[f][1], quads[f][3]);

  // ---- outward: positive enclosed volume
  std::vector<Point_3d> points(nv);
  for (std::size_t v = 0; v < nv; ++v) points[v] = soup.points[old_index[v]];
  // six times the signed volume, of diag^3 (on the normalised coordinates:
  // no overflow nor underflow whatever the scale)
  double volume6 = 0;
  for (const auto& q : quads) {
    const Point_3d& a = unit[old_index[q[0]]];
    const Point_3d& b = unit[old_index[q[1]]];
    const Point_3d& c = unit[old_index[q[2]]];
    const Point_3d& d = unit[old_index[q[3]]];
    volume6 += dot(a, cross(b, c)) + dot(a, cross(c, d));
  }
  if (!(std::abs(volume6) > 6 * max_zero_volume))
    return Error(Error_kind::degenerate_quad,
                 "the surface encloses no volume: its enclosed volume is " + format_number(volume6 / 6) +
                     " times its bounding box diagonal cubed (at most " + format_number(max_zero_volume) +
                     " counts as zero): a flat or folded-flat surface, closed but around nothing (bounding box " +
                     format_point(lo) + " to " + format_point(hi) + ", " + plural(nf, "quad", "quads") + ")");
  report.enclosed_volume = std::abs(volume6) / 6 * diag * diag * diag;
  if (volume6 < 0) {
    report.was_inward = true;
    for (auto& q : quads) std::swap(q[1], q[3]);
    report.notes.push_back("the quads were oriented inward (clockwise seen from outside): all were reversed");
  }
  if (!flipped.empty()) {
    report.repaired_orientation = true;
    report.flipped_quads = flipped.size();
    report.notes.push_back(plural(flipped.size(), "quad was", "quads were") +
                           " reversed to agree with " + (flipped.size() == 1 ? "its" : "their") +
                           " neighbours (quads " + format_list(flipped) + ")");
  }

  report.quads = nf;
  report.vertices = nv;
  report.genus = int((2 - chi) / 2);
  report.even = nf % 2 == 0;
  if (!report.even) report.notes.push_back("the number of quads (" + std::to_string(nf) + ") is odd");
  out.surface.points = std::move(points);
  out.surface.quads = std::move(quads);
  return out;
}

/// \ingroup PkgWhiskerWeavingRef
/// Fails with `Error_kind::odd_quad_count` when the validated surface has an
/// odd number of quads (no conforming all-hex mesh has such a boundary).
inline Status check_even(const Surface_report& report) {
  if (report.even) return Status();
  return Status(Error_kind::odd_quad_count, "the surface has " + std::to_string(report.quads) +
                                                " quads: an odd count has no conforming all-hex mesh");
}

/// \ingroup PkgWhiskerWeavingRef
/// A corner of a surface quad that is reflex: the cross product of its two
/// edges points against the quad's (Newell) normal, the outward normal of
/// an outward-oriented surface. The hex on such a quad has its corner
/// Jacobian there of the wrong sign unless its interior edge at the corner
/// leaves the quad's plane on the outer side, so a mesh with this boundary
/// is usually inverted there whatever the interior nodes do.
struct Reflex_corner {
  std::size_t quad = 0;  ///< index of the quad in `Quad_surface::quads`
  int corner = 0;        ///< local corner (0-3)
  int node = 0;          ///< the surface node at that corner
  /// normalised cross product of the corner's edges along the normal
  /// (the sine of the corner angle, negative: reflex)
  double sine = 0;
};

/// \ingroup PkgWhiskerWeavingRef
/// The reflex corners of the quads of `surface` (see `Reflex_corner`),
/// in quad order. Degenerate quads (zero normal or zero edge) are skipped.
inline std::vector<Reflex_corner> reflex_quad_corners(const Quad_surface& surface) {
  std::vector<Reflex_corner> out;
  const auto& P = surface.points;
  for (std::size_t q = 0; q < surface.quads.size(); ++q) {
    const auto& Q = surface.quads[q];
    double n[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      const Point_3d& a = P[static_cast<std::size_t>(Q[static_cast<std::size_t>(i)])];
      const Point_3d& b = P[static_cast<std::size_t>(Q[static_cast<std::size_t>((i + 1) % 4)])];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(nn > 0)) continue;
    for (int i = 0; i < 4; ++i) {
      const Point_3d& p = P[static_cast<std::size_t>(Q[static_cast<std::size_t>(i)])];
      const Point_3d& a = P[static_cast<std::size_t>(Q[static_cast<std::size_t>((i + 1) % 4)])];
      const Point_3d& b = P[static_cast<std::size_t>(Q[static_cast<std::size_t>((i + 3) % 4)])];
      const double u[3] = {a[0] - p[0], a[1] - p[1], a[2] - p[2]};
      const double w[3] = {b[0] - p[0], b[1] - p[1], b[2] - p[2]};
      const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double lu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      const double lw = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      if (!(lu > 0) || !(lw > 0)) continue;
      const double sine = (c[0] * n[0] + c[1] * n[1] + c[2] * n[2]) / (nn * lu * lw);
      if (sine < 0) out.push_back({q, i, Q[static_cast<std::size_t>(i)], sine});
    }
  }
  return out;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
