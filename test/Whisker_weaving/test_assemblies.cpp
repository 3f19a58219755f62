// Assemblies (assemblies.h): regions sharing interface quads, given as one
// quad surface complex, found by decompose_assembly() and meshed by
// make_hex_mesh_of_assembly() with every interface matched node for node.
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/assemblies.h>
#include <CGAL/Whisker_weaving/generators.h>

#include <catch2/catch.hpp>

#include <array>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {

// Boxes of unit quads ([0,n]^3 scaled by `size`, moved by `at`) merged into
// one complex: a vertex per point, an interface quad listed once. `flip`:
// the box's quads are given facing into it.
struct Complex_builder {
  Polygon_soup soup;
  std::map<std::tuple<double, double, double>, long long> vertex;
  std::set<std::array<long long, 4>> listed;
  void add_box(int n, double size, std::array<double, 3> at, bool flip = false) {
    const Quad_surface b = make_box_surface(n, n, n);
    std::vector<long long> id;
    for (const Point_3d& p : b.points) {
      const auto key = std::make_tuple(at[0] + p[0] * size / n, at[1] + p[1] * size / n, at[2] + p[2] * size / n);
      const auto ins = vertex.emplace(key, static_cast<long long>(soup.points.size()));
      if (ins.second) soup.points.push_back({{std::get<0>(key), std::get<1>(key), std::get<2>(key)}});
      id.push_back(ins.first->second);
    }
    for (const auto& q : b.quads) {
      std::vector<long long> f = {id[std::size_t(q[0])], id[std::size_t(q[1])], id[std::size_t(q[2])],
                                  id[std::size_t(q[3])]};
      if (flip) std::swap(f[1], f[3]);
      std::array<long long, 4> key = {{f[0], f[1], f[2], f[3]}};
      std::sort(key.begin(), key.end());
      if (listed.insert(key).second) soup.faces.push_back(f);
    }
  }
};

// every interface quad is a face of one hex of each of its two regions, and
// every boundary quad of exactly one hex
void check_conformal(const Assembly& A, const Assembly_mesh_result& m) {
  std::map<std::array<int, 4>, std::vector<int>> blocks_of;
  for (std::size_t h = 0; h < m.mesh.hexes.size(); ++h)
    for (int f = 0; f < 6; ++f) {
      std::array<int, 4> k = internal::sorted_quad(internal::hex_face_nodes(m.mesh.hexes[h], f));
      blocks_of[k].push_back(m.mesh.block[h]);
    }
  for (std::size_t q = 0; q < A.complex.quads.size(); ++q) {
    const auto it = blocks_of.find(internal::sorted_quad(A.complex.quads[q]));
    REQUIRE(it != blocks_of.end());
    std::vector<int> want;
    for (int r : A.face_regions[q])
      if (r >= 0) want.push_back(r + 1);
    std::vector<int> got = it->second;
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    CHECK(got == want);
  }
}

// `A` meshed on `threads` threads (by default, its loops made simple first), valid
Assembly_mesh_result mesh_valid(const Assembly& A, int threads = 2) {
  Make_hex_mesh_options o;
  o.finish.threads = threads;
  Result<Assembly_mesh_result> m = make_hex_mesh_of_assembly(A, o);
  REQUIRE(m);
  INFO((m.value().validity.problems.empty() ? std::string() : m.value().validity.problems.front()));
  CHECK(m.value().valid);
  return std::move(m.value());
}
// the assembly of the test file assemblies/`name`
Assembly read_assembly(const std::string& name) {
  Result<Polygon_soup> soup = read_polygon_soup(std::string(WW_TEST_DATA) + "/assemblies/" + name);
  REQUIRE(soup);
  Result<Assembly> a = decompose_assembly(soup.value());
  REQUIRE(a);
  return a.value();
}

// no loop of `s` crosses itself
bool loops_simple(const Quad_surface& s) {
  return internal::compute_surface_stc(s, internal::build_quad_adjacency(s), false).self_intersection_quads.empty();
}

}  // namespace

