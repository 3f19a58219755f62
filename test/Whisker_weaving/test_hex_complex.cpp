// The hex-complex kernel (internal/hex_complex.h, issue 19): incidences kept
// current under change, the journal's rollback, the defect counts kept
// current, and the operations moved onto it (pillows, edge splits).
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/hex_complex.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/pillow.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/weave.h>

#include "test_util_blocks.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;
using internal::Hex_complex;

namespace {

using Key = std::array<int, 4>;

Key face_of(const std::array<int, 8>& c, int lf) {
  Key k;
  for (int i = 0; i < 4; ++i) k[std::size_t(i)] = c[std::size_t(hex_faces()[std::size_t(lf)][std::size_t(i)])];
  std::sort(k.begin(), k.end());
  return k;
}

// The incidences and defect counts of a mesh, computed here from scratch in
// the plainest way (ordered maps), independently of the kernel.
struct Scratch {
  std::vector<std::vector<int>> node_hexes;
  std::map<Key, std::vector<int>> faces;  // key -> 6 * hex + local face, increasing
  Defect_counts counts;

  Scratch(const Hex_mesh& m, const std::vector<std::array<int, 4>>& surface) {
    node_hexes.resize(m.points.size());
    std::map<std::array<int, 8>, int> multisets;
    for (std::size_t h = 0; h < m.hexes.size(); ++h) {
      std::array<int, 8> s = m.hexes[h];
      std::sort(s.begin(), s.end());
      for (int i = 0; i < 8; ++i)
        if (i == 0 || s[std::size_t(i)] != s[std::size_t(i - 1)])
          node_hexes[std::size_t(s[std::size_t(i)])].push_back(int(h));
      if (std::adjacent_find(s.begin(), s.end()) != s.end()) ++counts.non_distinct_sup_cells;
      if (multisets[s]++ > 0) ++counts.duplicate_hexes;
      for (int lf = 0; lf < 6; ++lf) faces[face_of(m.hexes[h], lf)].push_back(int(6 * h) + lf);
    }
    std::map<Key, long> balance;  // surface quads - boundary faces, per key
    for (const auto& q : surface) {
      Key k = q;
      std::sort(k.begin(), k.end());
      ++balance[k];
    }
    for (const auto& kv : faces) {
      if (kv.second.size() > 2) ++counts.faces_in_more_than_two_hexes;
      if (kv.second.size() == 1) --balance[kv.first];
    }
    for (const auto& kb : balance) {
      if (kb.second > 0) counts.surface_quads_missing_from_boundary += std::size_t(kb.second);
      if (kb.second < 0) counts.boundary_quads_not_in_surface += std::size_t(-kb.second);
    }
  }
};

void require_current(const Hex_complex& cx, const std::vector<std::array<int, 4>>& surface) {
  const Hex_mesh& m = cx.mesh();
  const Scratch s(m, surface);
  for (std::size_t v = 0; v < m.points.size(); ++v) {
    INFO("node " << v);
    REQUIRE(cx.hexes_of_node(int(v)) == s.node_hexes[v]);
  }
  REQUIRE(cx.number_of_faces() == s.faces.size());
  for (const auto& kv : s.faces) {
    std::vector<int> got;
    cx.for_each_face_incidence(kv.first, [&](int h, int lf) { got.push_back(6 * h + lf); });
    REQUIRE(got == kv.second);
    REQUIRE(cx.face_size(kv.first) == kv.second.size());
  }
  // the edges of every 7th hex, against a scan of all hexes
  for (std::size_t h = 0; h < m.hexes.size(); h += 7)
    for (const auto& e : hex_edges()) {
      const int a = m.hexes[h][std::size_t(e[0])], b = m.hexes[h][std::size_t(e[1])];
      std::vector<int> scan;
      for (std::size_t g = 0; g < m.hexes.size(); ++g)
        for (const auto& f : hex_edges())
          if (internal::edge_key(m.hexes[g][std::size_t(f[0])], m.hexes[g][std::size_t(f[1])]) == internal::edge_key(a, b)) {
            scan.push_back(int(g));
            break;
          }
      REQUIRE(cx.hexes_of_edge(a, b) == scan);
    }
  const Defect_counts d = cx.defect_counts();
  CHECK(d.non_distinct_sup_cells == s.counts.non_distinct_sup_cells);
  CHECK(d.duplicate_hexes == s.counts.duplicate_hexes);
  CHECK(d.faces_in_more_than_two_hexes == s.counts.faces_in_more_than_two_hexes);
  CHECK(d.boundary_quads_not_in_surface == s.counts.boundary_quads_not_in_surface);
  CHECK(d.surface_quads_missing_from_boundary == s.counts.surface_quads_missing_from_boundary);
}

// byte for byte: the same sizes and the same bytes in every array
void require_same_bytes(const Hex_mesh& a, const Hex_mesh& b) {
  REQUIRE(a.points.size() == b.points.size());
  REQUIRE(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Point_3d)) == 0);
  REQUIRE(a.hexes == b.hexes);
  REQUIRE(a.on_surface == b.on_surface);
  REQUIRE(a.block == b.block);
  REQUIRE(a.origin == b.origin);
}

