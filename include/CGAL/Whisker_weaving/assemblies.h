// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
/// \file assemblies.h
/// Assemblies (the seed's use case: parts and the potting around them):
/// regions that share interface quads, given as one quad surface complex
/// (each interface quad once; edges where three or more quads meet).
/// `decompose_assembly()` finds the regions (the bounded cells of the
/// complement of the complex, by sorting the quads around every edge), and
/// `make_hex_mesh_of_assembly()` meshes every region, on the threads, with
/// its surface kept exactly, so that the meshes of two regions match node
/// for node on the interface between them, and joins them into one mesh
/// with a `block` per region.
///
/// What is meshed today: regions whose surfaces the fixed-surface weave
/// meshes (every loop simple: structured blocks, stacks of them); a region
/// that needs its surface modified is refused with the count of its
/// self-intersection quads (weaving self-intersecting loops on a fixed
/// surface, paper §7, is not implemented). A region around another one
/// (potting) is a solid with a cavity whose wall is fixed
/// (internal/cavity_cut.h).

#ifndef CGAL_WHISKER_WEAVING_ASSEMBLIES_H
#define CGAL_WHISKER_WEAVING_ASSEMBLIES_H

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/handle_cuts.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/solids.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// One region of an assembly: a bounded cell of the complement of the
/// complex, bounded by an outer shell and, when other parts lie inside it,
/// the walls of its cavities.
struct Assembly_region {
  /// its boundary, oriented outward of the region: the outer shell's quads
  /// first, then each cavity wall's (facing into the cavity)
  Quad_surface surface;
  /// the complex vertex of each node of `surface`
  std::vector<int> nodes;
  /// the complex quad (= input face) of each quad of `surface`
  std::vector<std::size_t> faces;
  /// the first `outer_quads` quads of `surface` are the outer shell
  std::size_t outer_quads = 0;
  /// the quads of each cavity wall, in order after the outer shell's
  std::vector<std::size_t> cavity_quads;
  /// the region's volume (the outer shell's minus its cavities')
  double volume = 0;
};

/// \ingroup PkgWhiskerWeavingRef
/// The quads two regions share.
struct Assembly_interface {
  int a = -1;                      ///< the first region (index into `Assembly::regions`)
  int b = -1;                      ///< the second region (a < b)
  std::vector<std::size_t> faces;  ///< the complex quads between them, in input order
};

/// \ingroup PkgWhiskerWeavingRef
/// An assembly: the quad surface complex and the regions it bounds.
struct Assembly {
  /// the complex: the input's vertices that a face uses (in input order)
  /// and every input face (in input order; quad i is input face i), as given
  Quad_surface complex;
  /// the input vertex of each complex vertex
  std::vector<std::size_t> input_vertex;
  /// the regions, in the order of their first quad
  std::vector<Assembly_region> regions;
  /// the pairs of regions that share quads
  std::vector<Assembly_interface> interfaces;
  /// for each complex quad, the region on the side its normal points to
  /// and the region on the other side (-1: outside, or an empty cavity)
  std::vector<std::array<int, 2>> face_regions;
  /// edges where three or more quads meet
  std::size_t non_manifold_edges = 0;
  /// closed parts inside a region whose quads face into them: empty cavities
  std::size_t empty_cavities = 0;
  /// what was found, in words
  std::vector<std::string> notes;
};

namespace internal {

/// The input as a complex: quads only, indices in range, finite coordinates,
/// four distinct vertices per quad, no quad listed twice, no two vertices at
/// the same point; the vertices no face uses are dropped.
inline Result<Assembly> assembly_complex(const Polygon_soup& soup) {
  Assembly A;
  std::vector<long long> local(soup.points.size(), -1);
  std::map<std::array<int, 4>, std::size_t> seen;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const std::vector<long long>& face = soup.faces[f];
    const std::string where = "face " + std::to_string(f);
    if (face.size() != 4)
      return Error(Error_kind::non_quad_face, where + " has " + std::to_string(face.size()) + " vertices, not 4");
    std::array<int, 4> q{};
    for (int c = 0; c < 4; ++c) {
      const long long v = face[std::size_t(c)];
      if (v < 0 || v >= static_cast<long long>(soup.points.size()))
        return Error(Error_kind::index_out_of_range, where + " refers to vertex " + std::to_string(v) + " of " +
                                                         std::to_string(soup.points.size()));
      const Point_3d& p = soup.points[std::size_t(v)];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        return Error(Error_kind::non_finite_coordinate, "vertex " + std::to_string(v) + " (of " + where +
                                                            ") has a coordinate that is not finite");
      if (local[std::size_t(v)] < 0) {
        local[std::size_t(v)] = static_cast<long long>(A.complex.points.size());
        A.complex.points.push_back(p);
        A.input_vertex.push_back(std::size_t(v));
      }
      q[std::size_t(c)] = int(local[std::size_t(v)]);
    }
    std::array<int, 4> key = q;
    std::sort(key.begin(), key.end());
    if (std::adjacent_find(key.begin(), key.end()) != key.end())
      return Error(Error_kind::degenerate_quad, where + " uses a vertex twice");
    const auto ins = seen.emplace(key, f);
    if (!ins.second)
      return Error(Error_kind::non_manifold_edge, "faces " + std::to_string(ins.first->second) + " and " +
                                                      std::to_string(f) +
                                                      " are the same quad: list each interface quad once");
    A.complex.quads.push_back(q);
  }
  std::unordered_map<std::array<std::uint64_t, 3>, std::size_t, Point_bits_hash> at;
  for (std::size_t v = 0; v < A.complex.points.size(); ++v) {
    const auto ins = at.emplace(point_bits(A.complex.points[v]), v);
    if (!ins.second)
      return Error(Error_kind::non_manifold_vertex,
                   "vertices " + std::to_string(A.input_vertex[ins.first->second]) + " and " +
                       std::to_string(A.input_vertex[v]) + " are at the same point: merge them");
  }
  return A;
}