TEST_CASE("assembly: two boxes sharing a face are two regions, meshed conformally", "[assemblies]") {
  Complex_builder c;
  c.add_box(2, 1.0, {{0, 0, 0}});
  c.add_box(2, 1.0, {{1, 0, 0}});
  REQUIRE(c.soup.faces.size() == 24 + 24 - 4);
  Result<Assembly> a = decompose_assembly(c.soup);
  REQUIRE(a);
  const Assembly& A = a.value();
  CHECK(A.regions.size() == 2);
  REQUIRE(A.interfaces.size() == 1);
  CHECK(A.interfaces[0].faces.size() == 4);
  CHECK(A.non_manifold_edges == 8);  // the shared square's rim: 4 edges of 2 quads each
  for (const Assembly_region& r : A.regions) {
    CHECK(r.surface.quads.size() == 24);
    CHECK(r.volume == Approx(1.0));
    CHECK(r.cavity_quads.empty());
  }
  const Assembly_mesh_result m = mesh_valid(A);
  CHECK(m.mesh.hexes.size() == 16);  // 2 x 2^3: each region is its structured grid
  CHECK(m.mesh.points.size() == 5 * 3 * 3);  // the nodes of the shared face once
  CHECK(m.quality.sj_min == Approx(1.0));
  check_conformal(A, m);
  // the same mesh with one thread
  const Assembly_mesh_result one = mesh_valid(A, 1);
  CHECK(one.mesh.hexes == m.mesh.hexes);
  CHECK(one.mesh.points == m.mesh.points);
}

TEST_CASE("assembly: a 3x3x3 stack of 27 cubes", "[assemblies]") {
  Complex_builder c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c.add_box(1, 1.0, {{double(i), double(j), double(k)}}, (i + j + k) % 2 == 1);
  Result<Assembly> a = decompose_assembly(c.soup);
  REQUIRE(a);
  const Assembly& A = a.value();
  CHECK(A.regions.size() == 27);
  CHECK(A.interfaces.size() == 54);  // 3 directions x 2 x 9
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  Result<Assembly_mesh_result> m = make_hex_mesh_of_assembly(A, o);
  REQUIRE(m);
  CHECK(m.value().valid);
  CHECK(m.value().mesh.hexes.size() == 27);
  CHECK(m.value().mesh.points.size() == 64);
  std::set<int> blocks(m.value().mesh.block.begin(), m.value().mesh.block.end());
  CHECK(blocks.size() == 27);
  check_conformal(A, m.value());
}

TEST_CASE("assembly: a box in a potting box, and an empty cavity", "[assemblies]") {
  // the part inside, given like the potting's outer box: a region of its own
  Complex_builder c;
  c.add_box(3, 3.0, {{0, 0, 0}});
  c.add_box(1, 1.0, {{1, 1, 1}});
  Result<Assembly> a = decompose_assembly(c.soup);
  REQUIRE(a);
  const Assembly& A = a.value();
  REQUIRE(A.regions.size() == 2);
  CHECK(A.regions[0].cavity_quads == std::vector<std::size_t>{6});  // the potting, around the part
  CHECK(A.regions[0].volume == Approx(26.0));
  CHECK(A.regions[1].volume == Approx(1.0));
  REQUIRE(A.interfaces.size() == 1);
  CHECK(A.interfaces[0].faces.size() == 6);
  CHECK(A.empty_cavities == 0);
  // the same part given facing into itself: an empty cavity of the potting
  Complex_builder e;
  e.add_box(3, 3.0, {{0, 0, 0}});
  e.add_box(1, 1.0, {{1, 1, 1}}, true);
  Result<Assembly> b = decompose_assembly(e.soup);
  REQUIRE(b);
  CHECK(b.value().regions.size() == 1);
  CHECK(b.value().empty_cavities == 1);
  CHECK(b.value().interfaces.empty());
}

TEST_CASE("assembly: a potting region around a part is meshed conformally", "[assemblies]") {
  // two elements of potting between the part and the outside
  Complex_builder c;
  c.add_box(6, 6.0, {{0, 0, 0}});
  c.add_box(2, 2.0, {{2, 2, 2}});
  Result<Assembly> a = decompose_assembly(c.soup);
  REQUIRE(a);
  REQUIRE(a.value().regions.size() == 2);
  CHECK(a.value().regions[0].volume == Approx(208.0));
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  Result<Assembly_mesh_result> m = make_hex_mesh_of_assembly(a.value(), o);
  REQUIRE(m);
  INFO((m.value().validity.problems.empty() ? std::string() : m.value().validity.problems.front()));
  CHECK(m.value().valid);
  CHECK(m.value().quality.sj_min > 0.2);
  CHECK(m.value().regions[1].mesh.hexes.empty());  // moved into the joined mesh
  CHECK(m.value().regions[1].quality.hexes == 8);  // the part: its structured grid
  check_conformal(a.value(), m.value());
}

