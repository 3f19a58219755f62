// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_HEX_MESH_VALIDITY_H
#define CGAL_WHISKER_WEAVING_HEX_MESH_VALIDITY_H

/// \file hex_mesh_validity.h
/// Topological and geometric validity of an all-hex mesh: the checks of the
/// independent checker `hexcheck.py`, in C++.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/defect_counts.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <unordered_set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// The result of `check_hex_mesh()`: the verdict, the problems in words and,
/// in the `Defect_counts` it derives from, one count per kind of problem
/// (all kinds but the §5 `through_cells` and `boundary_dihedral`, which are
/// not problems here and stay 0; see `Defect_counts` for each kind and how
/// `check_hex_mesh()` counts it). The geometric counts (`inverted_hexes`,
/// `inconsistently_oriented_faces`) are counted also when `topology_only`.
struct Validity_report : Defect_counts {
  /// true when no problem was found
  bool valid = true;
  /// one message per problem (at most a few per kind, then a count), naming hex indices
  std::vector<std::string> problems;
  /// V - E + F - H of the cell complex (V counts the nodes used by hexes); 1 for a ball
  long euler_characteristic = 0;
  /// the Euler characteristic the mesh must have: half that of the surface
  /// given to `check_hex_mesh()` (else of the mesh's boundary); 1 for a
  /// ball, 1 - g for a handlebody of genus g, summed over the solids
  long solid_euler_characteristic = 1;
  /// V - E + F of the boundary quads; 2 for a sphere
  long boundary_euler_characteristic = 0;
  /// faces in exactly one hex
  std::size_t boundary_quads = 0;
  /// faces in exactly two hexes
  std::size_t interior_faces = 0;
  /// nodes used by no hex (reported, not a problem)
  std::size_t unused_nodes = 0;
  /// minimum scaled Jacobian (Verdict), 0 when there is no hex
  double sj_min = 0;
};

namespace internal {

struct Validity_problem_log {
  Validity_report* rep;
  std::map<std::string, std::size_t> counts;
  static constexpr std::size_t max_examples = 5;
  void add(const std::string& kind, const std::string& msg) {
    rep->valid = false;
    if (++counts[kind] <= max_examples) rep->problems.push_back(msg);
  }
  void finish() {
    for (const auto& kc : counts)
      if (kc.second > max_examples)
        rep->problems.push_back(kind_summary(kc.first, kc.second));
    // the counts of the problems one per entity (the others are set by
    // their checks: conformity and geometry count also what is no problem)
    rep->non_distinct_sup_cells = count_of("hex_with_repeated_node");
    rep->duplicate_hexes = count_of("duplicate_hexes");
    rep->faces_in_more_than_two_hexes = count_of("face_in_more_than_two_hexes");
    rep->non_simplicial_meets = count_of("hexes_meet_not_in_a_common_vertex_edge_or_face");
    rep->edge_rings_not_a_cycle_or_path = count_of("edge_ring_not_a_cycle_or_path");
    rep->boundary_edges_not_in_two_boundary_quads = count_of("boundary_edge_not_in_two_boundary_quads");
  }
  std::size_t count_of(const std::string& kind) const {
    const auto it = counts.find(kind);
    return it == counts.end() ? 0 : it->second;
  }
  static std::string kind_summary(const std::string& kind, std::size_t n) {
    return "... " + std::to_string(n - max_examples) + " more of kind '" + kind + "' (" +
           std::to_string(n) + " in all)";
  }
};

/// The Euler characteristic of the solid a closed surface bounds: half the
/// surface's (V - E + F over its used nodes, edges and quads): 1 for a
/// sphere, 0 for a torus, 1 - g for genus g, summed over components.
inline long solid_euler_characteristic(const std::vector<std::array<int, 4>>& quads, std::size_t nodes) {
  std::vector<char> used(nodes, 0);
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(2 * quads.size() + 16);
  long V = 0;
  for (const auto& q : quads)
    for (int i = 0; i < 4; ++i) {
      if (q[i] >= 0 && std::size_t(q[i]) < nodes && !used[std::size_t(q[i])]) {
        used[std::size_t(q[i])] = 1;
        ++V;
      }
      edges.insert(edge_key(q[i], q[(i + 1) % 4]));
    }
  const long chi = V - static_cast<long>(edges.size()) + static_cast<long>(quads.size());
  return chi / 2;
}

// true when quads a and b (same node set) have the same cyclic orientation
inline bool validity_same_orientation(const std::array<int, 4>& a, const std::array<int, 4>& b) {
  for (int s = 0; s < 4; ++s) {
    if (b[s] != a[0]) continue;
    return b[(s + 1) % 4] == a[1];
  }
  return false;
}

inline std::string validity_hex_name(std::size_t h) { return "hex " + std::to_string(h); }

/// What the stages of `check_hex_mesh()` find of the mesh's faces and
/// edges, passed from stage to stage.
struct Hex_mesh_incidences {
  std::vector<std::array<int, 8>> sorted_hex;  ///< each hex's nodes, sorted
  /// per face: its (hex, local face) uses
  std::vector<std::vector<std::pair<std::size_t, int>>> face_hexes;
  std::vector<std::array<std::size_t, 6>> hex_face;  ///< per hex: its faces
  std::vector<std::size_t> fcount;                   ///< per face: the number of its hexes
  std::vector<std::array<int, 4>> boundary;          ///< the faces of one hex, as that hex lists them
  std::unordered_map<std::uint64_t, std::size_t> edge_id;  ///< `edge_key()` -> edge
  std::vector<std::size_t> edge_hex_incidences;            ///< per edge: the number of its hexes
  std::vector<std::array<std::size_t, 12>> hex_edge;       ///< per hex: its edges
};

/// Indices: every hex's node indices in range. The other checks index the
/// nodes with them, so `check_hex_mesh()` stops when this fails (false).
inline bool check_hex_node_indices(const Hex_mesh& mesh, Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  const std::size_t N = mesh.points.size();
  bool indices_ok = true;
  for (std::size_t h = 0; h < H; ++h)
    for (int i = 0; i < 8; ++i)
      if (mesh.hexes[h][i] < 0 || static_cast<std::size_t>(mesh.hexes[h][i]) >= N) {
        log.add("node_index_out_of_range", validity_hex_name(h) + " refers to node " +
                                               std::to_string(mesh.hexes[h][i]) + " at corner " +
                                               std::to_string(i) + ", but there are " +
                                               std::to_string(N) + " nodes");
        indices_ok = false;
      }
  return indices_ok;
}

/// Coordinates: every node's finite.
inline void check_hex_node_coordinates(const Hex_mesh& mesh, Validity_problem_log& log) {
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.points[v][k])) {
        log.add("non_finite_coordinate", "node " + std::to_string(v) + " has a non-finite coordinate");
        break;
      }
}

