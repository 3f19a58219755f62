// Pillowing and the removal of degeneracies (paper §5; issue "From hex
// complex to a well-defined hex mesh").
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/pillow.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/untangle.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/weave.h>

#include "test_util_blocks.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;
using ww_test::block_surface;
using ww_test::make_block;

namespace {

const std::string corpus = std::string(WW_TEST_DATA) + "/corpus";

std::string problems(const Validity_report& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s;
}

// number of faces of the shrink set's boundary in a valid mesh
std::size_t boundary_faces_of(const Hex_mesh& m, const std::vector<int>& set) {
  std::map<std::array<int, 4>, int> in;
  for (int h : set)
    for (int lf = 0; lf < 6; ++lf) {
      std::array<int, 4> f;
      for (int i = 0; i < 4; ++i) f[i] = m.hexes[h][hex_faces()[lf][i]];
      std::sort(f.begin(), f.end());
      in[f]++;
    }
  std::size_t n = 0;
  for (const auto& kv : in)
    if (kv.second == 1) ++n;
  return n;
}

void check_pillow(int nx, int ny, int nz, const std::vector<int>& set, bool geometry) {
  Hex_mesh m = make_block(nx, ny, nz);
  const Quad_surface s = block_surface(m);
  const std::size_t before = m.hexes.size(), nodes = m.points.size();
  const std::size_t nb = boundary_faces_of(m, set);
  const Hex_mesh original = m;
  REQUIRE(pillow_hexes(m, set).ok());
  CHECK(m.hexes.size() == before + nb);
  REQUIRE(m.on_surface.size() == m.points.size());
  // originals unchanged and keep their flags; copies are interior
  for (std::size_t i = 0; i < nodes; ++i) {
    CHECK(m.points[i] == original.points[i]);
    CHECK(m.on_surface[i] == original.on_surface[i]);
  }
  for (std::size_t i = nodes; i < m.points.size(); ++i) CHECK(m.on_surface[i] == 0);
  // hexes outside the set untouched
  for (std::size_t h = 0; h < before; ++h)
    if (std::find(set.begin(), set.end(), int(h)) == set.end()) CHECK(m.hexes[h] == original.hexes[h]);
  const Validity_report topo = check_hex_mesh(m, &s, true);
  INFO(problems(topo));
  CHECK(topo.valid);
  CHECK(topo.boundary_quads == s.quads.size());
  CHECK(topo.surface_quads_missing_from_boundary == 0);
  CHECK(topo.boundary_quads_not_in_surface == 0);
  if (geometry) {
    const Validity_report full = check_hex_mesh(m, &s, false);
    INFO(problems(full));
    CHECK(full.valid);
    CHECK(full.inverted_hexes == 0);
  }
  CHECK(find_non_simplicial_meets(m).empty());
  CHECK(find_non_distinct_sup_cells(m).empty());
}

Hex_mesh unit_hex(const std::array<Point_3d, 8>& p) {
  Hex_mesh m;
  for (const auto& q : p) m.points.push_back(q);
  m.hexes.push_back({{0, 1, 2, 3, 4, 5, 6, 7}});
  m.on_surface.assign(8, 1);
  return m;
}

// hex 1 is the unit cube next to hex 0 (x in [1,2]) but with its own copy of
// node 6: they share nodes 1, 2, 5 only (a non-simplicial meet)
Hex_mesh two_hexes_sharing_three_nodes() {
  Hex_mesh m = unit_hex({{{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 0, 1}}, {{1, 1, 1}},
                          {{0, 1, 1}}}});
  for (Point_3d p : {Point_3d{{2, 0, 0}}, Point_3d{{2, 1, 0}}, Point_3d{{2, 0, 1}}, Point_3d{{2, 1, 1}},
                     Point_3d{{1, 1, 1.1}}}) {
    m.points.push_back(p);
    m.on_surface.push_back(1);
  }
  m.hexes.push_back({{1, 8, 9, 2, 5, 10, 11, 12}});
  return m;
}

Quad_surface read_corpus(const std::string& name) {
  auto soup = read_polygon_soup(corpus + "/" + name);
  REQUIRE(soup.ok());
  auto v = validate_surface(soup.value());
  REQUIRE(v.ok());
  Quad_surface s = v.value().surface;
  if (compute_surface_stc(s).number_of_self_intersections() > 0) {
    auto r = simplify_loops(s);
    REQUIRE(r.ok());
  }
  return s;
}

