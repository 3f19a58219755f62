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
#include <CGAL/Whisker_weaving/quality.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <unordered_map>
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



inline Point_3d pillow_newell_normal(const std::vector<Point_3d>& P, const std::array<int, 4>& q) {
  // Newell's normal, |n| = 2 * area for a planar quad; oriented like q
  Point_3d n{{0, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    const Point_3d& a = P[static_cast<std::size_t>(q[i])];
    const Point_3d& b = P[static_cast<std::size_t>(q[(i + 1) % 4])];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

// The layer hex on an outer face `f` (listed counter-clockwise seen from the
// side the new sheet faces: outward from the shrink set) and its inner copy
// `g` (g[i] is the copy of f[i]): bottom face 0-3-2-1 = f, top = g.
inline std::array<int, 8> pillow_layer_hex(const std::array<int, 4>& f, const std::array<int, 4>& g) {
  return {{f[0], f[3], f[2], f[1], g[0], g[3], g[2], g[1]}};
}

// For each original node n (n < copy_of.size()) whose copy is used by some of
// `hexes` (all hexes when null), the sum and the number of the centroids of
// those hexes (each distinct node counted once per hex).
inline void pillow_copy_centroids(const Hex_mesh& mesh, const std::vector<int>& copy_of,
                                  const std::vector<int>* hexes, std::vector<Point_3d>& csum,
                                  std::vector<int>& ccount) {
  const std::size_t N = copy_of.size();
  csum.assign(N, Point_3d{{0, 0, 0}});
  ccount.assign(N, 0);
  std::vector<int> orig_of(mesh.points.size(), -1);
  for (std::size_t n = 0; n < N; ++n)
    if (copy_of[n] >= 0) orig_of[static_cast<std::size_t>(copy_of[n])] = static_cast<int>(n);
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
      const int o = orig_of[static_cast<std::size_t>(s[j])];
      if (o < 0) continue;
      for (int k = 0; k < 3; ++k) csum[static_cast<std::size_t>(o)][k] += ctr[k];
      ccount[static_cast<std::size_t>(o)]++;
    }
  }
}

// New position of the copies. `copy_of[n]` is the copy of node n (-1 when n
// is not copied); `set_hexes` the hexes that use the copies (already
// renumbered); `outer_faces` the mesh-boundary faces among the set's boundary
// faces (original nodes, outward).
inline void pillow_place_copies(Hex_mesh& mesh, const std::vector<int>& copy_of, const std::vector<int>& set_hexes,
                                const std::vector<std::array<int, 4>>& outer_faces,
                                const std::vector<std::array<int, 4>>& inner_faces, const Pillow_options& opt) {
  const std::size_t N = copy_of.size();  // number of nodes before the copies
  std::vector<Point_3d> csum;
  std::vector<int> ccount;
  pillow_copy_centroids(mesh, copy_of, &set_hexes, csum, ccount);
  // inward normals and edge lengths from the mesh-boundary faces
  std::vector<Point_3d> nsum(N, Point_3d{{0, 0, 0}});
  std::vector<double> lsum(N, 0);
  std::vector<int> lcount(N, 0);
  // nodes on a boundary face of the set that is not on the mesh boundary move
  // towards the centroid (the inward normal would slide them along that face)
  std::vector<char> on_inner(N, 0);
  for (const auto& f : inner_faces)
    for (int v : f) on_inner[static_cast<std::size_t>(v)] = 1;
  for (const auto& f : outer_faces) {
    const Point_3d nn = pillow_newell_normal(mesh.points, f);
    for (int i = 0; i < 4; ++i) {
      const std::size_t v = static_cast<std::size_t>(f[i]);
      for (int k = 0; k < 3; ++k) nsum[v][k] -= nn[k];
      for (int j : {i + 1, i + 3}) {
        const Point_3d& a = mesh.points[v];
        const Point_3d& b = mesh.points[static_cast<std::size_t>(f[j % 4])];
        lsum[v] += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                             (a[2] - b[2]) * (a[2] - b[2]));
        lcount[v]++;
      }
    }
  }
  for (std::size_t n = 0; n < N; ++n) {
    if (copy_of[n] < 0) continue;
    const Point_3d p = mesh.points[n];
    Point_3d& q = mesh.points[static_cast<std::size_t>(copy_of[n])];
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
}

/// Keeps `mesh.block` (when there is one) of the size of `mesh.hexes`
/// while a pillow appends its layer hexes: each new hex on a face `g` of an
/// existing hex gets that hex's block. Call `record()` before relabelling
/// Made after the hexes took their copies, before the layer is appended.
class Pillow_blocks {
 public:
  explicit Pillow_blocks(const Hex_mesh& mesh) : on_(!mesh.block.empty() && mesh.block.size() == mesh.hexes.size()) {
    if (!on_) return;
    for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
      for (const auto& lf : hex_faces()) {
        std::array<int, 4> f;
        for (int i = 0; i < 4; ++i) f[std::size_t(i)] = mesh.hexes[h][std::size_t(lf[std::size_t(i)])];
        block_of_face_.emplace(sorted_quad(f), mesh.block[h]);
      }
  }
  /// appends the block of the new hex on the face `g` of an existing hex
  void append(Hex_mesh& mesh, const std::array<int, 4>& g) const {
    if (!on_) return;
    const auto it = block_of_face_.find(sorted_quad(g));
    mesh.block.push_back(it != block_of_face_.end() ? it->second : 1);
  }

 private:
  bool on_;
  std::unordered_map<std::array<int, 4>, int, Index_array_hash> block_of_face_;
};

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
  const std::size_t H = mesh.hexes.size();
  const std::size_t N = mesh.points.size();
  if (shrink_set.empty()) return Status();
  std::vector<char> in_set(H, 0);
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
  for (std::size_t h = 0; h < H; ++h)
    for (int v : mesh.hexes[h])
      if (v < 0 || static_cast<std::size_t>(v) >= N)
        return Error(Error_kind::index_out_of_range,
                     "pillow_hexes: hex " + std::to_string(h) + " refers to node " + std::to_string(v) +
                         ", but there are " + std::to_string(N) + " nodes");
  // face key -> (occurrences in the set, occurrences outside), for the faces
  // of the set's hexes (a hex outside the set is looked at only for its
  // faces whose 4 nodes are nodes of the set)
  std::unordered_map<std::array<int, 4>, std::array<int, 2>, internal::Index_array_hash> count;
  std::vector<char> set_node(N, 0);
  for (int h : shrink_set) {
    for (int v : mesh.hexes[static_cast<std::size_t>(h)]) set_node[static_cast<std::size_t>(v)] = 1;
    for (int lf = 0; lf < 6; ++lf)
      count[internal::sorted_quad(internal::hex_face_nodes(mesh.hexes[static_cast<std::size_t>(h)], lf))][0]++;
  }
  for (std::size_t h = 0; h < H; ++h) {
    if (in_set[h]) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = internal::hex_face_nodes(mesh.hexes[h], lf);
      if (!set_node[static_cast<std::size_t>(f[0])] || !set_node[static_cast<std::size_t>(f[1])] ||
          !set_node[static_cast<std::size_t>(f[2])] || !set_node[static_cast<std::size_t>(f[3])])
        continue;
      const auto it = count.find(internal::sorted_quad(f));
      if (it != count.end()) it->second[1]++;
    }
  }
  // boundary faces of the set: (outward, original nodes)
  std::vector<std::array<int, 4>> bfaces, outer, inner;
  for (int h : shrink_set)
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = internal::hex_face_nodes(mesh.hexes[static_cast<std::size_t>(h)], lf);
      const auto& c = count[internal::sorted_quad(f)];
      const bool interior = c[1] == 0 && c[0] % 2 == 0;
      if (interior) continue;
      bfaces.push_back(f);
      if (c[0] + c[1] == 1) outer.push_back(f);  // a face of the mesh boundary
      else inner.push_back(f);
    }
  if (bfaces.empty()) return Status();
  std::vector<int> copy_of(N, -1);
  for (const auto& f : bfaces)
    for (int v : f)
      if (copy_of[static_cast<std::size_t>(v)] < 0) {
        copy_of[static_cast<std::size_t>(v)] = static_cast<int>(mesh.points.size());
        mesh.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
      }
  mesh.on_surface.resize(mesh.points.size(), 0);
  for (int h : shrink_set)
    for (int& v : mesh.hexes[static_cast<std::size_t>(h)])
      if (copy_of[static_cast<std::size_t>(v)] >= 0) v = copy_of[static_cast<std::size_t>(v)];
  internal::pillow_place_copies(mesh, copy_of, shrink_set, outer, inner, options);
  const internal::Pillow_blocks blocks(mesh);
  for (const auto& f : bfaces) {
    std::array<int, 4> g;
    for (int i = 0; i < 4; ++i) g[i] = copy_of[static_cast<std::size_t>(f[i])];
    mesh.hexes.push_back(internal::pillow_layer_hex(f, g));
    blocks.append(mesh, g);
  }
  return Status();
}