/// The quads around every edge: (quad, corner of the edge's first vertex)
/// per edge {u < v}. An edge of one quad is a hole in the complex.
inline Result<std::map<std::pair<int, int>, std::vector<std::pair<std::size_t, int>>>> assembly_edges(
    const Assembly& A) {
  std::map<std::pair<int, int>, std::vector<std::pair<std::size_t, int>>> edges;
  for (std::size_t q = 0; q < A.complex.quads.size(); ++q)
    for (int c = 0; c < 4; ++c) {
      const int u = A.complex.quads[q][std::size_t(c)], v = A.complex.quads[q][std::size_t((c + 1) % 4)];
      edges[std::make_pair((std::min)(u, v), (std::max)(u, v))].emplace_back(q, c);
    }
  for (const auto& e : edges)
    if (e.second.size() == 1)
      return Error(Error_kind::open_boundary, "the edge between vertices " +
                                                  std::to_string(A.input_vertex[std::size_t(e.first.first)]) +
                                                  " and " + std::to_string(A.input_vertex[std::size_t(e.first.second)]) +
                                                  " is used by face " + std::to_string(e.second.front().first) +
                                                  " only: the complex has a hole there");
  return edges;
}

/// Face sides: 2q is the side of quad q its normal points to, 2q + 1 the
/// other one. Around each edge the quads are sorted by angle about the
/// edge; two consecutive quads bound the same cell with their sides that
/// face each other, so the sides fall into closed shells (union-find; the
/// root of each side is returned).
inline std::vector<std::size_t> assembly_side_shells(
    const Assembly& A, const std::map<std::pair<int, int>, std::vector<std::pair<std::size_t, int>>>& edges) {
  const std::vector<Point_3d>& P = A.complex.points;
  std::vector<std::size_t> up(2 * A.complex.quads.size());
  std::iota(up.begin(), up.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while (up[x] != x) x = up[x] = up[up[x]];
    return x;
  };
  auto unite = [&](std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) up[(std::max)(a, b)] = (std::min)(a, b);
  };
  struct Around {
    double angle;
    std::size_t quad;
    bool normal_ahead;  // the quad's normal points towards increasing angles
  };
  for (const auto& e : edges) {
    const Point_3d& pu = P[std::size_t(e.first.first)];
    const Point_3d d = unit_or_zero(sub(P[std::size_t(e.first.second)], pu));
    // a basis of the plane normal to the edge
    const Point_3d helper = std::abs(d[0]) < 0.6 ? Point_3d{{1, 0, 0}} : Point_3d{{0, 1, 0}};
    const Point_3d b1 = unit_or_zero(cross(d, helper)), b2 = cross(d, b1);
    const Point_3d mid = scale(add(pu, P[std::size_t(e.first.second)]), 0.5);
    std::vector<Around> around;
    for (const auto& qc : e.second) {
      const std::array<int, 4>& q = A.complex.quads[qc.first];
      // from the edge towards the quad's two other vertices
      const Point_3d far = scale(add(P[std::size_t(q[std::size_t((qc.second + 2) % 4)])],
                                     P[std::size_t(q[std::size_t((qc.second + 3) % 4)])]),
                                 0.5);
      Point_3d w = sub(far, mid);
      w = sub(w, scale(d, dot(w, d)));
      const double angle = std::atan2(dot(w, b2), dot(w, b1));
      around.push_back(Around{angle, qc.first, dot(quad_normal(P, q), cross(d, w)) > 0});
    }
    std::sort(around.begin(), around.end(), [](const Around& x, const Around& y) {
      return x.angle < y.angle || (x.angle == y.angle && x.quad < y.quad);
    });
    for (std::size_t i = 0; i < around.size(); ++i) {
      const Around& a = around[i];
      const Around& b = around[(i + 1) % around.size()];
      // a's side facing increasing angles and b's side facing back to a
      unite(2 * a.quad + (a.normal_ahead ? 0 : 1), 2 * b.quad + (b.normal_ahead ? 1 : 0));
    }
  }
  for (std::size_t s = 0; s < up.size(); ++s) up[s] = find(s);
  return up;
}

/// A shell of face sides as a surface oriented away from the cell its sides
/// face (a side facing the normal's way is its quad reversed), with the
/// complex vertex of each node and the quad of each face
struct Assembly_shell {
  Quad_surface surface;
  std::vector<int> nodes;
  std::vector<std::size_t> faces;
  double volume6 = 0;  // > 0: a bounded cell's outer boundary; < 0: the outside of a part
  std::size_t component = 0;
};

