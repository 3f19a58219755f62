// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of simplify_loops.h: collapse_quad and pillow_quads alone, then
// simplify_loops on the corpus (zero self-intersections, closed manifold
// sphere, even count).
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>

#include <catch2/catch.hpp>

#include "test_util_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {


std::string corpus(const std::string& f) { return std::string(WW_TEST_DATA) + "/corpus/" + f; }

// Independent check: every undirected edge used exactly twice, in opposite
// directions, no repeated node in a quad, every point used, V - E + F == 2.
void require_closed_oriented_sphere(const Quad_surface& s, bool all_points_used = true) {
  std::map<std::pair<int, int>, int> directed;
  std::set<int> used;
  for (const auto& q : s.quads) {
    std::set<int> distinct(q.begin(), q.end());
    REQUIRE(distinct.size() == 4);
    for (int k = 0; k < 4; ++k) {
      REQUIRE(q[k] >= 0);
      REQUIRE(q[k] < int(s.points.size()));
      used.insert(q[k]);
      ++directed[{q[k], q[(k + 1) % 4]}];
    }
  }
  std::set<std::pair<int, int>> undirected;
  for (const auto& kv : directed) {
    REQUIRE(kv.second == 1);  // each directed edge once: manifold and oriented
    const int a = kv.first.first, b = kv.first.second;
    REQUIRE(directed.count({b, a}) == 1);  // the opposite direction exists: closed
    undirected.insert({std::min(a, b), std::max(a, b)});
  }
  if (all_points_used) CHECK(used.size() == s.points.size());
  const long long chi = (long long)used.size() - (long long)undirected.size() + (long long)s.quads.size();
  REQUIRE(chi == 2);
}

int self_intersections(const Quad_surface& s) { return int(compute_surface_stc(s).number_of_self_intersections()); }

// Two quads glued along their whole boundary (closed, but every node of valence 2).
Quad_surface two_quad_pillow() {
  Quad_surface s;
  s.points = {{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}};
  s.quads = {{{0, 1, 2, 3}}, {{0, 3, 2, 1}}};
  return s;
}

}  // namespace

TEST_CASE("collapse_quad on a cube", "[simplify_loops][collapse]") {
  Quad_surface s = read_off_quads(corpus("good/box_1x1x1.off"));
  const auto q0 = s.quads[0];
  const Point_3d mid = {{(s.points[q0[0]][0] + s.points[q0[2]][0]) / 2, (s.points[q0[0]][1] + s.points[q0[2]][1]) / 2,
                         (s.points[q0[0]][2] + s.points[q0[2]][2]) / 2}};
  const int kept = std::min(q0[0], q0[2]) == q0[0] ? q0[0] : q0[0] - 1;  // index after the erase
  REQUIRE(collapse_quad(s, 0, 0).ok());
  CHECK(s.quads.size() == 5);
  CHECK(s.points.size() == 7);
  require_closed_oriented_sphere(s);
  CHECK(s.points[kept][0] == Approx(mid[0]));
  CHECK(s.points[kept][1] == Approx(mid[1]));
  CHECK(s.points[kept][2] == Approx(mid[2]));
  // merging two loops of the cube: 5 quads, 2 loops left, self-intersections appear
  Surface_stc stc = compute_surface_stc(s);
  CHECK(stc.number_of_loops() == 2);
  CHECK(stc.number_of_self_intersections() == 1);
}

TEST_CASE("collapse_quad with an explicit position and on a self-intersection", "[simplify_loops][collapse]") {
  Quad_surface s = read_off_quads(corpus("bad/odd_quad_count.off"));
  Surface_stc stc = compute_surface_stc(s);
  REQUIRE(stc.number_of_self_intersections() == 1);
  const int q = stc.self_intersection_quads[0];
  const Point_3d p = s.points[s.quads[q][1]];
  bool done = false;
  for (int d = 0; d < 2 && !done; ++d) {
    Quad_surface t = s;
    if (collapse_quad(t, q, d, &p).ok()) {
      done = true;
      CHECK(t.quads.size() == 22);
      require_closed_oriented_sphere(t, false);  // the input has one unused point
      CHECK(self_intersections(t) == 0);
    }
  }
  CHECK(done);
}

TEST_CASE("collapse_quad refuses invalid collapses and leaves the surface unchanged", "[simplify_loops][collapse]") {
  Quad_surface s = two_quad_pillow();
  const Quad_surface before = s;
  Status st = collapse_quad(s, 0, 0);
  CHECK_FALSE(st.ok());
  CHECK(st.kind == Error_kind::cannot_mesh);
  CHECK(s.quads == before.quads);
  CHECK(s.points.size() == before.points.size());
  CHECK_FALSE(collapse_quad(s, 7, 0).ok());
  CHECK_FALSE(collapse_quad(s, 0, 2).ok());
}

