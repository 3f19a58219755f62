// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Solids with through-holes (handles.h, internal/handle_cuts.h): linking
// numbers, homology bases, meridians, the cut, loop simplification with a
// frozen region, the Euler characteristic of a solid, and whole meshes of
// genus 1 and 2.

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/handles.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace CGAL::Whisker_weaving;

namespace {
const std::string data = std::string(WW_TEST_DATA);

Validated_surface read_with_handles(const std::string& path) {
  Result<Polygon_soup> soup = read_polygon_soup(path);
  REQUIRE(soup);
  Validation_options vo;
  vo.allow_handles = true;
  Result<Validated_surface> v = validate_surface(soup.value(), vo);
  REQUIRE(v);
  return v.value();
}

// a unit square in the plane z = 0 at (cx, cy) of half-size r, and one in y = 0
std::vector<Point_3d> square_xy(double cx, double cy, double r) {
  return {{{cx - r, cy - r, 0}}, {{cx + r, cy - r, 0}}, {{cx + r, cy + r, 0}}, {{cx - r, cy + r, 0}}};
}
std::vector<Point_3d> square_xz(double cx, double cz, double r) {
  return {{{cx - r, 0, cz - r}}, {{cx + r, 0, cz - r}}, {{cx + r, 0, cz + r}}, {{cx - r, 0, cz + r}}};
}
}  // namespace

TEST_CASE("linking numbers of polygons", "[handles]") {
  // a Hopf link: the second square passes through the first once
  const double hopf = internal::linking_number(square_xy(0, 0, 1), square_xz(1, 0, 1));
  CHECK(std::fabs(std::fabs(hopf) - 1.0) < 1e-9);
  // reversing one loop flips the sign
  std::vector<Point_3d> rev = square_xz(1, 0, 1);
  std::reverse(rev.begin(), rev.end());
  CHECK(std::fabs(internal::linking_number(square_xy(0, 0, 1), rev) + hopf) < 1e-9);
  // far apart, and side by side without linking
  CHECK(std::fabs(internal::linking_number(square_xy(0, 0, 1), square_xz(5, 0, 1))) < 1e-9);
  CHECK(std::fabs(internal::linking_number(square_xy(0, 0, 1), square_xz(3.5, 0, 1))) < 1e-9);
}

TEST_CASE("the Euler characteristic of a solid is half its boundary's", "[handles][validity]") {
  // a 3 x 3 x 1 block of hexes without its middle one: a solid torus
  Hex_mesh m;
  auto id = [](int x, int y, int z) { return (z * 4 + y) * 4 + x; };
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) m.points.push_back({{double(x), double(y), double(z)}});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      if (x == 1 && y == 1) continue;
      m.hexes.push_back({{id(x, y, 0), id(x + 1, y, 0), id(x + 1, y + 1, 0), id(x, y + 1, 0), id(x, y, 1),
                          id(x + 1, y, 1), id(x + 1, y + 1, 1), id(x, y + 1, 1)}});
    }
  const Validity_report v = check_hex_mesh(m);
  CHECK(v.valid);
  CHECK(v.euler_characteristic == 0);
  CHECK(v.solid_euler_characteristic == 0);
  CHECK(v.boundary_euler_characteristic == 0);
  // the full 3 x 3 block is a ball
  m.hexes.push_back({{id(1, 1, 0), id(2, 1, 0), id(2, 2, 0), id(1, 2, 0), id(1, 1, 1), id(2, 1, 1), id(2, 2, 1),
                      id(1, 2, 1)}});
  const Validity_report b = check_hex_mesh(m);
  CHECK(b.valid);
  CHECK(b.euler_characteristic == 1);
  CHECK(b.solid_euler_characteristic == 1);
}