void end_to_end(const std::string& name) {
  INFO(name);
  const Quad_surface s = read_corpus(name);
  Weave_result w = weave(s, Default_weaving_policy());
  REQUIRE(w.report.complete);
  // the detectors agree with the weave's own through-cell count
  auto map = surface_node_map(w.mesh, s, &w.neighbours);
  REQUIRE(map.ok());
  CHECK(count(find_through_cells(w.mesh, s, &map.value())) == w.degeneracies.through_cells);
  auto rec = surface_node_map(w.mesh, s);
  REQUIRE(rec.ok());
  CHECK(rec.value() == map.value());
  Resolve_options o;
  o.surface_node_map = &map.value();
  auto r = resolve_degeneracies(w.mesh, s, o);
  REQUIRE(r.ok());
  const Resolve_report& rep = r.value();
  std::string notes;
  for (const auto& n : rep.notes) notes += n + "\n";
  INFO(notes);
  CHECK(rep.remaining.through_cells == 0);
  CHECK(rep.remaining.boundary_dihedral == 0);
  CHECK(rep.remaining.non_simplicial_meets == 0);
  CHECK(rep.remaining.non_distinct_sup_cells == 0);
  CHECK(rep.hexes_after == w.mesh.hexes.size());
  CHECK(rep.hexes_after >= rep.hexes_before);
  const Validity_report v = check_hex_mesh(w.mesh, &s, /*topology_only=*/true);
  INFO(problems(v));
  CHECK(v.valid);
  CHECK(rep.valid == v.valid);
}

}  // namespace

// ====================================================================== pillow_hexes

TEST_CASE("pillow of one interior hex of a 3x3x3 block adds 6 hexes, stays valid") {
  check_pillow(3, 3, 3, {13}, true);
}

TEST_CASE("pillow of an L of three hexes adds one hex per boundary face") {
  // hexes 0, 1, 4 of a 3x3x2 block: 3*6 - 2*2 = 14 boundary faces
  check_pillow(3, 3, 2, {0, 1, 4}, false);
  check_pillow(4, 4, 4, {21, 22, 25}, true);
}

TEST_CASE("pillow of a corner hex touching the mesh boundary keeps the boundary") {
  check_pillow(2, 2, 2, {0}, true);
  check_pillow(3, 2, 2, {0, 1, 2}, true);
}

TEST_CASE("pillow_inverted_hexes pillows the inverted hexes and their face neighbours") {
  Hex_mesh m = make_block(4, 4, 4);
  const Quad_surface s = block_surface(m);
  // nothing inverted: nothing done
  {
    Hex_mesh same = m;
    CHECK(pillow_inverted_hexes(same) == 0);
    CHECK(same.hexes == m.hexes);
    CHECK(same.points == m.points);
  }
  // interior node (1,1,1) pushed beyond its neighbours: its hexes fold
  const int node = 1 + 5 * (1 + 5 * 1);
  REQUIRE(m.on_surface[node] == 0);
  m.points[node] = {{2.6, 2.5, 2.7}};
  const std::vector<int> bad = inverted_hexes(m);
  REQUIRE(!bad.empty());
  // the expected set, by brute force: the inverted hexes and every hex sharing a face with one
  auto face_set = [&](int h) {
    std::vector<std::array<int, 4>> fs;
    for (int lf = 0; lf < 6; ++lf) {
      std::array<int, 4> f;
      for (int i = 0; i < 4; ++i) f[i] = m.hexes[h][hex_faces()[lf][i]];
      std::sort(f.begin(), f.end());
      fs.push_back(f);
    }
    return fs;
  };
  std::vector<int> expected;
  for (int h = 0; h < int(m.hexes.size()); ++h) {
    bool in = false;
    for (int b : bad)
      for (const auto& f : face_set(b))
        for (const auto& g : face_set(h)) in = in || f == g;
    if (in) expected.push_back(h);
  }
  REQUIRE(expected.size() > bad.size());
  const std::size_t nb = boundary_faces_of(m, expected), before = m.hexes.size();
  CHECK(pillow_inverted_hexes(m) == expected.size());
  CHECK(m.hexes.size() == before + nb);
  const Validity_report topo = check_hex_mesh(m, &s, true);
  INFO(problems(topo));
  CHECK(topo.valid);
  // the copies are free nodes: the untangler repairs every hex
  untangle(m);
  const Validity_report v = check_hex_mesh(m, &s, false);
  INFO(problems(v));
  CHECK(v.valid);
  CHECK(inverted_hexes(m).empty());
}

