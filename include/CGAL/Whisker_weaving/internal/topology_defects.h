// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_TOPOLOGY_DEFECTS_H
#define CGAL_WHISKER_WEAVING_INTERNAL_TOPOLOGY_DEFECTS_H

// The topological checks of check_hex_mesh() as counts, for code that
// changes a mesh by pillows (hexes changed in place and appended) and must
// know whether the result is still valid without checking the whole mesh
// again: the §5 resolution (resolve_degeneracies.h) judges its candidate
// pillows with them, the edge splits (split_high_valence_edges.h) check each
// split. All counts zero and an Euler characteristic of 1 is exactly
// check_hex_mesh(mesh, nullptr, true).valid for a mesh whose node indices are
// in range and whose coordinates are finite.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <climits>
#include <cstdint>
#include <cstdlib>
#ifdef CGAL_WHISKER_WEAVING_CHECK_DEFECTS
#include <cstdio>
#endif
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

inline std::vector<int> rd_distinct(const std::array<int, 8>& h) {
  std::vector<int> s(h.begin(), h.end());
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}
inline bool rd_has_edge(const std::array<int, 8>& h, int a, int b) {
  for (const auto& E : hex_edges())
    if (edge_key(h[E[0]], h[E[1]]) == edge_key(a, b)) return true;
  return false;
}
inline bool rd_has_face(const std::array<int, 8>& h, const std::array<int, 4>& key) {
  for (int lf = 0; lf < 6; ++lf)
    if (sorted_quad(hex_face_nodes(h, lf)) == key) return true;
  return false;
}
// true when hexes a and b with common nodes c (sorted, distinct) meet properly
inline bool rd_meet_ok(const std::array<int, 8>& a, const std::array<int, 8>& b, const std::vector<int>& c) {
  if (c.size() <= 1) return true;
  if (c.size() == 2) return rd_has_edge(a, c[0], c[1]) && rd_has_edge(b, c[0], c[1]);
  if (c.size() == 4) {
    const std::array<int, 4> key = {{c[0], c[1], c[2], c[3]}};
    return rd_has_face(a, key) && rd_has_face(b, key);
  }
  return false;
}

// node -> hexes using it (each hex once)
inline std::vector<std::vector<int>> rd_node_hexes(const Hex_mesh& m) {
  std::vector<std::vector<int>> nh(m.points.size());
  for (std::size_t h = 0; h < m.hexes.size(); ++h)
    for (int v : rd_distinct(m.hexes[h])) nh[static_cast<std::size_t>(v)].push_back(static_cast<int>(h));
  return nh;
}

// The number of times each face key occurs among the faces of the hexes
// (a hex having a face twice counts twice), by one sort.
class Face_counts {
 public:
  explicit Face_counts(const Hex_mesh& m) {
    keys_.reserve(6 * m.hexes.size());
    for (const auto& h : m.hexes)
      for (int lf = 0; lf < 6; ++lf) keys_.push_back(sorted_quad(hex_face_nodes(h, lf)));
    std::sort(keys_.begin(), keys_.end());
  }
  // occurrences of the face `key` (0 when no hex has it)
  std::size_t count(const std::array<int, 4>& key) const {
    const auto r = std::equal_range(keys_.begin(), keys_.end(), key);
    return static_cast<std::size_t>(r.second - r.first);
  }
  // the faces that occur more than n times, increasing
  std::vector<std::array<int, 4>> keys_above(std::size_t n) const {
    std::vector<std::array<int, 4>> out;
    for (std::size_t i = 0; i < keys_.size();) {
      std::size_t j = i;
      while (j < keys_.size() && keys_[j] == keys_[i]) ++j;
      if (j - i > n) out.push_back(keys_[i]);
      i = j;
    }
    return out;
  }

 private:
  std::vector<std::array<int, 4>> keys_;  // every face of every hex, sorted
};

// The body of for_each_non_simplicial_meet(), on adjacency given by the
// caller: `node_hexes(v)` the hexes having node v (each once, increasing),
// `overfull(key)` true when more than two hexes have the face `key` (sorted).
// Calls f(h, g, common nodes) for every pair of hexes h < g that is a
// non-simplicial meet, in increasing order of h, then g; the common nodes in
// increasing order.
template <class Node_hexes, class Overfull, class F>
void for_each_non_simplicial_meet_by(const Hex_mesh& mesh, Node_hexes&& node_hexes, Overfull&& overfull, F&& f) {
  std::vector<std::pair<int, int>> shared;  // (other hex, common node), grouped by hex below
  std::vector<int> common;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    shared.clear();
    std::array<int, 8> nodes = mesh.hexes[h];
    std::sort(nodes.begin(), nodes.end());
    const auto end = std::unique(nodes.begin(), nodes.end());
    for (auto it = nodes.begin(); it != end; ++it)
      for (int g : node_hexes(*it))
        if (g > static_cast<int>(h)) shared.push_back({g, *it});
    // by hex, each hex's nodes in increasing order (a pair is never repeated)
    std::sort(shared.begin(), shared.end());
    for (std::size_t i = 0; i < shared.size();) {
      const int g = shared[i].first;
      common.clear();
      for (; i < shared.size() && shared[i].first == g; ++i) common.push_back(shared[i].second);
      if (rd_meet_ok(mesh.hexes[h], mesh.hexes[static_cast<std::size_t>(g)], common)) {
        // a common face that more than two hexes have is not one face either
        if (common.size() != 4 || !overfull(std::array<int, 4>{{common[0], common[1], common[2], common[3]}}))
          continue;
      }
      f(static_cast<int>(h), g, common);
    }
  }
}