TEST_CASE("pillow_quads around one quad and around a vertex star", "[simplify_loops][pillow]") {
  Quad_surface s = read_off_quads(corpus("good/box_2x2x2.off"));
  const std::size_t loops = compute_surface_stc(s).number_of_loops();
  Result<int> r = pillow_quads(s, {0});
  REQUIRE(r.ok());
  CHECK(r.value() == 4);
  CHECK(s.quads.size() == 28);
  CHECK(s.points.size() == 26 + 4);
  require_closed_oriented_sphere(s);
  Surface_stc stc = compute_surface_stc(s);
  CHECK(stc.number_of_loops() == loops + 1);
  CHECK(stc.number_of_self_intersections() == 0);

  // the star of a valence-4 vertex (face centre): 8 boundary edges
  Quad_surface t = read_off_quads(corpus("good/box_2x2x2.off"));
  std::vector<int> count(t.points.size(), 0);
  for (const auto& q : t.quads)
    for (int v : q) ++count[v];
  int centre = -1;
  for (int v = 0; v < int(count.size()); ++v)
    if (count[v] == 4 && centre < 0) centre = v;
  REQUIRE(centre >= 0);
  std::vector<int> star;
  for (int q = 0; q < int(t.quads.size()); ++q)
    for (int v : t.quads[q])
      if (v == centre) star.push_back(q);
  REQUIRE(star.size() == 4);
  Result<int> r2 = pillow_quads(t, star);
  REQUIRE(r2.ok());
  CHECK(r2.value() == 8);
  CHECK(t.quads.size() == 32);
  CHECK(t.points.size() == 26 + 8);
  require_closed_oriented_sphere(t);

  // the whole surface has no boundary: nothing is added
  Quad_surface u = read_off_quads(corpus("good/box_1x1x1.off"));
  Result<int> r3 = pillow_quads(u, {0, 1, 2, 3, 4, 5});
  REQUIRE(r3.ok());
  CHECK(r3.value() == 0);
  CHECK(u.quads.size() == 6);
}

TEST_CASE("pillowing keeps self-intersections, collapsing the inner copy removes one", "[simplify_loops][pillow]") {
  Quad_surface s = read_off_quads(corpus("small/octagonal_spindle.off"));
  REQUIRE(self_intersections(s) == 8);
  Result<int> r = pillow_quads(s, {0});
  REQUIRE(r.ok());
  CHECK(r.value() == 4);
  require_closed_oriented_sphere(s);
  CHECK(self_intersections(s) == 8);
  REQUIRE(compute_surface_stc(s).is_self_intersection(0));
  REQUIRE(collapse_quad(s, 0, 0).ok());  // the inner copy has fresh nodes: always valid
  require_closed_oriented_sphere(s);
  CHECK(self_intersections(s) < 8);
  CHECK_FALSE(pillow_quads(s, {-1}).ok());
}

TEST_CASE("simplify_loops removes every self-intersection of the corpus", "[simplify_loops][corpus]") {
  const char* files[] = {"good/bent_pipe.off",   "good/box_10x10x10.off",   "good/box_1x1x1.off",
                         "good/box_2x2x2.off",   "good/box_2x2x2_one_flipped.off", "good/box_3x4x5.off",
                         "good/box_6x2x3.off",   "good/box_holes.off",      "good/cylinder.off",
                         "good/l_bracket.off",   "small/eppstein.off",      "small/fig10.off",
                         "small/geode_template.off", "small/octagonal_spindle.off", "small/schneiders_pyramid.off",
                         "small/tetra_dice.off", "bad/odd_quad_count.off"};
  for (const char* f : files) {
    INFO(f);
    Quad_surface s = read_off_quads(corpus(f));
    const int before = self_intersections(s);
    const std::size_t quads = s.quads.size();
    Result<Simplify_report> r = simplify_loops(s);
    INFO(r.error().message);
    REQUIRE(r.ok());
    const Simplify_report& rep = r.value();
    CHECK(rep.self_intersection_quads_before == before);
    CHECK(rep.self_intersection_quads_after == 0);
    CHECK(self_intersections(s) == 0);
    CHECK(s.quads.size() % 2 == 0);
    CHECK(rep.quads == s.quads.size());
    CHECK(rep.quads_before == quads);
    CHECK(rep.modified == (before > 0));
    CHECK(int(s.quads.size()) == int(quads) - rep.collapsed + rep.pillowed_quads);
    if (before == 0) {
      CHECK(rep.collapsed == 0);
      CHECK(s.quads.size() == quads);
    } else {
      CHECK(rep.collapsed > 0);
      CHECK(rep.min_angle_after > 0);
      require_closed_oriented_sphere(s);
    }
    if (std::string(f) != "good/box_2x2x2_one_flipped.off") require_closed_oriented_sphere(s);
  }
}

