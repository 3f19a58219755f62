// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_RESOLVE_DEGENERACIES_H
#define CGAL_WHISKER_WEAVING_RESOLVE_DEGENERACIES_H

/// \file resolve_degeneracies.h
/// From a hex complex to a well-defined hex mesh (paper §5): detectors of
/// the four degeneracies (usable as test oracles) and their removal by
/// pillowing, in the paper's order.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/defect_counts.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/hex_complex.h>
#include <CGAL/Whisker_weaving/internal/progress.h>
#include <CGAL/Whisker_weaving/internal/topology_defects.h>
#include <CGAL/Whisker_weaving/internal/union_find.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/pillow.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// One degeneracy found by a detector: which hexes and nodes. This is one
/// instance of a kind; the number of each kind is counted in
/// `Defect_counts` (the sum of the weights of a detector's details).
struct Degeneracy_detail {
  Degeneracy_kind kind = Degeneracy_kind::through_cell;  ///< which degeneracy this is
  /// the hexes involved: the pair (non-simplicial meet), the hex (the others);
  /// for a through-cell the hexes using the mesh node
  std::vector<int> hexes;
  /// mesh nodes involved: the shared nodes (meet), the repeated nodes
  /// (sup-cell), the mesh node standing for several surface nodes (through-cell)
  std::vector<int> nodes;
  /// through-cell: the surface nodes identified in `nodes[0]`
  std::vector<int> surface_nodes;
  /// through-cell: the surface quads having two of those surface nodes or
  /// more... (i.e. whose nodes are not distinct in the mesh); boundary
  /// dihedral: the two local faces (hex_faces() order) of the hex
  std::vector<int> quads;
  /// boundary dihedral: the dihedral angle in degrees
  double angle = 0;
  /// what was found, in words
  std::string message;
  /// how much it counts: extra identified surface nodes for a through-cell
  /// (as `Defect_counts::through_cells` counts them), 1 otherwise
  std::size_t weight = 1;
};

/// \ingroup PkgWhiskerWeavingRef
/// Sum of the weights of `details`.
inline std::size_t count(const std::vector<Degeneracy_detail>& details) {
  std::size_t n = 0;
  for (const auto& d : details) n += d.weight;
  return n;
}

namespace internal {

inline std::uint64_t rd_directed_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

}  // namespace internal

// ===================================================================== node map

/// \ingroup PkgWhiskerWeavingRef
/// The mesh node of every surface node, reconstructed from the mesh alone
/// with the convention of `weave()`: surface node i is mesh node i when a hex
/// uses it; a surface node used by no hex was identified with another node,
/// found by matching its surface quads (outward) to hex faces (outward)
/// through their known nodes, propagated until every node is known.
/// With `neighbours` (`Weave_result::neighbours`: `-1 - q` for a hex face
/// glued to surface quad q) the quads glued to hex faces are matched exactly
/// first. A node that still cannot be placed is taken as its own mesh node (a
/// surface node used by no hex whose quads are all glued to each other).
/// Returns an error only when the mesh has fewer nodes than the surface.
inline Result<std::vector<int>> surface_node_map(const Hex_mesh& mesh, const Quad_surface& surface,
                                                 const std::vector<std::array<int, 6>>* neighbours) {
  const std::size_t ns = surface.points.size();
  if (mesh.points.size() < ns)
    return Error(Error_kind::internal, "surface_node_map: the mesh has fewer nodes than the surface");
  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& h : mesh.hexes)
    for (int v : h)
      if (v >= 0 && static_cast<std::size_t>(v) < used.size()) used[static_cast<std::size_t>(v)] = 1;
  std::vector<int> map(ns, -1);
  for (std::size_t i = 0; i < ns; ++i)
    if (used[i]) map[i] = static_cast<int>(i);
  // exact: from the gluing of hex faces to surface quads
  if (neighbours && neighbours->size() == mesh.hexes.size()) {
    for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
      for (int lf = 0; lf < 6; ++lf) {
        const int nb = (*neighbours)[h][lf];
        if (nb >= 0 || nb == INT_MIN) continue;
        const std::size_t q = static_cast<std::size_t>(-1 - nb);
        if (q >= surface.quads.size()) continue;
        const auto f = internal::hex_face_nodes(mesh.hexes[h], lf);
        const auto& Q = surface.quads[q];
        for (int s = 0; s < 4; ++s) {
          bool ok = true, any = false;
          for (int t = 0; t < 4 && ok; ++t) {
            const int m = map[static_cast<std::size_t>(Q[t])];
            if (m >= 0) {
              any = true;
              ok = m == f[(s + t) % 4];
            }
          }
          if (!ok || !any) continue;
          for (int t = 0; t < 4; ++t)
            if (map[static_cast<std::size_t>(Q[t])] < 0) map[static_cast<std::size_t>(Q[t])] = f[(s + t) % 4];
          break;
        }
      }
  }
  // propagation: oriented hex faces by directed edge
  std::vector<std::array<int, 4>> faces;
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> by_edge;  // (face, position)
  for (const auto& h : mesh.hexes)
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = internal::hex_face_nodes(h, lf);
      const int id = static_cast<int>(faces.size());
      faces.push_back(f);
      for (int i = 0; i < 4; ++i) by_edge[internal::rd_directed_key(f[i], f[(i + 1) % 4])].push_back({id, i});
    }
  std::vector<char> referenced(ns, 0);
  for (const auto& Q : surface.quads)
    for (int v : Q)
      if (v >= 0 && static_cast<std::size_t>(v) < ns) referenced[static_cast<std::size_t>(v)] = 1;
  for (std::size_t i = 0; i < ns; ++i)
    if (!referenced[i] && map[i] < 0) map[i] = static_cast<int>(i);  // isolated: itself
  std::set<std::array<int, 4>> hex_face_keys;
  for (const auto& f : faces) hex_face_keys.insert(internal::sorted_quad(f));
  // the mesh images of Q consistent with the known nodes: hex faces, or the
  // reversed image of a known quad glued to no hex face (quads glued to each other)
  auto images = [&](const std::array<int, 4>& Q, const std::vector<std::array<int, 4>>& glued) {
    std::set<std::array<int, 4>> candidates;
    auto try_face = [&](const std::array<int, 4>& f, int j, int pos) {
      std::array<int, 4> img;
      for (int t = 0; t < 4; ++t) {
        img[(j + t) % 4] = f[(pos + t) % 4];
        const int m = map[static_cast<std::size_t>(Q[(j + t) % 4])];
        if (m >= 0 && m != img[(j + t) % 4]) return;
      }
      candidates.insert(img);
    };
    for (int j = 0; j < 4; ++j) {
      const int u = map[static_cast<std::size_t>(Q[j])], v = map[static_cast<std::size_t>(Q[(j + 1) % 4])];
      if (u < 0 || v < 0) continue;
      auto it = by_edge.find(internal::rd_directed_key(u, v));
      if (it != by_edge.end())
        for (const auto& fp : it->second) try_face(faces[static_cast<std::size_t>(fp.first)], j, fp.second);
      for (const auto& g : glued)
        for (int pos = 0; pos < 4; ++pos)
          if (g[pos] == u && g[(pos + 1) % 4] == v) try_face(g, j, pos);
    }
    return candidates;
  };
  auto unknown_left = [&] {
    for (int m : map)
      if (m < 0) return true;
    return false;
  };
  while (unknown_left()) {
    // reversed images of the known quads that are not hex faces
    std::vector<std::array<int, 4>> glued;
    for (const auto& Q : surface.quads) {
      std::array<int, 4> img;
      bool known = true;
      for (int t = 0; t < 4; ++t) {
        img[t] = map[static_cast<std::size_t>(Q[t])];
        if (img[t] < 0) known = false;
      }
      if (known && !hex_face_keys.count(internal::sorted_quad(img))) glued.push_back({{img[0], img[3], img[2], img[1]}});
    }
    bool progress = false;
    for (int pass = 0; pass < 2 && !progress; ++pass)  // unambiguous matches first
      for (const auto& Q : surface.quads) {
        int nunknown = 0;
        for (int v : Q)
          if (map[static_cast<std::size_t>(v)] < 0) ++nunknown;
        if (nunknown == 0 || nunknown == 4) continue;
        const auto c = images(Q, glued);
        if (c.empty() || (pass == 0 && c.size() > 1)) continue;
        for (int t = 0; t < 4; ++t)
          if (map[static_cast<std::size_t>(Q[t])] < 0) map[static_cast<std::size_t>(Q[t])] = (*c.begin())[t];
        progress = true;
        if (pass == 1) break;
      }
    if (progress) continue;
    // stuck: the smallest unknown node is taken as its own mesh node (a
    // surface node used by no hex whose quads are all glued to each other)
    for (std::size_t i = 0; i < ns; ++i)
      if (map[i] < 0) {
        map[i] = static_cast<int>(i);
        break;
      }
  }
  return map;
}