TEST_CASE("pillow_close_set removes the pinches of a shrink set; the pillow is then valid") {
  // 2 x 2 x 1: hexes 0 (i 0, j 0), 1 (1, 0), 2 (0, 1), 3 (1, 1); 0 and 3 share the middle edge only
  const Hex_mesh m = make_block(2, 2, 1);
  const Quad_surface s = block_surface(m);
  {
    Hex_mesh raw = m;
    REQUIRE(pillow_hexes(raw, {0, 3}).ok());
    const Validity_report v = check_hex_mesh(raw, &s, true);
    CHECK_FALSE(v.valid);  // the pinch: the faces of the copied edge in four hexes
  }
  Hex_mesh work = m;
  internal::Hex_complex cx(work);
  std::vector<int> set{0, 3};
  CHECK(internal::pillow_close_set(cx, set, 100));
  // of the two fans outside the set around the edge, the first (hex 1) stays out
  CHECK(set == std::vector<int>{0, 2, 3});
  {
    Hex_mesh closed = m;
    REQUIRE(pillow_hexes(closed, set).ok());
    const Validity_report v = check_hex_mesh(closed, &s, true);
    INFO(problems(v));
    CHECK(v.valid);
  }
  // a set without pinches is left as it is
  std::vector<int> plain{0, 1};
  CHECK(internal::pillow_close_set(cx, plain, 100));
  CHECK(plain == std::vector<int>{0, 1});
  // 2 x 2 x 2: hexes 0 and 7 share the centre node only; its other hexes are one fan
  // outside, so the whole star joins (a pillow of the block: its boundary layer)
  const Hex_mesh m8 = make_block(2, 2, 2);
  Hex_mesh work8 = m8;
  internal::Hex_complex cx8(work8);
  std::vector<int> corners{0, 7};
  CHECK(internal::pillow_close_set(cx8, corners, 100));
  CHECK(corners == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7});
  // the bound: growing past max_size returns false
  std::vector<int> capped{0, 7};
  CHECK_FALSE(internal::pillow_close_set(cx8, capped, 3));
}

TEST_CASE("boundary_layer on a 2x2x2 block gives 8 + 24 hexes") {
  Hex_mesh m = make_block(2, 2, 2);
  const Quad_surface s = block_surface(m);
  const std::size_t nodes = m.points.size();
  REQUIRE(boundary_layer(m).ok());
  CHECK(m.hexes.size() == 32);
  CHECK(m.points.size() == nodes + 26);  // one copy per boundary node
  for (std::size_t i = 0; i < nodes; ++i) CHECK(m.on_surface[i] == (i == 13 ? 0 : 1));
  for (std::size_t i = nodes; i < m.points.size(); ++i) CHECK(m.on_surface[i] == 0);
  const Validity_report v = check_hex_mesh(m, &s, false);
  INFO(problems(v));
  CHECK(v.valid);
  CHECK(v.inverted_hexes == 0);
  CHECK(v.boundary_quads == 24);
  // the copies are strictly inside
  for (std::size_t i = nodes; i < m.points.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      CHECK(m.points[i][k] > 0.0);
      CHECK(m.points[i][k] < 2.0);
    }
  // every layer hex has one boundary face: no boundary dihedral degeneracy
  CHECK(find_boundary_dihedral(m).empty());
}

TEST_CASE("boundary_layer on a single hex and on a 3x4x5 block") {
  for (auto dims : {std::array<int, 3>{{1, 1, 1}}, std::array<int, 3>{{3, 4, 5}}}) {
    Hex_mesh m = make_block(dims[0], dims[1], dims[2]);
    const Quad_surface s = block_surface(m);
    const std::size_t before = m.hexes.size();
    REQUIRE(boundary_layer(m).ok());
    CHECK(m.hexes.size() == before + s.quads.size());
    const Validity_report v = check_hex_mesh(m, &s, false);
    INFO(problems(v));
    CHECK(v.valid);
  }
}

TEST_CASE("pillow_hexes rejects bad shrink sets and leaves the mesh unchanged") {
  Hex_mesh m = make_block(2, 1, 1);
  const Hex_mesh before = m;
  CHECK(pillow_hexes(m, {5}).kind == Error_kind::index_out_of_range);
  CHECK(pillow_hexes(m, {-1}).kind == Error_kind::index_out_of_range);
  CHECK(pillow_hexes(m, {0, 0}).kind == Error_kind::index_out_of_range);
  CHECK(m.hexes == before.hexes);
  CHECK(m.points == before.points);
  CHECK(pillow_hexes(m, {}).ok());
  CHECK(m.hexes == before.hexes);
}