/// \ingroup PkgWhiskerWeavingRef
/// The boundary layer: `pillow_hexes()` with all hexes as shrink set. The
/// mesh boundary is unchanged; one new hex per boundary quad.
inline Status boundary_layer(Hex_mesh& mesh, const Pillow_options& options = {}) {
  std::vector<int> all(mesh.hexes.size());
  for (std::size_t h = 0; h < all.size(); ++h) all[h] = static_cast<int>(h);
  return pillow_hexes(mesh, all, options);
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
  std::vector<int> copy_of(N, -1);
  for (std::size_t i = 0; i < ns; ++i) {
    const std::size_t m = static_cast<std::size_t>(node_map[i]);
    if (copy_of[m] < 0) {
      copy_of[m] = static_cast<int>(mesh.points.size());
      mesh.points.push_back(mesh.points[m]);
    }
  }
  mesh.on_surface.resize(mesh.points.size(), 0);
  for (std::size_t i = 0; i < ns; ++i) {
    mesh.on_surface[i] = 1;
    mesh.points[i] = surface.points[i];
  }
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    for (int& v : mesh.hexes[h])
      if (copy_of[static_cast<std::size_t>(v)] >= 0) v = copy_of[static_cast<std::size_t>(v)];
  }
  {
    // normals and lengths of the surface itself (positions of surface node i)
    // use the surface geometry around each mesh node: outward faces with
    // surface positions, accumulated on the mesh node
    std::vector<Point_3d> nsum(N, Point_3d{{0, 0, 0}});
    std::vector<double> lsum(N, 0);
    std::vector<int> lcount(N, 0);
    for (const auto& q : surface.quads) {
      const Point_3d nn = internal::pillow_newell_normal(surface.points, q);
      for (int i = 0; i < 4; ++i) {
        const std::size_t m = static_cast<std::size_t>(node_map[static_cast<std::size_t>(q[i])]);
        for (int k = 0; k < 3; ++k) nsum[m][k] -= nn[k];
        for (int j : {i + 1, i + 3}) {
          const Point_3d& a = surface.points[static_cast<std::size_t>(q[i])];
          const Point_3d& b = surface.points[static_cast<std::size_t>(q[j % 4])];
          lsum[m] += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                               (a[2] - b[2]) * (a[2] - b[2]));
          lcount[m]++;
        }
      }
    }
    // centroids of the hexes around each copy
    std::vector<Point_3d> csum;
    std::vector<int> ccount;
    internal::pillow_copy_centroids(mesh, copy_of, nullptr, csum, ccount);
    for (std::size_t n = 0; n < N; ++n) {
      if (copy_of[n] < 0) continue;
      const Point_3d p = mesh.points[n];
      Point_3d& q = mesh.points[static_cast<std::size_t>(copy_of[n])];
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
  }
  const internal::Pillow_blocks blocks(mesh);
  for (const auto& q : surface.quads) {
    std::array<int, 4> g;
    for (int i = 0; i < 4; ++i)
      g[i] = copy_of[static_cast<std::size_t>(node_map[static_cast<std::size_t>(q[i])])];
    mesh.hexes.push_back(internal::pillow_layer_hex(q, g));
    blocks.append(mesh, g);
  }
  return Status();
}

