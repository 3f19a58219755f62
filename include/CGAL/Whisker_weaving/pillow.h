// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_PILLOW_H
#define CGAL_WHISKER_WEAVING_PILLOW_H

/// \file pillow.h
/// Pillowing of a hex mesh (paper §5.1): a new sheet of hexes inserted
/// around a set of hexes (the *shrink set*), and the boundary layer (the
/// pillow of all hexes, the new sheet parallel to the boundary).
///
/// Works on degenerate hex complexes too (hexes with repeated nodes, two hexes
/// sharing three nodes, faces in more than two hexes): faces are handled as
/// node 4-tuples (sorted keys), nothing else is assumed.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/internal/hex_complex.h>
#include <CGAL/Whisker_weaving/internal/union_find.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Parameters of `pillow_hexes()` and `boundary_layer()`: where the copies of
/// the nodes go.
struct Pillow_options {
  /// a copy of an interior node moves this fraction of the way from the node
  /// towards the average centroid of the shrink-set hexes around it
  double inset = 0.3;
  /// a copy of a node of the mesh boundary moves along the average inward
  /// normal of the boundary quads around it by this fraction of the average
  /// length of the boundary edges at the node (capped by `inset_cap` times
  /// the distance to the centroid of the shrink-set hexes around it)
  double boundary_offset = 0.25;
  /// see `boundary_offset`
  double inset_cap = 0.6;
};

namespace internal {

// The layer hex on an outer face `f` (listed counter-clockwise seen from the
// side the new sheet faces: outward from the shrink set) and its inner copy
// `g` (g[i] is the copy of f[i]): bottom face 0-3-2-1 = f, top = g.
inline std::array<int, 8> pillow_layer_hex(const std::array<int, 4>& f, const std::array<int, 4>& g) {
  return {{f[0], f[3], f[2], f[1], g[0], g[3], g[2], g[1]}};
}

/// The copies a pillow makes: node `first + i` is the copy of node
/// `orig[i]`, and `copy_of[n]` is the copy of node `n` (`n < first`), -1 for
/// a node without one. The sums of the placement are indexed by copy, so a
/// small pillow in a large mesh costs no array of the size of the mesh but
/// `copy_of`.
struct Pillow_copies {
  std::size_t first = 0;
  std::vector<int> orig;
  std::vector<int> copy_of;
  /// the index of the copy of node `n` among the copies (`n` has one)
  std::size_t of(int n) const { return static_cast<std::size_t>(copy_of[static_cast<std::size_t>(n)]) - first; }
};

// For each copy i (node first + i) used by some of `hexes` (all hexes when
// null), the sum and the number of the centroids of those hexes (each
// distinct node counted once per hex).
inline void pillow_copy_centroids(const Hex_mesh& mesh, const Pillow_copies& cp, const std::vector<int>* hexes,
                                  std::vector<Point_3d>& csum, std::vector<int>& ccount) {
  csum.assign(cp.orig.size(), Point_3d{{0, 0, 0}});
  ccount.assign(cp.orig.size(), 0);
  const std::size_t count = hexes ? hexes->size() : mesh.hexes.size();
  for (std::size_t i = 0; i < count; ++i) {
    const auto& c = mesh.hexes[hexes ? static_cast<std::size_t>((*hexes)[i]) : i];
    Point_3d ctr{{0, 0, 0}};
    for (int v : c)
      for (int k = 0; k < 3; ++k) ctr[k] += mesh.points[static_cast<std::size_t>(v)][k] / 8.0;
    std::array<int, 8> s = c;
    std::sort(s.begin(), s.end());
    for (int j = 0; j < 8; ++j) {
      if (j > 0 && s[j] == s[j - 1]) continue;
      if (static_cast<std::size_t>(s[j]) < cp.first) continue;  // not a copy: the copies are the last nodes
      const std::size_t o = static_cast<std::size_t>(s[j]) - cp.first;
      for (int k = 0; k < 3; ++k) csum[o][k] += ctr[k];
      ccount[o]++;
    }
  }
}

// Adds Newell's normal of the quad `q` (positions `P`, negated: inward for
// an outward quad) to `nsum` and the lengths of its two edges at each node to
// `lsum` / `lcount`, at the index `at(node)`.
template <class At>
void pillow_add_normals(const std::vector<Point_3d>& P, const std::array<int, 4>& q, At&& at,
                        std::vector<Point_3d>& nsum, std::vector<double>& lsum, std::vector<int>& lcount) {
  const Point_3d nn = newell_normal(P, q);
  for (int i = 0; i < 4; ++i) {
    const std::size_t o = at(i);
    for (int k = 0; k < 3; ++k) nsum[o][k] -= nn[k];
    for (int j : {i + 1, i + 3}) {
      const Point_3d& a = P[static_cast<std::size_t>(q[i])];
      const Point_3d& b = P[static_cast<std::size_t>(q[j % 4])];
      lsum[o] += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                           (a[2] - b[2]) * (a[2] - b[2]));
      lcount[o]++;
    }
  }
}