// Calls f(h, g, common nodes) for every pair of hexes h < g that is a
// non-simplicial meet (see `find_non_simplicial_meets()`), in increasing
// order of h, then g; the common nodes in increasing order. Builds its
// tables for the call (`for_each_non_simplicial_meet(const Hex_complex&, f)`
// uses those of the complex).
template <class F>
void for_each_non_simplicial_meet(const Hex_mesh& mesh, F&& f) {
  const auto nh = rd_node_hexes(mesh);
  // the faces that more than two hexes have (usually none), listed once (a
  // hash map of all faces, looked up for every pair of face neighbours,
  // cost twice as much at 270k hexes)
  const std::vector<std::array<int, 4>> overfull = Face_counts(mesh).keys_above(2);
  for_each_non_simplicial_meet_by(
      mesh, [&nh](int v) -> const std::vector<int>& { return nh[static_cast<std::size_t>(v)]; },
      [&overfull](const std::array<int, 4>& key) {
        return !overfull.empty() && std::binary_search(overfull.begin(), overfull.end(), key);
      },
      std::forward<F>(f));
}

// The topological defects of check_hex_mesh(mesh, nullptr, true), counted
// (in the kinds of `Defect_counts`: `non_simplicial_meets` as the detector
// `find_non_simplicial_meets()` counts them, `non_distinct_sup_cells`,
// `duplicate_hexes`, `faces_in_more_than_two_hexes`,
// `edge_rings_not_a_cycle_or_path`, `boundary_edges_not_in_two_boundary_quads`;
// the others stay 0) with the Euler characteristic: used to judge a
// candidate pillow. `score()` 0 for a valid mesh.
struct Topology_defects : Defect_counts {
  /// V - E + F - H (as `Validity_report::euler_characteristic`)
  long euler_characteristic = 1;
  /// the Euler characteristic of the solid (a ball 1, a solid torus 0; half
  /// that of its boundary surface; as `Validity_report::solid_euler_characteristic`):
  /// `euler_characteristic` differing from it is a defect
  long solid_euler_characteristic = 1;
  // the defects, the ones no pillow should trade a meet for weighing more
  std::size_t score() const {
    return non_simplicial_meets + non_distinct_sup_cells +
           3 * (faces_in_more_than_two_hexes + edge_rings_not_a_cycle_or_path +
                boundary_edges_not_in_two_boundary_quads + duplicate_hexes +
                static_cast<std::size_t>(std::labs(euler_characteristic - solid_euler_characteristic)));
  }
};

// true when the counts are those of a valid mesh: no defect, the Euler
// characteristic of the solid
inline bool no_defects(const Topology_defects& d) {
  return d.score() == 0 && d.euler_characteristic == d.solid_euler_characteristic;
}