// One random change through the kernel: nodes added and moved, flags set,
// hexes changed (a node replaced, repeated, corners swapped), appended
// (copies of others too) and removed; now and then the incidences dropped.
void random_change(Hex_complex& cx, std::mt19937& rng) {
  auto uni = [&](std::size_t n) { return std::size_t(std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)); };
  const Hex_mesh& m = cx.mesh();
  const int N = int(m.points.size());
  auto any_node = [&] { return int(uni(std::size_t(N))); };
  const Point_3d p{{double(uni(100)) / 10, double(uni(100)) / 10, double(uni(100)) / 10}};
  switch (uni(20)) {
    case 0:
      cx.add_node(p, uni(2) == 0);
      break;
    case 1:
      cx.set_point(any_node(), p);
      break;
    case 2:
      cx.set_surface_flag(any_node(), uni(2) == 0);
      break;
    case 3:
    case 4:
    case 5: {
      const int h = int(uni(m.hexes.size()));
      std::array<int, 8> c = m.hexes[std::size_t(h)];
      c[uni(8)] = c[uni(8)];  // maybe a repeated node
      cx.set_hex(h, c);
      break;
    }
    case 6:
    case 7:
    case 8: {
      // a node of a neighbouring hex: faces shared, split, overfull
      const int h = int(uni(m.hexes.size()));
      std::array<int, 8> c = m.hexes[std::size_t(h)];
      const auto& g = m.hexes[uni(m.hexes.size())];
      c[uni(8)] = g[uni(8)];
      cx.set_hex(h, c);
      break;
    }
    case 9: {
      const int h = int(uni(m.hexes.size()));
      std::array<int, 8> c = m.hexes[std::size_t(h)];
      std::swap(c[uni(8)], c[uni(8)]);
      cx.set_hex(h, c);
      break;
    }
    case 10:
    case 11: {
      // a copy of a hex (a duplicate, its faces overfull), or one with a new node
      std::array<int, 8> c = m.hexes[uni(m.hexes.size())];
      if (uni(2)) c[uni(8)] = any_node();
      const bool with_origin = m.origin.size() == m.hexes.size();
      const bool with_block = m.block.size() == m.hexes.size();
      cx.add_hex(c, with_origin ? std::optional<std::uint8_t>(std::uint8_t(1 + uni(5))) : std::nullopt,
                 with_block ? std::optional<int>(int(1 + uni(3))) : std::nullopt);
      break;
    }
    case 12:
    case 13:
      if (m.hexes.size() > 2) {
        // removes a random hex: the last one moves into its place
        const int h = int(uni(m.hexes.size()));
        cx.set_hex(h, m.hexes.back());
        cx.remove_last_hex();
      }
      break;
    case 14:
      if (uni(4) == 0) cx.defer_incidences();
      break;
    default: {
      const int h = int(uni(m.hexes.size()));
      std::array<int, 8> c = m.hexes[std::size_t(h)];
      for (int& v : c)
        if (uni(3) == 0) v = any_node();
      cx.set_hex(h, c);
    }
  }
}