TEST_CASE("pillow_hexes works on a degenerate complex (two hexes sharing 3 nodes)") {
  Hex_mesh m = two_hexes_sharing_three_nodes();
  REQUIRE(find_non_simplicial_meets(m).size() == 1);
  REQUIRE(pillow_hexes(m, {0}).ok());
  CHECK(m.hexes.size() == 2 + 6);
  REQUIRE(boundary_layer(m).ok());
  CHECK(m.hexes.size() > 8);
}

TEST_CASE("a face of 4 hexes: un-identifying its nodes restores a column whose faces were identified") {
  // a column of 6 hexes whose faces at z = 1 and z = 4 are one face (its
  // nodes identified): hexes 0, 1, 3 and 4 have it, and no pillow separates them
  Hex_mesh m = make_block(1, 1, 6);
  const Hex_mesh column = m;
  for (auto& h : m.hexes)
    for (int& v : h)
      if (v >= 4 * 4 && v < 5 * 4) v -= 3 * 4;  // the nodes of z = 4 are those of z = 1
  REQUIRE(internal::topology_defects(m).faces_in_more_than_two_hexes == 1);
  REQUIRE(!check_hex_mesh(m, nullptr, true).valid);
  {
    // every pair of the four hexes on it is a non-simplicial meet, the two
    // pairs that were face neighbours in the column included (a face of
    // more than two hexes is not one face)
    const std::vector<Degeneracy_detail> meets = find_non_simplicial_meets(m);
    std::vector<std::vector<int>> pairs;
    for (const auto& d : meets) pairs.push_back(d.hexes);
    CHECK(pairs == std::vector<std::vector<int>>{{0, 1}, {0, 3}, {0, 4}, {1, 3}, {1, 4}, {3, 4}});
  }
  Hex_mesh pillowed = m;
  REQUIRE(pillow_hexes(pillowed, {1}).ok());
  CHECK(internal::topology_defects(pillowed).faces_in_more_than_two_hexes == 1);  // the pillow's hex takes hex 1's place
  // the matching of the face's hexes that gives back the column wins
  CHECK(internal::rd_separate_overfull_faces(m) == 1);
  CHECK(internal::topology_defects(m).score() == 0);
  CHECK(check_hex_mesh(m, nullptr, true).valid);
  CHECK(m.points.size() == column.points.size() + 4);
  // hexes 3 and 4 now share the 4 new nodes (at the positions of those of z = 1)
  for (int c = 0; c < 4; ++c) {
    CHECK(m.hexes[4][c] >= static_cast<int>(column.points.size()));  // hex 4's bottom
    CHECK(m.hexes[3][c + 4] == m.hexes[4][c]);                       // is hex 3's top
  }
  CHECK(find_non_simplicial_meets(m).empty());
}

// ====================================================================== local defect count

namespace {
// topology_defects_after(before, ...) against the whole count of `after`, field by field
void check_local_count(const Hex_mesh& before, const Hex_mesh& after) {
  const internal::Topology_defects d0 = internal::topology_defects(before);
  const internal::Topology_defects whole = internal::topology_defects(after);
  const internal::Topology_defects local =
      internal::topology_defects_after(before, d0, internal::rd_node_hexes(before), after);
  CHECK(local.non_simplicial_meets == whole.non_simplicial_meets);
  CHECK(local.non_distinct_sup_cells == whole.non_distinct_sup_cells);
  CHECK(local.faces_in_more_than_two_hexes == whole.faces_in_more_than_two_hexes);
  CHECK(local.edge_rings_not_a_cycle_or_path == whole.edge_rings_not_a_cycle_or_path);
  CHECK(local.boundary_edges_not_in_two_boundary_quads == whole.boundary_edges_not_in_two_boundary_quads);
  CHECK(local.duplicate_hexes == whole.duplicate_hexes);
  CHECK(local.euler_characteristic == whole.euler_characteristic);
}
}  // namespace

