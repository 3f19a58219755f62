// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// surface_mesh_example IN.off [OUT.vtk]
//
// The package on a CGAL::Surface_mesh: a closed quad surface is read with
// CGAL's own IO (CGAL::IO::read_polygon_mesh: OFF, OBJ, PLY, ...) into a
// CGAL::Surface_mesh<Point_3>, turned into the package's Quad_surface by the
// face-graph adapter quad_surface_from_graph() (Quad_surface_graph.h), which
// also gives back, as a Surface_mesh vertex property, the surface node of
// every vertex; the whole pipeline make_hex_mesh() (loop simplification when
// needed, weave, degeneracy resolution, smoothing, quality) meshes it, and
// the hex mesh is written with the package's writers (the format from the
// extension: .vtk, .vtu, .mesh, .msh; default "surface_mesh_example.vtk").
// Prints the number of hexes and the min / mean scaled Jacobian.
//
// Without simplification the mesh keeps the input nodes (make_hex_mesh gives
// them back bit for bit): the program checks, with the vertex -> node map,
// that every vertex of the Surface_mesh is a node of the surface at its point.
//
// Exit status: 0 on success; 1 if the file cannot be read, is not a valid
// closed quad surface, cannot be meshed, gives an invalid mesh or cannot be
// written; 2 on a usage error.

#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface_graph.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cstddef>
#include <iostream>
#include <string>

namespace WW = CGAL::Whisker_weaving;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_3 = Kernel::Point_3;
using Surface_mesh = CGAL::Surface_mesh<Point_3>;
using Vertex_index = Surface_mesh::Vertex_index;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: surface_mesh_example IN.off [OUT.vtk]\n";
    return 2;
  }
  const std::string in = argv[1];
  const std::string out = argc > 2 ? argv[2] : "surface_mesh_example.vtk";
  if (!WW::can_write_hex_mesh(out)) {
    std::cerr << "surface_mesh_example: cannot write '" << out << "' (supported: .vtk, .vtu, .mesh, .msh)\n";
    return 2;
  }

  // 1. CGAL's reader into a CGAL::Surface_mesh.
  Surface_mesh sm;
  if (!CGAL::IO::read_polygon_mesh(in, sm) || is_empty(sm)) {
    // CGAL's reader refuses a file that is not a polygon mesh as it stands
    // (e.g. a face listed against its neighbours' orientation): the package's
    // read_polygon_soup() + validate_surface() (or whisker_weave) repair that
    std::cerr << "surface_mesh_example: CGAL::IO::read_polygon_mesh cannot read a polygon mesh from '" << in
              << "'\n";
    return 1;
  }
  std::cout << "read " << in << ": " << sm.number_of_faces() << " faces, " << sm.number_of_vertices()
            << " vertices\n";

  // 2. The adapter: validated (closed, manifold, genus 0, quads only) and
  //    oriented outward; `node[v]` is the surface node of vertex v (the nodes
  //    follow the order in which the faces visit the vertices, not the order
  //    of vertices(sm)).
  auto node = sm.add_property_map<Vertex_index, std::size_t>("v:ww_node", std::size_t(-1)).first;
  WW::Result<WW::Validated_surface> v =
      WW::quad_surface_from_graph(sm, get(CGAL::vertex_point, sm), WW::Validation_options(), node);
  if (!v) {
    std::cerr << "surface_mesh_example: " << v.error().message << "\n";
    return 1;
  }
  WW::Quad_surface surface = v.value().surface;
  std::cout << "surface: " << surface.number_of_quads() << " quads, " << surface.number_of_vertices()
            << " nodes\n";

  // 3. The whole pipeline, default policy and options.
  WW::Result<WW::Make_hex_mesh_result> r = WW::make_hex_mesh(surface);
  if (!r) {
    std::cerr << "surface_mesh_example: " << r.error().message << "\n";
    return 1;
  }
  const WW::Make_hex_mesh_result& m = r.value();
  if (!m.simplify.modified) {
    // the surface was not modified: its nodes, and the mesh's first nodes,
    // are the Surface_mesh's vertices at their points
    std::size_t misplaced = 0;
    for (Vertex_index x : sm.vertices()) {
      if (sm.is_isolated(x)) continue;
      const Point_3& p = sm.point(x);
      const std::size_t i = node[x];
      if (i >= m.mesh.points.size() || m.mesh.points[i][0] != p.x() || m.mesh.points[i][1] != p.y() ||
          m.mesh.points[i][2] != p.z())
        ++misplaced;
    }
    std::cout << "vertex -> node map: " << misplaced << " vertices misplaced\n";
    if (misplaced != 0) return 1;
  } else {
    std::cout << "the loops were simplified (" << m.simplify.quads << " quads)\n";
  }
  std::cout << "hexes: " << m.mesh.number_of_hexes() << "\n"
            << "nodes: " << m.mesh.number_of_nodes() << "\n"
            << "scaled Jacobian: min " << m.quality.sj_min << ", mean " << m.quality.sj_mean << ", "
            << m.quality.inverted << " inverted\n";
  if (!m.validity.valid) {
    std::cerr << "surface_mesh_example: the mesh is not valid:";
    for (const std::string& p : m.validity.problems) std::cerr << "\n  " << p;
    std::cerr << "\n";
    return 1;
  }

  // 4. The package's writer (written to a temporary and renamed).
  const WW::Status st = WW::write_hex_mesh(out, m.mesh);
  if (!st.ok()) {
    std::cerr << "surface_mesh_example: " << st.message << "\n";
    return 1;
  }
  std::cout << "wrote " << out << "\n";
  return 0;
}