// a 3x3x2 block with origin and block arrays (so that they are journalled too)
Hex_mesh test_block() {
  Hex_mesh m = ww_test::make_block(3, 3, 2);
  m.origin.assign(m.hexes.size(), std::uint8_t(Hex_origin::weave));
  m.block.assign(m.hexes.size(), 1);
  return m;
}

bool no_topology_defects(const internal::Topology_defects& d) { return internal::no_defects(d); }

// weave + resolution of a random simple surface; `quads`: the surface's
// quads with mesh node indices
bool woven(std::uint32_t seed, Quad_surface& s, Hex_mesh& m, std::vector<std::array<int, 4>>& quads) {
  s = make_random_simple_surface(seed);
  Weave_result w = weave(s, Default_weaving_policy());
  if (!w.report.complete) return false;
  Resolve_options ro;
  ro.surface_node_map = &w.surface_node_map;
  Result<Resolve_report> r = resolve_degeneracies(w.mesh, s, ro);
  if (!r.ok() || !r.value().valid) return false;
  const std::vector<int>& map = r.value().surface_node_map;
  quads = s.quads;
  for (auto& q : quads)
    for (int& v : q) v = map[std::size_t(v)];
  m = std::move(w.mesh);
  return true;
}

}  // namespace

TEST_CASE("Hex_complex: the incidences equal ones rebuilt from scratch after random changes", "[hex_complex]") {
  for (std::uint32_t seed = 0; seed < 6; ++seed) {
    INFO("seed " << seed);
    Hex_mesh m = test_block();
    const std::vector<std::array<int, 4>> surface = ww_test::block_surface(m).quads;
    Hex_complex cx(m, surface);
    CHECK(cx.defects() == 0);  // the block is valid
    require_current(cx, surface);
    std::mt19937 rng(seed);
    for (int step = 0; step < 300; ++step) {
      random_change(cx, rng);
      if (step % 25 == 24) require_current(cx, surface);
    }
    require_current(cx, surface);
    CHECK(cx.defects() > 0);  // 300 random changes break it
  }
}

TEST_CASE("Hex_complex: the overfull faces and the non-simplicial meets from the incidences after random changes",
          "[hex_complex]") {
  // a column of 6 hexes with the nodes of z = 4 identified with those of z =
  // 1: the face at z = 1 is had by four hexes
  {
    Hex_mesh m = ww_test::make_block(1, 1, 6);
    for (auto& h : m.hexes)
      for (int& v : h)
        if (v >= 4 * 4 && v < 5 * 4) v -= 3 * 4;
    Hex_complex cx(m);
    REQUIRE(cx.overfull_faces() == std::vector<Key>{Key{{4, 5, 6, 7}}});
    CHECK(cx.face_size(Key{{4, 5, 6, 7}}) == 4);
    // a hex moved off the face: onto 8 new nodes of its own
    auto move_off = [&cx](int h) {
      std::array<int, 8> c;
      for (int& v : c) v = cx.add_node(Point_3d{{0, 0, 0}});
      cx.set_hex(h, c);
    };
    const Hex_complex::Mark mark = cx.checkpoint();
    move_off(3);
    CHECK(cx.face_size(Key{{4, 5, 6, 7}}) == 3);
    CHECK(cx.overfull_faces() == std::vector<Key>{Key{{4, 5, 6, 7}}});
    move_off(0);  // two off: two hexes left on the face
    CHECK(cx.face_size(Key{{4, 5, 6, 7}}) == 2);
    CHECK(cx.overfull_faces().empty());
    cx.rollback(mark);
    CHECK(cx.overfull_faces() == std::vector<Key>{Key{{4, 5, 6, 7}}});
  }
  std::size_t overfull_seen = 0, meets_seen = 0;
  for (std::uint32_t seed = 0; seed < 6; ++seed) {
    INFO("seed " << seed);
    Hex_mesh m = test_block();
    Hex_complex cx(m);
    std::mt19937 rng(300 + seed);
    for (int step = 0; step < 200; ++step) {
      random_change(cx, rng);
      if (step % 10 != 9) continue;
      const Scratch sc(m, {});
      std::vector<Key> overfull;  // increasing: the keys of an ordered map
      for (const auto& kv : sc.faces)
        if (kv.second.size() > 2) overfull.push_back(kv.first);
      REQUIRE(cx.overfull_faces() == overfull);
      overfull_seen += overfull.size();
      // the meets through the kernel, against those from tables built for the call
      using Meet = std::pair<std::pair<int, int>, std::vector<int>>;
      std::vector<Meet> from_kernel, from_tables;
      internal::for_each_non_simplicial_meet(
          cx, [&](int h, int g, const std::vector<int>& c) { from_kernel.push_back({{h, g}, c}); });
      internal::for_each_non_simplicial_meet(
          m, [&](int h, int g, const std::vector<int>& c) { from_tables.push_back({{h, g}, c}); });
      REQUIRE(from_kernel == from_tables);
      meets_seen += from_kernel.size();
    }
  }
  CHECK(overfull_seen > 0);  // the random changes do make faces of three hexes and more
  CHECK(meets_seen > 0);
}