TEST_CASE("the local defect count of a changed mesh equals the whole count") {
  SECTION("nodes identified in place (a face of 4 hexes), and back") {
    const Hex_mesh column = make_block(1, 1, 6);
    Hex_mesh m = column;
    for (auto& h : m.hexes)
      for (int& v : h)
        if (v >= 4 * 4 && v < 5 * 4) v -= 3 * 4;
    REQUIRE(internal::topology_defects(m).faces_in_more_than_two_hexes == 1);
    check_local_count(column, m);
    check_local_count(m, column);
  }
  SECTION("pillows of woven complexes with degeneracies: single hexes and separating sets") {
    std::size_t trials = 0, changed = 0;
    for (std::uint32_t seed : {3u, 17u, 103u, 194u}) {
      INFO("seed " << seed);
      const Quad_surface s = make_random_simple_surface(seed);
      Weave_result w = weave(s, Default_weaving_policy());
      REQUIRE(w.report.complete);
      const Hex_mesh& m = w.mesh;
      const internal::Hex_complex cx(w.mesh);
      std::vector<std::vector<int>> sets;
      for (const auto& d : find_non_simplicial_meets(m)) {
        sets.push_back(internal::separating_set(cx, d.hexes[0], d.hexes[1], 64));
        sets.push_back({d.hexes[0]});
      }
      for (std::size_t h = 0; h < m.hexes.size(); h += 7) sets.push_back({static_cast<int>(h)});
      for (auto& set : sets) {
        if (set.empty()) continue;
        std::sort(set.begin(), set.end());
        Hex_mesh trial = m;
        if (!pillow_hexes(trial, set).ok()) continue;
        ++trials;
        const internal::Topology_defects before = internal::topology_defects(m);
        if (internal::topology_defects(trial).score() != before.score()) ++changed;
        check_local_count(m, trial);
      }
    }
    CHECK(trials > 20);
    CHECK(changed > 0);  // some pillows do change the count the local one must follow
  }
}

TEST_CASE("resolve_degeneracies reports its progress when asked, and the same mesh as without") {
  const Quad_surface s = read_corpus("good/l_bracket.off");
  Weave_result w = weave(s, Default_weaving_policy());
  REQUIRE(w.report.complete);
  Hex_mesh a = w.mesh, b = w.mesh;
  std::vector<std::string> lines;
  Resolve_options o;
  o.surface_node_map = &w.surface_node_map;
  o.progress = [&](const std::string& l) { lines.push_back(l); };
  o.progress_interval_seconds = 0;  // a line after every pillow
  auto ra = resolve_degeneracies(a, s, o);
  Resolve_options quiet;
  quiet.surface_node_map = &w.surface_node_map;
  auto rb = resolve_degeneracies(b, s, quiet);
  REQUIRE(ra.ok());
  REQUIRE(rb.ok());
  REQUIRE(!lines.empty());
  // a line per meet tried and per accepted pillow batch: the count never
  // goes down, and ends with no meet left
  std::size_t last = 0, rises = 0;
  for (const auto& l : lines) {
    std::size_t pillows = 0, meets = 0, repeated = 0;
    REQUIRE(std::sscanf(l.c_str(), "  resolving: %zu pillows, %zu non-simplicial meets and %zu hexes", &pillows,
                        &meets, &repeated) == 3);
    CHECK(pillows >= last);
    if (pillows > last) ++rises;
    last = pillows;
  }
  CHECK(rises >= 2);
  CHECK(lines.back().find(" 0 non-simplicial meets and 0 hexes with repeated nodes left") != std::string::npos);
  CHECK(last + ra.value().boundary_layers == ra.value().pillows);
  CHECK(a.hexes == b.hexes);
  CHECK(a.points == b.points);
}

// ====================================================================== detectors

TEST_CASE("detectors find nothing on structured blocks") {
  Hex_mesh m = make_block(3, 2, 2);
  const Quad_surface s = block_surface(m);
  CHECK(find_non_simplicial_meets(m).empty());
  CHECK(find_non_distinct_sup_cells(m).empty());
  CHECK(find_boundary_dihedral(m).empty());
  CHECK(find_through_cells(m, s).empty());
  auto map = surface_node_map(m, s);
  REQUIRE(map.ok());
  for (std::size_t i = 0; i < map.value().size(); ++i) CHECK(map.value()[i] == int(i));
  auto r = resolve_degeneracies(m, s);
  REQUIRE(r.ok());
  CHECK(r.value().pillows == 0);
  CHECK(r.value().hexes_after == 12);
  CHECK(r.value().valid);
}

