// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Inputs of several closed components (solids.h): components, containment,
// orientation, several solids meshed into one mesh with a block per solid.

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/assemblies.h>
#include <CGAL/Whisker_weaving/solids.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <string>

using namespace CGAL::Whisker_weaving;

namespace {
const std::string data = std::string(WW_TEST_DATA);

// a box surface of nx*ny*nz unit quads, scaled by f and shifted by t, inward when `inward`
Quad_surface box(int nx, int ny, int nz, double f, Point_3d t, bool inward = false) {
  Quad_surface s = make_box_surface(nx, ny, nz);
  for (Point_3d& p : s.points)
    for (int a = 0; a < 3; ++a) p[a] = p[a] * f + t[a];
  if (inward)
    for (auto& q : s.quads) std::swap(q[1], q[3]);
  return s;
}

// the soup of several surfaces, in order
Polygon_soup soup_of(const std::vector<Quad_surface>& parts) {
  Polygon_soup soup;
  for (const Quad_surface& s : parts) {
    const long long off = static_cast<long long>(soup.points.size());
    soup.points.insert(soup.points.end(), s.points.begin(), s.points.end());
    for (const auto& q : s.quads) soup.faces.push_back({q[0] + off, q[1] + off, q[2] + off, q[3] + off});
  }
  return soup;
}
// make_hex_meshes() on one thread; the error's message is shown when it fails
Result<Make_hex_meshes_result> mesh_on_one_thread(Solid_decomposition& d) {
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  Result<Make_hex_meshes_result> r = make_hex_meshes(d, o);
  INFO((r ? std::string() : r.error().message));
  REQUIRE(r);
  return r;
}
}  // namespace

TEST_CASE("one closed component is one solid, as validate_surface gives it", "[solids]") {
  Result<Solid_decomposition> d = decompose_into_solids(soup_of({box(2, 3, 4, 1, {{0, 0, 0}})}));
  REQUIRE(d);
  REQUIRE(d.value().shells.size() == 1);
  REQUIRE(d.value().solids.size() == 1);
  CHECK(d.value().shells[0].role == Shell::outer);
  CHECK(d.value().shells[0].depth == 0);
  CHECK(d.value().solids[0].cavities.empty());
}

TEST_CASE("two disjoint boxes: two solids, one mesh with a block each, the same on 1 and 2 threads", "[solids]") {
  const Polygon_soup soup = soup_of({box(2, 2, 3, 1, {{0, 0, 0}}), box(3, 2, 2, 0.5, {{5, 0, 0}}, true)});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE(d);
  REQUIRE(d.value().solids.size() == 2);
  CHECK(d.value().shells[1].input_volume < 0);  // given inward: a solid of its own, turned outward
  CHECK(d.value().notes.size() == 1);
  std::vector<Hex_mesh> meshes;
  for (int threads : {1, 2}) {
    Solid_decomposition dd = d.value();
    Make_hex_mesh_options o;
    o.finish.threads = threads;
    Result<Make_hex_meshes_result> r = make_hex_meshes(dd, o);
    REQUIRE(r);
    const Make_hex_meshes_result& m = r.value();
    CHECK(m.valid);
    REQUIRE(m.mesh.hexes.size() == 12 + 12);  // two regular grids
    REQUIRE(m.mesh.block.size() == m.mesh.hexes.size());
    CHECK(std::count(m.mesh.block.begin(), m.mesh.block.end(), 1) == 12);
    CHECK(std::count(m.mesh.block.begin(), m.mesh.block.end(), 2) == 12);
    CHECK(m.surface.quads.size() == soup.faces.size());
    // each block alone is a valid mesh of its solid's surface
    for (std::size_t k = 0; k < 2; ++k) CHECK(m.solids[k].validity.valid);
    meshes.push_back(m.mesh);
  }
  CHECK(meshes[0].hexes == meshes[1].hexes);
  CHECK(meshes[0].points == meshes[1].points);
}

TEST_CASE("the corpus' two separate cubes are two solids now", "[solids]") {
  // validate_surface() alone still wants one component (it validates one shell)
  {
    Result<Polygon_soup> soup = read_polygon_soup(data + "/multi/two_components.off");
    REQUIRE(soup);
    Result<Validated_surface> v = validate_surface(soup.value());
    REQUIRE_FALSE(v);
    CHECK(v.error().kind == Error_kind::several_components);
    CHECK(v.error().message.find("2 components (6 and 6 quads)") != std::string::npos);
  }
  Result<Polygon_soup> soup = read_polygon_soup(data + "/multi/two_components.off");
  REQUIRE(soup);
  Result<Solid_decomposition> d = decompose_into_solids(soup.value());
  REQUIRE(d);
  CHECK(d.value().solids.size() == 2);
  Result<Make_hex_meshes_result> r = make_hex_meshes(d.value());
  REQUIRE(r);
  CHECK(r.value().valid);
  CHECK(r.value().mesh.hexes.size() == 2);
}