TEST_CASE("simplify_loops stays on the input surface and keeps the box corners", "[simplify_loops][geometry]") {
  // box_holes: a cube; every node must stay on the cube's boundary and the
  // 8 cube corners must still be nodes
  Quad_surface s = read_off_quads(corpus("good/box_holes.off"));
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& p : s.points)
    for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], p[d]); hi[d] = std::max(hi[d], p[d]); }
  REQUIRE(simplify_loops(s).ok());
  const double tol = 1e-9 * (hi[0] - lo[0]);
  int corners = 0;
  for (const auto& p : s.points) {
    bool on_face = false;
    int at_bound = 0;
    for (int d = 0; d < 3; ++d) {
      CHECK(p[d] >= lo[d] - tol);
      CHECK(p[d] <= hi[d] + tol);
      const bool b = std::abs(p[d] - lo[d]) < tol || std::abs(p[d] - hi[d]) < tol;
      on_face = on_face || b;
      at_bound += b ? 1 : 0;
    }
    CHECK(on_face);
    if (at_bound == 3) ++corners;
  }
  CHECK(corners == 8);
}

TEST_CASE("simplify_loops rejects what it cannot handle and always terminates", "[simplify_loops][errors]") {
  Quad_surface torus = read_off_quads(corpus("genus/torus.off"));
  Result<Simplify_report> r = simplify_loops(torus);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().kind == Error_kind::genus_not_zero);

  Quad_surface open = read_off_quads(corpus("bad/open_box.off"));
  Result<Simplify_report> r2 = simplify_loops(open);
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().kind == Error_kind::open_boundary);

  // an iteration cap below what is needed: an error, not a loop
  Quad_surface pipe = read_off_quads(corpus("good/bent_pipe.off"));
  Simplify_options o;
  o.max_iterations = 2;
  Result<Simplify_report> r3 = simplify_loops(pipe, o);
  REQUIRE_FALSE(r3.ok());
  CHECK(r3.error().kind == Error_kind::cannot_mesh);
}

TEST_CASE("simplify_loops on a surface listed with one flipped quad", "[simplify_loops]") {
  // the flipped box has no self-intersection: untouched
  Quad_surface s = read_off_quads(corpus("good/box_2x2x2_one_flipped.off"));
  const auto quads = s.quads;
  Result<Simplify_report> r = simplify_loops(s);
  REQUIRE(r.ok());
  CHECK_FALSE(r.value().modified);
  CHECK(s.quads == quads);
  // a self-intersecting surface with one quad flipped is reoriented first
  Quad_surface t = read_off_quads(corpus("small/eppstein.off"));
  std::swap(t.quads[3][1], t.quads[3][3]);
  Result<Simplify_report> r2 = simplify_loops(t);
  REQUIRE(r2.ok());
  CHECK(r2.value().reoriented);
  CHECK(self_intersections(t) == 0);
  require_closed_oriented_sphere(t);
}

namespace {
// Corners of more than `deg` degrees between two edges of the cylinder's
// circular rims (radius 0.5 at z = 0 and z = 2), in quads that are not
// quads of `input` (the ones loop simplification made).
int new_large_rim_corners(const Quad_surface& input, const Quad_surface& s, double deg) {
  auto key = [](const Point_3d& p) { return std::array<long long, 3>{{std::llround(p[0] * 1e7), std::llround(p[1] * 1e7), std::llround(p[2] * 1e7)}}; };
  auto quad_key = [&](const Quad_surface& x, const std::array<int, 4>& q) {
    std::vector<std::array<long long, 3>> k;
    for (int v : q) k.push_back(key(x.points[v]));
    std::sort(k.begin(), k.end());
    return k;
  };
  std::set<std::vector<std::array<long long, 3>>> old;
  for (const auto& q : input.quads) old.insert(quad_key(input, q));
  auto on_rim = [&](int v) {
    const Point_3d& p = s.points[v];
    const bool cap = std::abs(p[2]) < 1e-6 || std::abs(p[2] - 2) < 1e-6;
    return cap && std::abs(std::hypot(p[0], p[1]) - 0.5) < 0.005;  // on a chord of the rim polygon
  };
  int n = 0;
  for (const auto& q : s.quads) {
    if (old.count(quad_key(s, q))) continue;
    for (int k = 0; k < 4; ++k) {
      const int a = q[(k + 3) % 4], b = q[k], c = q[(k + 1) % 4];
      if (!(on_rim(a) && on_rim(b) && on_rim(c))) continue;
      double u[3], w[3], uu = 0, ww = 0, uw = 0;
      for (int d = 0; d < 3; ++d) {
        u[d] = s.points[a][d] - s.points[b][d];
        w[d] = s.points[c][d] - s.points[b][d];
        uu += u[d] * u[d];
        ww += w[d] * w[d];
        uw += u[d] * w[d];
      }
      if (std::acos(uw / std::sqrt(uu * ww)) * 180 / 3.14159265358979323846 > deg) ++n;
    }
  }
  return n;
}
}  // namespace