inline Assembly_shell assembly_shell_surface(const Assembly& A, const std::vector<std::size_t>& sides) {
  Assembly_shell sh;
  std::unordered_map<int, int> local;
  for (std::size_t s : sides) {
    std::array<int, 4> q = A.complex.quads[s / 2];
    if (s % 2 == 0) std::reverse(q.begin(), q.end());
    for (int& v : q) {
      const auto ins = local.emplace(v, int(sh.nodes.size()));
      if (ins.second) {
        sh.nodes.push_back(v);
        sh.surface.points.push_back(A.complex.points[std::size_t(v)]);
      }
      v = ins.first->second;
    }
    sh.surface.quads.push_back(q);
    sh.faces.push_back(s / 2);
  }
  for (const auto& q : sh.surface.quads) {
    const Point_3d& a = sh.surface.points[std::size_t(q[0])];
    for (int t = 1; t < 3; ++t)
      sh.volume6 += det3(a, sh.surface.points[std::size_t(q[std::size_t(t)])],
                         sh.surface.points[std::size_t(q[std::size_t(t + 1)])]);
  }
  return sh;
}

/// The connected parts of the complex (quads sharing a vertex), by quad
inline std::vector<std::size_t> assembly_components(const Assembly& A, std::size_t& count) {
  std::vector<std::size_t> up(A.complex.points.size());
  std::iota(up.begin(), up.end(), std::size_t(0));
  auto find = [&](std::size_t x) {
    while (up[x] != x) x = up[x] = up[up[x]];
    return x;
  };
  for (const auto& q : A.complex.quads)
    for (int c = 1; c < 4; ++c) {
      const std::size_t a = find(std::size_t(q[0])), b = find(std::size_t(q[std::size_t(c)]));
      if (a != b) up[(std::max)(a, b)] = (std::min)(a, b);
    }
  std::map<std::size_t, std::size_t> id;
  std::vector<std::size_t> of(A.complex.quads.size());
  for (std::size_t q = 0; q < of.size(); ++q)
    of[q] = id.emplace(find(std::size_t(A.complex.quads[q][0])), id.size()).first->second;
  count = id.size();
  return of;
}

/// true when shell `inner` lies inside the closed shell `outer` (winding
/// number of up to 16 of its nodes; nodes on `outer` decide nothing)
inline bool assembly_inside(const Assembly_shell& inner, const Assembly_shell& outer) {
  const std::size_t np = inner.surface.points.size(), samples = (std::min)(np, std::size_t(16));
  int in = 0, out = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double w = winding_number(outer.surface, inner.surface.points[i * np / samples]);
    if (std::abs(std::abs(w) - 1) < 0.25) ++in;
    else if (std::abs(w) < 0.25) ++out;
  }
  return in > 0 && in >= out;
}

/// Each cell's sides into shells, the regions (bounded cells, without the
/// empty cavities), the cavity walls of each region, the interfaces
inline Status assembly_regions(Assembly& A, const std::vector<std::size_t>& side_root) {
  std::map<std::size_t, std::vector<std::size_t>> by_root;
  for (std::size_t s = 0; s < side_root.size(); ++s) by_root[side_root[s]].push_back(s);
  std::size_t parts = 0;
  const std::vector<std::size_t> part_of = assembly_components(A, parts);
  std::vector<Assembly_shell> shells;
  std::vector<int> shell_of_side(side_root.size(), -1);
  for (const auto& kv : by_root) {  // in the order of their first side
    for (std::size_t s : kv.second) shell_of_side[s] = int(shells.size());
    shells.push_back(assembly_shell_surface(A, kv.second));
    shells.back().component = part_of[kv.second.front() / 2];
  }
  // the quads of a part as given: a closed part whose quads face into it
  // (negative volume) and that lies in a region is an empty cavity
  std::vector<double> given6(parts, 0.0);
  std::vector<std::size_t> part_shells(parts, 0);
  for (const Assembly_shell& sh : shells) ++part_shells[sh.component];
  for (std::size_t q = 0; q < A.complex.quads.size(); ++q) {
    const auto& Q = A.complex.quads[q];
    const Point_3d& a = A.complex.points[std::size_t(Q[0])];
    for (int t = 1; t < 3; ++t)
      given6[part_of[q]] += det3(a, A.complex.points[std::size_t(Q[std::size_t(t)])],
                                 A.complex.points[std::size_t(Q[std::size_t(t + 1)])]);
  }
  // the outside of each part lies in the smallest bounded cell of another part around it
  std::vector<int> container(shells.size(), -1);
  for (std::size_t i = 0; i < shells.size(); ++i) {
    if (shells[i].volume6 >= 0) continue;
    double best = HUGE_VAL;
    for (std::size_t j = 0; j < shells.size(); ++j)
      if (shells[j].volume6 > 0 && shells[j].component != shells[i].component && shells[j].volume6 < best &&
          assembly_inside(shells[i], shells[j])) {
        best = shells[j].volume6;
        container[i] = int(j);
      }
  }
  // the bounded cells; a closed manifold part (two shells) in a region, given
  // facing into itself, is an empty cavity
  std::vector<int> region_of_shell(shells.size(), -1);
  for (std::size_t i = 0; i < shells.size(); ++i) {
    if (shells[i].volume6 <= 0) continue;
    const std::size_t part = shells[i].component;
    bool empty = false;
    for (std::size_t j = 0; j < shells.size() && !empty; ++j)
      empty = shells[j].component == part && shells[j].volume6 < 0 && container[j] >= 0 && part_shells[part] == 2 &&
              given6[part] < 0;
    if (empty) {
      ++A.empty_cavities;
      continue;
    }
    region_of_shell[i] = int(A.regions.size());
    Assembly_region r;
    r.surface = shells[i].surface;
    r.nodes = shells[i].nodes;
    r.faces = shells[i].faces;
    r.outer_quads = r.surface.quads.size();
    r.volume = shells[i].volume6 / 6;
    A.regions.push_back(std::move(r));
  }
  if (A.regions.empty()) return Error(Error_kind::cannot_mesh, "the complex bounds no region");
  // the cavity walls: the outside of each part inside a region
  for (std::size_t i = 0; i < shells.size(); ++i) {
    if (shells[i].volume6 >= 0 || container[i] < 0) continue;
    const int r = region_of_shell[std::size_t(container[i])];
    if (r < 0) continue;  // inside an empty cavity: a region of its own, with no cavity around it to mesh
    region_of_shell[i] = r;
    Assembly_region& R = A.regions[std::size_t(r)];
    const int off = int(R.surface.points.size());
    R.surface.points.insert(R.surface.points.end(), shells[i].surface.points.begin(), shells[i].surface.points.end());
    R.nodes.insert(R.nodes.end(), shells[i].nodes.begin(), shells[i].nodes.end());
    for (auto q : shells[i].surface.quads) {
      for (int& v : q) v += off;
      R.surface.quads.push_back(q);
    }
    R.faces.insert(R.faces.end(), shells[i].faces.begin(), shells[i].faces.end());
    R.cavity_quads.push_back(shells[i].faces.size());
    R.volume += shells[i].volume6 / 6;
  }
  // the regions on the two sides of each quad, and the interfaces
  A.face_regions.assign(A.complex.quads.size(), {{-1, -1}});
  std::map<std::pair<int, int>, std::size_t> interface_of;
  for (std::size_t q = 0; q < A.complex.quads.size(); ++q) {
    const int a = region_of_shell[std::size_t(shell_of_side[2 * q])];
    const int b = region_of_shell[std::size_t(shell_of_side[2 * q + 1])];
    A.face_regions[q] = {{a, b}};
    if (a >= 0 && a == b)
      return Error(Error_kind::non_manifold_edge, "face " + std::to_string(q) + " has region " +
                                                      std::to_string(a + 1) +
                                                      " on both sides: a quad inside a region bounds nothing");
    if (a < 0 || b < 0) continue;
    const auto key = std::make_pair((std::min)(a, b), (std::max)(a, b));
    const auto ins = interface_of.emplace(key, A.interfaces.size());
    if (ins.second) A.interfaces.push_back(Assembly_interface{key.first, key.second, {}});
    A.interfaces[ins.first->second].faces.push_back(q);
  }
  return Status();
}