// The positions of the copies (by copy index) of a pillow of `set_hexes`
// (already renumbered); `outer_faces` the mesh-boundary faces among the set's
// boundary faces, `inner_faces` the others (original nodes, outward).
inline std::vector<Point_3d> pillow_copy_positions(const Hex_mesh& mesh, const Pillow_copies& cp,
                                                   const std::vector<int>& set_hexes,
                                                   const std::vector<std::array<int, 4>>& outer_faces,
                                                   const std::vector<std::array<int, 4>>& inner_faces,
                                                   const Pillow_options& opt) {
  const std::size_t C = cp.orig.size();
  std::vector<Point_3d> csum;
  std::vector<int> ccount;
  pillow_copy_centroids(mesh, cp, &set_hexes, csum, ccount);
  // inward normals and edge lengths from the mesh-boundary faces
  std::vector<Point_3d> nsum(C, Point_3d{{0, 0, 0}});
  std::vector<double> lsum(C, 0);
  std::vector<int> lcount(C, 0);
  // nodes on a boundary face of the set that is not on the mesh boundary move
  // towards the centroid (the inward normal would slide them along that face)
  std::vector<char> on_inner(C, 0);
  for (const auto& f : inner_faces)
    for (int v : f) on_inner[cp.of(v)] = 1;
  for (const auto& f : outer_faces)
    pillow_add_normals(mesh.points, f, [&](int i) { return cp.of(f[i]); }, nsum, lsum, lcount);
  std::vector<Point_3d> out(C);
  for (std::size_t n = 0; n < C; ++n) {
    const Point_3d p = mesh.points[static_cast<std::size_t>(cp.orig[n])];
    Point_3d& q = out[n];
    q = p;
    if (ccount[n] == 0) continue;
    Point_3d c;
    for (int k = 0; k < 3; ++k) c[k] = csum[n][k] / ccount[n] - p[k];  // towards the centroid
    const double dc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double nl = std::sqrt(nsum[n][0] * nsum[n][0] + nsum[n][1] * nsum[n][1] + nsum[n][2] * nsum[n][2]);
    if (lcount[n] > 0 && nl > 0 && dc > 0 && !on_inner[n]) {
      Point_3d d;
      for (int k = 0; k < 3; ++k) d[k] = nsum[n][k] / nl;
      const double along = d[0] * c[0] + d[1] * c[1] + d[2] * c[2];
      if (along > 0) {
        double len = opt.boundary_offset * lsum[n] / lcount[n];
        len = std::min(len, opt.inset_cap * dc);
        for (int k = 0; k < 3; ++k) q[k] = p[k] + len * d[k];
        continue;
      }
    }
    for (int k = 0; k < 3; ++k) q[k] = p[k] + opt.inset * c[k];
  }
  return out;
}

/// The block of the hex a pillow appends on the face `g` of an existing hex,
/// for a mesh without a `Hex_complex`: the block of the first hex (by index)
/// having that face, 1 when none has it. Made after the hexes took their
/// copies, before the layer is appended.
class Pillow_blocks {
 public:
  explicit Pillow_blocks(const Hex_mesh& mesh) {
    for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
      for (const auto& lf : hex_faces()) {
        std::array<int, 4> f;
        for (int i = 0; i < 4; ++i) f[std::size_t(i)] = mesh.hexes[h][std::size_t(lf[std::size_t(i)])];
        block_of_face_.emplace(sorted_quad(f), mesh.block[h]);
      }
  }
  /// the block for the new hex on the face `g` of an existing hex
  int operator()(const std::array<int, 4>& g) const {
    const auto it = block_of_face_.find(sorted_quad(g));
    return it != block_of_face_.end() ? it->second : 1;
  }

 private:
  std::unordered_map<std::array<int, 4>, int, Index_array_hash> block_of_face_;
};

/// The same for a mesh held by a `Hex_complex`, from its face incidences:
/// the block of the first hex below `hexes_before` (the hexes before the
/// layer) having the face `g`, 1 when none has it.
inline int pillow_block_of_face(const Hex_complex& cx, const std::array<int, 4>& g, std::size_t hexes_before) {
  int block = 1;
  bool found = false;
  cx.for_each_face_incidence(sorted_quad(g), [&](int h, int) {
    if (!found && static_cast<std::size_t>(h) < hexes_before) {
      block = cx.mesh().block[static_cast<std::size_t>(h)];
      found = true;
    }
  });
  return block;
}