TEST_CASE("assembly: potting one element thick around a part", "[assemblies][!mayfail]") {
  // Not yet: the potting is a solid with a cavity whose wall is fixed; the
  // cavity cut (internal/cavity_cut.h) leaves inverted hexes when only one
  // element separates the part from the outside (270 hexes instead of the
  // 26 of the grid).
  Complex_builder c;
  c.add_box(3, 3.0, {{0, 0, 0}});
  c.add_box(1, 1.0, {{1, 1, 1}});
  Result<Assembly> a = decompose_assembly(c.soup);
  REQUIRE(a);
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  Result<Assembly_mesh_result> m = make_hex_mesh_of_assembly(a.value(), o);
  REQUIRE(m);
  CHECK(m.value().valid);
  check_conformal(a.value(), m.value());
}

TEST_CASE("assembly: unstructured regions get their loops made simple together", "[assemblies][simplify]") {
  // two boxes sharing a face, Gmsh's unstructured quads (make_gmsh_assemblies.py):
  // loops that cross themselves on both regions, on the interface too
  const Assembly A = read_assembly("gmsh_two_boxes_free.msh");
  REQUIRE(A.regions.size() == 2);
  Simplify_report sr;
  Result<Assembly> s = simplify_assembly_loops(A, Simplify_options(), &sr);
  REQUIRE(s);
  const Assembly& S = s.value();
  CHECK(sr.modified);
  CHECK(sr.self_intersection_quads_before > 0);
  CHECK(sr.self_intersection_quads_after == 0);
  REQUIRE(S.regions.size() == 2);
  REQUIRE(S.interfaces.size() == 1);
  // the regions in the input's order (the same volumes, nearly), every loop
  // of every region simple now, an even quad count each
  for (std::size_t r = 0; r < 2; ++r) {
    CHECK(S.regions[r].volume == Approx(A.regions[r].volume).epsilon(0.02));
    CHECK(loops_simple(S.regions[r].surface));
    CHECK(S.regions[r].surface.quads.size() % 2 == 0);
  }
  // the vertices kept in place have the input's coordinates bit for bit
  std::set<std::array<double, 3>> given;
  for (const Point_3d& p : A.complex.points) given.insert({{p[0], p[1], p[2]}});
  std::size_t kept = 0;
  for (const Point_3d& p : S.complex.points) kept += given.count({{p[0], p[1], p[2]}});
  CHECK(kept > S.complex.points.size() / 2);
  // meshed: every interface quad a face of a hex of each region
  const Assembly_mesh_result m = mesh_valid(A);
  CHECK(m.simplify.modified);
  CHECK(m.assembly.complex.quads.size() == S.complex.quads.size());
  CHECK(m.quality.inverted == 0);
  check_conformal(m.assembly, m);
  // with the surface fixed, nothing is simplified
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  o.fixed_surface = true;
  o.paired_elements_max_quads = 1;  // and no paired-element layer (1 quad at most): refused at once
  Result<Assembly_mesh_result> f = make_hex_mesh_of_assembly(A, o);
  REQUIRE_FALSE(f);
  CHECK(f.error().message.find("region") != std::string::npos);
}

TEST_CASE("assembly: a loop crossing itself only on an interface is cut away from it", "[assemblies][simplify]") {
  // a box on one end of a longer box, flush on three sides (Gmsh's
  // unstructured quads): after the collapses alike on both regions, the
  // last self-intersections are on the interface, where no collapse alike
  // on both removes them; a collapse away from it merging such a loop with
  // another, and the collapses that follow it (lookahead_steps), cut it
  const Assembly A = read_assembly("gmsh_l_pair.msh");
  REQUIRE(A.regions.size() == 2);
  Simplify_report sr;
  Result<Assembly> s = simplify_assembly_loops(A, Simplify_options(), &sr);
  REQUIRE(s);
  CHECK(sr.self_intersection_quads_before > 0);
  CHECK(sr.self_intersection_quads_after == 0);
  REQUIRE(s.value().regions.size() == 2);
  REQUIRE(s.value().interfaces.size() == 1);
  for (const Assembly_region& r : s.value().regions) {
    CHECK(loops_simple(r.surface));
    CHECK(r.surface.quads.size() % 2 == 0);
  }
  // without the collapses that follow a trial one, no trial can help: refused
  Simplify_options none;
  none.lookahead_steps = 0;
  Result<Assembly> refused = simplify_assembly_loops(A, none);
  REQUIRE_FALSE(refused);
  CHECK(refused.error().message.find("no collapsible self-intersection quad") != std::string::npos);
}

