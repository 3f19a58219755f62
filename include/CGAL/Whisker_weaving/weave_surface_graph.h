// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_WEAVE_SURFACE_GRAPH_H
#define CGAL_WHISKER_WEAVING_WEAVE_SURFACE_GRAPH_H

/// \file weave_surface_graph.h
/// `weave()` over any model of `QuadSurfaceGraph` (CGAL::Surface_mesh,
/// CGAL::Polyhedron_3, a user's half-edge structure).

#include <CGAL/Whisker_weaving/Quad_surface_graph.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Validates the quad surface `g` (see `quad_surface_from_graph()`), then
/// weaves it with `policy` (see `weave()`). The surface's loops must be simple
/// (run `simplify_loops()` on `quad_surface_from_graph(g).value().surface` and
/// call `weave()` otherwise).
///
/// <b>Numbering.</b> Input surface node `i` (`Weave_result::surface_node_map`'s
/// index, and mesh node `i` unless it is a through-cell) is the `i`-th
/// distinct vertex met when the faces of `g` are visited in the order of
/// `faces(g)`, each face's vertices in the order of
/// `halfedges_around_face(halfedge(f, g), g)`: it is in general *not* the
/// `i`-th vertex of `vertices(g)`. Use the overload with a `VertexNodeMap` to
/// know the mesh node of each vertex.
///
/// \tparam QuadSurfaceGraph a model of `QuadSurfaceGraph`
/// \tparam WeavingPolicy a model of `WeavingPolicy`
/// \returns the weave, or the first defect of the surface
template <class QuadSurfaceGraph, class WeavingPolicy>
Result<Weave_result> weave_surface_graph(const QuadSurfaceGraph& g, const WeavingPolicy& policy,
                                         const Weave_options& options = Weave_options()) {
  Result<Validated_surface> v = quad_surface_from_graph(g);
  if (!v) return v.error();
  return weave(v.value().surface, policy, options);
}

/// \ingroup PkgWhiskerWeavingRef
/// Same as above, and, when a weave is returned, puts into `vertex_node_map`
/// the node of `result.value().mesh` that each vertex of a face of `g` became:
/// `surface_node_map[i]` for the vertex of surface node `i` (that is `i`
/// itself, unless the weave identified the node with another surface node, a
/// through-cell, see `Weave_result::surface_node_map`). So for such a vertex
/// `v`, `mesh.points[get(vertex_node_map, v)]` is the point of `v` (converted
/// to `double`) unless `v` is in a through-cell. When the weave made no hex
/// at all (`mesh` empty) the surface node `i` is written. Nothing is written
/// when an error is returned; isolated vertices are never written.
///
/// \tparam VertexNodeMap a writable property map from
///   `boost::graph_traits<QuadSurfaceGraph>::vertex_descriptor` to an integer
///   type, e.g. `g.add_property_map<Vertex_index, std::size_t>("v:node").first`
///   for a `CGAL::Surface_mesh`
template <class QuadSurfaceGraph, class WeavingPolicy, class VertexNodeMap>
Result<Weave_result> weave_surface_graph(const QuadSurfaceGraph& g, const WeavingPolicy& policy,
                                         const Weave_options& options, VertexNodeMap vertex_node_map) {
  std::vector<typename boost::graph_traits<QuadSurfaceGraph>::vertex_descriptor> vertex_of_point;
  Result<Validated_surface> v = validate_surface(
      internal::polygon_soup_from_graph(g, get(CGAL::vertex_point, g), &vertex_of_point), Validation_options());
  if (!v) return v.error();
  Weave_result w = weave(v.value().surface, policy, options);
  const std::vector<int>& node = w.surface_node_map;
  internal::put_vertex_nodes(vertex_of_point, vertex_node_map, [&node](std::size_t i) {
    return i < node.size() ? std::size_t(node[i]) : i;
  });
  return Result<Weave_result>(std::move(w));
}

/// \ingroup PkgWhiskerWeavingRef
/// `weave_surface_graph()` with the default policy.
template <class QuadSurfaceGraph>
Result<Weave_result> weave_surface_graph(const QuadSurfaceGraph& g) {
  return weave_surface_graph(g, Default_weaving_policy());
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