TEST_CASE("the torus: validation with handles, a homology basis, a meridian", "[handles]") {
  CHECK_FALSE(validate_surface(read_polygon_soup(data + "/corpus/genus/torus.off").value()));
  const Validated_surface v = read_with_handles(data + "/corpus/genus/torus.off");
  REQUIRE(v.report.genus == 1);
  const Quad_surface& s = v.surface;
  const internal::Surface_graph g(s);
  const auto basis = internal::homology_basis(s, g);
  REQUIRE(basis.size() == 2);
  const internal::Edge_linking L = internal::edge_linking(s, g, basis);
  const auto cand = internal::meridian_candidates(s, g, L, 1);
  REQUIRE_FALSE(cand.empty());
  // the corpus torus turns around the z axis (major radius 1, tube 0.3): a
  // meridian winds once around the tube and not around the axis
  const std::vector<int>& loop = cand.front().nodes;
  CHECK(loop.size() % 2 == 0);
  double around_axis = 0, around_tube = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Point_3d& p = s.points[std::size_t(loop[i])];
    const Point_3d& q = s.points[std::size_t(loop[(i + 1) % loop.size()])];
    double da = std::atan2(q[1], q[0]) - std::atan2(p[1], p[0]);
    double dt = std::atan2(q[2], std::hypot(q[0], q[1]) - 1.0) - std::atan2(p[2], std::hypot(p[0], p[1]) - 1.0);
    for (double* d : {&da, &dt}) {
      while (*d > M_PI) *d -= 2 * M_PI;
      while (*d < -M_PI) *d += 2 * M_PI;
    }
    around_axis += da;
    around_tube += dt;
  }
  CHECK(std::fabs(around_axis) < 0.5);
  CHECK(std::fabs(std::fabs(around_tube) - 2 * M_PI) < 0.5);
}

TEST_CASE("the cut of the ring is a ball; simplification keeps the discs' copies alike", "[handles]") {
  const Validated_surface v = read_with_handles(data + "/genus/ring.off");
  REQUIRE(v.report.genus == 1);
  internal::Cut_solid cut;
  std::string why;
  REQUIRE(internal::cut_handles(v.surface, 1, cut, why));
  REQUIRE(cut.cuts.size() == 1);
  CHECK(cut.cuts[0].loop_edges % 2 == 0);
  const internal::Quad_adjacency adj = internal::build_quad_adjacency(cut.surface);
  CHECK(adj.is_closed_manifold());
  CHECK(adj.is_consistently_oriented());
  long long used = 0;
  std::vector<char> seen(cut.surface.points.size(), 0);
  for (const auto& q : cut.surface.quads)
    for (int x : q)
      if (!seen[std::size_t(x)]) { seen[std::size_t(x)] = 1; ++used; }
  CHECK(used - adj.number_of_edges + (long long)cut.surface.quads.size() == 2);
  CHECK(cut.frozen_quads.size() == 2 * cut.cuts[0].disc_quads);
  // loop simplification with the discs frozen: every frozen quad left
  // is still there, and each has its twin (the other copy, reversed)
  Quad_surface ball = cut.surface;
  std::vector<std::array<int, 4>> disc = cut.frozen_quads;
  std::vector<int> map;
  Result<Simplify_report> r = internal::simplify_loops_frozen(ball, Simplify_options(), cut.frozen, disc, cut.twins, map);
  REQUIRE(r);
  CHECK(compute_surface_stc(ball).self_intersection_quads.empty());
  std::vector<int> twin(cut.surface.points.size(), -1);
  for (const auto& t : cut.twins) {
    twin[std::size_t(t.first)] = t.second;
    twin[std::size_t(t.second)] = t.first;
  }
  std::vector<std::array<int, 4>> now = ball.quads;
  std::sort(now.begin(), now.end());
  std::size_t found = 0;
  for (const auto& q : disc) {
    std::array<int, 4> mapped, mirror;
    for (int i = 0; i < 4; ++i) {
      mapped[std::size_t(i)] = map[std::size_t(q[std::size_t(i)])];
      mirror[std::size_t(i)] = map[std::size_t(twin[std::size_t(q[std::size_t(3 - i)])])];
    }
    // the reversed twin, rotated to start at the twin of corner 0
    std::rotate(mirror.begin(), mirror.begin() + 3, mirror.end());
    found += std::binary_search(now.begin(), now.end(), mapped) && std::binary_search(now.begin(), now.end(), mirror);
  }
  CHECK(found == disc.size());
}