TEST_CASE("non-simplicial meet detector: two hexes sharing 3 nodes") {
  Hex_mesh m = two_hexes_sharing_three_nodes();
  const auto d = find_non_simplicial_meets(m);
  REQUIRE(d.size() == 1);
  CHECK(d[0].kind == Degeneracy_kind::non_simplicial_meet);
  CHECK(d[0].hexes == std::vector<int>{0, 1});
  CHECK(d[0].nodes == std::vector<int>{1, 2, 5});
  CHECK(find_non_distinct_sup_cells(m).empty());
  // the same two hexes sharing their whole face are fine
  m.hexes[1][7] = 6;
  CHECK(find_non_simplicial_meets(m).empty());
  // nor are two hexes sharing 3 nodes scattered over a face and an edge
  m.hexes[1] = {{1, 8, 9, 10, 11, 12, 6, 7}};
  const auto e = find_non_simplicial_meets(m);
  REQUIRE(e.size() == 1);
  CHECK(e[0].nodes == std::vector<int>{1, 6, 7});
}

TEST_CASE("non-simplicial meet detector: two faces of one hex glued to the other, a face in 3 hexes") {
  Hex_mesh m = make_block(2, 1, 1);
  m.hexes.push_back(m.hexes[0]);  // a duplicate of hex 0: shares 8 nodes
  const auto d = find_non_simplicial_meets(m);
  bool found = false;
  for (const auto& x : d)
    if (x.hexes == std::vector<int>{0, 2}) found = true;
  CHECK(found);
  CHECK(d.size() >= 1);
}

TEST_CASE("non-distinct sup-cell detector: a hex with a repeated node") {
  Hex_mesh m = make_block(1, 1, 1);
  m.hexes[0][6] = m.hexes[0][5];
  const auto d = find_non_distinct_sup_cells(m);
  REQUIRE(d.size() == 1);
  CHECK(d[0].kind == Degeneracy_kind::non_distinct_sup_cell);
  CHECK(d[0].hexes == std::vector<int>{0});
  CHECK(d[0].nodes == std::vector<int>{m.hexes[0][5]});
  CHECK(find_non_distinct_sup_cells(make_block(2, 2, 1)).empty());
}

TEST_CASE("boundary dihedral detector: a hex with two nearly coplanar boundary faces") {
  // corner 2 near the segment 1-3: faces x1 (1,2,6,5) and y1 (3,7,6,2) almost coplanar
  Hex_mesh m = unit_hex({{{{0, 0, 0}}, {{1, 0, 0}}, {{0.55, 0.55, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 0, 1}},
                          {{0.55, 0.55, 1}}, {{0, 1, 1}}}});
  const auto d = find_boundary_dihedral(m);
  REQUIRE(d.size() == 1);
  CHECK(d[0].kind == Degeneracy_kind::boundary_dihedral);
  CHECK(d[0].hexes == std::vector<int>{0});
  CHECK(d[0].quads == std::vector<int>{3, 5});
  CHECK(d[0].angle > 165.0);
  CHECK(find_boundary_dihedral(m, 179.0).empty());
  // a unit cube has right angles only
  CHECK(find_boundary_dihedral(make_block(1, 1, 1)).empty());
  // the boundary layer removes it
  const Quad_surface s = block_surface(m);
  auto r = resolve_degeneracies(m, s);
  REQUIRE(r.ok());
  CHECK(r.value().found.boundary_dihedral == 1);
  CHECK(r.value().remaining.boundary_dihedral == 0);
  CHECK(r.value().boundary_layers == 1);
  CHECK(r.value().hexes_after == 7);
  CHECK(r.value().valid);
}