/// The changes of a pillow made on a mesh without a `Hex_complex` (the
/// trial copies of `resolve_degeneracies()`): the members of `Hex_complex`
/// a pillow uses, with the same effect on the mesh, minus the incidences.
struct Pillow_mesh_editor {
  Hex_mesh& m;
  const Hex_mesh& mesh() const { return m; }
  int add_node(const Point_3d& p, bool flag = false) {
    const Point_3d q = p;  // p may be a point of the mesh
    const std::size_t v = m.points.size();
    m.points.push_back(q);
    if (m.on_surface.size() < v) m.on_surface.resize(v, 0);
    if (m.on_surface.size() == v) m.on_surface.push_back(flag ? 1 : 0);
    else m.on_surface[v] = flag ? 1 : 0;
    return static_cast<int>(v);
  }
  void set_point(int v, const Point_3d& p) { m.points[static_cast<std::size_t>(v)] = p; }
  void set_hex(int h, const std::array<int, 8>& c) { m.hexes[static_cast<std::size_t>(h)] = c; }
  int add_hex(const std::array<int, 8>& c, std::optional<std::uint8_t> origin = std::nullopt,
              std::optional<int> block = std::nullopt) {
    m.hexes.push_back(c);
    if (origin) m.origin.push_back(*origin);
    if (block) m.block.push_back(*block);
    return static_cast<int>(m.hexes.size()) - 1;
  }
};

/// The boundary faces of a shrink set (outward, original nodes), all and
/// split into those on the mesh boundary (`outer`) and the others (`inner`).
struct Pillow_faces {
  std::vector<std::array<int, 4>> boundary, outer, inner;
  /// files the face `f` of the set, had `in_set` times by hexes of the set
  /// and `outside` times by other hexes: a face of the set counts as interior
  /// when every hex having it is in the set and it is had an even number of times
  void add(const std::array<int, 4>& f, int in_set, int outside) {
    if (outside == 0 && in_set % 2 == 0) return;
    boundary.push_back(f);
    if (in_set + outside == 1) outer.push_back(f);  // a face of the mesh boundary
    else inner.push_back(f);
  }
};

/// The boundary faces of `shrink_set` from the face incidences of `cx`.
/// O(set size) expected (O(H) when the incidences must be built).
inline Pillow_faces pillow_faces(const Hex_complex& cx, const std::vector<int>& shrink_set,
                                 const std::vector<char>& in_set) {
  Pillow_faces out;
  for (int h : shrink_set)
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = hex_face_nodes(cx.mesh().hexes[static_cast<std::size_t>(h)], lf);
      int inside = 0, outside = 0;
      cx.for_each_face_incidence(sorted_quad(f), [&](int g, int) { ++(in_set[static_cast<std::size_t>(g)] ? inside : outside); });
      out.add(f, inside, outside);
    }
  return out;
}

/// The same for a mesh without a `Hex_complex`: the faces of the set are
/// counted in a map, and a hex outside the set is looked at only for its
/// faces whose 4 nodes are nodes of the set. O(H) (one pass over the hexes).
inline Pillow_faces pillow_faces(const Hex_mesh& mesh, const std::vector<int>& shrink_set,
                                 const std::vector<char>& in_set) {
  // face key -> (occurrences in the set, occurrences outside)
  std::unordered_map<std::array<int, 4>, std::array<int, 2>, Index_array_hash> count;
  std::vector<char> set_node(mesh.points.size(), 0);
  for (int h : shrink_set) {
    for (int v : mesh.hexes[static_cast<std::size_t>(h)]) set_node[static_cast<std::size_t>(v)] = 1;
    for (int lf = 0; lf < 6; ++lf)
      count[sorted_quad(hex_face_nodes(mesh.hexes[static_cast<std::size_t>(h)], lf))][0]++;
  }
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    if (in_set[h]) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = hex_face_nodes(mesh.hexes[h], lf);
      if (!set_node[static_cast<std::size_t>(f[0])] || !set_node[static_cast<std::size_t>(f[1])] ||
          !set_node[static_cast<std::size_t>(f[2])] || !set_node[static_cast<std::size_t>(f[3])])
        continue;
      const auto it = count.find(sorted_quad(f));
      if (it != count.end()) it->second[1]++;
    }
  }
  Pillow_faces out;
  for (int h : shrink_set)
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = hex_face_nodes(mesh.hexes[static_cast<std::size_t>(h)], lf);
      const auto& c = count[sorted_quad(f)];
      out.add(f, c[0], c[1]);
    }
  return out;
}