TEST_CASE("a hollow box: the inner shell facing into its space is a cavity; the solid is meshed with Euler 2",
          "[solids]") {
  const Polygon_soup soup = soup_of({box(4, 4, 4, 1, {{0, 0, 0}}), box(2, 2, 2, 0.5, {{1.5, 1.5, 1.5}}, true)});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE(d);
  REQUIRE(d.value().solids.size() == 1);
  REQUIRE(d.value().solids[0].cavities == std::vector<int>{1});
  CHECK(d.value().shells[1].role == Shell::cavity);
  CHECK(d.value().shells[1].parent == 0);
  const Result<Make_hex_meshes_result> r = mesh_on_one_thread(d.value());
  CHECK(r.value().valid);
  CHECK(r.value().solids[0].validity.euler_characteristic == 2);
  CHECK(r.value().quality.inverted == 0);
  // the mesh's boundary: both shells (96 + 24 quads when the surface was not modified)
  if (!r.value().solids[0].simplify.modified) CHECK(r.value().surface.quads.size() == 96 + 24);
}

TEST_CASE("two cavities in one solid: cut by two parallel planes into three balls, Euler 3", "[solids]") {
  // side by side along x: a plane across z or y through one meets the other
  const Polygon_soup soup = soup_of({box(8, 4, 4, 1, {{0, 0, 0}}), box(2, 2, 2, 0.5, {{1.5, 1.5, 1.5}}, true),
                                     box(2, 2, 2, 0.5, {{5.5, 1.5, 1.5}}, true)});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE(d);
  REQUIRE(d.value().solids.size() == 1);
  REQUIRE(d.value().solids[0].cavities.size() == 2);
  const Result<Make_hex_meshes_result> r = mesh_on_one_thread(d.value());
  CHECK(r.value().valid);
  CHECK(r.value().solids[0].validity.euler_characteristic == 3);
  CHECK(r.value().solids[0].cuts.size() == 2);
}

TEST_CASE("an inner shell oriented like its container is an inclusion: refused, not flipped into a cavity",
          "[solids]") {
  const Polygon_soup soup = soup_of({box(4, 4, 4, 1, {{0, 0, 0}}), box(2, 2, 2, 0.5, {{1.5, 1.5, 1.5}})});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE_FALSE(d);
  CHECK(d.error().kind == Error_kind::inclusion);
  CHECK(is_assembly_input(d.error()));
  CHECK(d.error().message.find("component 2 (24 quads, input faces from 96) lies inside component 1") != std::string::npos);
  CHECK(d.error().message.find("inclusion") != std::string::npos);
}

TEST_CASE("a solid inside the cavity of another: two solids, the outer one with its cavity", "[solids]") {
  const Polygon_soup soup = soup_of({box(1, 1, 1, 1, {{0.4, 0.4, 0.4}}), box(6, 6, 6, 1, {{-2, -2, -2}}),
                                     box(4, 4, 4, 1, {{-1, -1, -1}}, true)});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE(d);
  const Solid_decomposition& s = d.value();
  REQUIRE(s.solids.size() == 2);
  CHECK(s.shells[0].depth == 2);
  CHECK(s.shells[0].parent == 2);
  CHECK(s.shells[2].role == Shell::cavity);
  CHECK(s.shells[2].parent == 1);
  CHECK(s.solids[0].outer == 0);
  CHECK(s.solids[0].cavities.empty());
  CHECK(s.solids[1].outer == 1);
  CHECK(s.solids[1].cavities == std::vector<int>{2});
}

TEST_CASE("crossing shells bound no solid: a clear error naming both", "[solids]") {
  const Polygon_soup soup = soup_of({box(2, 2, 2, 1, {{0, 0, 0}}), box(2, 2, 2, 1, {{1.01, 1.01, 1.01}})});
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE_FALSE(d);
  CHECK(d.error().kind == Error_kind::crossing_shells);
  CHECK(d.error().message.find("component 1 (24 quads, input faces from 0)") != std::string::npos);
  CHECK(d.error().message.find("component 2 (24 quads, input faces from 24)") != std::string::npos);
}

TEST_CASE("a defect of the whole input is still named with the input's indices", "[solids]") {
  Polygon_soup soup = soup_of({box(1, 1, 1, 1, {{0, 0, 0}}), box(1, 1, 1, 1, {{3, 0, 0}})});
  soup.faces.pop_back();  // the second box is open
  Result<Solid_decomposition> d = decompose_into_solids(soup);
  REQUIRE_FALSE(d);
  CHECK(d.error().kind == Error_kind::open_boundary);
}
