// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_HEX_MESH_H
#define CGAL_WHISKER_WEAVING_HEX_MESH_H

/// \file Hex_mesh.h
/// The output container: nodes, hexahedra in VTK order, surface flags.

#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Where a hex of the final mesh came from (`Hex_mesh::origin`): the stage of
/// the pipeline that created it. The values are those written as the cell
/// data `origin` (.vtk, .vtu, .msh) and listed in the manual.
enum class Hex_origin : std::uint8_t {
  weave = 1,              ///< the weave of the surface (the paper's §4 core)
  resolution_pillow = 2,  ///< a pillow of the §5 resolution of degeneracies
  padding = 3,            ///< a padding (boundary) layer under the surface
  edge_split = 4,         ///< a pillow splitting an edge of too many hexes
  inverted_pillow = 5,    ///< a pillow around hexes left inverted by the untangling
  paired_layer = 6        ///< the layer of paired elements on a fixed surface whose loops cross themselves (paired_elements.h)
};

/// \ingroup PkgWhiskerWeavingRef
/// The name of an origin, as the manual and the report give it
/// ("weave", "resolution_pillow", "padding", "edge_split", "inverted_pillow",
/// "paired_layer"), or "unknown".
inline const char* hex_origin_name(std::uint8_t o) {
  switch (o) {
    case 1: return "weave";
    case 2: return "resolution_pillow";
    case 3: return "padding";
    case 4: return "edge_split";
    case 5: return "inverted_pillow";
    case 6: return "paired_layer";
    default: return "unknown";
  }
}

/// \ingroup PkgWhiskerWeavingRef
/// An all-hexahedral mesh.
///
/// Corner order is VTK_HEXAHEDRON (the same as Gmsh's hexahedron and
/// Exodus II HEX8): the bottom face 0-1-2-3 counter-clockwise seen from +z
/// (from above), the top face 4-5-6-7 above it, node i+4 above node i:
/// \code
///        7-----------6
///       /|          /|
///      / |         / |
///     4-----------5  |
///     |  |        |  |
///     |  3--------|--2
///     | /         | /
///     |/          |/
///     0-----------1
/// \endcode
/// With this order the corner Jacobians of a well-shaped hex are positive.
struct Hex_mesh {
  /// node coordinates
  std::vector<Point_3d> points;
  /// 8 node indices per hex, VTK order
  std::vector<std::array<int, 8>> hexes;
  /// `on_surface[i]` is true when node i is a node of the input (or
  /// `--surface-out`) surface; those nodes never move. Either empty or of
  /// the size of `points`.
  std::vector<char> on_surface;
  /// `block[h]` (1, 2, ...) is the body or region hex h belongs to
  /// (`make_hex_meshes()`: the solid); either empty (one block) or of the
  /// size of `hexes`. The writers give it as the CELL_DATA array `block`
  /// (.vtk, .vtu), element blocks (Exodus), references (MEDIT) and physical
  /// tags (Gmsh)
  std::vector<int> block;
  /// `origin[h]` is the `Hex_origin` (as its integer value) of hex h: the
  /// stage that created it. Either empty (unknown) or of the size of
  /// `hexes`; `make_hex_mesh()` and `make_hex_meshes()` fill it. The writers
  /// give it as the cell data `origin` (.vtk, .vtu, .msh).
  std::vector<std::uint8_t> origin;

  /// number of nodes (size of `points`)
  std::size_t number_of_nodes() const { return points.size(); }
  /// number of hexes (size of `hexes`)
  std::size_t number_of_hexes() const { return hexes.size(); }
  /// true when node `i` is flagged in `on_surface` (false when `on_surface` is empty)
  bool is_surface_node(std::size_t i) const { return i < on_surface.size() && on_surface[i] != 0; }
};

/// \ingroup PkgWhiskerWeavingRef
/// The 6 faces of a VTK hexahedron, each listed counter-clockwise seen from
/// outside the hex (outward normal).
inline const std::array<std::array<int, 4>, 6>& hex_faces() {
  static const std::array<std::array<int, 4>, 6> f = {{
      {{0, 3, 2, 1}},  // z0 (bottom)
      {{4, 5, 6, 7}},  // z1 (top)
      {{0, 1, 5, 4}},  // y0
      {{3, 7, 6, 2}},  // y1
      {{0, 4, 7, 3}},  // x0
      {{1, 2, 6, 5}}   // x1
  }};
  return f;
}

namespace internal {
/// gives the hexes that `mesh.origin` does not cover yet (the ones appended
/// since it was last filled) the origin `o`; clears `origin` when it has more
/// entries than there are hexes (then no origin is known)
inline void tag_new_hexes(Hex_mesh& mesh, Hex_origin o) {
  if (mesh.origin.size() > mesh.hexes.size())
    mesh.origin.clear();
  else
    mesh.origin.resize(mesh.hexes.size(), static_cast<std::uint8_t>(o));
}

/// the 4 node indices of local face lf of hex h (outward, `hex_faces()` order)
inline std::array<int, 4> hex_face_nodes(const std::array<int, 8>& h, int lf) {
  const auto& F = hex_faces()[static_cast<std::size_t>(lf)];
  return {{h[F[0]], h[F[1]], h[F[2]], h[F[3]]}};
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// The 12 edges of a VTK hexahedron.
inline const std::array<std::array<int, 2>, 12>& hex_edges() {
  static const std::array<std::array<int, 2>, 12> e = {{{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 0}},
                                                       {{4, 5}}, {{5, 6}}, {{6, 7}}, {{7, 4}},
                                                       {{0, 4}}, {{1, 5}}, {{2, 6}}, {{3, 7}}}};
  return e;
}

/// \ingroup PkgWhiskerWeavingRef
/// The corner frames of a VTK hexahedron: for corner `c`, `{c, a, b, d}` such
/// that `(p[a]-p[c], p[b]-p[c], p[d]-p[c])` is right-handed on a well-shaped
/// hex: (0;1,3,4) (1;2,0,5) (2;3,1,6) (3;0,2,7) (4;7,5,0) (5;4,6,1) (6;5,7,2) (7;6,4,3).
/// These are the frames of Verdict's (and VTK's) hex scaled Jacobian.
inline const std::array<std::array<int, 4>, 8>& hex_corner_frames() {
  static const std::array<std::array<int, 4>, 8> f = {{{{0, 1, 3, 4}},
                                                      {{1, 2, 0, 5}},
                                                      {{2, 3, 1, 6}},
                                                      {{3, 0, 2, 7}},
                                                      {{4, 7, 5, 0}},
                                                      {{5, 4, 6, 1}},
                                                      {{6, 5, 7, 2}},
                                                      {{7, 6, 4, 3}}}};
  return f;
}

/// \ingroup PkgWhiskerWeavingRef
/// The builder concept `HexMeshBuilder`: anything with
/// `add_node(const Point_3d&) -> index` and `add_hex(const std::array<index,8>&)`
/// in VTK order. `build(mesh, builder)` feeds a `Hex_mesh` into it, so results
/// can go into a user's structure.
template <class HexMeshBuilder>
void build(const Hex_mesh& mesh, HexMeshBuilder& builder) {
  using Index = decltype(builder.add_node(mesh.points.front()));
  std::vector<Index> ids;
  ids.reserve(mesh.points.size());
  for (const auto& p : mesh.points) ids.push_back(builder.add_node(p));
  for (const auto& h : mesh.hexes) {
    std::array<Index, 8> c;
    for (int i = 0; i < 8; ++i) c[i] = ids[h[i]];
    builder.add_hex(c);
  }
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