/// `in_set` for `shrink_set` of a mesh of H hexes, or the error of a hex
/// out of range or repeated
inline Status pillow_check_set(std::size_t H, const std::vector<int>& shrink_set, std::vector<char>& in_set) {
  in_set.assign(H, 0);
  for (int h : shrink_set) {
    if (h < 0 || static_cast<std::size_t>(h) >= H)
      return Error(Error_kind::index_out_of_range, "pillow_hexes: hex " + std::to_string(h) +
                                                       " of the shrink set is not in the mesh (" +
                                                       std::to_string(H) + " hexes)");
    if (in_set[static_cast<std::size_t>(h)])
      return Error(Error_kind::index_out_of_range,
                   "pillow_hexes: hex " + std::to_string(h) + " is twice in the shrink set");
    in_set[static_cast<std::size_t>(h)] = 1;
  }
  return Status();
}

/// the error of a node index of `mesh` out of range (a `Hex_complex` needs
/// them in range), or success
inline Status pillow_check_nodes(const Hex_mesh& mesh) {
  const std::size_t N = mesh.points.size();
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    for (int v : mesh.hexes[h])
      if (v < 0 || static_cast<std::size_t>(v) >= N)
        return Error(Error_kind::index_out_of_range,
                     "pillow_hexes: hex " + std::to_string(h) + " refers to node " + std::to_string(v) +
                         ", but there are " + std::to_string(N) + " nodes");
  return Status();
}

