// Splitting interior edges of high valence (split_high_valence_edges.h): the
// connectivity fix for hexes that untangling cannot open (issue: node
// placement, smoothing and untangling).
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/weave.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/untangle.h>

#include "test_util_blocks.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {

// A "pie": k wedge hexes around a vertical axis, `layers` layers high. Per
// level: the axis node, k ring nodes at radius 1, k outer nodes at radius 1.3
// between them. The axis edges between two levels have valence k and are
// interior edges (no boundary face has them); with layers >= 2 the inner axis
// nodes are interior nodes.
Hex_mesh pie(int k, int layers) {
  Hex_mesh m;
  const double pi = std::acos(-1.0);
  const int per_level = 1 + 2 * k;
  for (int z = 0; z <= layers; ++z) {
    m.points.push_back({{0, 0, double(z)}});
    for (int i = 0; i < k; ++i) m.points.push_back({{std::cos(2 * pi * i / k), std::sin(2 * pi * i / k), double(z)}});
    for (int i = 0; i < k; ++i)
      m.points.push_back({{1.3 * std::cos(2 * pi * (i + 0.5) / k), 1.3 * std::sin(2 * pi * (i + 0.5) / k), double(z)}});
  }
  auto c = [&](int z) { return z * per_level; };
  auto p = [&](int z, int i) { return z * per_level + 1 + (i % k); };
  auto q = [&](int z, int i) { return z * per_level + 1 + k + (i % k); };
  for (int z = 0; z < layers; ++z)
    for (int i = 0; i < k; ++i)
      m.hexes.push_back({{c(z), p(z, i), q(z, i), p(z, i + 1), c(z + 1), p(z + 1, i), q(z + 1, i), p(z + 1, i + 1)}});
  const Quad_surface s = ww_test::block_surface(m);
  m.on_surface.assign(m.points.size(), 0);
  for (const auto& f : s.quads)
    for (int v : f) m.on_surface[std::size_t(v)] = 1;
  return m;
}

std::size_t ring_size(const Hex_mesh& m, int a, int b) {
  Result<std::vector<int>> r = edge_ring(m, a, b);
  return r ? r.value().size() : 0;
}

// the sorted node sets of the boundary faces
std::multiset<std::array<int, 4>> boundary(const Hex_mesh& m) {
  std::map<std::array<int, 4>, int> count;
  for (const auto& h : m.hexes)
    for (const auto& f : hex_faces()) {
      std::array<int, 4> k{{h[f[0]], h[f[1]], h[f[2]], h[f[3]]}};
      std::sort(k.begin(), k.end());
      count[k]++;
    }
  std::multiset<std::array<int, 4>> b;
  for (const auto& kv : count)
    if (kv.second == 1) b.insert(kv.first);
  return b;
}

// The woven and §5-resolved mesh of make_random_simple_surface(seed) in
// `m` (its surface in `s`); false when the resolution fails
bool resolved_random_weave(std::uint32_t seed, Quad_surface& s, Hex_mesh& m) {
  s = make_random_simple_surface(seed);
  Weave_result w = weave(s, Default_weaving_policy());
  REQUIRE(w.report.complete);
  Resolve_options ro;
  ro.surface_node_map = &w.surface_node_map;
  if (!resolve_degeneracies(w.mesh, s, ro).ok()) return false;
  m = std::move(w.mesh);
  return true;
}

}  // namespace

TEST_CASE("edge_ring orders the hexes around an interior edge") {
  const Hex_mesh m = pie(12, 2);
  const int per_level = 25;
  Result<std::vector<int>> r = edge_ring(m, 0, per_level);  // axis edge of layer 0
  REQUIRE(r.ok());
  REQUIRE(r.value().size() == 12);
  // consecutive hexes of the ring are neighbours around the axis (pie order)
  for (std::size_t i = 0; i < 12; ++i) {
    const int d = (r.value()[(i + 1) % 12] - r.value()[i] + 12) % 12;
    CHECK((d == 1 || d == 11));
  }
  // a boundary edge (ring node to outer node, on the bottom face) has no ring
  CHECK_FALSE(edge_ring(m, 1, 13).ok());
  // not an edge at all
  CHECK(edge_ring(m, 0, 13).error().kind == Error_kind::index_out_of_range);
}

