// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// The experimental drilling of solids with cavities (internal/cavity_tubes.h):
// the drilled surface is a closed, consistently oriented genus-0 surface of
// the solid's volume less the tube's; the mesh of the drilled solid is a
// known gap ([!shouldfail]: it reports when it starts to work).

#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/internal/cavity_tubes.h>

#include <catch2/catch.hpp>

#include <map>
#include <utility>

using namespace CGAL::Whisker_weaving;

namespace {
// a 6x6x6 box of unit quads with a 2x2x2 cavity of unit quads in its middle,
// the cavity's wall facing into the cavity
Quad_surface box_with_cavity() {
  Quad_surface s = make_box_surface(6, 6, 6);
  const Quad_surface c = make_box_surface(2, 2, 2);
  const int off = int(s.points.size());
  for (const Point_3d& p : c.points) s.points.push_back({{p[0] + 2, p[1] + 2, p[2] + 2}});
  for (auto q : c.quads) {
    for (int& v : q) v += off;
    std::swap(q[1], q[3]);
    s.quads.push_back(q);
  }
  return s;
}
}  // namespace

TEST_CASE("cavity tubes: components and their volumes", "[cavity_tubes]") {
  const Quad_surface s = box_with_cavity();
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  REQUIRE(count == 2);
  const std::vector<double> v6 = internal::component_volumes6(s, comp, count);
  CHECK(v6[0] == Approx(6.0 * 216));
  CHECK(v6[1] == Approx(-6.0 * 8));
}

TEST_CASE("cavity tubes: the drilled solid is a ball of the right volume", "[cavity_tubes]") {
  const Quad_surface s = box_with_cavity();
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  internal::Drilled_solid d;
  std::string why;
  REQUIRE(internal::drill_cavities(s, comp, count, 0, std::vector<char>(s.quads.size(), 0), d, why));
  REQUIRE(d.tubes.size() == 1);
  const internal::Tube& t = d.tubes.front();
  // the shortest tube goes straight through the wall, 2 units thick: 2 layers
  CHECK(t.length == Approx(2.0));
  CHECK(t.rings.size() == 3);
  CHECK(t.cavity == 1);
  CHECK(t.to == 0);
  // the shells without the two end quads, and 4 wall quads per layer
  CHECK(d.surface.quads.size() == s.quads.size() - 2 + 8);
  CHECK(d.frozen_quads.size() == 8);
  // closed and consistently oriented: every directed edge once, its reverse once
  std::map<std::pair<int, int>, int> directed;
  for (const auto& q : d.surface.quads)
    for (int i = 0; i < 4; ++i) ++directed[{q[i], q[(i + 1) % 4]}];
  for (const auto& e : directed) {
    CHECK(e.second == 1);
    CHECK(directed.count({e.first.second, e.first.first}) == 1);
  }
  // one component, Euler characteristic 2 (a sphere)
  std::size_t parts = 0;
  internal::quad_components(d.surface, parts);
  CHECK(parts == 1);
  std::vector<char> used(d.surface.points.size(), 0);
  for (const auto& q : d.surface.quads)
    for (int v : q) used[std::size_t(v)] = 1;
  const long V = long(std::count(used.begin(), used.end(), char(1)));
  const long E = long(directed.size()) / 2, F = long(d.surface.quads.size());
  CHECK(V - E + F == 2);
  // the solid's volume (216 - 8) less the tube's (1 x 1 x 2)
  const std::vector<double> v6 =
      internal::component_volumes6(d.surface, std::vector<int>(d.surface.quads.size(), 0), 1);
  CHECK(v6[0] / 6 == Approx(206.0));
  // the inner ring is new, interior and frozen; the end rings are the end quads' corners
  for (int v : t.rings[1]) {
    CHECK(d.interior[std::size_t(v)] == 1);
    CHECK(d.frozen[std::size_t(v)] == 1);
    CHECK(v >= int(s.points.size()));
  }
  for (int v : t.rings[0]) CHECK(v < int(s.points.size()));
}

TEST_CASE("cavity tubes: no tube when the cavity has no quad facing the outer shell", "[cavity_tubes]") {
  const Quad_surface s = box_with_cavity();
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(s, count);
  // every quad of the cavity banned
  std::vector<char> banned(s.quads.size(), 0);
  for (std::size_t k = 0; k < s.quads.size(); ++k) banned[k] = comp[k] == 1;
  internal::Drilled_solid d;
  std::string why;
  CHECK_FALSE(internal::drill_cavities(s, comp, count, 0, banned, d, why));
  CHECK(why.find("cavity (component 2)") != std::string::npos);
}

// KNOWN GAP (see internal/cavity_tubes.h): the weave of the drilled ball
// closes a tube's wall rings inside the tube and leaves inverted hexes.
TEST_CASE("cavity tubes: the box with a cavity gets a valid mesh", "[cavity_tubes][!shouldfail]") {
  Quad_surface s = box_with_cavity();
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  Weave_visitor_base vis;
  Result<Make_hex_mesh_result> r = internal::mesh_solid_with_cavities(s, Default_weaving_policy(), o, vis);
  REQUIRE(r);
  CHECK(r.value().validity.valid);
  CHECK(r.value().validity.euler_characteristic == 2);
}
