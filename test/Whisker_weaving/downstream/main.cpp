// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Downstream use of the installed package:
//  1. weave a 3x2x2 box and check that the result is the regular block mesh
//     (12 hexes, 36 nodes, no degeneracy);
//  2. with a surface file as argument, the README's library example: the
//     whole pipeline (make_hex_mesh) on it, and the mesh written to
//     part.vtk next to the surface it conforms to (part_surface.off).
// Exit status 0 on success, 1 otherwise.

#include <CGAL/Whisker_weaving.h>

#include <cstdio>

int main(int argc, char** argv) {
  namespace WW = CGAL::Whisker_weaving;
  const WW::Quad_surface box = WW::make_box_surface(3, 2, 2);
  const WW::Weave_result r = WW::weave(box);
  const std::size_t hexes = r.mesh.number_of_hexes(), nodes = r.mesh.number_of_nodes();
  std::printf("downstream: complete=%d hexes=%zu nodes=%zu degeneracies=%zu\n", int(r.report.complete),
              hexes, nodes, r.degeneracies.total());
  if (!r.report.complete || hexes != 12 || nodes != 36 || r.degeneracies.total() != 0) {
    std::printf("downstream: FAIL (expected a complete weave of 12 hexes and 36 nodes)\n");
    return 1;
  }
  if (argc > 1) {
    // the README's example
    auto soup = WW::read_polygon_soup(argv[1]);
    if (!soup) { std::printf("downstream: FAIL %s\n", soup.error().message.c_str()); return 1; }
    auto checked = WW::validate_surface(soup.value());
    if (!checked) { std::printf("downstream: FAIL %s\n", checked.error().message.c_str()); return 1; }
    WW::Quad_surface s = checked.value().surface;
    auto m = WW::make_hex_mesh(s);
    if (!m || !m.value().validity.valid) {
      std::printf("downstream: FAIL no valid mesh of %s\n", argv[1]);
      return 1;
    }
    if (!WW::write_hex_mesh("part.vtk", m.value().mesh).ok() || !WW::write_quad_surface("part_surface.off", s).ok()) {
      std::printf("downstream: FAIL cannot write\n");
      return 1;
    }
    std::printf("downstream: part hexes=%zu sj_min=%.3f inverted=%zu\n", m.value().mesh.number_of_hexes(),
                m.value().quality.sj_min, m.value().quality.inverted);
  }
  std::printf("downstream: ok\n");
  return 0;
}
