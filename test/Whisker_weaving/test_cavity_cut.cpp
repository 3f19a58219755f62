// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// A solid with one cavity cut into two balls along a quad annulus
// (internal/cavity_cut.h): the loops of the cutting plane, the annulus with
// its 3-to-1 transitions, the two halves closed and oriented, and the whole
// mesh of a box with a cavity (Euler characteristic 2).

#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/internal/cavity_cut.h>

#include <catch2/catch.hpp>

#include <map>
#include <utility>

using namespace CGAL::Whisker_weaving;

namespace {
// an n x n x n box of unit quads with an m x m x m cavity of unit quads at
// (at, at, at) (by default 6, 2, 2: in its middle), the cavity's wall facing
// into the cavity
Quad_surface box_with_cavity(int n = 6, int m = 2, double at = 2) {
  Quad_surface s = make_box_surface(n, n, n);
  const Quad_surface c = make_box_surface(m, m, m);
  const int off = int(s.points.size());
  for (const Point_3d& p : c.points) s.points.push_back({{p[0] + at, p[1] + at, p[2] + at}});
  for (auto q : c.quads) {
    for (int& v : q) v += off;
    std::swap(q[1], q[3]);
    s.quads.push_back(q);
  }
  return s;
}

// every directed edge once and its reverse once: closed and consistently oriented
bool closed_and_oriented(const std::vector<std::array<int, 4>>& quads) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& q : quads)
    for (int i = 0; i < 4; ++i) ++directed[{q[std::size_t(i)], q[std::size_t((i + 1) % 4)]}];
  for (const auto& e : directed)
    if (e.second != 1 || directed.count({e.first.second, e.first.first}) != 1) return false;
  return true;
}
}  // namespace

TEST_CASE("cavity cut: components and their signed volumes", "[cavity_cut]") {
  const Quad_surface s = box_with_cavity();
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  REQUIRE(count == 2);
  const std::vector<double> v6 = internal::component_volumes6(s, comp, count);
  CHECK(v6[0] == Approx(6.0 * 216));
  CHECK(v6[1] == Approx(-6.0 * 8));
}

TEST_CASE("cavity cut: the plane z = 3 cuts the box into two closed halves along an annulus", "[cavity_cut]") {
  const Quad_surface s = box_with_cavity();
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  internal::Cavity_cut cut;
  std::string why;
  REQUIRE(internal::cut_cavity(s, comp, 0, 1, Point_3d{{0, 0, 1}}, 0.0, cut, why));
  // the loops: 24 edges around the box, 8 around the cavity, 2 apart: 2 rows
  CHECK(cut.outer_loop == 24);
  CHECK(cut.cavity_loop == 8);
  CHECK(cut.rows == 2);
  // (24 - 8) / 2 = 8 transitions of 4 quads, then one row of 24
  CHECK(cut.transitions == 8);
  CHECK(cut.annulus.size() == 8 * 4 + 24);
  // each half (its quads and the annulus, reversed for the lower one) is closed
  std::vector<std::array<int, 4>> upper = cut.annulus, lower;
  for (auto q : cut.annulus) {
    std::swap(q[1], q[3]);
    lower.push_back(q);
  }
  std::size_t up = 0;
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    (cut.above[k] ? upper : lower).push_back(s.quads[k]);
    up += cut.above[k] ? 1 : 0;
  }
  CHECK(up == s.quads.size() / 2);
  CHECK(closed_and_oriented(upper));
  CHECK(closed_and_oriented(lower));
  // the annulus's new nodes lie between the box's wall and the cavity's, in the plane
  for (std::size_t v = cut.surface_nodes; v < cut.points.size(); ++v) {
    CHECK(cut.points[v][2] == Approx(3.0));
    const double x = cut.points[v][0], y = cut.points[v][1];
    CHECK((x < 2 || x > 4 || y < 2 || y > 4));
    CHECK((x > 0 && x < 6 && y > 0 && y < 6));
  }
}

TEST_CASE("cavity cut: loops of the plane too different for an annulus are refused, not searched forever",
          "[cavity_cut]") {
  // a 10x10x10 box with a unit cavity: loops of 40 and 4 edges; an annulus
  // of 3-to-1 templates turns at most 3 x 4 = 12 edges into 4. Before the
  // check the search for template placements drew from 4 cells forever
  const Quad_surface s = box_with_cavity(10, 1, 4.5);
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  REQUIRE(count == 2);
  internal::Cavity_cut cut;
  std::string why;
  CHECK_FALSE(internal::cut_cavity(s, comp, 0, 1, Point_3d{{0, 0, 1}}, 0.0, cut, why));
  CHECK(why.find("too different in length") != std::string::npos);
  CHECK(why.find("40 and 4 edges") != std::string::npos);
}

TEST_CASE("cavity cut: a surface that is not one shell and one cavity is refused", "[cavity_cut]") {
  Weave_visitor_base vis;
  Quad_surface one = make_box_surface(2, 2, 2);
  Result<Make_hex_mesh_result> r = internal::mesh_solid_with_cavities(one, Default_weaving_policy(), {}, vis);
  REQUIRE_FALSE(r);
  CHECK(r.error().kind == Error_kind::cannot_mesh);
  CHECK(r.error().message.find("one outer shell") != std::string::npos);
  // the cavity's wall facing out of the cavity (two positive volumes)
  Quad_surface s = box_with_cavity();
  for (std::size_t k = 6 * 36; k < s.quads.size(); ++k) std::swap(s.quads[k][1], s.quads[k][3]);
  r = internal::mesh_solid_with_cavities(s, Default_weaving_policy(), {}, vis);
  REQUIRE_FALSE(r);
  CHECK(r.error().message.find("cavities (negative ones)") != std::string::npos);
}

TEST_CASE("cavity cut: the box with a cavity gets a valid mesh of Euler characteristic 2", "[cavity_cut]") {
  Quad_surface s = box_with_cavity();
  const std::size_t quads = s.quads.size();
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  Weave_visitor_base vis;
  Result<Make_hex_mesh_result> r = internal::mesh_solid_with_cavities(s, Default_weaving_policy(), o, vis);
  REQUIRE(r);
  CHECK(r.value().validity.valid);
  CHECK(r.value().validity.euler_characteristic == 2);
  CHECK(r.value().quality.inverted == 0);
  // its boundary: both shells again (the annulus is inside)
  std::size_t parts = 0;
  internal::quad_components(s, parts);
  CHECK(parts == 2);
  CHECK(closed_and_oriented(s.quads));
  if (!r.value().simplify.modified) CHECK(s.quads.size() == quads);
}
