// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of surface_stc.h: loops and self-intersections of the corpus surfaces
// must equal the corpus README (measured by the independent quadsurf.py).
#include <CGAL/Whisker_weaving/surface_stc.h>

#include <catch2/catch.hpp>

#include "test_util_surface.h"

#include <fstream>
#include <set>
#include <sstream>
#include <string>

using namespace CGAL::Whisker_weaving;

namespace {


std::string corpus(const std::string& f) { return std::string(WW_TEST_DATA) + "/corpus/" + f; }

struct Expected { const char* file; int quads, loops, self_int; };

}  // namespace

TEST_CASE("single cube: 3 loops of 4 quads, no self-intersection", "[surface_stc]") {
  Quad_surface s = read_off_quads(corpus("good/box_1x1x1.off"));
  Surface_stc stc = compute_surface_stc(s);
  REQUIRE(stc.number_of_loops() == 3);
  REQUIRE(stc.number_of_self_intersections() == 0);
  for (const Surface_loop& l : stc.loops) {
    CHECK(l.closed);
    CHECK(l.quads.size() == 4);
    CHECK(l.entry_edges.size() == 4);
  }
  // two distinct loops of a cube meet twice
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) CHECK(stc.intersection_count(a, b) == (a == b ? 0 : 2));
  // cells: 8 vertices of valence 3, each side a loop
  int cells = 0;
  for (const Surface_cell& c : stc.cells) {
    if (c.quads.empty()) continue;
    ++cells;
    CHECK(c.closed);
    CHECK(c.number_of_sides() == 3);
    for (std::size_t i = 0; i < c.quads.size(); ++i) CHECK(s.quads[c.quads[i]][c.corners[i]] == int(&c - &stc.cells[0]));
  }
  CHECK(cells == 8);
}

TEST_CASE("loop chain is consistent with the adjacency", "[surface_stc]") {
  Quad_surface s = read_off_quads(corpus("good/bent_pipe.off"));
  internal::Quad_adjacency adj = internal::build_quad_adjacency(s);
  REQUIRE(adj.is_closed_manifold());
  REQUIRE(adj.is_consistently_oriented());
  Surface_stc stc = compute_surface_stc(s);
  std::size_t passes = 0;
  for (std::size_t id = 0; id < stc.loops.size(); ++id) {
    const Surface_loop& l = stc.loops[id];
    passes += l.quads.size();
    for (std::size_t i = 0; i < l.quads.size(); ++i) {
      const int q = l.quads[i], e = l.entry_edges[i];
      CHECK(stc.quad_loops[q][e % 2] == int(id));
      CHECK(stc.quad_positions[q][e % 2] == int(i));
      const std::size_t j = (i + 1) % l.quads.size();
      CHECK(adj.neighbor[q][(e + 2) % 4] == l.quads[j]);
      CHECK(adj.neighbor_edge[q][(e + 2) % 4] == l.entry_edges[j]);
    }
  }
  CHECK(passes == 2 * s.quads.size());
  // every self-intersection quad is crossed twice by the same loop
  for (int q : stc.self_intersection_quads) CHECK(stc.quad_loops[q][0] == stc.quad_loops[q][1]);
  // cells: the sides are the valences
  std::size_t sides = 0;
  for (const Surface_cell& c : stc.cells) { CHECK(c.closed); sides += c.number_of_sides(); }
  CHECK(sides == 4 * s.quads.size());
}

TEST_CASE("corpus loops and self-intersections equal the README", "[surface_stc][corpus]") {
  const Expected table[] = {
      {"good/bent_pipe.off", 540, 6, 98},        {"good/box_10x10x10.off", 600, 30, 0},
      {"good/box_1x1x1.off", 6, 3, 0},           {"good/box_2x2x2.off", 24, 6, 0},
      {"good/box_2x2x2_one_flipped.off", 24, 6, 0}, {"good/box_3x4x5.off", 94, 12, 0},
      {"good/box_6x2x3.off", 72, 11, 0},         {"good/box_holes.off", 1144, 4, 440},
      {"good/cylinder.off", 844, 4, 298},        {"good/l_bracket.off", 1048, 10, 244},
      {"small/eppstein.off", 20, 3, 8},          {"small/fig10.off", 24, 5, 8},
      {"small/geode_template.off", 30, 6, 0},    {"small/octagonal_spindle.off", 8, 1, 8},
      {"small/schneiders_pyramid.off", 16, 2, 8}, {"small/tetra_dice.off", 12, 4, 0},
      {"genus/torus.off", 1028, 10, 222},        {"bad/odd_quad_count.off", 23, 5, 1},
      {"bad/degenerate_quad.off", 24, 6, 0},
      {"../multi/two_components.off", 12, 6, 0},
  };
  for (const Expected& e : table) {
    INFO(e.file);
    Quad_surface s = read_off_quads(corpus(e.file));
    CHECK(int(s.quads.size()) == e.quads);
    Surface_stc stc = compute_surface_stc(s);
    CHECK(int(stc.number_of_loops()) == e.loops);
    CHECK(int(stc.number_of_self_intersections()) == e.self_int);
    int diag = 0;
    for (std::size_t a = 0; a < stc.loops.size(); ++a) diag += stc.intersection_count(int(a), int(a));
    CHECK(diag == e.self_int);
  }
}

TEST_CASE("open surface: chords end at the boundary", "[surface_stc]") {
  Quad_surface s = read_off_quads(corpus("bad/open_box.off"));
  internal::Quad_adjacency adj = internal::build_quad_adjacency(s);
  CHECK_FALSE(adj.is_closed_manifold());
  CHECK(adj.number_of_boundary_edges == 4);
  Surface_stc stc = compute_surface_stc(s);
  std::size_t passes = 0;
  int open = 0;
  for (const Surface_loop& l : stc.loops) { passes += l.size(); open += l.closed ? 0 : 1; }
  CHECK(passes == 2 * s.quads.size());
  CHECK(open == 2);
}