TEST_CASE("through-cell detector: surface nodes identified in the mesh") {
  // a 2x1x1 block whose surface keeps the middle nodes apart while the mesh
  // identifies surface node 1 with surface node 2 (both ends of an edge)
  Hex_mesh block = make_block(2, 1, 1);
  const Quad_surface s = block_surface(block);
  Hex_mesh m = block;
  const int a = ww_test::block_node(2, 1, 1, 0, 0), b = ww_test::block_node(2, 1, 2, 0, 0);
  for (auto& h : m.hexes)
    for (int& v : h)
      if (v == b) v = a;
  std::vector<int> map(s.points.size());
  for (std::size_t i = 0; i < map.size(); ++i) map[i] = int(i);
  map[b] = a;
  const auto d = find_through_cells(m, s, &map);
  REQUIRE(d.size() == 1);
  CHECK(d[0].kind == Degeneracy_kind::through_cell);
  CHECK(d[0].nodes == std::vector<int>{a});
  CHECK(d[0].surface_nodes == std::vector<int>{a, b});
  CHECK(d[0].weight == 1);
  CHECK(!d[0].quads.empty());  // quads with edge a-b have a repeated node in the mesh
  // the reconstruction of the map finds the identification
  auto rec = surface_node_map(m, s);
  REQUIRE(rec.ok());
  CHECK(rec.value()[b] == a);
  CHECK(count(find_through_cells(m, s)) == 1);
  // the surface boundary layer separates them again
  Hex_mesh fixed = m;
  REQUIRE(boundary_layer(fixed, s, map).ok());
  CHECK(find_through_cells(fixed, s).empty());
  CHECK(fixed.hexes.size() == m.hexes.size() + s.quads.size());
}

TEST_CASE("through-cells of a weave: the detector agrees with the weave's count") {
  const Quad_surface s = read_corpus("small/geode_template.off");
  Weave_result w = weave(s, Default_weaving_policy());
  REQUIRE(w.report.complete);
  auto map = surface_node_map(w.mesh, s, &w.neighbours);
  REQUIRE(map.ok());
  CHECK(count(find_through_cells(w.mesh, s, &map.value())) == w.degeneracies.through_cells);
  CHECK(count(find_through_cells(w.mesh, s)) == w.degeneracies.through_cells);
}

// ====================================================================== end to end

TEST_CASE("weave + resolve_degeneracies: eppstein") { end_to_end("small/eppstein.off"); }
TEST_CASE("weave + resolve_degeneracies: schneiders_pyramid") { end_to_end("small/schneiders_pyramid.off"); }
TEST_CASE("weave + resolve_degeneracies: fig10") { end_to_end("small/fig10.off"); }
TEST_CASE("weave + resolve_degeneracies: octagonal_spindle") { end_to_end("small/octagonal_spindle.off"); }
TEST_CASE("weave + resolve_degeneracies: geode_template") { end_to_end("small/geode_template.off"); }
TEST_CASE("weave + resolve_degeneracies: bent_pipe") { end_to_end("good/bent_pipe.off"); }
TEST_CASE("weave + resolve_degeneracies: cylinder") { end_to_end("good/cylinder.off"); }
TEST_CASE("weave + resolve_degeneracies: box_holes") { end_to_end("good/box_holes.off"); }
TEST_CASE("weave + resolve_degeneracies: l_bracket") { end_to_end("good/l_bracket.off"); }

namespace {
// Seeds whose weave glues two pairs of faces that node identifications later
// make the same quad (a face of 4 hexes): step 5 of resolve_degeneracies()
// (un-identification of the face's nodes) separates them.
const std::vector<std::uint32_t> shared_face_seeds = {103, 194, 261, 262};

bool weave_and_resolve(std::uint32_t seed, std::string& why, std::size_t& degeneracies,
                       std::size_t* separated_faces = nullptr) {
  const Quad_surface s = make_random_simple_surface(seed);
  Weave_result w = weave(s, Default_weaving_policy());
  if (!w.report.complete) { why = "incomplete"; return false; }
  degeneracies = w.degeneracies.total();
  Resolve_options ro;
  ro.surface_node_map = &w.surface_node_map;
  auto r = resolve_degeneracies(w.mesh, s, ro);
  if (!r.ok()) { why = r.error().message; return false; }
  if (separated_faces) *separated_faces = r.value().separated_faces;
  const Validity_report v = check_hex_mesh(w.mesh, &s, true);
  why = v.problems.empty() ? std::string() : v.problems.front();
  return v.valid && v.euler_characteristic == 1;
}
}  // namespace

TEST_CASE("weave + resolve_degeneracies: 300 random pillowed surfaces become valid hex meshes", "[random]") {
  std::size_t with_degeneracies = 0;
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    INFO("seed " << seed);
    std::string why;
    std::size_t deg = 0;
    bool ok = weave_and_resolve(seed, why, deg);
    INFO(why);
    REQUIRE(ok);
    if (deg > 0) ++with_degeneracies;
  }
  // the generator's pillows do produce degenerate complexes to resolve
  REQUIRE(with_degeneracies > 100);
}