/// Distinct nodes: 8 per hex, and no two hexes on the same nodes; sets
/// `inc.sorted_hex`.
inline void check_distinct_hex_nodes(const Hex_mesh& mesh, Hex_mesh_incidences& inc, Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  std::vector<std::array<int, 8>>& sorted_hex = inc.sorted_hex;
  sorted_hex.resize(H);
  for (std::size_t h = 0; h < H; ++h) {
    sorted_hex[h] = mesh.hexes[h];
    std::sort(sorted_hex[h].begin(), sorted_hex[h].end());
    for (int i = 0; i + 1 < 8; ++i)
      if (sorted_hex[h][i] == sorted_hex[h][i + 1]) {
        log.add("hex_with_repeated_node",
                validity_hex_name(h) + " has node " + std::to_string(sorted_hex[h][i]) + " more than once");
        break;
      }
  }
  std::unordered_map<std::array<int, 8>, std::size_t, Index_array_hash> seen;
  seen.reserve(H + 16);
  for (std::size_t h = 0; h < H; ++h) {
    auto ins = seen.emplace(sorted_hex[h], h);
    if (!ins.second)
      log.add("duplicate_hexes", validity_hex_name(h) + " has the same nodes as " + validity_hex_name(ins.first->second));
  }
}

/// Faces: every face in one (boundary) or two (interior) hexes, and an
/// interior face seen by its two hexes with opposite orientations (else one
/// is flipped; a problem unless `topology_only`, counted anyway). Sets the
/// faces of `inc` and counts the boundary and interior faces in `rep`.
inline void check_hex_faces(const Hex_mesh& mesh, bool topology_only, Hex_mesh_incidences& inc,
                            Validity_report& rep, Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  std::unordered_map<std::array<int, 4>, std::size_t, Index_array_hash> face_id;
  face_id.reserve(3 * H + 16);
  auto& face_hexes = inc.face_hexes;  // (hex, local face)
  inc.hex_face.resize(H);
  for (std::size_t h = 0; h < H; ++h)
    for (int lf = 0; lf < 6; ++lf) {
      auto key = sorted_quad(hex_face_nodes(mesh.hexes[h], lf));
      auto ins = face_id.emplace(key, face_hexes.size());
      if (ins.second) face_hexes.emplace_back();
      face_hexes[ins.first->second].push_back({h, lf});
      inc.hex_face[h][lf] = ins.first->second;
    }
  const std::size_t nfaces = face_hexes.size();
  inc.fcount.resize(nfaces);
  for (std::size_t f = 0; f < nfaces; ++f) {
    const auto& fh = face_hexes[f];
    inc.fcount[f] = fh.size();
    if (fh.size() > 2) {
      std::string m = "a face is shared by " + std::to_string(fh.size()) + " hexes:";
      for (const auto& p : fh) m += " " + std::to_string(p.first);
      log.add("face_in_more_than_two_hexes", m);
    } else if (fh.size() == 1) {
      inc.boundary.push_back(hex_face_nodes(mesh.hexes[fh[0].first], fh[0].second));
    } else {
      ++rep.interior_faces;
      const auto a = hex_face_nodes(mesh.hexes[fh[0].first], fh[0].second);
      const auto b = hex_face_nodes(mesh.hexes[fh[1].first], fh[1].second);
      if (fh[0].first != fh[1].first && validity_same_orientation(a, b)) {
        ++rep.inconsistently_oriented_faces;
        if (!topology_only)
          log.add("inconsistently_oriented_face",
                  validity_hex_name(fh[0].first) + " and " + validity_hex_name(fh[1].first) +
                      " see their common face with the same orientation (one is flipped)");
      }
    }
  }
  rep.boundary_quads = inc.boundary.size();
}

