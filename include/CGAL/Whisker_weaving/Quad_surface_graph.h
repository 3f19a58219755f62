// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_QUAD_SURFACE_GRAPH_H
#define CGAL_WHISKER_WEAVING_QUAD_SURFACE_GRAPH_H

/// \file Quad_surface_graph.h
/// Bridge between CGAL face graphs (models of `QuadSurfaceGraph`, such as
/// `CGAL::Surface_mesh` and `CGAL::Polyhedron_3`) and the index-based
/// `Polygon_soup` / `Quad_surface` of the package.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/number_utils.h>

#include <boost/graph/graph_traits.hpp>
#include <boost/property_map/property_map.hpp>

#include <array>
#include <cstddef>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

template <class Graph, class = void>
struct Has_face_descriptor : std::false_type {};
template <class Graph>
struct Has_face_descriptor<Graph, std::void_t<typename boost::graph_traits<Graph>::face_descriptor,
                                               typename boost::graph_traits<Graph>::halfedge_descriptor>>
    : std::true_type {};

template <class Point, class = void>
struct Has_xyz : std::false_type {};
template <class Point>
struct Has_xyz<Point, std::void_t<decltype(std::declval<const Point&>().x()), decltype(std::declval<const Point&>().y()),
                                  decltype(std::declval<const Point&>().z())>> : std::true_type {};

}  // namespace internal

namespace internal {

/// `polygon_soup_from_graph()`; when `vertex_of_point` is not null, it is
/// given the vertex of each point of the soup (`(*vertex_of_point)[i]` is the
/// vertex of point `i`).
template <class Graph, class VertexPointMap>
Polygon_soup polygon_soup_from_graph(
    const Graph& g, VertexPointMap vpm,
    std::vector<typename boost::graph_traits<Graph>::vertex_descriptor>* vertex_of_point) {
  static_assert(Has_face_descriptor<Graph>::value,
                "polygon_soup_from_graph(): the Graph must be a model of FaceListGraph "
                "(boost::graph_traits<Graph> with face and halfedge descriptors)");
  using vertex_descriptor = typename boost::graph_traits<Graph>::vertex_descriptor;
  using Point = typename boost::property_traits<VertexPointMap>::value_type;
  static_assert(Has_xyz<Point>::value,
                "polygon_soup_from_graph(): the vertex point map must give 3D points with x(), y(), z()");

  Polygon_soup soup;
  std::unordered_map<vertex_descriptor, long long> index;
  if (vertex_of_point != nullptr) vertex_of_point->clear();
  for (auto f : faces(g)) {
    std::vector<long long> polygon;
    for (auto h : halfedges_around_face(halfedge(f, g), g)) {
      vertex_descriptor v = target(h, g);
      auto it = index.find(v);
      if (it == index.end()) {
        it = index.emplace(v, static_cast<long long>(soup.points.size())).first;
        const auto& p = get(vpm, v);
        soup.points.push_back(Point_3d{{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())}});
        if (vertex_of_point != nullptr) vertex_of_point->push_back(v);
      }
      polygon.push_back(it->second);
    }
    soup.faces.push_back(std::move(polygon));
  }
  return soup;
}