/// The pillow itself, once its boundary faces `pf` are known: one copy per
/// node of those faces, which replaces it in the hexes of the set, the copies
/// placed, one layer hex per boundary face. Every change goes through
/// `ed` (a `Hex_complex` or a `Pillow_mesh_editor`); `block_of(g, hexes
/// before)` gives the block of the layer hex on the copy face `g` when the
/// mesh has blocks.
template <class Editor, class Block_of>
void pillow_apply(Editor& ed, const std::vector<int>& shrink_set, const Pillow_faces& pf,
                  const Pillow_options& options, Block_of&& block_of) {
  const Hex_mesh& mesh = ed.mesh();
  Pillow_copies cp;
  cp.first = mesh.points.size();
  cp.copy_of.assign(cp.first, -1);
  for (const auto& f : pf.boundary)
    for (int v : f)
      if (cp.copy_of[static_cast<std::size_t>(v)] < 0) {
        cp.copy_of[static_cast<std::size_t>(v)] = ed.add_node(mesh.points[static_cast<std::size_t>(v)]);
        cp.orig.push_back(v);
      }
  for (int h : shrink_set) {
    std::array<int, 8> c = mesh.hexes[static_cast<std::size_t>(h)];
    for (int& v : c)
      if (cp.copy_of[static_cast<std::size_t>(v)] >= 0) v = cp.copy_of[static_cast<std::size_t>(v)];
    ed.set_hex(h, c);
  }
  const std::vector<Point_3d> q = pillow_copy_positions(mesh, cp, shrink_set, pf.outer, pf.inner, options);
  for (std::size_t i = 0; i < q.size(); ++i) ed.set_point(static_cast<int>(cp.first + i), q[i]);
  const std::size_t hexes_before = mesh.hexes.size();
  const bool blocks = !mesh.block.empty() && mesh.block.size() == hexes_before;
  for (const auto& f : pf.boundary) {
    std::array<int, 4> g;
    for (int i = 0; i < 4; ++i) g[i] = cp.copy_of[static_cast<std::size_t>(f[i])];
    ed.add_hex(pillow_layer_hex(f, g), std::nullopt,
               blocks ? std::optional<int>(block_of(g, hexes_before)) : std::nullopt);
  }
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Inserts a pillow sheet around the hexes `shrink_set` of `mesh`.
///
/// The boundary of the shrink set is made of the faces of its hexes that are
/// not shared with another hex of the set: faces shared with a hex outside
/// the set and faces of the mesh boundary. Every node of these faces gets one
/// copy, which replaces it in the hexes of the set; then one new hex is added
/// per boundary face, between the face (original nodes) and its copy, in VTK
/// order with positive orientation (the face's outward side is the new hex's
/// bottom face 0-3-2-1, the copy is its top face 4-5-6-7). The hexes of the
/// set keep their indices; new hexes and nodes are appended.
///
/// With the whole mesh as shrink set, the set's boundary is the mesh boundary
/// and the result is a boundary layer: the boundary nodes stay where they
/// are (and keep their `on_surface` flags), their copies move inward and are
/// interior nodes. Copies of nodes of the mesh boundary move along the
/// average inward normal when all the set's boundary faces at the node are on
/// the mesh boundary, other copies towards the centroid of the shrink-set
/// hexes around them (see `Pillow_options`).
///
/// Faces are compared as sets of nodes (sorted 4-tuples), so degenerate
/// complexes are accepted: a face of the set counts as interior when every
/// hex having it is in the set and it is had an even number of times.
///
/// Returns an error (and leaves `mesh` unchanged) when a hex index of
/// `shrink_set` is out of range or repeated, or a node index of `mesh` is out
/// of range. An empty shrink set does nothing.
inline Status pillow_hexes(Hex_mesh& mesh, const std::vector<int>& shrink_set, const Pillow_options& options = {}) {
  // The mesh overload, for callers that hold no Hex_complex (the trial copies
  // of resolve_degeneracies(), many per mesh): building the kernel's face
  // incidences for one small pillow would cost more than the one pass of
  // internal::pillow_faces(mesh, ...) over the hexes.
  if (shrink_set.empty()) return Status();
  std::vector<char> in_set;
  Status st = internal::pillow_check_set(mesh.hexes.size(), shrink_set, in_set);
  if (st.ok()) st = internal::pillow_check_nodes(mesh);
  if (!st.ok()) return st;
  const internal::Pillow_faces pf = internal::pillow_faces(mesh, shrink_set, in_set);
  if (pf.boundary.empty()) return Status();
  internal::Pillow_mesh_editor ed{mesh};
  std::unique_ptr<internal::Pillow_blocks> blocks;  // made when first needed: after the renumbering
  internal::pillow_apply(ed, shrink_set, pf, options, [&](const std::array<int, 4>& g, std::size_t) {
    if (!blocks) blocks.reset(new internal::Pillow_blocks(mesh));
    return (*blocks)(g);
  });
  return Status();
}

/// `pillow_hexes()` on the mesh of `cx`, every change through it (so that it
/// can be undone with `rollback()` and its incidences stay current). The
/// boundary of the shrink set comes from the face incidences of `cx`: O(set
/// size) expected, plus O(N) for the table of copies, when the incidences
/// are built. A shrink set of more than a quarter of the hexes drops them
/// (`defer_incidences()`: updating them hex by hex would cost more than
/// building them again when next used). Errors as the mesh overload, except
/// that node indices in range are a precondition of `cx`.
inline Status pillow_hexes(internal::Hex_complex& cx, const std::vector<int>& shrink_set,
                           const Pillow_options& options = {}) {
  if (shrink_set.empty()) return Status();
  std::vector<char> in_set;
  const Status st = internal::pillow_check_set(cx.number_of_hexes(), shrink_set, in_set);
  if (!st.ok()) return st;
  const internal::Pillow_faces pf = internal::pillow_faces(cx, shrink_set, in_set);
  if (pf.boundary.empty()) return Status();
  if (4 * shrink_set.size() > cx.number_of_hexes()) cx.defer_incidences();
  internal::pillow_apply(cx, shrink_set, pf, options, [&](const std::array<int, 4>& g, std::size_t hexes_before) {
    return internal::pillow_block_of_face(cx, g, hexes_before);
  });
  return Status();
}

/// `boundary_layer()` on the mesh of `cx`: `pillow_hexes(cx, all hexes)`.
inline Status boundary_layer(internal::Hex_complex& cx, const Pillow_options& options = {}) {
  std::vector<int> all(cx.number_of_hexes());
  for (std::size_t h = 0; h < all.size(); ++h) all[h] = static_cast<int>(h);
  return pillow_hexes(cx, all, options);
}

/// \ingroup PkgWhiskerWeavingRef
/// The boundary layer: `pillow_hexes()` with all hexes as shrink set. The
/// mesh boundary is unchanged; one new hex per boundary quad.
inline Status boundary_layer(Hex_mesh& mesh, const Pillow_options& options = {}) {
  if (!mesh.hexes.empty()) {
    const Status st = internal::pillow_check_nodes(mesh);
    if (!st.ok()) return st;
  }
  internal::Hex_complex cx(mesh);
  return boundary_layer(cx, options);
}

namespace internal {

// The positions of the copies (by copy index) of the boundary layer against
// a surface (`boundary_layer(cx, surface, node_map)`): along the inward
// normal of the surface quads around the copied mesh node (surface
// positions), else towards the centroid of the hexes around the copy.
inline std::vector<Point_3d> surface_layer_positions(const Hex_mesh& mesh, const Pillow_copies& cp,
                                                     const Quad_surface& surface, const std::vector<int>& node_map,
                                                     const Pillow_options& options) {
  const std::size_t C = cp.orig.size();
  std::vector<Point_3d> nsum(C, Point_3d{{0, 0, 0}});
  std::vector<double> lsum(C, 0);
  std::vector<int> lcount(C, 0);
  for (const auto& q : surface.quads)
    pillow_add_normals(surface.points, q, [&](int i) { return cp.of(node_map[static_cast<std::size_t>(q[i])]); },
                       nsum, lsum, lcount);
  // centroids of the hexes around each copy
  std::vector<Point_3d> csum;
  std::vector<int> ccount;
  pillow_copy_centroids(mesh, cp, nullptr, csum, ccount);
  std::vector<Point_3d> out(C);
  for (std::size_t n = 0; n < C; ++n) {
    const Point_3d p = mesh.points[static_cast<std::size_t>(cp.orig[n])];
    Point_3d& q = out[n];
    q = p;
    const double nl = std::sqrt(nsum[n][0] * nsum[n][0] + nsum[n][1] * nsum[n][1] + nsum[n][2] * nsum[n][2]);
    double len = lcount[n] > 0 ? options.boundary_offset * lsum[n] / lcount[n] : 0;
    Point_3d c{{0, 0, 0}};
    double dc = 0;
    if (ccount[n] > 0) {
      for (int k = 0; k < 3; ++k) c[k] = csum[n][k] / ccount[n] - p[k];
      dc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
    if (nl > 0) {
      Point_3d d;
      for (int k = 0; k < 3; ++k) d[k] = nsum[n][k] / nl;
      if (dc > 0) len = std::min(len, options.inset_cap * dc);
      for (int k = 0; k < 3; ++k) q[k] = p[k] + len * d[k];
    } else {
      for (int k = 0; k < 3; ++k) q[k] = p[k] + options.inset * c[k];
    }
  }
  return out;
}

// the error of `boundary_layer(mesh, surface, node_map)`'s arguments, or success
inline Status surface_layer_check(const Hex_mesh& mesh, const Quad_surface& surface,
                                  const std::vector<int>& node_map) {
  const std::size_t ns = surface.points.size();
  const std::size_t N = mesh.points.size();
  if (node_map.size() != ns)
    return Error(Error_kind::index_out_of_range, "boundary_layer: the node map has " +
                                                     std::to_string(node_map.size()) + " entries for " +
                                                     std::to_string(ns) + " surface nodes");
  if (N < ns)
    return Error(Error_kind::index_out_of_range, "boundary_layer: the mesh has fewer nodes than the surface");
  for (std::size_t i = 0; i < ns; ++i)
    if (node_map[i] < 0 || static_cast<std::size_t>(node_map[i]) >= N)
      return Error(Error_kind::index_out_of_range, "boundary_layer: surface node " + std::to_string(i) +
                                                       " maps to node " + std::to_string(node_map[i]) +
                                                       ", not in the mesh");
  for (const auto& q : surface.quads)
    for (int v : q)
      if (v < 0 || static_cast<std::size_t>(v) >= ns)
        return Error(Error_kind::index_out_of_range, "boundary_layer: a surface quad refers to vertex " +
                                                         std::to_string(v) + ", not in the surface");
  return Status();
}

}  // namespace internal

/// `boundary_layer(mesh, surface, node_map)` on the mesh of `cx`, every
/// change through it. It renumbers every hex: the incidences are dropped
/// first (`defer_incidences()`) and built again when next used.
inline Status boundary_layer(internal::Hex_complex& cx, const Quad_surface& surface,
                             const std::vector<int>& node_map, const Pillow_options& options = {}) {
  const Hex_mesh& mesh = cx.mesh();
  {
    const Status st = internal::surface_layer_check(mesh, surface, node_map);
    if (!st.ok()) return st;
  }
  const std::size_t ns = surface.points.size();
  internal::Pillow_copies cp;
  cp.first = mesh.points.size();
  cp.copy_of.assign(cp.first, -1);
  for (std::size_t i = 0; i < ns; ++i) {
    const std::size_t m = static_cast<std::size_t>(node_map[i]);
    if (cp.copy_of[m] < 0) {
      cp.copy_of[m] = cx.add_node(mesh.points[m]);
      cp.orig.push_back(static_cast<int>(m));
    }
  }
  for (std::size_t i = 0; i < ns; ++i) {
    cx.set_surface_flag(static_cast<int>(i), true);
    cx.set_point(static_cast<int>(i), surface.points[i]);
  }
  cx.defer_incidences();
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    std::array<int, 8> c = mesh.hexes[h];
    for (int& v : c)
      if (cp.copy_of[static_cast<std::size_t>(v)] >= 0) v = cp.copy_of[static_cast<std::size_t>(v)];
    cx.set_hex(static_cast<int>(h), c);
  }
  const std::vector<Point_3d> q = internal::surface_layer_positions(mesh, cp, surface, node_map, options);
  for (std::size_t i = 0; i < q.size(); ++i) cx.set_point(static_cast<int>(cp.first + i), q[i]);
  const std::size_t hexes_before = mesh.hexes.size();
  const bool blocks = !mesh.block.empty() && mesh.block.size() == hexes_before;
  for (const auto& f : surface.quads) {
    std::array<int, 4> g;
    for (int i = 0; i < 4; ++i) g[i] = cp.copy_of[static_cast<std::size_t>(node_map[static_cast<std::size_t>(f[i])])];
    cx.add_hex(internal::pillow_layer_hex(f, g), std::nullopt,
               blocks ? std::optional<int>(internal::pillow_block_of_face(cx, g, hexes_before)) : std::nullopt);
  }
  return Status();
}

/// \ingroup PkgWhiskerWeavingRef
/// A boundary layer against a surface whose nodes may be identified in the
/// mesh (through-cells of paper §5): `node_map[i]` is the mesh node of
/// surface node `i`, and surface node `i` is mesh node `i` (same position)
/// for every `i` (the convention of `weave()`: identified surface nodes stay
/// in the mesh as unused nodes).
///
/// Every mesh node `node_map[i]` gets one copy, which replaces it in every
/// hex; then one hex is added per surface quad, between the quad (surface
/// nodes `i`, outward) and the copies of its mesh nodes. The boundary of the
/// result is the surface, with its nodes distinct again; the copies are
/// interior nodes placed like those of `boundary_layer()`. When surface
/// quads share their mesh image (glued to each other, or to hexes on both
/// sides) the new hexes are glued to each other.
///
/// Returns an error, mesh unchanged, when `node_map` has not one entry per
/// surface node, an entry out of range, or the mesh has fewer nodes than the
/// surface.
inline Status boundary_layer(Hex_mesh& mesh, const Quad_surface& surface, const std::vector<int>& node_map,
                             const Pillow_options& options = {}) {
  internal::Hex_complex cx(mesh);
  return boundary_layer(cx, surface, node_map, options);
}

namespace internal {

/// The fans of `hexes` (all having node v, and node w too when w >= 0): the
/// classes of hexes joined through the faces they share that contain v (and
/// w). Per hex its fan's index (`fan`), and the number of fans.
inline int pillow_fans(const Hex_complex& cx, const std::vector<int>& hexes, int v, int w, std::vector<int>& fan) {
  const std::size_t n = hexes.size();
  Union_find fans(n);
  std::map<std::array<int, 4>, std::size_t> first;  // face -> the first hex seen with it
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = cx.mesh().hexes[static_cast<std::size_t>(hexes[i])];
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = hex_face_nodes(c, lf);
      if (std::find(f.begin(), f.end(), v) == f.end()) continue;
      if (w >= 0 && std::find(f.begin(), f.end(), w) == f.end()) continue;
      const auto inserted = first.emplace(sorted_quad(f), i);
      if (!inserted.second) fans.unite(i, inserted.first->second);
    }
  }
  std::map<std::size_t, int> index;  // fans numbered in the order of their first hex
  fan.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    fan[i] = index.emplace(fans.find(i), static_cast<int>(index.size())).first->second;
  return static_cast<int>(index.size());
}