/// `expected_euler`: the solid's Euler characteristic; the default
/// (`LONG_MIN`) takes half that of the mesh's own boundary
inline Topology_defects topology_defects(const Hex_mesh& mesh, long expected_euler = LONG_MIN) {
  Topology_defects d;
  internal::for_each_non_simplicial_meet(mesh, [&](int, int, const std::vector<int>&) { ++d.non_simplicial_meets; });
  for (const auto& h : mesh.hexes)
    if (rd_distinct(h).size() < 8) ++d.non_distinct_sup_cells;
  const std::size_t H = mesh.hexes.size();
  {
    std::unordered_set<std::array<int, 8>, Index_array_hash> seen;
    seen.reserve(H + 16);
    for (const auto& h : mesh.hexes) {
      auto s = h;
      std::sort(s.begin(), s.end());
      if (!seen.insert(s).second) ++d.duplicate_hexes;
    }
  }
  std::unordered_map<std::array<int, 4>, int, Index_array_hash> fid;
  fid.reserve(3 * H + 16);
  std::vector<int> fcount;
  std::vector<std::array<int, 6>> hf(H);
  for (std::size_t h = 0; h < H; ++h)
    for (int lf = 0; lf < 6; ++lf) {
      auto ins = fid.emplace(sorted_quad(hex_face_nodes(mesh.hexes[h], lf)), static_cast<int>(fcount.size()));
      if (ins.second) fcount.push_back(0);
      fcount[static_cast<std::size_t>(ins.first->second)]++;
      hf[h][lf] = ins.first->second;
    }
  for (int c : fcount)
    if (c > 2) ++d.faces_in_more_than_two_hexes;
  std::unordered_map<std::uint64_t, int> eid;
  std::vector<int> ehex;
  for (std::size_t h = 0; h < H; ++h)
    for (const auto& E : hex_edges()) {
      auto ins = eid.emplace(edge_key(mesh.hexes[h][E[0]], mesh.hexes[h][E[1]]), static_cast<int>(ehex.size()));
      if (ins.second) ehex.push_back(0);
      ehex[static_cast<std::size_t>(ins.first->second)]++;
    }
  std::vector<std::vector<int>> ef(ehex.size());
  std::unordered_map<std::uint64_t, int> bedge;
  for (std::size_t h = 0; h < H; ++h)
    for (int lf = 0; lf < 6; ++lf) {
      const auto q = hex_face_nodes(mesh.hexes[h], lf);
      for (int i = 0; i < 4; ++i) {
        const auto k = edge_key(q[i], q[(i + 1) % 4]);
        ef[static_cast<std::size_t>(eid[k])].push_back(hf[h][lf]);
        if (fcount[static_cast<std::size_t>(hf[h][lf])] == 1) bedge[k]++;
      }
    }
  for (std::size_t e = 0; e < ef.size(); ++e) {
    auto& fl = ef[e];
    std::sort(fl.begin(), fl.end());
    fl.erase(std::unique(fl.begin(), fl.end()), fl.end());
    std::size_t nb = 0;
    for (int f : fl)
      if (fcount[static_cast<std::size_t>(f)] == 1) ++nb;
    const std::size_t ni = fl.size() - nb, nh = static_cast<std::size_t>(ehex[e]);
    if (!((nb == 0 && ni == nh) || (nb == 2 && ni + 1 == nh))) ++d.edge_rings_not_a_cycle_or_path;
  }
  for (const auto& be : bedge)
    if (be.second != 2) ++d.boundary_edges_not_in_two_boundary_quads;
  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& h : mesh.hexes)
    for (int v : h) used[static_cast<std::size_t>(v)] = 1;
  const long V = static_cast<long>(std::count(used.begin(), used.end(), 1));
  d.euler_characteristic = V - static_cast<long>(ehex.size()) + static_cast<long>(fcount.size()) - static_cast<long>(H);
  if (expected_euler != LONG_MIN) {
    d.solid_euler_characteristic = expected_euler;
  } else {
    std::vector<std::array<int, 4>> boundary;
    for (std::size_t h = 0; h < H; ++h)
      for (int lf = 0; lf < 6; ++lf)
        if (fcount[static_cast<std::size_t>(hf[h][lf])] == 1) boundary.push_back(hex_face_nodes(mesh.hexes[h], lf));
    d.solid_euler_characteristic = solid_euler_characteristic(boundary, mesh.points.size());
  }
  return d;
}

// `d` = `whole` with the counts of a part of it, `old_part`, replaced by
// `new_part` (the counts and the Euler characteristic; the solid's stays
// that of `d`): a local change counted on the hexes around it.
inline void topology_defects_shift(Topology_defects& d, const Topology_defects& whole,
                                   const Topology_defects& old_part, const Topology_defects& new_part) {
  auto shift = [](std::size_t w, std::size_t o, std::size_t n) { return w - o + n; };  // o is a part of w
  d.non_simplicial_meets =
      shift(whole.non_simplicial_meets, old_part.non_simplicial_meets, new_part.non_simplicial_meets);
  d.non_distinct_sup_cells =
      shift(whole.non_distinct_sup_cells, old_part.non_distinct_sup_cells, new_part.non_distinct_sup_cells);
  d.faces_in_more_than_two_hexes = shift(whole.faces_in_more_than_two_hexes, old_part.faces_in_more_than_two_hexes,
                                         new_part.faces_in_more_than_two_hexes);
  d.edge_rings_not_a_cycle_or_path = shift(whole.edge_rings_not_a_cycle_or_path,
                                           old_part.edge_rings_not_a_cycle_or_path,
                                           new_part.edge_rings_not_a_cycle_or_path);
  d.boundary_edges_not_in_two_boundary_quads = shift(whole.boundary_edges_not_in_two_boundary_quads,
                                                     old_part.boundary_edges_not_in_two_boundary_quads,
                                                     new_part.boundary_edges_not_in_two_boundary_quads);
  d.duplicate_hexes = shift(whole.duplicate_hexes, old_part.duplicate_hexes, new_part.duplicate_hexes);
  d.euler_characteristic = whole.euler_characteristic - old_part.euler_characteristic + new_part.euler_characteristic;
}