/// \ingroup PkgWhiskerWeavingRef
/// `surface_node_map()` from the mesh alone.
inline Result<std::vector<int>> surface_node_map(const Hex_mesh& mesh, const Quad_surface& surface) {
  return surface_node_map(mesh, surface, nullptr);
}

// ===================================================================== detectors

namespace internal {

// The node map of `find_through_cells()`: `*node_map`, else
// `surface_node_map(mesh, surface)`; false (with the detail naming the
// problem in `out`) when it cannot be found.
inline bool rd_through_cell_map(const Hex_mesh& mesh, const Quad_surface& surface, const std::vector<int>* node_map,
                                std::vector<int>& map, std::vector<Degeneracy_detail>& out) {
  if (node_map) {
    map = *node_map;
    return true;
  }
  auto r = surface_node_map(mesh, surface);
  if (!r) {
    Degeneracy_detail d;
    d.kind = Degeneracy_kind::through_cell;
    d.message = r.error().message;
    out.push_back(d);
    return false;
  }
  map = r.value();
  return true;
}

// The body of `find_through_cells()` once the node map `map` is known, on
// adjacency given by the caller: `node_hexes(v)` the hexes having node v
// (each once, increasing), `face_count(key)` the number of hex faces with
// the nodes `key` (sorted); `nodes` the number of mesh nodes.
template <class Node_hexes, class Face_count>
std::vector<Degeneracy_detail> rd_through_cells(std::size_t nodes, const Quad_surface& surface,
                                                const std::vector<int>& map, Node_hexes&& node_hexes,
                                                Face_count&& face_count) {
  std::vector<Degeneracy_detail> out;
  std::map<int, std::vector<int>> group;
  for (std::size_t i = 0; i < map.size(); ++i) group[map[i]].push_back(static_cast<int>(i));
  for (const auto& g : group) {
    if (g.second.size() < 2) continue;
    Degeneracy_detail d;
    d.kind = Degeneracy_kind::through_cell;
    d.nodes = {g.first};
    d.surface_nodes = g.second;
    d.weight = g.second.size() - 1;
    if (g.first >= 0 && static_cast<std::size_t>(g.first) < nodes) d.hexes = node_hexes(g.first);
    for (std::size_t q = 0; q < surface.quads.size(); ++q) {
      std::array<int, 4> img;
      bool touches = false;
      for (int t = 0; t < 4; ++t) {
        img[t] = map[static_cast<std::size_t>(surface.quads[q][t])];
        if (img[t] == g.first) touches = true;
      }
      if (!touches) continue;
      auto key = internal::sorted_quad(img);
      const bool distinct = std::unique(key.begin(), key.end()) == key.end();
      key = internal::sorted_quad(img);
      if (!distinct || face_count(key) != 1) d.quads.push_back(static_cast<int>(q));
    }
    d.message = "mesh node " + std::to_string(g.first) + " stands for " + std::to_string(g.second.size()) +
                " surface nodes";
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Through-cells: mesh nodes standing for two or more surface nodes. One
/// detail per such mesh node, of weight (number of surface nodes - 1), with
/// the surface quads whose nodes are not distinct in the mesh or whose mesh
/// image is not a boundary face of the mesh (listed in `quads`).
/// `node_map` (surface node -> mesh node) is reconstructed with
/// `surface_node_map()` when not given. A surface whose node map cannot be
/// found gives one detail naming the node.
inline std::vector<Degeneracy_detail> find_through_cells(const Hex_mesh& mesh, const Quad_surface& surface,
                                                         const std::vector<int>* node_map = nullptr) {
  std::vector<Degeneracy_detail> out;
  std::vector<int> map;
  if (!internal::rd_through_cell_map(mesh, surface, node_map, map, out)) return out;
  const internal::Face_counts fc(mesh);
  const auto nh = internal::rd_node_hexes(mesh);
  return internal::rd_through_cells(
      mesh.points.size(), surface, map, [&nh](int v) { return nh[static_cast<std::size_t>(v)]; },
      [&fc](const std::array<int, 4>& key) { return fc.count(key); });
}

/// `find_through_cells()` on the mesh of `cx`, from its incidences instead
/// of tables built for the call.
inline std::vector<Degeneracy_detail> find_through_cells(const internal::Hex_complex& cx, const Quad_surface& surface,
                                                         const std::vector<int>* node_map = nullptr) {
  std::vector<Degeneracy_detail> out;
  std::vector<int> map;
  if (!internal::rd_through_cell_map(cx.mesh(), surface, node_map, map, out)) return out;
  return internal::rd_through_cells(
      cx.number_of_nodes(), surface, map, [&cx](int v) { return cx.hexes_of_node(v); },
      [&cx](const std::array<int, 4>& key) { return cx.face_size(key); });
}

namespace internal {

// the detail of the non-simplicial meet of hexes h and g with common nodes `nodes`
inline Degeneracy_detail rd_meet_detail(int h, int g, const std::vector<int>& nodes) {
  Degeneracy_detail d;
  d.kind = Degeneracy_kind::non_simplicial_meet;
  d.hexes = {h, g};
  d.nodes = nodes;
  d.message = "hexes " + std::to_string(h) + " and " + std::to_string(g) + " share " +
              std::to_string(nodes.size()) + " nodes that are not a common vertex, edge or face";
  return d;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Non-simplicial meets: pairs of hexes whose common nodes are not a common
/// vertex, edge or face of both (3 common nodes, 2 that are not an edge of
/// both, 4 that are not a face of both or a face that more than two hexes
/// have, more than 4: two faces of one hex glued to the other). One detail per pair (`hexes` = the pair, `nodes` = the
/// common nodes).
inline std::vector<Degeneracy_detail> find_non_simplicial_meets(const Hex_mesh& mesh) {
  std::vector<Degeneracy_detail> out;
  internal::for_each_non_simplicial_meet(mesh, [&](int h, int g, const std::vector<int>& nodes) {
    out.push_back(internal::rd_meet_detail(h, g, nodes));
  });
  return out;
}

/// `find_non_simplicial_meets()` on the mesh of `cx`, from its incidences
/// instead of tables built for the call.
inline std::vector<Degeneracy_detail> find_non_simplicial_meets(const internal::Hex_complex& cx) {
  std::vector<Degeneracy_detail> out;
  internal::for_each_non_simplicial_meet(cx, [&](int h, int g, const std::vector<int>& nodes) {
    out.push_back(internal::rd_meet_detail(h, g, nodes));
  });
  return out;
}

/// \ingroup PkgWhiskerWeavingRef
/// Non-distinct sup-cells: hexes with fewer than 8 distinct nodes (`nodes` =
/// the repeated ones).
inline std::vector<Degeneracy_detail> find_non_distinct_sup_cells(const Hex_mesh& mesh) {
  std::vector<Degeneracy_detail> out;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    std::array<int, 8> s = mesh.hexes[h];
    std::sort(s.begin(), s.end());
    std::vector<int> rep;
    for (int i = 1; i < 8; ++i)
      if (s[i] == s[i - 1] && (rep.empty() || rep.back() != s[i])) rep.push_back(s[i]);
    if (rep.empty()) continue;
    Degeneracy_detail d;
    d.kind = Degeneracy_kind::non_distinct_sup_cell;
    d.hexes = {static_cast<int>(h)};
    d.nodes = rep;
    d.message = "hex " + std::to_string(h) + " has " + std::to_string(internal::rd_distinct(mesh.hexes[h]).size()) +
                " distinct nodes";
    out.push_back(std::move(d));
  }
  return out;
}

namespace internal {

// The body of `find_boundary_dihedral()` on face counts given by the caller:
// `face_count(key)` the number of hex faces with the nodes `key` (sorted).
template <class Face_count>
std::vector<Degeneracy_detail> rd_boundary_dihedral(const Hex_mesh& mesh, double max_dihedral_deg,
                                                    Face_count&& face_count) {
  std::vector<Degeneracy_detail> out;
  const double pi = 3.14159265358979323846;
  const double lim = std::cos((180.0 - max_dihedral_deg) * pi / 180.0);
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    std::array<bool, 6> bnd;
    for (int lf = 0; lf < 6; ++lf) bnd[lf] = face_count(sorted_quad(hex_face_nodes(mesh.hexes[h], lf))) == 1;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        if (!bnd[a] || !bnd[b] || a / 2 == b / 2) continue;
        const auto na = unit_quad_normal(mesh.points, hex_face_nodes(mesh.hexes[h], a));
        const auto nb = unit_quad_normal(mesh.points, hex_face_nodes(mesh.hexes[h], b));
        const double dot = na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
        if (dot <= lim) continue;
        Degeneracy_detail d;
        d.kind = Degeneracy_kind::boundary_dihedral;
        d.hexes = {static_cast<int>(h)};
        d.quads = {a, b};
        d.angle = 180.0 - std::acos(std::max(-1.0, std::min(1.0, dot))) * 180.0 / pi;
        d.message = "hex " + std::to_string(h) + " has boundary faces " + std::to_string(a) + " and " +
                    std::to_string(b) + " at a dihedral angle of " + std::to_string(d.angle) + " degrees";
        out.push_back(std::move(d));
      }
  }
  return out;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Boundary dihedral: hexes with two edge-adjacent boundary faces (faces of
/// the mesh boundary: in one hex only) whose dihedral angle exceeds
/// `max_dihedral_deg` (their outward normals make less than 180 -
/// `max_dihedral_deg` degrees). One detail per pair of faces (`quads` = the
/// two local faces), as `Defect_counts::boundary_dihedral` counts them.
inline std::vector<Degeneracy_detail> find_boundary_dihedral(const Hex_mesh& mesh, double max_dihedral_deg = 150.0) {
  const internal::Face_counts fc(mesh);
  return internal::rd_boundary_dihedral(mesh, max_dihedral_deg,
                                        [&fc](const std::array<int, 4>& key) { return fc.count(key); });
}

/// `find_boundary_dihedral()` on the mesh of `cx`, from its face incidences
/// instead of a table built for the call.
inline std::vector<Degeneracy_detail> find_boundary_dihedral(const internal::Hex_complex& cx,
                                                             double max_dihedral_deg = 150.0) {
  return internal::rd_boundary_dihedral(cx.mesh(), max_dihedral_deg,
                                        [&cx](const std::array<int, 4>& key) { return cx.face_size(key); });
}

// ===================================================================== shrink sets

namespace internal {

// The hexes of a shrink set around hex h that separates h from hex g: h,
// then the neighbours across every face f of a set hex whose nodes meet g in
// something the new hex on f could not share with g (3 nodes, 2 that are not
// an edge of f and g, 4 that are not a face of g). Empty when it would need g
// or a face of the mesh boundary, or grows beyond `cap` hexes. The face
// neighbours come from the face incidences of `cx`.
inline std::vector<int> separating_set(const Hex_complex& cx, int h, int g, std::size_t cap) {
  const Hex_mesh& mesh = cx.mesh();
  const auto& G = mesh.hexes[static_cast<std::size_t>(g)];
  const std::vector<int> gn = rd_distinct(G);
  std::vector<int> set{h};
  std::set<int> in{h};
  for (std::size_t i = 0; i < set.size(); ++i) {
    const int k = set[i];
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = hex_face_nodes(mesh.hexes[static_cast<std::size_t>(k)], lf);
      std::vector<int> I;
      for (int v : f)
        if (std::binary_search(gn.begin(), gn.end(), v)) I.push_back(v);
      std::sort(I.begin(), I.end());
      I.erase(std::unique(I.begin(), I.end()), I.end());
      bool ok = I.size() <= 1;
      if (I.size() == 2) {
        bool edge_of_f = false;
        for (int t = 0; t < 4; ++t)
          if (edge_key(f[t], f[(t + 1) % 4]) == edge_key(I[0], I[1])) edge_of_f = true;
        ok = edge_of_f && rd_has_edge(G, I[0], I[1]);
      } else if (I.size() == 4) {
        ok = rd_has_face(G, sorted_quad(f));
      }
      if (ok) continue;
      bool added = false;
      for (int o : cx.hexes_of_face(sorted_quad(f))) {
        if (o == g) return {};
        if (in.count(o)) {
          if (o != k) added = true;
          continue;
        }
        in.insert(o);
        set.push_back(o);
        added = true;
      }
      if (!added) return {};  // a face of the mesh boundary (or glued to itself)
      if (set.size() > cap) return {};
    }
  }
  return set;
}


}  // namespace internal

// ===================================================================== resolution

/// \ingroup PkgWhiskerWeavingRef
/// Parameters of `resolve_degeneracies()`.
struct Resolve_options {
  /// rounds of the steps (each round runs the detectors again)
  int max_rounds = 8;
  /// boundary hexes whose two boundary faces make a larger dihedral angle are pillowed
  double max_dihedral_deg = 150.0;
  /// at most this many boundary layers are inserted in all
  int max_boundary_layers = 2;
  /// first pillow the non-simplicial meets in groups (paper §5.1), then one by one
  bool group_meets = true;
  /// largest shrink set tried for one meet
  std::size_t max_shrink_set = 64;
  /// at most this many pillows for meets and sup-cells in all
  std::size_t max_pillows = 2000;
  /// when the pillows are stuck and a face is still had by more than two
  /// hexes, un-identify its nodes (`resolve_degeneracies()`, step 5)
  bool separate_overfull_faces = true;
  /// the surface node -> mesh node map, when known (e.g. from
  /// `surface_node_map(mesh, surface, &weave_result.neighbours)`); otherwise
  /// reconstructed with `surface_node_map(mesh, surface)`
  const std::vector<int>* surface_node_map = nullptr;
  /// where the copies go
  Pillow_options pillow;
  /// receives progress lines while the call runs (empty: silent): after a
  /// pillow for meets or sup-cells, and while their candidates are tried,
  /// the pillows so far and the meets and hexes with repeated nodes left.
  /// At most one line per
  /// `progress_interval_seconds`, none in the first interval
  std::function<void(const std::string&)> progress;
  /// see `progress`
  double progress_interval_seconds = 1.0;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `resolve_degeneracies()` found and did.
struct Resolve_report {
  /// the §5 degeneracies the detectors found before the resolution: the
  /// four §5 counts of `Defect_counts` (`count()` of `find_through_cells()`,
  /// `find_boundary_dihedral()`, `find_non_simplicial_meets()`,
  /// `find_non_distinct_sup_cells()`); the other counts are 0 (the verdict
  /// on the rest is `valid`)
  Defect_counts found;
  /// the same counts after the resolution
  Defect_counts remaining;
  /// `found.number_of(k) - remaining.number_of(k)`, or 0 when there are more after than before
  std::size_t fixed(Degeneracy_kind k) const {
    return found.number_of(k) > remaining.number_of(k) ? found.number_of(k) - remaining.number_of(k) : 0;
  }
  std::size_t pillows = 0;          ///< pillow sheets inserted in all (boundary layers included)
  std::size_t boundary_layers = 0;  ///< of which boundary layers
  std::size_t grouped_pillows = 0;  ///< meet pillows inserted by the grouped pass
  /// faces had by more than two hexes whose nodes step 5 un-identified
  std::size_t separated_faces = 0;
  std::size_t hexes_before = 0;     ///< hexes of the mesh before the resolution
  std::size_t hexes_after = 0;      ///< hexes of the mesh after it
  int rounds = 0;                   ///< rounds of the steps run (at most `Resolve_options::max_rounds`)
  /// check_hex_mesh(mesh, &surface, true).valid after the resolution
  bool valid = false;
  /// wall-clock time of the call
  double seconds = 0;
  /// what could not be done, in words
  std::vector<std::string> notes;
  /// for each surface node, its mesh node after the resolution (a boundary
  /// layer gives every surface node its own)
  std::vector<int> surface_node_map;
};

namespace internal {

// A progress line after a pillow (`budget` counts down from `max_pillows`).
inline void rd_say(Progress_lines& progress, const Resolve_options& opt, std::size_t budget,
                   const Topology_defects& d) {
  if (progress.due())
    progress.say("  resolving: %zu pillows, %zu non-simplicial meets and %zu hexes with repeated nodes left, %.0f s\n",
                 opt.max_pillows - budget, d.non_simplicial_meets, d.non_distinct_sup_cells, progress.elapsed());
}

// Pillows `sets` on `cx` and keeps them: the trial that found them better
// was undone, so they are made again, and `counts` (the topology counts
// the trial found: the same pillows on the same mesh) become those of `cx`
// without counting again. `cx` tracks its topology counts.
inline void rd_keep_pillows(Hex_complex& cx, const std::vector<std::vector<int>>& sets, const Pillow_options& po,
                            const Topology_defects& counts) {
  for (const auto& s : sets) pillow_hexes(cx, s, po);
  cx.track_topology(counts);
  cx.commit();
}

// The candidate shrink sets for the degeneracy `d`, each sorted, without
// repeats: for a meet (`meets`) the separating sets around either hex and
// either hex alone; for a sup-cell the hex alone, the hexes around its
// repeated nodes and the hex with its face neighbours.
inline std::vector<std::vector<int>> rd_candidates(const Hex_complex& cx, const Degeneracy_detail& d, bool meets,
                                                   const Resolve_options& opt) {
  std::vector<std::vector<int>> cands;
  auto add = [&](std::vector<int> s) {
    if (s.empty()) return;
    std::sort(s.begin(), s.end());
    if (std::find(cands.begin(), cands.end(), s) == cands.end()) cands.push_back(s);
  };
  if (meets) {
    const int h = d.hexes[0], g = d.hexes[1];
    add(separating_set(cx, h, g, opt.max_shrink_set));
    add(separating_set(cx, g, h, opt.max_shrink_set));
    add({h});
    add({g});
    return cands;
  }
  const int h = d.hexes[0];
  add({h});
  // the hexes around the repeated nodes, and h with its face neighbours
  std::vector<int> around, nbrs{h};
  for (int v : d.nodes)
    for (int k : cx.hexes_of_node(v)) around.push_back(k);
  std::sort(around.begin(), around.end());
  around.erase(std::unique(around.begin(), around.end()), around.end());
  add(around);
  for (int lf = 0; lf < 6; ++lf)
    for (int o : cx.hexes_of_face(sorted_quad(hex_face_nodes(cx.mesh().hexes[static_cast<std::size_t>(h)], lf))))
      nbrs.push_back(o);
  std::sort(nbrs.begin(), nbrs.end());
  nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
  add(nbrs);
  return cands;
}

// One pass of pillows for the non-simplicial meets (`meets`) or the
// non-distinct sup-cells: for each, the candidate shrink sets
// (`rd_candidates()`), each pillowed on `cx` and undone (`rollback()`); the
// one lowering the defect count most is pillowed again and kept, and the
// degeneracies are detected again. A degeneracy no candidate improves is not
// tried again. `cx` tracks its topology counts. Returns the number of
// pillows inserted.
inline std::size_t rd_one_by_one(Hex_complex& cx, bool meets, const Resolve_options& opt, std::size_t& budget,
                                 Progress_lines& progress) {
  std::size_t inserted = 0;
  std::set<std::vector<int>> hopeless;
  Topology_defects cur = cx.topology_counts();
  while (budget > 0) {
    const auto bad = meets ? find_non_simplicial_meets(cx) : find_non_distinct_sup_cells(cx.mesh());
    bool done = false;
    for (const auto& d : bad) {
      if (hopeless.count(d.hexes)) continue;
      rd_say(progress, opt, budget, cur);  // also while the candidates of many meets are refused
      const std::vector<std::vector<int>> cands = rd_candidates(cx, d, meets, opt);
      std::size_t best = cur.score();
      const std::vector<int>* best_set = nullptr;
      Topology_defects best_defects;
      for (const auto& s : cands) {
        const Hex_complex::Mark mark = cx.checkpoint();
        pillow_hexes(cx, s, opt.pillow);
        const Topology_defects t = cx.topology_counts();
        cx.rollback(mark);
        if (t.score() < best) {
          best = t.score();
          best_set = &s;
          best_defects = t;
        }
      }
      if (!best_set) {
        hopeless.insert(d.hexes);
        continue;
      }
      rd_keep_pillows(cx, {*best_set}, opt.pillow, best_defects);
      cur = best_defects;
      ++inserted;
      --budget;
      rd_say(progress, opt, budget, cur);
      done = true;
      break;  // detect again
    }
    if (!done) break;
  }
  return inserted;
}

// The grouped pass for meets: one separating set per bad pair; the sets are
// pillowed together when they are node-disjoint and none holds the partner of
// another; kept when the defect count drops, else undone. `cx` tracks its
// topology counts. Returns the number of pillows.
inline std::size_t rd_grouped_meets(Hex_complex& cx, const Resolve_options& opt, std::size_t& budget,
                                    Progress_lines& progress) {
  const Hex_mesh& mesh = cx.mesh();
  const auto bad = find_non_simplicial_meets(cx);
  if (bad.empty()) return 0;
  std::vector<std::vector<int>> chosen;
  std::set<int> used_nodes, partners, members;
  for (const auto& d : bad) {
    const int h = d.hexes[0], g = d.hexes[1];
    if (members.count(h) && members.count(g)) continue;
    std::vector<int> s = separating_set(cx, h, g, opt.max_shrink_set);
    int partner = g;
    if (s.empty()) {
      s = separating_set(cx, g, h, opt.max_shrink_set);
      partner = h;
    }
    if (s.empty()) continue;
    std::set<int> nodes;
    bool clash = partners.count(s[0]) > 0 || members.count(partner) > 0;
    for (int k : s) {
      if (partners.count(k)) clash = true;
      for (int v : mesh.hexes[static_cast<std::size_t>(k)]) nodes.insert(v);
    }
    for (int v : nodes)
      if (used_nodes.count(v)) clash = true;
    if (clash) continue;
    chosen.push_back(s);
    used_nodes.insert(nodes.begin(), nodes.end());
    partners.insert(partner);
    members.insert(s.begin(), s.end());
  }
  if (chosen.size() < 2 || chosen.size() > budget) return 0;
  const std::size_t before = cx.topology_counts().score();
  const Hex_complex::Mark mark = cx.checkpoint();
  for (const auto& s : chosen) pillow_hexes(cx, s, opt.pillow);
  const Topology_defects t = cx.topology_counts();
  if (t.score() >= before) {
    cx.rollback(mark);
    return 0;
  }
  cx.commit();
  budget -= chosen.size();
  rd_say(progress, opt, budget, t);
  return chosen.size();
}

// A gluing of the hexes across some overfull faces: face key -> the
// (hex, local face) pairs glued, two by two (consecutive entries).
using Rd_pairing = std::map<std::array<int, 4>, std::vector<std::pair<int, int>>>;

// Un-identifies nodes by a gluing of the hex faces: two hex corners are one
// node when a chain of glued faces containing them joins them. A face key
// had by at most two hexes glues its hexes; an overfull face key (more than
// two hexes) glues only the pairs of (hex, local face) listed for it in
// `pairing`. Only the nodes of the keys of `pairing` are split: every class
// of their corners but the largest (the first by corner 8 * hex + corner
// among equal ones) gets a new node (same position and surface flag),
// appended, every change through `cx`. The corners of a node are glued only
// through faces having it, which only the hexes having it have: those hexes
// are all that is looked at. Returns the number of new nodes.
inline std::size_t rd_split_nodes_by_gluing(Hex_complex& cx, const Rd_pairing& pairing) {
  const Hex_mesh& mesh = cx.mesh();
  std::set<int> split;
  for (const auto& p : pairing) split.insert(p.first.begin(), p.first.end());
  // the hexes having a node to split, increasing: corner 8 * i + a stands
  // for corner a of hex local[i], in the order of the corners of the mesh
  std::vector<int> local;
  for (int v : split) local.insert(local.end(), cx.hexes_of_node(v).begin(), cx.hexes_of_node(v).end());
  std::sort(local.begin(), local.end());
  local.erase(std::unique(local.begin(), local.end()), local.end());
  auto at = [&](int h) { return 8 * static_cast<int>(std::lower_bound(local.begin(), local.end(), h) - local.begin()); };
  Union_find corners(8 * local.size());
  auto find = [&](int x) { return static_cast<int>(corners.find(static_cast<std::size_t>(x))); };
  auto unite = [&](int a, int b) { corners.unite(static_cast<std::size_t>(a), static_cast<std::size_t>(b)); };
  // the corners of face lf of hex h and of face lg of hex g with the same node
  auto glue = [&](int h, int lf, int g, int lg) {
    const auto& A = mesh.hexes[static_cast<std::size_t>(h)];
    const auto& B = mesh.hexes[static_cast<std::size_t>(g)];
    const int ah = at(h), ag = at(g);
    for (int ca : hex_faces()[static_cast<std::size_t>(lf)])
      for (int cb : hex_faces()[static_cast<std::size_t>(lg)])
        if (A[static_cast<std::size_t>(ca)] == B[static_cast<std::size_t>(cb)]) unite(ah + ca, ag + cb);
  };
  // the faces having a node to split, each once, with their hexes
  std::vector<std::array<int, 4>> keys;
  for (int h : local)
    for (int lf = 0; lf < 6; ++lf) {
      const auto key = sorted_quad(hex_face_nodes(mesh.hexes[static_cast<std::size_t>(h)], lf));
      for (int v : key)
        if (split.count(v)) {
          keys.push_back(key);
          break;
        }
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<int, int>> occ;
  for (const auto& key : keys) {
    const auto it = pairing.find(key);
    if (it != pairing.end()) {
      const auto& P = it->second;
      for (std::size_t i = 0; i + 1 < P.size(); i += 2) glue(P[i].first, P[i].second, P[i + 1].first, P[i + 1].second);
      continue;
    }
    // (an overfull key not in `pairing` glues all its hexes: not split anyway)
    occ.clear();
    cx.for_each_face_incidence(key, [&](int h, int lf) { occ.push_back({h, lf}); });
    for (std::size_t i = 1; i < occ.size(); ++i) glue(occ[0].first, occ[0].second, occ[i].first, occ[i].second);
  }
  // a node repeated in a hex is one node
  std::vector<std::array<int, 8>> hexes(local.size());
  for (std::size_t i = 0; i < local.size(); ++i) {
    hexes[i] = mesh.hexes[static_cast<std::size_t>(local[i])];
    for (int a = 0; a < 8; ++a)
      for (int b = a + 1; b < 8; ++b)
        if (hexes[i][static_cast<std::size_t>(a)] == hexes[i][static_cast<std::size_t>(b)])
          unite(static_cast<int>(8 * i) + a, static_cast<int>(8 * i) + b);
  }
  std::map<int, std::map<int, std::vector<int>>> classes;  // node -> class -> corners
  for (std::size_t i = 0; i < local.size(); ++i)
    for (int a = 0; a < 8; ++a) {
      const int v = hexes[i][static_cast<std::size_t>(a)];
      if (split.count(v)) classes[v][find(static_cast<int>(8 * i) + a)].push_back(static_cast<int>(8 * i) + a);
    }
  std::size_t added = 0;
  for (const auto& nc : classes) {
    if (nc.second.size() < 2) continue;
    std::vector<const std::vector<int>*> cs;
    for (const auto& c : nc.second) cs.push_back(&c.second);
    std::stable_sort(cs.begin(), cs.end(), [](const std::vector<int>* a, const std::vector<int>* b) {
      return a->size() > b->size();
    });
    for (std::size_t i = 1; i < cs.size(); ++i) {
      const std::size_t v = static_cast<std::size_t>(nc.first);
      const int n = cx.add_node(mesh.points[v], mesh.is_surface_node(v));
      for (int c : *cs[i]) hexes[static_cast<std::size_t>(c / 8)][static_cast<std::size_t>(c % 8)] = n;
      ++added;
    }
  }
  for (std::size_t i = 0; i < local.size(); ++i) cx.set_hex(local[i], hexes[i]);
  return added;
}

// The matching of the hexes on the overfull face `key` across it that
// leaves the fewest topological defects when its gluing splits the face's
// nodes (`rd_split_nodes_by_gluing()`), if fewer than `cur`: its pairing,
// and its counts in `best_defects`. The hexes on the face, two to four on
// either side (same cyclic orientation as its first incidence, or
// reversed), are matched in every way, each tried on `cx` and undone. Empty
// when none lowers the count or the sides differ. `cx` tracks its topology
// counts.
inline Rd_pairing rd_best_matching(Hex_complex& cx, const std::array<int, 4>& key, const Topology_defects& cur,
                                   Topology_defects& best_defects) {
  const Hex_mesh& mesh = cx.mesh();
  std::vector<std::pair<int, int>> occ;
  cx.for_each_face_incidence(key, [&](int h, int lf) { occ.push_back({h, lf}); });
  std::vector<std::pair<int, int>> side[2];
  const auto f0 = hex_face_nodes(mesh.hexes[static_cast<std::size_t>(occ[0].first)], occ[0].second);
  for (const auto& hf : occ) {
    const auto f = hex_face_nodes(mesh.hexes[static_cast<std::size_t>(hf.first)], hf.second);
    side[validity_same_orientation(f0, f) ? 0 : 1].push_back(hf);
  }
  Rd_pairing best_pairing;
  if (side[0].size() != side[1].size() || side[0].size() > 4) return best_pairing;
  std::vector<std::size_t> perm(side[1].size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::size_t best = cur.score();
  do {
    Rd_pairing pairing;
    auto& P = pairing[key];
    for (std::size_t i = 0; i < perm.size(); ++i) {
      P.push_back(side[0][i]);
      P.push_back(side[1][perm[i]]);
    }
    const Hex_complex::Mark mark = cx.checkpoint();
    const bool split = rd_split_nodes_by_gluing(cx, pairing) > 0;
    const Topology_defects t = split ? cx.topology_counts() : cur;
    cx.rollback(mark);
    if (split && t.score() < best) {
      best = t.score();
      best_pairing = std::move(pairing);
      best_defects = t;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best_pairing;
}

// Separates the hexes of overfull faces (one face key had by more than two
// hexes: the weave, or pillows on such a face, identified the nodes of
// several faces). A pillow cannot do it (every hex it moves off the face is
// replaced by a new hex on the face), so the nodes are un-identified
// instead: the hexes on the face are matched across it (`rd_best_matching()`)
// and the best matching is kept when it lowers the number of topological
// defects. One face at a time (by increasing key), until none improves; a
// face is tried once. `cx` tracks its topology counts. Returns the number of
// faces separated.
inline std::size_t rd_separate_overfull_faces(Hex_complex& cx) {
  std::size_t separated = 0;
  std::set<std::array<int, 4>> hopeless;
  Topology_defects cur = cx.topology_counts();
  while (cur.faces_in_more_than_two_hexes > 0) {
    bool done = false;
    for (const auto& key : cx.overfull_faces()) {
      if (hopeless.count(key)) continue;
      hopeless.insert(key);  // tried now: a face whose key comes back is not tried again
      Topology_defects best_defects;
      const Rd_pairing best = rd_best_matching(cx, key, cur, best_defects);
      if (best.empty()) continue;
      rd_split_nodes_by_gluing(cx, best);
      cx.track_topology(best_defects);  // the counts of the same split, tried
      cx.commit();
      cur = best_defects;
      ++separated;
      done = true;
      break;  // detect again
    }
    if (!done) break;
  }
  return separated;
}

// `rd_separate_overfull_faces()` on `mesh` (node indices in range), through
// a complex made for the call; `solid_euler` the solid's Euler characteristic.
inline std::size_t rd_separate_overfull_faces(Hex_mesh& mesh, long solid_euler = 1) {
  Hex_complex cx(mesh);
  cx.track_topology(topology_defects(mesh, solid_euler));
  return rd_separate_overfull_faces(cx);
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Turns the hex complex `mesh` (e.g. `weave(surface, ...).mesh`) into a
/// well-defined hex mesh whose boundary is `surface`, in the order of paper
/// §5.1, each step a pillow:
///  1. through-cells: one boundary layer against the surface (each surface
///     quad gets its own hex, so identified surface nodes are separated; the
///     layer also removes the boundary dihedral degeneracies). Sheet moving
///     (§5.2) is not implemented;
///  2. boundary dihedral: the boundary layer (`boundary_layer()`), when step
///     1 did not insert one;
///  3. non-simplicial meets: for each bad pair of hexes, the shrink set
///     around one of them that separates it from the other
///     (`internal::separating_set`): first all pairs with disjoint sets at
///     once (grouped), then one by one, each time the candidate set (either
///     side, or the single hexes) that lowers the number of topological
///     defects most;
///  4. non-distinct sup-cells: pillows around the hex (alone, with its
///     neighbours, the hexes around its repeated node), kept when they lower
///     the number of defects;
///  5. faces had by more than two hexes, when steps 1-4 changed nothing in a
///     round (`separate_overfull_faces`): no pillow separates them (each hex
///     a pillow moves off such a face is replaced on it by the pillow's new
///     hex), so their nodes are un-identified instead. The hexes on the face
///     are matched across it (each matching of the hexes on one side to
///     those on the other is tried); two hex corners stay one node only when
///     a chain of glued faces (the face itself glued by the matching) joins
///     them, every other class of corners of the face's nodes gets a new
///     node at the same place; the matching leaving the fewest topological
///     defects is kept when it lowers their number. Where the two glued
///     pairs of the face are twisted (the hexes around two edges of the face
///     close up with one matching, around the other two with the other one:
///     filleted_box), either matching leaves two hexes sharing 3 nodes,
///     which the pillows of step 3 then separate in the next round.
/// The steps are repeated until the detectors find nothing (at most
/// `max_rounds` rounds). New nodes are placed by the pillows (inward
/// offsets); the result is meant to be smoothed / untangled afterwards.
///
/// The report counts each degeneracy before and after; `valid` tells whether
/// `check_hex_mesh(mesh, &surface, true)` passes. An error is returned (mesh
/// unchanged) when the surface node map cannot be found or a hex refers to a
/// node that is not in the mesh.
///
/// The whole resolution runs on one `internal::Hex_complex` over `mesh`: the
/// detectors use its incidences, and each candidate pillow or node split is
/// made on it, judged by its topology counts and undone by `rollback()`.
inline Result<Resolve_report> resolve_degeneracies(Hex_mesh& mesh, const Quad_surface& surface,
                                                   const Resolve_options& options = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  Resolve_report rep;
  rep.hexes_before = mesh.hexes.size();
  // the Euler characteristic of the solid (1 for a ball): half the surface's
  const long solid_euler = internal::solid_euler_characteristic(surface.quads, surface.points.size());
  std::vector<int> map;
  if (options.surface_node_map) map = *options.surface_node_map;
  else {
    auto r = surface_node_map(mesh, surface);
    if (!r) return r.error();
    map = r.value();
  }
  if (map.size() != surface.points.size())
    return Error(Error_kind::internal, "resolve_degeneracies: the surface node map has " +
                                           std::to_string(map.size()) + " entries for " +
                                           std::to_string(surface.points.size()) + " surface nodes");
  {
    const Status st = internal::pillow_check_nodes(mesh);  // a precondition of the complex
    if (!st.ok()) return st;
  }
  // one complex for the whole resolution: every change goes through it, the
  // detectors use its incidences, and a candidate is undone by rollback()
  internal::Hex_complex cx(mesh);
  // whether `cx` tracks the topology counts of the mesh now (a boundary
  // layer renumbers every hex: the counts are then taken again, once)
  bool counting = false;
  auto count_topology = [&] {
    if (counting) return;
    cx.track_topology(internal::topology_defects(mesh, solid_euler));
    cx.commit();  // forgets the journal of the layers
    counting = true;
  };
  rep.found.through_cells = count(find_through_cells(cx, surface, &map));
  rep.found.boundary_dihedral = find_boundary_dihedral(cx, options.max_dihedral_deg).size();
  rep.found.non_simplicial_meets = find_non_simplicial_meets(cx).size();
  rep.found.non_distinct_sup_cells = find_non_distinct_sup_cells(mesh).size();
  std::size_t budget = options.max_pillows;
  internal::Progress_lines progress(options.progress, options.progress_interval_seconds);
  std::vector<int> identity(surface.points.size());
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int>(i);
  for (int round = 0; round < options.max_rounds; ++round) {
    rep.rounds = round + 1;
    bool changed = false;
    // (1) through-cells
    if (count(find_through_cells(cx, surface, &map)) > 0 &&
        static_cast<int>(rep.boundary_layers) < options.max_boundary_layers) {
      Status s = boundary_layer(cx, surface, map, options.pillow);
      if (!s.ok()) return s;
      counting = false;
      map = identity;
      ++rep.boundary_layers;
      ++rep.pillows;
      changed = true;
    }
    // (2) boundary dihedral
    if (!find_boundary_dihedral(cx, options.max_dihedral_deg).empty() &&
        static_cast<int>(rep.boundary_layers) < options.max_boundary_layers) {
      Status s = boundary_layer(cx, options.pillow);
      if (!s.ok()) return s;
      counting = false;
      ++rep.boundary_layers;
      ++rep.pillows;
      changed = true;
    }
    // (3) non-simplicial meets
    if (!find_non_simplicial_meets(cx).empty()) {
      std::size_t n = 0;
      count_topology();
      if (options.group_meets) {
        std::size_t g;
        while ((g = internal::rd_grouped_meets(cx, options, budget, progress)) > 0) {
          n += g;
          rep.grouped_pillows += g;
        }
      }
      n += internal::rd_one_by_one(cx, true, options, budget, progress);
      rep.pillows += n;
      if (n) changed = true;
    }
    // (4) non-distinct sup-cells
    if (!find_non_distinct_sup_cells(mesh).empty()) {
      count_topology();
      const std::size_t n = internal::rd_one_by_one(cx, false, options, budget, progress);
      rep.pillows += n;
      if (n) changed = true;
    }
    const bool clean = count(find_through_cells(cx, surface, &map)) == 0 &&
                       find_non_simplicial_meets(cx).empty() && find_non_distinct_sup_cells(mesh).empty() &&
                       (find_boundary_dihedral(cx, options.max_dihedral_deg).empty() ||
                        static_cast<int>(rep.boundary_layers) >= options.max_boundary_layers);
    // (5) overfull faces, when no pillow helped any more: un-identification
    if (!clean && !changed && options.separate_overfull_faces) {
      count_topology();
      const std::size_t n = internal::rd_separate_overfull_faces(cx);
      rep.separated_faces += n;
      if (n) changed = true;
    }
    if (clean || !changed) break;
  }
  rep.remaining.through_cells = count(find_through_cells(cx, surface, &map));
  rep.remaining.boundary_dihedral = find_boundary_dihedral(cx, options.max_dihedral_deg).size();
  rep.remaining.non_simplicial_meets = find_non_simplicial_meets(cx).size();
  rep.remaining.non_distinct_sup_cells = find_non_distinct_sup_cells(mesh).size();
  rep.hexes_after = mesh.hexes.size();
  rep.surface_node_map = map;
  const Validity_report v = check_hex_mesh(mesh, &surface, true);
  rep.valid = v.valid;
  if (!v.valid) rep.notes = v.problems;
  if (rep.remaining.through_cells) rep.notes.push_back("through-cells remain");
  if (rep.remaining.boundary_dihedral) rep.notes.push_back("boundary dihedral degeneracies remain");
  if (rep.remaining.non_simplicial_meets) rep.notes.push_back("non-simplicial meets remain");
  if (rep.remaining.non_distinct_sup_cells) rep.notes.push_back("non-distinct sup-cells remain");
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