/// Edges: the distinct edges of the hexes and how many hexes hold each
/// (sets the edges of `inc`).
inline void collect_hex_mesh_edges(const Hex_mesh& mesh, Hex_mesh_incidences& inc) {
  const std::size_t H = mesh.hexes.size();
  inc.hex_edge.resize(H);
  for (std::size_t h = 0; h < H; ++h)
    for (int le = 0; le < 12; ++le) {
      const auto& E = hex_edges()[le];
      auto ins = inc.edge_id.emplace(edge_key(mesh.hexes[h][E[0]], mesh.hexes[h][E[1]]),
                                     inc.edge_hex_incidences.size());
      if (ins.second) inc.edge_hex_incidences.push_back(0);
      ++inc.edge_hex_incidences[ins.first->second];
      inc.hex_edge[h][le] = ins.first->second;
    }
}

/// Euler characteristic: V - E + F - H (V over the nodes used by hexes)
/// equal to half that of `surface`, else of the mesh's boundary. Sets it,
/// the expected one and the unused nodes in `rep`.
inline void check_hex_euler_characteristic(const Hex_mesh& mesh, const Quad_surface* surface,
                                           const Hex_mesh_incidences& inc, Validity_report& rep,
                                           Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  const std::size_t N = mesh.points.size();
  std::vector<char> used(N, 0);
  for (const auto& h : mesh.hexes)
    for (int v : h) used[static_cast<std::size_t>(v)] = 1;
  const std::size_t nused = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  rep.unused_nodes = N - nused;
  rep.euler_characteristic =
      static_cast<long>(nused) - static_cast<long>(inc.edge_hex_incidences.size()) +
      static_cast<long>(inc.face_hexes.size()) - static_cast<long>(H);
  // A hex mesh of a solid has half the Euler characteristic of its boundary
  // (1 for a ball, 0 for a solid torus, 1 - g for genus g, 2 for a ball with
  // a cavity): that of the given surface, else of the mesh's own boundary.
  if (!surface) {
    std::vector<std::array<int, 4>> boundary;
    for (std::size_t h = 0; h < H; ++h)
      for (int lf = 0; lf < 6; ++lf)
        if (inc.face_hexes[inc.hex_face[h][lf]].size() == 1) boundary.push_back(hex_face_nodes(mesh.hexes[h], lf));
    rep.solid_euler_characteristic = solid_euler_characteristic(boundary, N);
  } else {
    rep.solid_euler_characteristic = solid_euler_characteristic(surface->quads, surface->points.size());
  }
  if (rep.euler_characteristic != rep.solid_euler_characteristic)
    log.add("euler_characteristic", "the Euler characteristic V-E+F-H is " +
                                        std::to_string(rep.euler_characteristic) + ", not " +
                                        std::to_string(rep.solid_euler_characteristic) +
                                        (surface ? " (half the surface's)" : " (half the boundary's)"));
}