TEST_CASE("assembly: interface quads at nodes of three regions collapse alike", "[assemblies][simplify]") {
  // a cylinder through a plate (Gmsh, unstructured): the pin's middle piece
  // has only interface quads, most with a corner on a rim where three
  // regions meet (no twin there: its copies are found by the complex point)
  const Assembly A = read_assembly("gmsh_plate_pin.msh");
  REQUIRE(A.regions.size() == 4);
  Simplify_report sr;
  Result<Assembly> s = simplify_assembly_loops(A, Simplify_options(), &sr);
  REQUIRE(s);
  CHECK(sr.self_intersection_quads_before > 0);
  CHECK(sr.self_intersection_quads_after == 0);
  REQUIRE(s.value().regions.size() == 4);
  CHECK(s.value().interfaces.size() == A.interfaces.size());
  for (const Assembly_region& r : s.value().regions) CHECK(loops_simple(r.surface));
}

TEST_CASE("assembly: a cylinder through a plate", "[assemblies][!mayfail]") {
  // Not yet: the loops are made simple together (above), but the plate, a
  // solid with a hole whose surface is now fixed, is cut into a ball whose
  // loops cross themselves (the cut discs would need the same joint
  // simplification); exit 3, "region 1: make_hex_mesh_of_handlebody"
  const Assembly A = read_assembly("gmsh_plate_pin.msh");
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  Result<Assembly_mesh_result> m = make_hex_mesh_of_assembly(A, o);
  REQUIRE(m);
  CHECK(m.value().valid);
  check_conformal(m.value().assembly, m.value());
}

TEST_CASE("assembly: what bounds no region is refused, naming the face", "[assemblies]") {
  Complex_builder c;
  c.add_box(1, 1.0, {{0, 0, 0}});
  Polygon_soup open = c.soup;
  open.faces.pop_back();
  Result<Assembly> a = decompose_assembly(open);
  REQUIRE_FALSE(a);
  CHECK(a.error().kind == Error_kind::open_boundary);
  CHECK(a.error().message.find("face") != std::string::npos);
  Polygon_soup twice = c.soup;
  twice.faces.push_back(twice.faces.front());
  Result<Assembly> t = decompose_assembly(twice);
  REQUIRE_FALSE(t);
  CHECK(t.error().message.find("same quad") != std::string::npos);
  // two cubes touching along an edge only: no face between them
  Complex_builder e;
  e.add_box(1, 1.0, {{0, 0, 0}});
  e.add_box(1, 1.0, {{1, 1, 0}});
  Result<Assembly> edge = decompose_assembly(e.soup);
  REQUIRE_FALSE(edge);
  CHECK(edge.error().kind == Error_kind::non_manifold_edge);
  CHECK(edge.error().message.find("touch along it") != std::string::npos);
  // the middle plane of a 2x2x2 box, added as four quads: it splits the
  // box into two regions (edges of three quads on the plane's rim)
  Complex_builder d;
  d.add_box(2, 2.0, {{0, 0, 0}});
  Polygon_soup split = d.soup;
  const auto v = [&](double x, double y, double z) {
    const auto ins = d.vertex.emplace(std::make_tuple(x, y, z), static_cast<long long>(split.points.size()));
    if (ins.second) split.points.push_back({{x, y, z}});  // the plane's centre
    return ins.first->second;
  };
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k)
      split.faces.push_back({v(1, j, k), v(1, j + 1, k), v(1, j + 1, k + 1), v(1, j, k + 1)});
  Result<Assembly> s = decompose_assembly(split);
  REQUIRE(s);
  REQUIRE(s.value().regions.size() == 2);
  CHECK(s.value().regions[0].volume == Approx(4.0));
  CHECK(s.value().regions[1].volume == Approx(4.0));
  CHECK(s.value().non_manifold_edges == 8);
  REQUIRE(s.value().interfaces.size() == 1);
  CHECK(s.value().interfaces[0].faces.size() == 4);
}