/// One step of `pillow_close_set()` at node v (w = -1) or edge (v, w), whose
/// hexes are `around`: when the hexes outside the set fall into several
/// fans, all but the largest (the first on a tie) join the set; when the
/// set's hexes fall into several fans with one fan outside, that fan joins
/// too. True when the set grew.
inline bool pillow_close_at(const Hex_complex& cx, const std::vector<int>& around, int v, int w,
                            std::vector<char>& in_set) {
  std::vector<int> inside, outside;
  for (int h : around) (in_set[static_cast<std::size_t>(h)] ? inside : outside).push_back(h);
  if (inside.empty() || outside.empty()) return false;
  std::vector<int> fan_in, fan_out;
  const int n_in = pillow_fans(cx, inside, v, w, fan_in);
  const int n_out = pillow_fans(cx, outside, v, w, fan_out);
  if (n_out > 1) {
    std::vector<int> size(static_cast<std::size_t>(n_out), 0);
    for (int f : fan_out) ++size[static_cast<std::size_t>(f)];
    const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::size_t i = 0; i < outside.size(); ++i)
      if (fan_out[i] != largest) in_set[static_cast<std::size_t>(outside[i])] = 1;
    return true;
  }
  if (n_in > 1) {
    for (int h : outside) in_set[static_cast<std::size_t>(h)] = 1;
    return true;
  }
  return false;
}