// true when `a` and `b` have the same counts (not comparing the Euler
// characteristics: a debugging check of a local count against the whole one)
inline bool same_topology_counts(const Topology_defects& a, const Topology_defects& b) {
  return a.non_simplicial_meets == b.non_simplicial_meets && a.non_distinct_sup_cells == b.non_distinct_sup_cells &&
         a.faces_in_more_than_two_hexes == b.faces_in_more_than_two_hexes &&
         a.edge_rings_not_a_cycle_or_path == b.edge_rings_not_a_cycle_or_path &&
         a.boundary_edges_not_in_two_boundary_quads == b.boundary_edges_not_in_two_boundary_quads &&
         a.duplicate_hexes == b.duplicate_hexes;
}

// The hexes `region` of `mesh` as a mesh of their own, nodes renumbered
// (the topology of those hexes, without positions).
inline Hex_mesh rd_sub_mesh(const Hex_mesh& mesh, const std::vector<int>& region) {
  Hex_mesh sub;
  sub.hexes.reserve(region.size());
  std::unordered_map<int, int> id;
  id.reserve(8 * region.size() + 16);
  for (int h : region) {
    std::array<int, 8> c = mesh.hexes[static_cast<std::size_t>(h)];
    for (int& v : c) v = id.emplace(v, static_cast<int>(id.size())).first->second;
    sub.hexes.push_back(c);
  }
  sub.points.assign(id.size(), Point_3d{{0, 0, 0}});
  return sub;
}

// The topological defects of `after`, a copy of `before` in which some
// hexes were changed in place and some appended (none removed), from
// `d_before` = topology_defects(before) and `nh_before` =
// rd_node_hexes(before), counting only around the change; the same numbers
// as topology_defects(after). Every defect (and every cell of the Euler
// characteristic) belongs to an entity (hex, pair of hexes, face, edge,
// node) and is decided by the hexes containing it. Let K be the nodes of
// the changed and appended hexes (before and after the change). An entity
// with no node in K is contained by unchanged hexes only, the same in both
// meshes; one with a node in K only by hexes having a node in K. So each
// count changes by as much as it changes between the two sub-meshes made of
// the hexes with a node in K, before and after.
inline Topology_defects topology_defects_after(const Hex_mesh& before, const Topology_defects& d_before,
                                               const std::vector<std::vector<int>>& nh_before,
                                               const Hex_mesh& after) {
  const std::size_t Hb = before.hexes.size(), Ha = after.hexes.size();
  if (Ha < Hb || after.points.size() < before.points.size() || nh_before.size() != before.points.size())
    return topology_defects(after, d_before.solid_euler_characteristic);
  std::vector<int> key;
  for (std::size_t h = 0; h < Ha; ++h) {
    if (h < Hb && after.hexes[h] == before.hexes[h]) continue;
    if (h < Hb) key.insert(key.end(), before.hexes[h].begin(), before.hexes[h].end());
    key.insert(key.end(), after.hexes[h].begin(), after.hexes[h].end());
  }
  if (key.empty()) return d_before;
  std::sort(key.begin(), key.end());
  key.erase(std::unique(key.begin(), key.end()), key.end());
  // the hexes with a node in K: the same indices in both meshes (a changed
  // hex had only nodes of K), plus the appended ones after
  std::vector<int> region;
  for (int v : key)
    if (v >= 0 && static_cast<std::size_t>(v) < nh_before.size())
      region.insert(region.end(), nh_before[static_cast<std::size_t>(v)].begin(),
                    nh_before[static_cast<std::size_t>(v)].end());
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  const Topology_defects b = topology_defects(rd_sub_mesh(before, region), 1);
  for (std::size_t h = Hb; h < Ha; ++h) region.push_back(static_cast<int>(h));
  const Topology_defects a = topology_defects(rd_sub_mesh(after, region), 1);
  Topology_defects d;
  topology_defects_shift(d, d_before, b, a);
  d.solid_euler_characteristic = d_before.solid_euler_characteristic;  // a local change keeps the solid
#ifdef CGAL_WHISKER_WEAVING_CHECK_DEFECTS
  // a debugging check of the local count against the whole one
  const Topology_defects full = topology_defects(after);
  if (!same_topology_counts(full, d) || full.euler_characteristic != d.euler_characteristic) {
    std::fprintf(stderr, "topology_defects_after: local count differs from the whole one\n");
    std::abort();
  }
#endif
  return d;
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_TOPOLOGY_DEFECTS_H