/// \ingroup PkgWhiskerWeavingRef
/// Pillows the inverted hexes of `mesh` (`inverted_hexes()`) together with
/// the hexes that share a face with one of them: one sheet around that set
/// (`pillow_hexes()`), so that the nodes of the inverted hexes get copies
/// the untangler can move apart from the rest of the mesh.
///
/// This is for hexes that no motion of the interior nodes repairs: on a
/// held-out part (t_boxes) one hex kept a corner determinant of about
/// -1e-7 (normalised) whatever the untangler did, every node of it free; the
/// gradients of the few corner determinants near zero there were linearly
/// dependent. After this pillow, untangling left no inverted hex. Returns
/// the number of hexes in the pillowed set (0: nothing inverted, or the
/// pillow failed and `mesh` is unchanged).
inline std::size_t pillow_inverted_hexes(Hex_mesh& mesh, const Pillow_options& options = {}) {
  const std::vector<int> bad = inverted_hexes(mesh);
  if (bad.empty()) return 0;
  auto key = [&](std::size_t h, int f) { return internal::sorted_quad(internal::hex_face_nodes(mesh.hexes[h], f)); };
  std::vector<std::array<int, 4>> faces;
  for (int h : bad)
    for (int f = 0; f < 6; ++f) faces.push_back(key(static_cast<std::size_t>(h), f));
  std::sort(faces.begin(), faces.end());
  std::vector<int> set;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    for (int f = 0; f < 6; ++f)
      if (std::binary_search(faces.begin(), faces.end(), key(h, f))) {
        set.push_back(static_cast<int>(h));
        break;
      }
  return pillow_hexes(mesh, set, options).ok() ? set.size() : 0;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