/// puts `node[i]` for the vertex `vertex_of_point[i]` of each point `i` into
/// the writable property map `vertex_node_map` (value type: an integer type)
template <class Vertex, class VertexNodeMap, class NodeOf>
void put_vertex_nodes(const std::vector<Vertex>& vertex_of_point, VertexNodeMap vertex_node_map, NodeOf node) {
  using Node = typename boost::property_traits<VertexNodeMap>::value_type;
  static_assert(std::is_integral<Node>::value,
                "the vertex -> node map must be a writable property map from vertex descriptors to an "
                "integer type (e.g. std::size_t or int)");
  for (std::size_t i = 0; i < vertex_of_point.size(); ++i)
    put(vertex_node_map, vertex_of_point[i], static_cast<Node>(node(i)));
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// The faces of `g` as a polygon soup: one point per vertex of a face (in the
/// order faces are visited), one polygon per face, its vertices in the order
/// of `halfedges_around_face()`. Nothing is checked: faces that are not quads
/// are kept so that `validate_surface()` can report them. Isolated vertices
/// are not included.
///
/// <b>Numbering.</b> Point `i` of the soup is the `i`-th distinct vertex met
/// when the faces are visited in the order of `faces(g)`, the vertices of
/// face `f` in the order of `halfedges_around_face(halfedge(f, g), g)` (the
/// target of `halfedge(f, g)` first). This is in general *not* the order of
/// `vertices(g)`, even without isolated vertices: use the overload with a
/// vertex -> node map to know which point a vertex became.
///
/// \tparam Graph a model of `QuadSurfaceGraph` (`FaceListGraph`)
/// \tparam VertexPointMap a readable property map from vertex descriptors to
///   points with `x()`, `y()`, `z()` convertible by `CGAL::to_double()`
template <class Graph, class VertexPointMap>
Polygon_soup polygon_soup_from_graph(const Graph& g, VertexPointMap vpm) {
  return internal::polygon_soup_from_graph(g, vpm, nullptr);
}

/// \ingroup PkgWhiskerWeavingRef
/// Same as above, and puts into `vertex_node_map`, for each vertex of a face
/// of `g`, the index of its point in the soup (isolated vertices are not
/// written).
///
/// \tparam VertexNodeMap a writable property map (`put(vertex_node_map, v, i)`)
///   from `boost::graph_traits<Graph>::vertex_descriptor` to an integer type,
///   e.g. a `CGAL::Surface_mesh` vertex property map of `std::size_t`, or
///   `boost::make_assoc_property_map()` of a `std::map`
template <class Graph, class VertexPointMap, class VertexNodeMap>
Polygon_soup polygon_soup_from_graph(const Graph& g, VertexPointMap vpm, VertexNodeMap vertex_node_map) {
  std::vector<typename boost::graph_traits<Graph>::vertex_descriptor> vertex_of_point;
  Polygon_soup soup = internal::polygon_soup_from_graph(g, vpm, &vertex_of_point);
  internal::put_vertex_nodes(vertex_of_point, vertex_node_map, [](std::size_t i) { return i; });
  return soup;
}

/// \ingroup PkgWhiskerWeavingRef
/// Same as above with the internal vertex point map `get(CGAL::vertex_point, g)`.
template <class Graph>
Polygon_soup polygon_soup_from_graph(const Graph& g) {
  static_assert(internal::Has_face_descriptor<Graph>::value,
                "polygon_soup_from_graph(): the Graph must be a model of FaceListGraph");
  return polygon_soup_from_graph(g, get(CGAL::vertex_point, g));
}

/// \ingroup PkgWhiskerWeavingRef
/// The faces of `g` checked by `validate_surface()` and oriented outward:
/// `validate_surface(polygon_soup_from_graph(g, vpm), options)`. Node `i` of
/// the surface is point `i` of `polygon_soup_from_graph()` (the order in which
/// the faces visit the vertices, see there; `validate_surface()` keeps it,
/// since the soup has no unused point).
template <class Graph, class VertexPointMap>
Result<Validated_surface> quad_surface_from_graph(const Graph& g, VertexPointMap vpm,
                                                  const Validation_options& options) {
  return validate_surface(polygon_soup_from_graph(g, vpm), options);
}

/// \ingroup PkgWhiskerWeavingRef
/// Same as above, and, when the surface is valid, puts into `vertex_node_map`
/// the surface node of each vertex of a face of `g`: for such a vertex `v`,
/// `result.value().surface.points[get(vertex_node_map, v)]` is the point of
/// `v` (converted to `double`). Nothing is written when an error is returned;
/// isolated vertices are never written.
///
/// \tparam VertexNodeMap a writable property map from
///   `boost::graph_traits<Graph>::vertex_descriptor` to an integer type
template <class Graph, class VertexPointMap, class VertexNodeMap>
Result<Validated_surface> quad_surface_from_graph(const Graph& g, VertexPointMap vpm,
                                                  const Validation_options& options,
                                                  VertexNodeMap vertex_node_map) {
  std::vector<typename boost::graph_traits<Graph>::vertex_descriptor> vertex_of_point;
  Result<Validated_surface> v =
      validate_surface(internal::polygon_soup_from_graph(g, vpm, &vertex_of_point), options);
  if (v) internal::put_vertex_nodes(vertex_of_point, vertex_node_map, [](std::size_t i) { return i; });
  return v;
}

/// \ingroup PkgWhiskerWeavingRef
/// The faces of `g` (with its internal vertex point map) checked by
/// `validate_surface()` and oriented outward. The nodes are numbered as in
/// `polygon_soup_from_graph()` (face visit order, not `vertices(g)` order);
/// the overload with a `VertexNodeMap` gives the node of each vertex.
///
/// \tparam Graph a model of `QuadSurfaceGraph`
/// \returns the validated surface and its report, or the first defect found
template <class Graph>
Result<Validated_surface> quad_surface_from_graph(const Graph& g, const Validation_options& options = {}) {
  return validate_surface(polygon_soup_from_graph(g), options);
}

/// \ingroup PkgWhiskerWeavingRef
/// Adds the vertices and quads of `surface` to `g`, with points put in `vpm`.
/// The quads keep their orientation. `g` is normally empty; its existing
/// elements are left alone.
///
/// \tparam Graph a model of `MutableFaceGraph`
/// \tparam VertexPointMap a writable property map whose point type is
///   constructible from three `double`s
/// \returns false when a quad could not be added (`CGAL::Euler::add_face()`
///   refused it, which does not happen for a surface from `validate_surface()`)
template <class Graph, class VertexPointMap>
bool graph_from_quad_surface(const Quad_surface& surface, Graph& g, VertexPointMap vpm) {
  static_assert(internal::Has_face_descriptor<Graph>::value,
                "graph_from_quad_surface(): the Graph must be a model of MutableFaceGraph");
  using vertex_descriptor = typename boost::graph_traits<Graph>::vertex_descriptor;
  using Point = typename boost::property_traits<VertexPointMap>::value_type;
  static_assert(std::is_constructible<Point, double, double, double>::value,
                "graph_from_quad_surface(): the point type must be constructible from three doubles");

  std::vector<vertex_descriptor> vs;
  vs.reserve(surface.points.size());
  for (const Point_3d& p : surface.points) {
    vertex_descriptor v = add_vertex(g);
    put(vpm, v, Point(p[0], p[1], p[2]));
    vs.push_back(v);
  }
  bool ok = true;
  for (const auto& q : surface.quads) {
    std::array<vertex_descriptor, 4> f{{vs[q[0]], vs[q[1]], vs[q[2]], vs[q[3]]}};
    if (CGAL::Euler::add_face(f, g) == boost::graph_traits<Graph>::null_face()) ok = false;
  }
  return ok;
}

/// \ingroup PkgWhiskerWeavingRef
/// Adds the vertices and quads of `surface` to `g`, with its internal vertex
/// point map `get(CGAL::vertex_point, g)`. See the overload above.
template <class Graph>
bool graph_from_quad_surface(const Quad_surface& surface, Graph& g) {
  return graph_from_quad_surface(surface, g, get(CGAL::vertex_point, g));
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