TEST_CASE("simplify_loops leaves no new quad with two rim edges at a nearly straight corner", "[simplify_loops][geometry]") {
  // A quad with two consecutive edges on the cylinder's rim has the rim's
  // angle there (167 degrees), and the hex on it a scaled Jacobian of at most
  // sin(167) = 0.22 at that corner. The collapses near the rims made three
  // such quads; the node opposite such a corner is now pillowed.
  const Quad_surface input = read_off_quads(corpus("good/cylinder.off"));
  Quad_surface s = input;
  REQUIRE(simplify_loops(s).ok());
  CHECK(self_intersections(s) == 0);
  CHECK(new_large_rim_corners(input, s, 160.0) == 0);
  // the rule is what does it: with the feature threshold at the general one
  // (170 degrees) the rim corners come back
  Quad_surface t = input;
  Simplify_options o;
  o.large_feature_angle_deg = o.large_angle_deg;
  REQUIRE(simplify_loops(t, o).ok());
  CHECK(new_large_rim_corners(input, t, 160.0) > 0);
}

namespace {
// smallest min(angle, 180 - angle) over the quad corners, in degrees
double flattest_corner(const Quad_surface& s) {
  double m = 180;
  for (const auto& q : s.quads)
    for (int k = 0; k < 4; ++k) {
      const auto& p = s.points[q[k]];
      const auto& a = s.points[q[(k + 1) % 4]];
      const auto& b = s.points[q[(k + 3) % 4]];
      double u[3], v[3];
      for (int i = 0; i < 3; ++i) {
        u[i] = a[i] - p[i];
        v[i] = b[i] - p[i];
      }
      const double c = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) /
                       std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
      const double ang = std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / 3.14159265358979323846;
      m = std::min(m, std::min(ang, 180.0 - ang));
    }
  return m;
}
}  // namespace

TEST_CASE("simplify_loops opens the nearly flat corners the smoothing leaves", "[simplify_loops][geometry]") {
  // l_bracket: the Laplacian left a corner of 168.4 degrees at a corner of
  // the L (the hex on that quad could not reach a scaled Jacobian of 0.2);
  // the compass search on the surface opens it. Every input corner is within
  // 35..145 degrees.
  const Quad_surface input = read_off_quads(corpus("good/l_bracket.off"));
  REQUIRE(flattest_corner(input) > 30.0);
  Quad_surface s = input;
  REQUIRE(simplify_loops(s).ok());
  CHECK(self_intersections(s) == 0);
  CHECK(flattest_corner(s) >= 20.0);
  // the search is what does it
  Quad_surface t = input;
  Simplify_options o;
  o.open_angles_below_deg = 0;
  REQUIRE(simplify_loops(t, o).ok());
  CHECK(flattest_corner(t) < 15.0);
}

TEST_CASE("simplify_loops removes a doublet of the input (a cone's apex in two quads)", "[simplify_loops][doublet]") {
  // held-out Gmsh cone: its apex, node 0, is in two quads only
  Quad_surface s = read_off_quads(std::string(WW_TEST_DATA) + "/heldout/cone.off");
  REQUIRE(doublet_nodes(s) == std::vector<int>{0});
  const Point_3d apex = s.points[0];
  auto r = simplify_loops(s);
  REQUIRE(r);
  CHECK(r.value().doublets == 1);
  CHECK(r.value().modified);
  CHECK(doublet_nodes(s).empty());
  CHECK(self_intersections(s) == 0);
  CHECK(s.quads.size() % 2 == 0);
  require_closed_oriented_sphere(s);
  // the apex is a corner of the part: it stays where it was
  CHECK(std::find(s.points.begin(), s.points.end(), apex) != s.points.end());
  // a surface without doublets reports none, and the two-quad pillow is all doublets
  CHECK(doublet_nodes(read_off_quads(corpus("good/box_2x2x2.off"))).empty());
  CHECK(doublet_nodes(two_quad_pillow()).size() == 4);
}