/// How two hexes meet: in one vertex, an edge of both or a face of both
/// (two nodes that are not an edge of both, three, four that are not a face
/// of both, or more are a problem).
inline void check_how_hexes_meet(const Hex_mesh& mesh, const Hex_mesh_incidences& inc, Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  const std::vector<std::array<int, 8>>& sorted_hex = inc.sorted_hex;
  std::vector<std::vector<std::size_t>> node_hexes(mesh.points.size());
  for (std::size_t h = 0; h < H; ++h) {
    const auto& s = sorted_hex[h];
    for (int i = 0; i < 8; ++i)
      if (i == 0 || s[i] != s[i - 1]) node_hexes[static_cast<std::size_t>(s[i])].push_back(h);
  }
  auto shares_edge = [&](std::size_t h, int a, int b) {
    for (const auto& E : hex_edges())
      if (edge_key(mesh.hexes[h][E[0]], mesh.hexes[h][E[1]]) == edge_key(a, b)) return true;
    return false;
  };
  auto shares_face = [&](std::size_t h, const std::array<int, 4>& key) {
    for (int lf = 0; lf < 6; ++lf)
      if (sorted_quad(hex_face_nodes(mesh.hexes[h], lf)) == key) return true;
    return false;
  };
  std::map<std::size_t, std::vector<int>> shared;  // other hex -> common nodes
  for (std::size_t h = 0; h < H; ++h) {
    shared.clear();
    const auto& s = sorted_hex[h];
    for (int i = 0; i < 8; ++i) {
      if (i > 0 && s[i] == s[i - 1]) continue;
      for (std::size_t g : node_hexes[static_cast<std::size_t>(s[i])])
        if (g > h) shared[g].push_back(s[i]);
    }
    for (const auto& gs : shared) {
      const std::size_t g = gs.first;
      const auto& c = gs.second;
      bool bad = false;
      if (c.size() == 3 || c.size() > 4) bad = true;
      else if (c.size() == 2)
        bad = !(shares_edge(h, c[0], c[1]) && shares_edge(g, c[0], c[1]));
      else if (c.size() == 4) {
        std::array<int, 4> key = {{c[0], c[1], c[2], c[3]}};
        key = sorted_quad(key);
        bad = !(shares_face(h, key) && shares_face(g, key));
      }
      if (bad) {
        std::string what = c.size() == 2   ? "2 nodes that are not an edge of both"
                           : c.size() == 4 ? "4 nodes that are not a face of both"
                                           : std::to_string(c.size()) + " nodes";
        log.add("hexes_meet_not_in_a_common_vertex_edge_or_face",
                validity_hex_name(h) + " and " + validity_hex_name(g) + " share " + what +
                    " (they must meet in a common vertex, edge or face)");
      }
    }
  }
}

/// Boundary manifoldness: every edge of the boundary quads in exactly two
/// of them (a closed 2-manifold); sets the boundary's V - E + F in `rep`.
inline void check_boundary_manifold(std::size_t N, const std::vector<std::array<int, 4>>& boundary,
                                    Validity_report& rep, Validity_problem_log& log) {
  if (boundary.empty()) return;
  std::unordered_map<std::uint64_t, std::size_t> bedge_count;
  std::vector<char> bused(N, 0);
  for (const auto& q : boundary)
    for (int i = 0; i < 4; ++i) {
      ++bedge_count[edge_key(q[i], q[(i + 1) % 4])];
      bused[static_cast<std::size_t>(q[i])] = 1;
    }
  for (const auto& ec : bedge_count)
    if (ec.second != 2)
      log.add("boundary_edge_not_in_two_boundary_quads",
              "boundary edge (" + std::to_string(ec.first >> 32) + ", " +
                  std::to_string(ec.first & 0xffffffffu) + ") is in " +
                  std::to_string(ec.second) + " boundary quads, not 2");
  const long bv = static_cast<long>(std::count(bused.begin(), bused.end(), 1));
  rep.boundary_euler_characteristic =
      bv - static_cast<long>(bedge_count.size()) + static_cast<long>(boundary.size());
}