TEST_CASE("Hex_complex: rollback restores the mesh byte for byte, and the incidences", "[hex_complex]") {
  for (std::uint32_t seed = 0; seed < 6; ++seed) {
    INFO("seed " << seed);
    Hex_mesh m = test_block();
    const std::vector<std::array<int, 4>> surface = ww_test::block_surface(m).quads;
    const Hex_mesh original = m;
    Hex_complex cx(m, surface);
    cx.track_topology(internal::topology_defects(m));
    std::mt19937 rng(100 + seed);
    for (int step = 0; step < 40; ++step) random_change(cx, rng);  // changes before the mark stay
    const Hex_mesh at_a = m;
    const Defect_counts counts_a = cx.defect_counts();
    const Hex_complex::Mark a = cx.checkpoint();
    for (int step = 0; step < 60; ++step) random_change(cx, rng);
    const Hex_mesh at_b = m;
    const Hex_complex::Mark b = cx.checkpoint();  // nested
    for (int step = 0; step < 60; ++step) random_change(cx, rng);
    REQUIRE(!(m.hexes == at_b.hexes && m.points == at_b.points));  // the changes changed something
    cx.rollback(b);
    require_same_bytes(m, at_b);
    require_current(cx, surface);
    cx.rollback(a);
    require_same_bytes(m, at_a);
    require_current(cx, surface);
    const Defect_counts back = cx.defect_counts();
    CHECK(back.total() == counts_a.total());
    CHECK(back.faces_in_more_than_two_hexes == counts_a.faces_in_more_than_two_hexes);
    // the topology counts too are those of the mesh at the mark
    const internal::Topology_defects t = cx.topology_counts(), full = internal::topology_defects(m);
    CHECK(t.non_simplicial_meets == full.non_simplicial_meets);
    CHECK(t.edge_rings_not_a_cycle_or_path == full.edge_rings_not_a_cycle_or_path);
    CHECK(t.euler_characteristic == full.euler_characteristic);
    // a commit keeps the changes
    const Hex_complex::Mark c = cx.checkpoint();
    for (int step = 0; step < 30; ++step) random_change(cx, rng);
    const Hex_mesh kept = m;
    CHECK(cx.hex_changes_since(c).size() > 0);
    cx.commit();
    require_same_bytes(m, kept);
    require_current(cx, surface);
    (void)original;
  }
}