/// Grows the shrink set `set` (increasing on return) until, around each
/// node and each edge of its hexes, its hexes form at most one fan and the
/// other hexes at most one fan (`pillow_close_at()`, nodes after edges, in
/// increasing order, until nothing grows). Then the set's boundary is a
/// surface without pinches, and the pillow's single copy per node glues no
/// faces wrongly: a set whose hexes touch along an edge only gives that
/// edge's faces four hexes each. Returns false, `set` grown so far, when it
/// passes `max_size` hexes or 50 rounds.
inline bool pillow_close_set(const Hex_complex& cx, std::vector<int>& set, std::size_t max_size) {
  std::vector<char> in_set(cx.number_of_hexes(), 0);
  for (int h : set) in_set[static_cast<std::size_t>(h)] = 1;
  for (int round = 0; round < 50; ++round) {
    std::set<int> nodes;
    std::set<std::pair<int, int>> edges;
    for (int h : set) {
      const auto& c = cx.mesh().hexes[static_cast<std::size_t>(h)];
      nodes.insert(c.begin(), c.end());
      for (const auto& e : hex_edges()) edges.insert(std::minmax(c[e[0]], c[e[1]]));
    }
    bool grew = false;
    for (const auto& e : edges) grew = pillow_close_at(cx, cx.hexes_of_edge(e.first, e.second), e.first, e.second, in_set) || grew;
    for (int v : nodes) grew = pillow_close_at(cx, cx.hexes_of_node(v), v, -1, in_set) || grew;
    set.clear();
    for (std::size_t h = 0; h < in_set.size(); ++h)
      if (in_set[h]) set.push_back(static_cast<int>(h));
    if (!grew) return true;
    if (set.size() > max_size) return false;
  }
  return false;
}

}  // namespace internal