/// Edge rings (hexcheck's criterion): the hexes around every edge form one
/// cycle (no boundary face at the edge, as many interior faces as hexes) or
/// one path (two boundary faces, one interior face fewer than hexes).
inline void check_edge_rings(const Hex_mesh& mesh, const Hex_mesh_incidences& inc, Validity_problem_log& log) {
  const std::size_t H = mesh.hexes.size();
  const std::size_t nedges = inc.edge_hex_incidences.size();
  // distinct faces containing each edge
  std::vector<std::vector<std::size_t>> edge_faces(nedges);
  for (std::size_t h = 0; h < H; ++h)
    for (int lf = 0; lf < 6; ++lf) {
      const auto q = hex_face_nodes(mesh.hexes[h], lf);
      for (int i = 0; i < 4; ++i) {
        auto it = inc.edge_id.find(edge_key(q[i], q[(i + 1) % 4]));
        edge_faces[it->second].push_back(inc.hex_face[h][lf]);
      }
    }
  // an example hex per edge, for messages
  std::vector<std::size_t> edge_example(nedges, 0);
  for (std::size_t h = H; h-- > 0;)
    for (int le = 0; le < 12; ++le) edge_example[inc.hex_edge[h][le]] = h;
  for (const auto& ek : inc.edge_id) {
    const std::size_t e = ek.second;
    auto& fl = edge_faces[e];
    std::sort(fl.begin(), fl.end());
    fl.erase(std::unique(fl.begin(), fl.end()), fl.end());
    std::size_t nb = 0;
    for (std::size_t f : fl)
      if (inc.fcount[f] == 1) ++nb;
    const std::size_t ni = fl.size() - nb;
    const std::size_t nh = inc.edge_hex_incidences[e];
    const bool ok = (nb == 0 && ni == nh) || (nb == 2 && ni + 1 == nh);
    if (!ok)
      log.add("edge_ring_not_a_cycle_or_path",
              "the hexes around edge (" + std::to_string(ek.first >> 32) + ", " +
                  std::to_string(ek.first & 0xffffffffu) + ") of " + validity_hex_name(edge_example[e]) +
                  " are not one cycle or one path");
  }
}

/// Conformity to the surface (by coordinates, like hexcheck.py): the
/// boundary quads and the surface's quads are the same multiset, matched by
/// their corners' coordinates rounded to 1e-7 times the largest extent of
/// the bounding box of both; sets the counts of either side's extra quads
/// in `rep`.
inline void check_conforms_to_surface(const Hex_mesh& mesh, const Quad_surface& surface,
                                      const std::vector<std::array<int, 4>>& boundary, Validity_report& rep,
                                      Validity_problem_log& log) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  auto grow = [&](const Point_3d& p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  };
  for (const auto& p : mesh.points) grow(p);
  for (const auto& p : surface.points) grow(p);
  double scale = 0;
  for (int k = 0; k < 3; ++k) scale = std::max(scale, hi[k] - lo[k]);
  if (!(scale > 0) || !std::isfinite(scale)) scale = 1.0;
  const double tol = 1e-7 * scale;
  using Key = std::array<long long, 3>;
  auto pkey = [&](const Point_3d& p) {
    return Key{{std::llround(p[0] / tol), std::llround(p[1] / tol), std::llround(p[2] / tol)}};
  };
  auto qkey = [&](const std::vector<Point_3d>& pts, const std::array<int, 4>& q) {
    std::array<Key, 4> k;
    for (int i = 0; i < 4; ++i) k[i] = pkey(pts[static_cast<std::size_t>(q[i])]);
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<Key, 4>, long> balance;  // +1 per surface quad, -1 per boundary quad
  bool surface_ok = true;
  for (std::size_t i = 0; i < surface.quads.size(); ++i) {
    const auto& q = surface.quads[i];
    bool in = true;
    for (int v : q)
      if (v < 0 || static_cast<std::size_t>(v) >= surface.points.size()) in = false;
    if (!in) {
      log.add("surface_index_out_of_range",
              "surface quad " + std::to_string(i) + " refers to a missing vertex");
      surface_ok = false;
      continue;
    }
    ++balance[qkey(surface.points, q)];
  }
  for (const auto& q : boundary) --balance[qkey(mesh.points, q)];
  for (const auto& kb : balance) {
    if (kb.second > 0) rep.surface_quads_missing_from_boundary += static_cast<std::size_t>(kb.second);
    if (kb.second < 0) rep.boundary_quads_not_in_surface += static_cast<std::size_t>(-kb.second);
  }
  if (surface_ok && (rep.surface_quads_missing_from_boundary || rep.boundary_quads_not_in_surface))
    log.add("boundary_does_not_conform_to_surface",
            std::to_string(rep.surface_quads_missing_from_boundary) +
                " surface quads are missing from the boundary and " +
                std::to_string(rep.boundary_quads_not_in_surface) +
                " boundary quads are not in the surface (matched by coordinates)");
}