TEST_CASE("Hex_complex: the topology counts kept current equal a whole-mesh count", "[hex_complex]") {
  for (std::uint32_t seed = 0; seed < 4; ++seed) {
    INFO("seed " << seed);
    Hex_mesh m = test_block();
    Hex_complex cx(m);
    cx.track_topology(internal::topology_defects(m));
    std::mt19937 rng(200 + seed);
    std::size_t broken = 0;
    for (int step = 0; step < 120; ++step) {
      random_change(cx, rng);
      if (step % 10 != 9) continue;
      const internal::Topology_defects t = cx.topology_counts();
      const internal::Topology_defects full = internal::topology_defects(m, t.solid_euler_characteristic);
      REQUIRE(t.non_simplicial_meets == full.non_simplicial_meets);
      REQUIRE(t.non_distinct_sup_cells == full.non_distinct_sup_cells);
      REQUIRE(t.faces_in_more_than_two_hexes == full.faces_in_more_than_two_hexes);
      REQUIRE(t.edge_rings_not_a_cycle_or_path == full.edge_rings_not_a_cycle_or_path);
      REQUIRE(t.boundary_edges_not_in_two_boundary_quads == full.boundary_edges_not_in_two_boundary_quads);
      REQUIRE(t.duplicate_hexes == full.duplicate_hexes);
      REQUIRE(t.euler_characteristic == full.euler_characteristic);
      if (!no_topology_defects(t)) ++broken;
    }
    CHECK(broken > 0);
  }
}

TEST_CASE("Hex_complex: the defect count agrees with check_hex_mesh on woven meshes with defects injected",
          "[hex_complex]") {
  std::size_t meshes = 0;
  auto agree = [](Hex_complex& cx, const Quad_surface& s) {
    const Validity_report v = check_hex_mesh(cx.mesh(), &s, true);
    CHECK((cx.defects() == 0) == v.valid);
    // the kinds both count the same way (one vocabulary: Defect_counts)
    const Defect_counts d = cx.defect_counts();
    CHECK(d.non_distinct_sup_cells == v.non_distinct_sup_cells);
    CHECK(d.duplicate_hexes == v.duplicate_hexes);
    CHECK(d.faces_in_more_than_two_hexes == v.faces_in_more_than_two_hexes);
    return v.valid;
  };
  auto try_mesh = [&](Hex_mesh& m, const Quad_surface& s, const std::vector<std::array<int, 4>>& quads) {
    Hex_complex cx(m, quads);
    REQUIRE(agree(cx, s));
    const Hex_mesh original = m;
    const std::size_t H = m.hexes.size();
    for (std::size_t k : {std::size_t(0), H / 2, H - 1}) {
      INFO("hex " << k);
      {
        // a duplicated hex
        const Hex_complex::Mark mark = cx.checkpoint();
        cx.add_hex(m.hexes[k]);
        CHECK(!agree(cx, s));
        CHECK(cx.defect_counts().duplicate_hexes == 1);
        cx.rollback(mark);
      }
      {
        // a hex with a repeated node
        const Hex_complex::Mark mark = cx.checkpoint();
        std::array<int, 8> c = m.hexes[k];
        c[6] = c[0];
        cx.set_hex(int(k), c);
        CHECK(!agree(cx, s));
        CHECK(cx.defect_counts().non_distinct_sup_cells == 1);
        cx.rollback(mark);
      }
      {
        // a removed hex: its faces become boundary faces that are not surface quads
        const Hex_complex::Mark mark = cx.checkpoint();
        cx.set_hex(int(k), m.hexes.back());
        cx.remove_last_hex();
        CHECK(!agree(cx, s));
        CHECK(cx.defect_counts().boundary_quads_not_in_surface + cx.defect_counts().surface_quads_missing_from_boundary > 0);
        cx.rollback(mark);
      }
      require_same_bytes(m, original);
      CHECK(agree(cx, s));
    }
    ++meshes;
  };
  for (int n : {1, 2, 3}) {
    Quad_surface s = make_box_surface(n, 2, 3);
    Make_hex_mesh_options o;
    o.fixed_surface = true;
    Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
    REQUIRE(r);
    Hex_mesh m = r.value().mesh;
    try_mesh(m, s, s.quads);
  }
  for (std::uint32_t seed = 0; seed < 12; ++seed) {
    INFO("seed " << seed);
    Quad_surface s;
    Hex_mesh m;
    std::vector<std::array<int, 4>> quads;
    if (!woven(seed, s, m, quads)) continue;
    try_mesh(m, s, quads);
  }
  CHECK(meshes >= 10);
}