/// `pillow_inverted_hexes()` on the mesh of `cx`: the face neighbours come
/// from its face incidences. O(inverted hexes) expected beyond finding them
/// (O(H)) and the pillow.
inline std::size_t pillow_inverted_hexes(internal::Hex_complex& cx, const Pillow_options& options = {}) {
  const std::vector<int> bad = inverted_hexes(cx.mesh());
  if (bad.empty()) return 0;
  std::vector<int> set;
  for (int h : bad)
    for (int f = 0; f < 6; ++f) {
      const auto key = internal::sorted_quad(internal::hex_face_nodes(cx.mesh().hexes[static_cast<std::size_t>(h)], f));
      for (int g : cx.hexes_of_face(key)) set.push_back(g);
    }
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  // without pinches (a thin wall's inverted hexes touch along edges); a set
  // that would grow past 4 times its size + 100 is pillowed as it was
  std::vector<int> closed = set;
  if (internal::pillow_close_set(cx, closed, 4 * set.size() + 100)) set.swap(closed);
  return pillow_hexes(cx, set, options).ok() ? set.size() : 0;
}

/// \ingroup PkgWhiskerWeavingRef
/// Pillows the inverted hexes of `mesh` (`inverted_hexes()`) together with
/// the hexes that share a face with one of them: one sheet around that set
/// (`pillow_hexes()`), so that the nodes of the inverted hexes get copies
/// the untangler can move apart from the rest of the mesh. The set is first
/// grown until it has no pinch (`internal::pillow_close_set()`: around each
/// of its nodes and edges, one fan of its hexes and one of the others), at
/// most to 4 times its size + 100 hexes: in a wall one or two hexes thick the
/// inverted hexes and their neighbours touch along edges, and the pillow of
/// such a set put four hexes on a face.
///
/// This is for hexes that no motion of the interior nodes repairs: on a
/// held-out part (t_boxes) one hex kept a corner determinant of about
/// -1e-7 (normalised) whatever the untangler did, every node of it free; the
/// gradients of the few corner determinants near zero there were linearly
/// dependent. After this pillow, untangling left no inverted hex. Returns
/// the number of hexes in the pillowed set (0: nothing inverted, or the
/// pillow failed and `mesh` is unchanged).
inline std::size_t pillow_inverted_hexes(Hex_mesh& mesh, const Pillow_options& options = {}) {
  if (!internal::pillow_check_nodes(mesh).ok()) return 0;
  internal::Hex_complex cx(mesh);
  return pillow_inverted_hexes(cx, options);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