/// Region `R` as a solid: its outer shell and its cavity walls, each
/// validated on its own (`validate_surface()`, handles allowed), as the
/// `Solid_decomposition` that `make_hex_meshes()` meshes
inline Result<Solid_decomposition> assembly_region_shells(const Assembly_region& R) {
  Solid_decomposition d;
  d.solids.push_back(Solid{0, {}});
  std::size_t first = 0;
  for (std::size_t k = 0; k <= R.cavity_quads.size(); ++k) {
    const std::size_t count = k == 0 ? R.outer_quads : R.cavity_quads[k - 1];
    Polygon_soup own;
    std::unordered_map<int, long long> local;
    Shell sh;
    for (std::size_t i = first; i < first + count; ++i) {
      std::vector<long long> f;
      for (int v : R.surface.quads[i]) {
        const auto ins = local.emplace(v, static_cast<long long>(own.points.size()));
        if (ins.second) own.points.push_back(R.surface.points[std::size_t(v)]);
        f.push_back(ins.first->second);
      }
      own.faces.push_back(std::move(f));
      sh.faces.push_back(R.faces[i]);
    }
    first += count;
    Validation_options vo;
    vo.allow_handles = true;
    vo.repair_orientation = false;  // oriented by the cell already
    Result<Validated_surface> v = validate_surface(own, vo);
    if (!v)
      return Error(v.error().kind, (k == 0 ? std::string("its outer shell: ")
                                           : "the wall of its cavity " + std::to_string(k) + ": ") +
                                       v.error().message);
    sh.surface = v.value().surface;
    sh.report = v.value().report;
    sh.input_volume = sh.report.enclosed_volume;
    sh.role = k == 0 ? Shell::outer : Shell::cavity;
    sh.solid = 0;
    sh.depth = k == 0 ? 0 : 1;
    sh.parent = k == 0 ? -1 : 0;
    if (k > 0) d.solids[0].cavities.push_back(int(k));
    d.shells.push_back(std::move(sh));
  }
  return d;
}

}  // namespace internal