TEST_CASE("a cut away from the place of a banned loop", "[handles]") {
  // handles.h retries with the places of failed loops banned: the new cut
  // has no node in a quad around a node of the banned loop
  const Validated_surface v = read_with_handles(data + "/genus/ring.off");
  const Quad_surface& s = v.surface;
  internal::Cut_solid first;
  std::string why;
  REQUIRE(internal::cut_handles(s, 1, first, why));
  REQUIRE(first.loops.size() == 1);
  internal::Cut_solid second;
  REQUIRE(internal::cut_handles(s, 1, second, why, {}, 0.15, first.loops));
  REQUIRE(second.loops.size() == 1);
  std::vector<char> near(s.points.size(), 0);
  for (int x : first.loops[0])
    for (const auto& q : s.quads)
      if (std::find(q.begin(), q.end(), x) != q.end())
        for (int w : q) near[std::size_t(w)] = 1;
  bool apart = true;
  for (int x : second.loops[0]) apart = apart && !near[std::size_t(x)];
  CHECK(apart);
  CHECK(second.cuts.size() == 1);
  // banning the exact loop only may give a loop next to it; banning every
  // candidate's place leaves no cut
  const internal::Surface_graph g(s);
  const auto basis = internal::homology_basis(s, g);
  const auto cand = internal::meridian_candidates(s, g, internal::edge_linking(s, g, basis), 1);
  std::vector<std::vector<int>> all;
  for (const auto& c : cand) all.push_back(c.nodes);
  internal::Cut_solid none;
  CHECK_FALSE(internal::cut_handles(s, 1, none, why, {}, 0.15, all));
}

TEST_CASE("solids with through-holes: valid meshes of genus 1 and 2", "[handles][slow]") {
  struct Part {
    const char* file;
    long euler;
  };
  for (const Part& p : {Part{"/genus/ring.off", 0}, Part{"/genus/plate2.off", -1}}) {
    INFO(p.file);
    Validated_surface v = read_with_handles(data + p.file);
    Quad_surface s = v.surface;
    Result<Make_hex_mesh_result> r = make_hex_mesh_of_handlebody(s, std::size_t(v.report.genus));
    REQUIRE(r);
    const Make_hex_mesh_result& m = r.value();
    CHECK(m.cuts.size() == std::size_t(v.report.genus));
    CHECK(m.validity.valid);
    CHECK(m.validity.euler_characteristic == p.euler);
    CHECK(m.quality.inverted == 0);
    // the mesh's boundary is the returned surface (matched by coordinates)
    CHECK(check_hex_mesh(m.mesh, &s).valid);
    CHECK(m.validity.boundary_quads == s.quads.size());
  }
}

// the genus-5 flange: no sequence of collapses keeps the rim corner rule
// (Simplify_options::frozen_rim_corners) on its cut ball; the ball is
// simplified again without it (it was refused, "no collapsible
// self-intersection quad", while the rule was a hard one)
TEST_CASE("the genus-5 flange: the rim corner rule yields when it leaves no collapse", "[handles][slow]") {
  Validated_surface v = read_with_handles(data + "/genus/flange4.off");
  REQUIRE(v.report.genus == 5);
  Quad_surface s = v.surface;
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  Result<Make_hex_mesh_result> r = make_hex_mesh_of_handlebody(s, 5, o);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  CHECK(m.cuts.size() == 5);
  CHECK(m.validity.valid);
  CHECK(m.validity.euler_characteristic == -4);
  CHECK(m.quality.inverted == 0);
  CHECK(check_hex_mesh(m.mesh, &s).valid);
}

TEST_CASE("a flat or reflex corner left on a cut ball is found, frozen quads aside", "[handles]") {
  // a 2 x 1 strip of quads in z = 0: quad 0 (0,1,4,3), quad 1 (1,2,5,4)
  Quad_surface s;
  s.points = {{{0, 0, 0}}, {{1, 0, 0}}, {{2, 0, 0}}, {{0, 1, 0}}, {{1, 1, 0}}, {{2, 1, 0}}};
  s.quads = {{{0, 1, 4, 3}}, {{1, 2, 5, 4}}};
  CHECK(internal::flat_surface_corner(s, {}).empty());
  // one quad over both: (0, 1, 2, 5) has a straight corner at node 1
  Quad_surface flat = s;
  flat.quads = {{{0, 1, 2, 5}}};
  const std::string m = internal::flat_surface_corner(flat, {});
  CHECK(m.find("quad 0") != std::string::npos);
  CHECK(m.find("180 degrees at node 1") != std::string::npos);
  // the same quad frozen (a disc's copy) is not the surface's
  CHECK(internal::flat_surface_corner(flat, {{{0, 1, 2, 5}}}).empty());
  // a reflex corner: node 1 pushed inside the quad (0, 1, 2, 5)
  Quad_surface reflex = flat;
  reflex.points[1] = {{1.2, 0.6, 0}};
  const std::string r = internal::flat_surface_corner(reflex, {});
  CHECK(r.find("at node 1") != std::string::npos);
  // below the limit: a corner of 170 degrees is kept
  Quad_surface bent = flat;
  bent.points[1] = {{1, -0.088, 0}};
  CHECK(internal::flat_surface_corner(bent, {}).empty());
}