TEST_CASE("split_edge halves the valence of an interior edge and keeps a valid mesh") {
  for (int k : {8, 12, 16}) {
    INFO("k = " << k);
    Hex_mesh m = pie(k, 2);
    const int per_level = 1 + 2 * k;
    const int a = 0, b = per_level;  // layer 0 axis edge; b is an interior node
    REQUIRE(!m.on_surface[std::size_t(b)]);
    const Hex_mesh original = m;
    const Quad_surface s = ww_test::block_surface(original);
    REQUIRE(ring_size(m, a, b) == std::size_t(k));
    REQUIRE(split_edge(m, a, b).ok());
    CHECK(m.hexes.size() > original.hexes.size());
    // the boundary is the same set of quads on the same (unmoved) nodes
    CHECK(boundary(m) == boundary(original));
    for (std::size_t v = 0; v < original.points.size(); ++v)
      if (original.on_surface[v]) CHECK(m.points[v] == original.points[v]);
    const Validity_report topo = check_hex_mesh(m, &s, true);
    for (const auto& p : topo.problems) UNSCOPED_INFO(p);
    CHECK(topo.valid);
    // the edge a-b now has about k/2 + 2 hexes, and so has its copy a'-b'
    // (or a-b' when a, a node of the boundary, was not copied)
    CHECK(ring_size(m, a, b) == std::size_t(k / 2 + 2));
    std::size_t max_axis = 0;
    for (std::size_t v = original.points.size(); v < m.points.size(); ++v)
      for (int u : {a, b})
        max_axis = std::max(max_axis, ring_size(m, u, int(v)));
    for (std::size_t v = original.points.size(); v < m.points.size(); ++v)
      for (std::size_t w = v + 1; w < m.points.size(); ++w) {
        const std::size_t n = ring_size(m, int(v), int(w));
        if (n > max_axis) max_axis = n;
      }
    CHECK(max_axis <= std::size_t(k - k / 2 + 2));
    // and the result can be untangled: no inverted hex after smoothing + untangling
    smooth(m);
    untangle(m);
    const Validity_report full = check_hex_mesh(m, &s, false);
    for (const auto& p : full.problems) UNSCOPED_INFO(p);
    CHECK(full.valid);
  }
}

TEST_CASE("split_high_valence_edges splits what is above the bar, near the given hexes only") {
  Hex_mesh m = pie(14, 3);
  Edge_split_options o;
  o.max_valence = 10;
  SECTION("everywhere") {
    const Edge_split_report r = split_high_valence_edges(m, o);
    CHECK(r.max_valence_before == 14);
    CHECK(r.splits >= 1);  // one sheet may split several axis edges
    CHECK(r.max_valence_after <= 10);
    CHECK(r.hexes_after == m.hexes.size());
    CHECK(check_hex_mesh(m, nullptr, true).valid);
  }
  SECTION("near hexes of layer 2 only: the axis edges of layers 0 and 1 stay") {
    for (int i = 0; i < 14; ++i) o.near_hexes.push_back(2 * 14 + i);
    const Edge_split_report r = split_high_valence_edges(m, o);
    CHECK(r.splits >= 1);
    CHECK(ring_size(m, 0, 29) == 14);  // layer 0 axis edge untouched
    CHECK(check_hex_mesh(m, nullptr, true).valid);
  }
  SECTION("with progress lines: one per split, the same mesh") {
    Hex_mesh quiet = m;
    std::vector<std::string> lines;
    o.progress = [&](const std::string& l) { lines.push_back(l); };
    o.progress_interval_seconds = 0;
    const Edge_split_report r = split_high_valence_edges(m, o);
    split_high_valence_edges(quiet, Edge_split_options{10});
    CHECK(lines.size() == r.splits + r.refused);
    REQUIRE(!lines.empty());
    CHECK(lines.front().find("  splitting edges: 1 split, 0 refused, the last split (valence 14)") == 0);
    CHECK(m.hexes == quiet.hexes);
    CHECK(m.points == quiet.points);
  }
  SECTION("nothing above the bar: nothing changes") {
    o.max_valence = 14;
    const std::size_t h = m.hexes.size();
    const Edge_split_report r = split_high_valence_edges(m, o);
    CHECK(r.splits == 0);
    CHECK(m.hexes.size() == h);
  }
}