TEST_CASE("weave + resolve_degeneracies: faces shared by four hexes are separated by un-identification",
          "[random]") {
  for (std::uint32_t seed : shared_face_seeds) {
    INFO("seed " << seed);
    std::string why;
    std::size_t deg = 0, separated = 0;
    bool ok = weave_and_resolve(seed, why, deg, &separated);
    CHECK(deg > 0);
    INFO(why);
    CHECK(ok);
    CHECK(separated > 0);  // pillows alone left the face of 4 hexes
  }
}

TEST_CASE("the face tables and the kernel list each face's hexes once and count every occurrence") {
  // a 2x1x1 block (two hexes sharing one face) and a third hex that has one
  // face twice: nodes 0..3 as its bottom and, reversed, its top
  Hex_mesh m = make_block_mesh(2, 1, 1, [](double u, double v, double w) { return Point_3d{{2 * u, v, w}}; });
  REQUIRE(m.hexes.size() == 2);
  const auto shared = internal::sorted_quad(internal::hex_face_nodes(m.hexes[0], 5));  // its face x1, at x = 1
  const auto bottom = internal::sorted_quad(internal::hex_face_nodes(m.hexes[1], 0));
  {
    const internal::Hex_complex cx(m);
    const internal::Face_counts fc(m);
    CHECK(cx.hexes_of_face(shared) == std::vector<int>{0, 1});
    CHECK(fc.count(shared) == 2);
    CHECK(cx.face_size(shared) == 2);
    CHECK(cx.hexes_of_face(bottom).size() == 1);
    CHECK(fc.count(bottom) == 1);
    CHECK(cx.hexes_of_face({{-3, -2, -1, 0}}).empty());  // no such face
    CHECK(fc.count({{-3, -2, -1, 0}}) == 0);
    CHECK(cx.face_size({{-3, -2, -1, 0}}) == 0);
  }
  const auto q = internal::hex_face_nodes(m.hexes[1], 0);
  m.hexes.push_back({{q[0], q[1], q[2], q[3], q[0], q[3], q[2], q[1]}});
  const auto twice = internal::sorted_quad(q);
  const internal::Hex_complex cx(m);
  const internal::Face_counts fc(m);
  CHECK(cx.hexes_of_face(twice) == std::vector<int>{1, 2});  // hex 2 once, though it has the face twice
  CHECK(fc.count(twice) == 3);                               // every occurrence counted
  CHECK(cx.face_size(twice) == 3);
  CHECK(cx.overfull_faces() == std::vector<std::array<int, 4>>{twice});
}

TEST_CASE("the detectors through the kernel find what those with tables built for the call find") {
  std::size_t found = 0;
  for (std::uint32_t seed : {3u, 17u, 103u, 194u}) {
    INFO("seed " << seed);
    const Quad_surface s = make_random_simple_surface(seed);
    Weave_result w = weave(s, Default_weaving_policy());
    REQUIRE(w.report.complete);
    const Hex_mesh copy = w.mesh;
    internal::Hex_complex cx(w.mesh);
    auto same = [](const std::vector<Degeneracy_detail>& a, const std::vector<Degeneracy_detail>& b) {
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].hexes != b[i].hexes || a[i].nodes != b[i].nodes || a[i].quads != b[i].quads ||
            a[i].surface_nodes != b[i].surface_nodes || a[i].weight != b[i].weight || a[i].message != b[i].message)
          return false;
      return true;
    };
    const auto meets = find_non_simplicial_meets(copy);
    CHECK(same(find_non_simplicial_meets(cx), meets));
    const auto cells = find_through_cells(copy, s, &w.surface_node_map);
    CHECK(same(find_through_cells(cx, s, &w.surface_node_map), cells));
    CHECK(same(find_through_cells(cx, s), find_through_cells(copy, s)));
    const auto dihedral = find_boundary_dihedral(copy, 120.0);
    CHECK(same(find_boundary_dihedral(cx, 120.0), dihedral));
    found += meets.size() + cells.size() + dihedral.size();
    // and after pillows through the kernel (its incidences kept current)
    for (const auto& d : meets) {
      REQUIRE(pillow_hexes(cx, {d.hexes[0]}).ok());
      break;
    }
    const Hex_mesh now = w.mesh;
    CHECK(same(find_non_simplicial_meets(cx), find_non_simplicial_meets(now)));
    CHECK(same(find_boundary_dihedral(cx, 120.0), find_boundary_dihedral(now, 120.0)));
  }
  CHECK(found > 0);  // the woven complexes have degeneracies to find
}