TEST_CASE("pillows through the kernel: the result of the mesh overload, current incidences, exact rollback",
          "[hex_complex]") {
  std::size_t pillows = 0;
  for (std::uint32_t seed = 0; seed < 8; ++seed) {
    INFO("seed " << seed);
    Quad_surface s;
    Hex_mesh m;
    std::vector<std::array<int, 4>> quads;
    if (!woven(seed, s, m, quads)) continue;
    m.block.assign(m.hexes.size(), 1);
    for (std::size_t h = 0; h < m.hexes.size(); h += 3) m.block[h] = 2;  // blocks to carry over
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 4; ++trial) {
      // a random connected-ish set: a hex and its face neighbours
      const int h0 = int(std::uniform_int_distribution<std::size_t>(0, m.hexes.size() - 1)(rng));
      std::vector<int> set{h0};
      {
        Hex_complex probe(m);
        for (int lf = 0; lf < 6; ++lf)
          for (int g : probe.hexes_of_face(face_of(m.hexes[std::size_t(h0)], lf))) set.push_back(g);
      }
      std::sort(set.begin(), set.end());
      set.erase(std::unique(set.begin(), set.end()), set.end());
      Hex_mesh plain = m;
      REQUIRE(pillow_hexes(plain, set).ok());
      Hex_mesh through = m;
      Hex_complex cx(through, quads);
      cx.hexes_of_node(0);  // incidences built before: they are updated by the pillow
      const Hex_complex::Mark mark = cx.checkpoint();
      REQUIRE(pillow_hexes(cx, set).ok());
      require_same_bytes(through, plain);
      require_current(cx, quads);
      CHECK(cx.defects() == 0);  // a pillow of a valid mesh keeps it valid
      cx.rollback(mark);
      require_same_bytes(through, m);
      require_current(cx, quads);
      ++pillows;
    }
    // the whole mesh (incidences dropped and built again) and the inverted hexes
    {
      Hex_mesh through = m;
      Hex_complex cx(through, quads);
      const Hex_complex::Mark mark = cx.checkpoint();
      REQUIRE(boundary_layer(cx).ok());
      Hex_mesh plain = m;
      std::vector<int> all(m.hexes.size());
      for (std::size_t h = 0; h < all.size(); ++h) all[h] = int(h);
      REQUIRE(pillow_hexes(plain, all).ok());
      require_same_bytes(through, plain);
      require_current(cx, quads);
      cx.rollback(mark);
      require_same_bytes(through, m);
      require_current(cx, quads);
    }
  }
  CHECK(pillows >= 20);
}

TEST_CASE("split_edge through the kernel: the result of the mesh overload, undone exactly", "[hex_complex]") {
  std::size_t splits = 0;
  for (std::uint32_t seed = 0; seed < 8; ++seed) {
    INFO("seed " << seed);
    Quad_surface s;
    Hex_mesh m;
    std::vector<std::array<int, 4>> quads;
    if (!woven(seed, s, m, quads)) continue;
    // interior edges of valence 5 and more
    internal::High_valence_edges high(m, 4);
    int tried = 0;
    for (const auto& kv : high.edges()) {
      if (++tried > 3) break;
      const int a = int(kv.first >> 32), b = int(kv.first & 0xffffffffu);
      Hex_mesh plain = m;
      const bool ok = split_edge(plain, a, b).ok();
      Hex_mesh through = m;
      Hex_complex cx(through, quads);
      cx.track_topology(internal::Topology_defects());
      const Hex_complex::Mark mark = cx.checkpoint();
      REQUIRE(split_edge(cx, a, b).ok() == ok);
      require_same_bytes(through, plain);
      require_current(cx, quads);
      // the kernel's verdict is that of the whole-mesh check
      CHECK((cx.defects() == 0 && no_topology_defects(cx.topology_counts())) ==
            check_hex_mesh(through, &s, true).valid);
      // the edges above the bar, kept up to date from the changes, equal a recount
      internal::High_valence_edges tracked = high;
      tracked.update(cx, cx.hex_changes_since(mark));
      CHECK(tracked.edges() == internal::High_valence_edges(through, 4).edges());
      cx.rollback(mark);
      require_same_bytes(through, m);
      ++splits;
    }
  }
  CHECK(splits >= 10);
}