/// Geometry: the minimum scaled Jacobian, and the inverted hexes (a corner
/// Jacobian <= 0 or a scaled Jacobian <= 0; a problem unless
/// `topology_only`, counted anyway), in `rep`.
inline void check_hex_geometry(const Hex_mesh& mesh, bool topology_only, Validity_report& rep,
                               Validity_problem_log& log) {
  rep.sj_min = std::numeric_limits<double>::infinity();
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    const auto p = hex_points(mesh, h);
    const double sj = scaled_jacobian(p);
    rep.sj_min = std::min(rep.sj_min, sj);
    if (is_inverted(p)) {
      ++rep.inverted_hexes;
      if (!topology_only) {
        const auto j = corner_jacobians(p);
        int worst = static_cast<int>(std::min_element(j.begin(), j.end()) - j.begin());
        log.add("inverted_hex", validity_hex_name(h) + " is inverted or degenerate (corner " +
                                    std::to_string(worst) + " Jacobian " + std::to_string(j[worst]) +
                                    ", scaled Jacobian " + std::to_string(sj) + ")");
      }
    }
  }
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Checks that `mesh` is a valid all-hex mesh, with the checks of the
/// independent `hexcheck.py`:
///  - node indices in range, coordinates finite;
///  - 8 distinct nodes per hex, no two hexes with the same node set;
///  - every face shared by one (boundary) or two (interior) hexes;
///  - two hexes meet only in a vertex, an edge of both or a face of both;
///  - the hexes around every edge form one cycle (interior edge) or one path
///    (boundary edge);
///  - the boundary quads form a closed 2-manifold (every boundary edge in
///    exactly two boundary quads);
///  - Euler characteristic V - E + F - H equal to half that of the surface
///    (1 for a ball, 0 for a solid torus; without `surface`, of the mesh's
///    boundary): a hex mesh of a solid has half its boundary's;
///  - when `surface` is given, the boundary quads equal the surface's quads,
///    matched **by node coordinates** as `hexcheck.py` does (coordinates
///    rounded to 1e-7 times the largest extent of the bounding box of both),
///    so node numbering may differ between the surface and the mesh;
///  - unless `topology_only`: no inverted hex (a corner Jacobian <= 0 or a
///    scaled Jacobian <= 0), and no interior face seen with the same
///    orientation by its two hexes (which `hexcheck.py` does not check
///    separately; such a mesh always has an inverted or overlapping hex).
///
/// Problem messages name hex indices; at most 5 messages per kind are kept,
/// followed by a count of the others. The number of problems of each kind is
/// in the report's `Defect_counts` (all of them, not only those with a message).
inline Validity_report check_hex_mesh(const Hex_mesh& mesh, const Quad_surface* surface = nullptr,
                                      bool topology_only = false) {
  using namespace internal;
  Validity_report rep;
  Validity_problem_log log{&rep, {}};

  if (mesh.hexes.empty()) {
    log.add("no_hexes", "the mesh has no hex");
    log.finish();
    return rep;
  }
  // ---- indices and coordinates
  if (!check_hex_node_indices(mesh, log)) {
    log.finish();
    return rep;
  }
  check_hex_node_coordinates(mesh, log);

  Hex_mesh_incidences inc;
  // ---- distinct nodes, duplicate hexes
  check_distinct_hex_nodes(mesh, inc, log);
  // ---- faces
  check_hex_faces(mesh, topology_only, inc, rep, log);
  // ---- edges
  collect_hex_mesh_edges(mesh, inc);
  // ---- Euler characteristic
  check_hex_euler_characteristic(mesh, surface, inc, rep, log);
  // ---- how two hexes meet
  check_how_hexes_meet(mesh, inc, log);
  // ---- boundary manifoldness
  check_boundary_manifold(mesh.points.size(), inc.boundary, rep, log);
  // ---- edge rings (hexcheck's criterion)
  check_edge_rings(mesh, inc, log);
  // ---- conformity to the surface (by coordinates, like hexcheck.py)
  if (surface) check_conforms_to_surface(mesh, *surface, inc.boundary, rep, log);
  // ---- geometry
  check_hex_geometry(mesh, topology_only, rep, log);
  log.finish();
  return rep;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