TEST_CASE("split_high_valence_edges never makes a valid mesh invalid (woven random surfaces)", "[random]") {
  // meshes from the whole pipeline's topology stages, with a bar so low that
  // even regular edges (valence 4 and up) are split, many times over, so some
  // cuts are not clean discs: those splits must be undone
  std::size_t splits = 0, refused = 0, meshes = 0;
  for (std::uint32_t seed = 0; seed < 40; ++seed) {
    Quad_surface s;
    Hex_mesh m;
    if (!resolved_random_weave(seed, s, m)) continue;
    if (!check_hex_mesh(m, &s, true).valid) continue;
    ++meshes;
    Edge_split_options o;
    o.max_valence = 4;
    o.max_splits = 30;
    const Edge_split_report r = split_high_valence_edges(m, o);
    splits += r.splits;
    refused += r.refused;
    INFO("seed " << seed);
    const Validity_report v = check_hex_mesh(m, &s, true);
    for (const auto& p : v.problems) UNSCOPED_INFO(p);
    REQUIRE(v.valid);
  }
  CHECK(meshes >= 30);
  CHECK(splits > 100);  // the test exercises splitting...
  CHECK(refused > 0);   // ...and the undoing of splits that would break the mesh
  WARN("splits " << splits << ", refused " << refused << " over " << meshes << " meshes");
}

TEST_CASE("split_high_valence_edges' local bookkeeping matches whole-mesh recounts (woven random surfaces)",
          "[random]") {
  // split_high_valence_edges() checks each split by counting the defects of
  // check_hex_mesh() around it (internal/topology_defects.h) and keeps the
  // edges above the bar up to date from the changed hexes only. Both are
  // compared here with the whole-mesh computations on every split tried,
  // including splits that break the mesh (the bar is low enough for cuts
  // that are not clean discs).
  std::size_t tried = 0, valid_after = 0, invalid_after = 0;
  for (std::uint32_t seed = 0; seed < 24; ++seed) {
    Quad_surface s;
    Hex_mesh m;
    if (!resolved_random_weave(seed, s, m)) continue;
    if (!check_hex_mesh(m, nullptr, true).valid) continue;
    INFO("seed " << seed);
    const std::size_t bar = 4;
    internal::High_valence_edges tracked(m, bar);
    for (int step = 0; step < 12 && !tracked.edges().empty(); ++step) {
      // the edges the tracker gives are those of a recount
      REQUIRE(tracked.edges() == internal::High_valence_edges(m, bar).edges());
      const std::uint64_t e = std::next(tracked.edges().begin(), step % tracked.edges().size())->first;
      Hex_mesh t = m;
      if (!split_edge(t, int(e >> 32), int(e & 0xffffffffu)).ok()) continue;
      ++tried;
      const bool local = internal::no_defects(
          internal::topology_defects_after(m, internal::Topology_defects{}, internal::rd_node_hexes(m), t));
      const bool whole = check_hex_mesh(t, nullptr, true).valid;
      CHECK(local == whole);
      if (!whole) {
        ++invalid_after;
        continue;
      }
      ++valid_after;
      tracked.update(m.hexes, t);
      m = std::move(t);
    }
  }
  CHECK(valid_after > 50);
  CHECK(invalid_after > 0);  // the broken splits are seen as broken
  WARN("splits tried " << tried << ": " << valid_after << " valid, " << invalid_after << " invalid");
}