namespace internal {
/// The quads of the complex with a region on one side only, oriented
/// outward of that region
inline Quad_surface assembly_boundary(const Assembly& A) {
  Quad_surface b;
  b.points = A.complex.points;
  for (std::size_t q = 0; q < A.complex.quads.size(); ++q) {
    const std::array<int, 2>& fr = A.face_regions[q];
    if ((fr[0] >= 0) == (fr[1] >= 0)) continue;
    std::array<int, 4> Q = A.complex.quads[q];
    if (fr[0] >= 0) std::reverse(Q.begin(), Q.end());  // the region is on the normal's side
    b.quads.push_back(Q);
  }
  return b;
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// True when `decompose_into_solids()` refused an input with `e` because it
/// is an assembly: edges where three or more quads meet
/// (`Error_kind::non_manifold_edge`), or a closed part inside a solid and
/// oriented like it (an inclusion). Such an input goes to
/// `decompose_assembly()`, as the `whisker_weave` program does.
inline bool is_assembly_input(const Error& e) {
  return e.kind == Error_kind::non_manifold_edge || e.kind == Error_kind::inclusion;
}

/// \ingroup PkgWhiskerWeavingRef
/// Finds the regions of a quad surface complex: the bounded cells of the
/// complement of its quads. The quads around each edge are sorted by angle
/// about it; two consecutive ones bound the same cell, which splits the
/// quads' sides into closed shells. A shell that encloses its cell is the
/// outer boundary of a region; the outside of a part that lies inside a
/// region (a part in potting) is a cavity wall of that region. A closed part
/// whose quads all face into it and that lies inside a region is an empty
/// cavity, not a region (as in `decompose_into_solids()`); otherwise the
/// orientation of the input does not matter.
///
/// Returns `Error_kind::non_quad_face`, `index_out_of_range`,
/// `non_finite_coordinate`, `degenerate_quad` (a vertex used twice),
/// `non_manifold_edge` (a quad listed twice, a quad with one region on both
/// sides, parts touching along an edge without sharing a face there: an edge
/// of the outer boundary in four quads), `non_manifold_vertex` (two vertices
/// at one point),
/// `open_boundary` (an edge of one quad), naming the face or vertex of the
/// input, or an error naming the region whose boundary `validate_surface()`
/// refuses.
inline Result<Assembly> decompose_assembly(const Polygon_soup& soup) {
  Result<Assembly> built = internal::assembly_complex(soup);
  if (!built) return built.error();
  Assembly A = std::move(built.value());
  auto edges = internal::assembly_edges(A);
  if (!edges) return edges.error();
  for (const auto& e : edges.value()) A.non_manifold_edges += e.second.size() > 2 ? 1 : 0;
  const Status st = internal::assembly_regions(A, internal::assembly_side_shells(A, edges.value()));
  if (!st.ok()) return Error(st.kind, st.message);
  // the outer boundary of the regions must be a manifold: parts that touch
  // along an edge without sharing a face there (two cubes glued along an
  // edge) make one hex mesh with an edge in four boundary quads
  {
    std::map<std::pair<int, int>, int> uses;
    for (const auto& q : internal::assembly_boundary(A).quads)
      for (int c = 0; c < 4; ++c) {
        const int u = q[std::size_t(c)], v = q[std::size_t((c + 1) % 4)];
        ++uses[std::make_pair((std::min)(u, v), (std::max)(u, v))];
      }
    for (const auto& e : uses)
      if (e.second != 2)
        return Error(Error_kind::non_manifold_edge,
                     "the edge between vertices " + std::to_string(A.input_vertex[std::size_t(e.first.first)]) +
                         " and " + std::to_string(A.input_vertex[std::size_t(e.first.second)]) + " is in " +
                         std::to_string(e.second) +
                         " quads of the outer boundary (non-manifold): parts touch along it without sharing a "
                         "face there");
  }
  // every shell of every region must be a closed oriented surface on its own
  for (std::size_t r = 0; r < A.regions.size(); ++r) {
    Result<Solid_decomposition> d = internal::assembly_region_shells(A.regions[r]);
    if (!d) return Error(d.error().kind, "region " + std::to_string(r + 1) + ": " + d.error().message);
  }
  A.notes.push_back(std::to_string(A.regions.size()) + " regions, " + std::to_string(A.interfaces.size()) +
                    " interfaces, " + std::to_string(A.non_manifold_edges) + " edges where three or more quads meet");
  return A;
}

namespace internal {
/// `A` with its regions renumbered: new region `i` is `A`'s region `old_of[i]`
inline void assembly_renumber_regions(Assembly& A, const std::vector<int>& old_of) {
  std::vector<int> new_of(old_of.size());
  for (std::size_t i = 0; i < old_of.size(); ++i) new_of[std::size_t(old_of[i])] = int(i);
  std::vector<Assembly_region> regions;
  for (int o : old_of) regions.push_back(std::move(A.regions[std::size_t(o)]));
  A.regions = std::move(regions);
  for (auto& fr : A.face_regions)
    for (int& r : fr)
      if (r >= 0) r = new_of[std::size_t(r)];
  for (Assembly_interface& i : A.interfaces) {
    i.a = new_of[std::size_t(i.a)];
    i.b = new_of[std::size_t(i.b)];
    if (i.a > i.b) std::swap(i.a, i.b);
  }
  std::stable_sort(A.interfaces.begin(), A.interfaces.end(), [](const Assembly_interface& x, const Assembly_interface& y) {
    return std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Makes the loops of every region of `assembly` simple (paper §3, as
/// `simplify_loops()` does for one surface), changing each interface in
/// the same way for the two regions on its sides, so that the regions can
/// then be meshed with their surfaces fixed and still match node for node.
///
/// The regions' boundaries are put side by side as one surface of several
/// components (one copy of each interface quad per region). The quads of an
/// interface are frozen: a self-intersection on one is collapsed only
/// together with its twin on the other region's copy (mirrored, as the two
/// copies of a cut disc of a handlebody, handles.h); the nodes shared by
/// regions never move otherwise, and nodes in three or more regions never
/// move. The quads no other region shares (the outer boundary) are
/// simplified freely. The result is decomposed again (`decompose_assembly()`)
/// with the regions in the order of `assembly`'s; a vertex of `assembly` kept
/// in place keeps its coordinates bit for bit.
///
/// `report` (when given) receives the simplification of the union. An
/// assembly whose loops are all simple (and without nodes in only two quads)
/// comes back unchanged (`report->modified` false). Fails (`cannot_mesh`)
/// when a self-intersection cannot be removed that way (for example one on
/// an interface quad whose twin collapse would break the other region).
inline Result<Assembly> simplify_assembly_loops(const Assembly& assembly, const Simplify_options& options = {},
                                                Simplify_report* report = nullptr) {
  const std::size_t V = assembly.complex.points.size();
  const Coordinate_frame frame = unit_frame(assembly.complex);
  // the union: one component per shell of every region
  Quad_surface U;
  std::vector<int> vertex_of, region_of_node;
  int shells = 0;
  for (std::size_t r = 0; r < assembly.regions.size(); ++r) {
    const Assembly_region& R = assembly.regions[r];
    const int off = int(U.points.size());
    for (std::size_t i = 0; i < R.surface.points.size(); ++i) {
      U.points.push_back(frame.to_internal(R.surface.points[i]));
      vertex_of.push_back(R.nodes[i]);
      region_of_node.push_back(int(r));
    }
    for (std::size_t i = 0; i < R.surface.quads.size(); ++i) {
      std::array<int, 4> q = R.surface.quads[i];
      for (int& v : q) v += off;
      U.quads.push_back(q);
    }
    shells += 1 + int(R.cavity_quads.size());
  }
  const std::vector<Point_3d> start = U.points;
  // the copies of each complex vertex; frozen: a vertex of two regions or more
  std::vector<std::vector<int>> copies(V);
  for (std::size_t u = 0; u < vertex_of.size(); ++u) copies[std::size_t(vertex_of[u])].push_back(int(u));
  std::vector<char> frozen(U.points.size(), 0);
  std::vector<std::pair<int, int>> twins;
  for (std::size_t v = 0; v < V; ++v) {
    const std::vector<int>& c = copies[v];
    if (c.size() < 2) continue;
    for (int u : c) frozen[std::size_t(u)] = 1;
    if (c.size() == 2 && region_of_node[std::size_t(c[0])] != region_of_node[std::size_t(c[1])])
      twins.emplace_back(c[0], c[1]);
  }
  std::vector<std::array<int, 4>> frozen_quads;
  for (std::size_t i = 0, k = 0; i < assembly.regions.size(); ++i) {
    const Assembly_region& R = assembly.regions[i];
    for (std::size_t j = 0; j < R.faces.size(); ++j, ++k) {
      const std::array<int, 2>& fr = assembly.face_regions[R.faces[j]];
      if (fr[0] >= 0 && fr[1] >= 0) frozen_quads.push_back(U.quads[k]);
    }
  }
  internal::Loop_simplifier simplifier(U, options);
  simplifier.expect_components(shells);
  simplifier.allow_handles();  // a region's shells may have through-holes (the parity is checked below)
  simplifier.freeze(frozen, frozen_quads, twins);
  simplifier.allow_mirrored_pillows();
  simplifier.set_node_groups(vertex_of);  // the twin of an interface quad whose corners have no twins
  Result<Simplify_report> run = simplifier.run();
  if (!run)
    return Error(run.error().kind,
                 "simplify_assembly_loops: the regions' loops could not all be made simple with every interface "
                 "changed alike for its two regions (" +
                     run.error().message +
                     "); with --fixed-surface (Make_hex_mesh_options::fixed_surface) each region is meshed with "
                     "its surface as given instead");
  if (report) *report = run.value();
  if (!run.value().modified) return assembly;
  // the soup of the simplified complex: the complex vertices first (a
  // frozen one that did not move keeps its coordinates), then the new nodes
  const std::vector<int>& node_map = simplifier.node_map();
  Polygon_soup soup;
  soup.points = assembly.complex.points;
  std::vector<long long> id(U.points.size(), -1);  // final node -> soup vertex
  for (std::size_t u = 0; u < node_map.size(); ++u) {
    const int f = node_map[u];
    if (f < 0) continue;
    const bool moved = !(U.points[std::size_t(f)] == start[u]);
    if (frozen[u]) {
      const std::size_t v = std::size_t(vertex_of[u]);
      id[std::size_t(f)] = static_cast<long long>(v);
      if (moved) soup.points[v] = frame.to_user(U.points[std::size_t(f)]);
    } else if (!moved) {
      // a vertex of one region only, in place
      id[std::size_t(f)] = static_cast<long long>(vertex_of[u]);
    }
  }
  // the other nodes are new (a node a pillow made) or moved: one vertex per
  // point, since the twin copies that a mirrored pillow makes on an
  // interface are placed alike, bit for bit (and two vertices at one point
  // would not be a valid complex)
  std::unordered_map<std::array<std::uint64_t, 3>, long long, internal::Point_bits_hash> new_at;
  for (std::size_t f = 0; f < U.points.size(); ++f)
    if (id[f] < 0) {
      const auto ins = new_at.emplace(internal::point_bits(U.points[f]), static_cast<long long>(soup.points.size()));
      if (ins.second) soup.points.push_back(frame.to_user(U.points[f]));
      id[f] = ins.first->second;
    }
  // every quad once (an interface's two copies are one quad), and the
  // regions whose boundary has it
  std::map<std::array<long long, 4>, std::size_t> face_of;
  std::vector<std::vector<int>> regions_of_face;
  // the region of each final node: of its input node, or (a node a pillow
  // made) of the nodes it shares a quad with, component by component
  std::vector<int> region_of_final(U.points.size(), -1);
  for (std::size_t u = 0; u < node_map.size(); ++u)
    if (node_map[u] >= 0) region_of_final[std::size_t(node_map[u])] = region_of_node[u];
  for (bool changed = true; changed;) {
    changed = false;
    for (const std::array<int, 4>& q : U.quads) {
      int region = -1;
      for (int v : q) region = (std::max)(region, region_of_final[std::size_t(v)]);
      if (region < 0) continue;
      for (int v : q)
        if (region_of_final[std::size_t(v)] < 0) {
          region_of_final[std::size_t(v)] = region;
          changed = true;
        }
    }
  }
  for (const std::array<int, 4>& q : U.quads) {
    std::vector<long long> f;
    int region = -1;
    for (int v : q) {
      f.push_back(id[std::size_t(v)]);
      if (region < 0) region = region_of_final[std::size_t(v)];
    }
    std::array<long long, 4> key{{f[0], f[1], f[2], f[3]}};
    std::sort(key.begin(), key.end());
    const auto ins = face_of.emplace(key, soup.faces.size());
    if (ins.second) {
      soup.faces.push_back(std::move(f));
      regions_of_face.emplace_back();
    }
    regions_of_face[ins.first->second].push_back(region);
  }
  Result<Assembly> again = decompose_assembly(soup);
  if (!again)
    return Error(again.error().kind, "simplify_assembly_loops: the simplified complex: " + again.error().message);
  Assembly B = std::move(again.value());
  if (B.regions.size() != assembly.regions.size())
    return Error(Error_kind::internal, "simplify_assembly_loops: the simplified complex has " +
                                           std::to_string(B.regions.size()) + " regions, not " +
                                           std::to_string(assembly.regions.size()));
  // each new region is the old region whose boundary had all its quads (a
  // part in potting: the regions of its quads are its own and the
  // potting's, which the potting's other quads tell apart)
  std::vector<std::vector<int>> candidates(B.regions.size());
  for (std::size_t i = 0; i < B.regions.size(); ++i) {
    bool first = true;
    for (std::size_t f : B.regions[i].faces) {
      std::vector<int> has = regions_of_face[f];
      std::sort(has.begin(), has.end());
      has.erase(std::unique(has.begin(), has.end()), has.end());
      if (first) {
        candidates[i] = has;
        first = false;
      } else {
        std::vector<int> both;
        std::set_intersection(candidates[i].begin(), candidates[i].end(), has.begin(), has.end(),
                              std::back_inserter(both));
        candidates[i].swap(both);
      }
    }
  }
  std::vector<int> old_of(B.regions.size(), -1);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < B.regions.size(); ++i) {
      if (old_of[i] >= 0 || candidates[i].size() != 1) continue;
      const int o = candidates[i].front();
      old_of[i] = o;
      progress = true;
      for (std::size_t j = 0; j < B.regions.size(); ++j)
        if (old_of[j] < 0) candidates[j].erase(std::remove(candidates[j].begin(), candidates[j].end(), o), candidates[j].end());
    }
  }
  for (std::size_t i = 0; i < B.regions.size(); ++i)
    if (old_of[i] < 0)
      return Error(Error_kind::internal, "simplify_assembly_loops: region " + std::to_string(i + 1) +
                                             " of the simplified complex matches no region of the input");
  std::vector<int> order(old_of.size());
  for (std::size_t i = 0; i < old_of.size(); ++i) order[std::size_t(old_of[i])] = int(i);
  internal::assembly_renumber_regions(B, order);
  for (std::size_t r = 0; r < B.regions.size(); ++r)
    if (B.regions[r].surface.quads.size() % 2 != 0)
      return Error(Error_kind::internal, "simplify_assembly_loops: region " + std::to_string(r + 1) +
                                             " has an odd quad count after the simplification");
  B.notes.push_back("loop simplification: " + std::to_string(run.value().self_intersection_quads_before) +
                    " self-intersection quads, " + std::to_string(run.value().collapsed) + " collapsed, " +
                    std::to_string(run.value().pillowed_quads) + " quads pillowed; " +
                    std::to_string(assembly.complex.quads.size()) + " -> " + std::to_string(B.complex.quads.size()) +
                    " quads");
  return B;
}

/// \ingroup PkgWhiskerWeavingRef
/// The result of `make_hex_mesh_of_assembly()`.
struct Assembly_mesh_result {
  /// the regions' meshes joined: the complex vertices first (in
  /// `Assembly::complex` order), then each region's interior nodes; the
  /// nodes of an interface are shared by the hexes of both regions;
  /// `mesh.block[h]` is 1 + the region of hex h
  Hex_mesh mesh;
  /// the complex's outer boundary (the quads with a region on one side
  /// only), oriented outward of the regions: the boundary of `mesh`
  Quad_surface boundary;
  /// each region's result (its `mesh` moved into `mesh` and left empty)
  std::vector<Make_hex_mesh_result> regions;
  /// the first hex of each region in `mesh`
  std::vector<std::size_t> first_hex;
  /// the scaled Jacobians of all hexes
  Quality_report quality;
  /// `check_hex_mesh(mesh, &boundary)`: with the regions' own checks, a
  /// valid mesh is one whose every region is valid and whose interfaces
  /// match node for node
  Validity_report validity;
  /// every region's mesh is valid and so is the joined mesh
  bool valid = false;
  /// the assembly meshed: the input's, or its copy whose loops
  /// `simplify_assembly_loops()` made simple (`simplify.modified`); its
  /// complex is the surface complex the mesh conforms to
  Assembly assembly;
  /// the loop simplification of the regions (not run with
  /// `Make_hex_mesh_options::fixed_surface`)
  Simplify_report simplify;
};


/// \ingroup PkgWhiskerWeavingRef
/// Meshes every region of `input` (`decompose_assembly()`) so that the
/// meshes of two regions match node for node on the interface between them.
/// Unless `Make_hex_mesh_options::fixed_surface` is set, the regions' loops
/// are first made simple together (`simplify_assembly_loops()`: each
/// interface changed alike for its two regions; `result.assembly` is the
/// complex as meshed, `result.simplify` what was done). Then every region
/// is meshed with its surface kept exactly (`fixed_surface` is forced), the
/// regions in parallel on `options.finish.threads` threads
/// (`make_hex_meshes()`), and the meshes are joined on the complex's vertices
/// (a boundary node of a region's mesh is the complex vertex at the same
/// point, bit for bit). The mesh does not depend on the number of threads.
///
/// Returns an error when the loops cannot be made simple that way, or
/// naming the region when one cannot be meshed with its surface fixed (with
/// `fixed_surface`: a region whose loops self-intersect goes through the
/// paired-element layer, paper §7, which may fail; a region with a node in
/// only two of its quads).
template <class WeavingPolicy>
Result<Assembly_mesh_result> make_hex_mesh_of_assembly(const Assembly& input, const WeavingPolicy& policy,
                                                       const Make_hex_mesh_options& options = {}) {
  Assembly_mesh_result r;
  // the regions' loops made simple first, each interface alike for its two
  // regions (unless the surface is to be kept)
  if (options.fixed_surface) {
    r.assembly = input;
  } else {
    Result<Assembly> simple = simplify_assembly_loops(input, options.simplify, &r.simplify);
    if (!simple) return simple.error();
    r.assembly = std::move(simple.value());
  }
  const Assembly& assembly = r.assembly;
  // one decomposition with a solid per region
  Solid_decomposition d;
  for (std::size_t r = 0; r < assembly.regions.size(); ++r) {
    Result<Solid_decomposition> one = internal::assembly_region_shells(assembly.regions[r]);
    if (!one) return Error(one.error().kind, "region " + std::to_string(r + 1) + ": " + one.error().message);
    Solid s;
    const int off = int(d.shells.size());
    for (Shell& sh : one.value().shells) {
      sh.solid = int(r);
      if (sh.parent >= 0) sh.parent += off;
      d.shells.push_back(std::move(sh));
    }
    s.outer = off;
    for (int c : one.value().solids[0].cavities) s.cavities.push_back(c + off);
    d.solids.push_back(s);
  }
  Make_hex_mesh_options o = options;
  o.fixed_surface = true;
  Result<Make_hex_meshes_result> m = make_hex_meshes(d, policy, o);
  if (!m) {
    std::string msg = m.error().message;
    if (msg.compare(0, 6, "solid ") == 0) msg = "region " + msg.substr(6);
    return Error(m.error().kind, msg);
  }
  Make_hex_meshes_result& M = m.value();
  r.boundary = internal::assembly_boundary(assembly);
  // the joined nodes: the complex's vertices, then the regions' interior nodes
  std::unordered_map<std::array<std::uint64_t, 3>, int, internal::Point_bits_hash> vertex_at;
  for (std::size_t v = 0; v < assembly.complex.points.size(); ++v)
    vertex_at.emplace(internal::point_bits(assembly.complex.points[v]), int(v));
  r.mesh.points = assembly.complex.points;
  r.mesh.on_surface.assign(r.mesh.points.size(), 1);
  std::vector<int> node(M.mesh.points.size());
  for (std::size_t i = 0; i < M.mesh.points.size(); ++i) {
    const auto it = vertex_at.find(internal::point_bits(M.mesh.points[i]));
    if (it != vertex_at.end()) {
      node[i] = it->second;
    } else {
      node[i] = int(r.mesh.points.size());
      r.mesh.points.push_back(M.mesh.points[i]);
      r.mesh.on_surface.push_back(0);
    }
  }
  for (auto h : M.mesh.hexes) {
    for (int& v : h) v = node[std::size_t(v)];
    r.mesh.hexes.push_back(h);
  }
  r.mesh.block = M.mesh.block;
  r.mesh.origin = M.mesh.origin;
  r.first_hex = M.first_hex;
  r.quality = M.quality;
  r.regions = std::move(M.solids);
  r.validity = check_hex_mesh(r.mesh, &r.boundary, false);
  r.valid = M.valid && r.validity.valid;
  return r;
}

/// \ingroup PkgWhiskerWeavingRef
/// `make_hex_mesh_of_assembly()` with the default policy.
inline Result<Assembly_mesh_result> make_hex_mesh_of_assembly(const Assembly& assembly,
                                                              const Make_hex_mesh_options& options = {}) {
  return make_hex_mesh_of_assembly(assembly, Default_weaving_policy(), options);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
