// The whole pipeline as library calls (make_hex_mesh.h): what a downstream
// program gets without re-implementing the whisker_weave program.
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {
const std::string data = std::string(WW_TEST_DATA);

Quad_surface load(const std::string& path) {
  Result<Polygon_soup> soup = read_polygon_soup(path);
  REQUIRE(soup);
  Result<Validated_surface> v = validate_surface(soup.value());
  REQUIRE(v);
  return v.value().surface;
}

/// one of `lines` (notes, progress lines) contains `text`
bool says(const std::vector<std::string>& lines, const std::string& text) {
  for (const std::string& l : lines)
    if (l.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("make_hex_mesh on a real part: a valid mesh whose boundary is the modified surface", "[make_hex_mesh]") {
  Quad_surface s = load(data + "/corpus/good/bent_pipe.off");
  const std::size_t quads_in = s.quads.size();
  std::size_t lines = 0;
  Make_hex_mesh_options o;
  o.finish.progress = [&](const std::string&) { ++lines; };
  Weave_visitor_base vis;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, Default_weaving_policy(), o, vis);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  INFO((m.validity.problems.empty() ? std::string() : m.validity.problems.front()));
  CHECK(m.simplify.modified);           // its loops self-intersect: simplified first
  CHECK(s.quads.size() != quads_in);    // ... in place
  CHECK(m.weave.complete);
  CHECK(m.degeneracies.total() > 0);
  CHECK(m.finish.resolved);
  CHECK(m.finish.padding_layers == 2);  // auto: two layers after a degenerate weave
  CHECK(m.validity.valid);
  CHECK(m.quality.inverted == 0);
  CHECK(m.quality.sj_min > 0.1);
  // no collapsed edge: the scaled-Jacobian optimisation alone left hexes of
  // condition number 756 here (an edge 3e-3 of the median), 13 with its condition term
  CHECK(m.quality.condition_max < 50);
  // the library's own check against the surface it returned, once more
  CHECK(check_hex_mesh(m.mesh, &s, false).valid);
  CHECK(lines > 0);
  // every hex's origin: the weave's hexes first, then what each stage appended
  REQUIRE(m.mesh.origin.size() == m.mesh.hexes.size());
  auto count = [&](Hex_origin o) {
    return static_cast<std::size_t>(std::count(m.mesh.origin.begin(), m.mesh.origin.end(), static_cast<std::uint8_t>(o)));
  };
  CHECK(count(Hex_origin::weave) == m.finish.resolve.hexes_before);
  CHECK(count(Hex_origin::resolution_pillow) == m.finish.resolve.hexes_after - m.finish.resolve.hexes_before);
  CHECK(count(Hex_origin::padding) == m.finish.padding_hexes);
  CHECK((count(Hex_origin::edge_split) > 0) == (m.finish.edge_splits > 0));
  CHECK((count(Hex_origin::inverted_pillow) > 0) == (m.finish.inverted_pillowed > 0));
  CHECK(count(Hex_origin::weave) + count(Hex_origin::resolution_pillow) + count(Hex_origin::padding) +
            count(Hex_origin::edge_split) + count(Hex_origin::inverted_pillow) == m.mesh.hexes.size());
  CHECK(std::is_sorted(m.mesh.origin.begin(), m.mesh.origin.end()));  // the stages in turn
}

TEST_CASE("make_hex_mesh on a box gives the structured grid, also with a fixed surface", "[make_hex_mesh]") {
  for (bool fixed : {false, true}) {
    Quad_surface s = make_box_surface(3, 4, 5);
    Make_hex_mesh_options o;
    o.fixed_surface = fixed;
    Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
    REQUIRE(r);
    CHECK(r.value().mesh.hexes.size() == 60);
    CHECK(r.value().finish.padding_layers == 0);
    CHECK(r.value().validity.valid);
    CHECK(r.value().quality.sj_min == Approx(1.0));
  }
  // two padding layers asked for: 60 + 2 * 94 hexes, still valid
  Quad_surface s = make_box_surface(3, 4, 5);
  Make_hex_mesh_options o;
  o.finish.padding = 2;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
  REQUIRE(r);
  CHECK(r.value().finish.padding_layers == 2);
  CHECK(r.value().mesh.hexes.size() == 60 + 2 * 94);
  CHECK(r.value().validity.valid);
}

TEST_CASE("make_hex_mesh with a fixed surface refuses what it would have to modify", "[make_hex_mesh]") {
  Make_hex_mesh_options o;
  o.fixed_surface = true;
  o.fixed_surface_pairs = false;  // the paired-element route off: loops crossing themselves are refused
  Quad_surface spindle = load(data + "/corpus/small/octagonal_spindle.off");
  const Quad_surface spindle_in = spindle;
  Result<Make_hex_mesh_result> r = make_hex_mesh(spindle, o);
  REQUIRE_FALSE(r);
  CHECK(r.error().kind == Error_kind::cannot_mesh);
  CHECK(r.error().message.find("self-intersections") != std::string::npos);
  CHECK(spindle.quads == spindle_in.quads);
  o.fixed_surface_pairs = true;  // no route for a doublet
  Quad_surface cone = load(data + "/heldout/cone.off");
  Result<Make_hex_mesh_result> c = make_hex_mesh(cone, o);
  REQUIRE_FALSE(c);
  CHECK(c.error().message.find("only two quads") != std::string::npos);
}

TEST_CASE("make_hex_mesh with a fixed surface meshes self-crossing loops through paired elements",
          "[make_hex_mesh][paired]") {
  // Schneiders' pyramid and the octagonal spindle: every quad of the
  // spindle is a self-intersection of its one loop
  for (const char* name : {"octagonal_spindle", "schneiders_pyramid"}) {
    INFO(name);
    Make_hex_mesh_options o;
    o.fixed_surface = true;
    o.finish.threads = 2;
    Quad_surface s = load(data + "/corpus/small/" + name + ".off");
    const Quad_surface in = s;
    Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
    REQUIRE(r);
    const Make_hex_mesh_result& m = r.value();
    CHECK(m.route == Mesh_route::paired_elements);
    CHECK(m.paired.pairs * 2 == in.quads.size());
    CHECK(m.paired.construction_hexes == 4 * in.quads.size());
    CHECK(m.paired.front_quads == 10 * in.quads.size());
    // the surface is the input, bit for bit, and the mesh conforms to it
    CHECK(s.points == in.points);
    CHECK(s.quads == in.quads);
    CHECK(m.validity.valid);
    CHECK(m.validity.euler_characteristic == 1);
    CHECK(m.quality.inverted == 0);
    CHECK(m.quality.sj_min > 0.1);
    // the input nodes are the mesh's first nodes, unmoved
    for (std::size_t v = 0; v < in.points.size(); ++v) CHECK(m.mesh.points[v] == in.points[v]);
  }
}

TEST_CASE("the paired-element layer's front is a sphere with simple loops and no doublet", "[paired]") {
  for (const char* name : {"octagonal_spindle", "schneiders_pyramid", "eppstein", "fig10"}) {
    INFO(name);
    const Quad_surface s = load(data + "/corpus/small/" + name + ".off");
    Result<internal::Paired_layer> r = internal::paired_layer(s);
    REQUIRE(r);
    const internal::Paired_layer& l = r.value();
    CHECK(l.pairs * 2 == s.quads.size());
    CHECK(l.mesh.hexes.size() == 4 * s.quads.size());
    CHECK(l.front.quads.size() == 10 * s.quads.size());
    CHECK(compute_surface_stc(l.front).self_intersection_quads.empty());
    CHECK(doublet_nodes(l.front).empty());
    // a closed sphere: every edge in two quads, V - E + F = 2
    std::map<std::pair<int, int>, int> edges;
    for (const auto& q : l.front.quads)
      for (int k = 0; k < 4; ++k) {
        const int a = q[std::size_t(k)], b = q[std::size_t((k + 1) % 4)];
        ++edges[{(std::min)(a, b), (std::max)(a, b)}];
      }
    bool two = true;
    for (const auto& kv : edges) two = two && kv.second == 2;
    CHECK(two);
    CHECK(long(l.front.points.size()) - long(edges.size()) + long(l.front.quads.size()) == 2);
    // the construction with the surface: no non-simplicial meet, no face in three hexes
    CHECK(find_non_simplicial_meets(l.mesh).empty());
    // its boundary is the surface plus the front
    Hex_mesh m = l.mesh;
    CHECK(check_hex_mesh(m, nullptr, true).faces_in_more_than_two_hexes == 0);
  }
}

TEST_CASE("make_hex_mesh with auto padding tries one layer fewer when more layers leave hexes inverted",
          "[make_hex_mesh]") {
  // A small random pillowed surface (make_random_simple_surface(103), 36
  // quads) on which two and three padding layers leave one hex inverted
  // whatever the untangling does, and one layer gives a valid mesh.
  Quad_surface s = make_random_simple_surface(103);
  std::vector<std::string> lines;
  Make_hex_mesh_options o;
  o.finish.progress = [&](const std::string& l) { lines.push_back(l); };
  Weave_visitor_base vis;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, Default_weaving_policy(), o, vis);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  INFO((m.validity.problems.empty() ? std::string() : m.validity.problems.front()));
  CHECK(m.validity.valid);
  CHECK(m.quality.inverted == 0);
  CHECK(m.finish.padding_layers == 1);
  // the progress says why it went back to fewer layers
  CHECK(says(lines, "still inverted with 3 padding layers: again from the resolved mesh with 1"));

  // with the padding fixed at two layers the same surface stays invalid:
  // the test above shows the retry, not a surface that meshes anyway
  Quad_surface s2 = make_random_simple_surface(103);
  Make_hex_mesh_options two;
  two.finish.padding = 2;
  Result<Make_hex_mesh_result> r2 = make_hex_mesh(s2, two);
  REQUIRE(r2);
  CHECK_FALSE(r2.value().validity.valid);
}

TEST_CASE("make_hex_mesh with auto padding tries one layer more when the quality goals are missed",
          "[make_hex_mesh]") {
  // fig10 (24 quads): valid with two padding layers but below a mean scaled
  // Jacobian of 0.7; three layers give a higher mean, at the same minimum
  Make_hex_mesh_options off;
  off.finish.retry_below_goals = false;
  Quad_surface s2 = load(data + "/corpus/small/fig10.off");
  Result<Make_hex_mesh_result> two = make_hex_mesh(s2, off);
  REQUIRE(two);
  REQUIRE(two.value().validity.valid);
  CHECK(two.value().finish.padding_layers == 2);
  CHECK(two.value().quality.sj_mean < 0.7);

  Quad_surface s3 = load(data + "/corpus/small/fig10.off");
  Result<Make_hex_mesh_result> r = make_hex_mesh(s3);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  CHECK(m.validity.valid);
  CHECK(m.quality.inverted == 0);
  CHECK(m.finish.padding_layers == 3);
  CHECK(std::min(m.quality.sj_min, 0.2) >= std::min(two.value().quality.sj_min, 0.2));
  CHECK(m.quality.sj_mean > two.value().quality.sj_mean);
  CHECK(says(m.finish.notes, "kept the mesh with 3, which is better"));
  // a part that meets the goals with two layers is not redone
  Quad_surface sp = load(data + "/corpus/good/bent_pipe.off");
  Result<Make_hex_mesh_result> pipe = make_hex_mesh(sp);
  REQUIRE(pipe);
  CHECK(pipe.value().finish.padding_layers == 2);
  CHECK(pipe.value().finish.notes.empty());
}

TEST_CASE("make_hex_mesh with unpadded_first keeps the unpadded mesh when it meets the quality goals",
          "[make_hex_mesh]") {
  // held-out hex_prism: without padding min >= 0.2 and mean > 0.7 (measured
  // 0.253 / 0.803 with 4946 hexes; 7230 hexes with the default two layers)
  Make_hex_mesh_options fewest;
  fewest.finish.unpadded_first = true;
  const Quad_surface prism = load(data + "/heldout/hex_prism.off");
  Quad_surface s1 = prism, s2 = prism;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s1, fewest);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  CHECK(m.validity.valid);
  CHECK(m.quality.inverted == 0);
  CHECK(m.finish.padding_layers == 0);
  CHECK(m.finish.padding_hexes == 0);
  CHECK(m.quality.sj_min >= 0.2);
  CHECK(m.quality.sj_mean > 0.7);
  Result<Make_hex_mesh_result> p = make_hex_mesh(s2);
  REQUIRE(p);
  CHECK(p.value().validity.valid);
  CHECK(p.value().finish.padding_layers == 2);
  CHECK(m.mesh.hexes.size() < p.value().mesh.hexes.size());

  // corpus bent_pipe: below the mean goal without padding (0.654), with one
  // layer above it (measured 0.244 / 0.715 with 1731 hexes, against 2253
  // with the default two layers): the one-layer mesh is kept
  Quad_surface b1 = load(data + "/corpus/good/bent_pipe.off"), b2 = b1;
  Result<Make_hex_mesh_result> a = make_hex_mesh(b1, fewest);
  Result<Make_hex_mesh_result> b = make_hex_mesh(b2);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a.value().validity.valid);
  CHECK(a.value().finish.padding_layers == 1);
  CHECK(a.value().quality.sj_min >= 0.2);
  CHECK(a.value().quality.sj_mean > 0.7);
  CHECK(b.value().finish.padding_layers == 2);
  CHECK(a.value().mesh.hexes.size() < b.value().mesh.hexes.size());
  CHECK(says(a.value().finish.notes,
             "below the quality goals with fewer padding layers; kept the mesh with 1 layer(s), which meets them"));

  // Schneiders' pyramid: below the goals with 0 and 1 layers (mean 0.39,
  // 0.54), so the padded attempts follow from the resolved mesh: the result
  // is the default's mesh (3 layers), node for node, and a note says why
  Quad_surface y1 = load(data + "/corpus/small/schneiders_pyramid.off"), y2 = y1;
  Result<Make_hex_mesh_result> c = make_hex_mesh(y1, fewest);
  Result<Make_hex_mesh_result> d = make_hex_mesh(y2);
  REQUIRE(c);
  REQUIRE(d);
  CHECK(c.value().validity.valid);
  CHECK(c.value().finish.padding_layers == d.value().finish.padding_layers);
  CHECK(c.value().mesh.hexes == d.value().mesh.hexes);
  CHECK(c.value().mesh.points == d.value().mesh.points);
  CHECK(says(c.value().finish.notes,
             "below the quality goals with fewer than 2 padding layers; kept the mesh with 3 padding layer(s)"));
}

TEST_CASE("make_hex_mesh on a wall one quad thick: the pillows around inverted hexes close their pinches",
          "[make_hex_mesh][thin]") {
  // thin/thin_angle (two plates 0.2 thick at a right angle, one quad
  // across): hexes stay inverted after the untangling with 2, 3 and 1
  // padding layers. The set of each pillow around them and their face
  // neighbours touches itself along edges; before the set was closed
  // (pillow_close_set()) every such pillow put four hexes on a face, was
  // undone, and no valid mesh came out. Now rounds of pillows free them.
  Make_hex_mesh_options o;
  o.finish.threads = 2;
  Quad_surface s = load(data + "/thin/thin_angle.off");
  const Quad_surface input = s;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  CHECK(m.validity.valid);
  CHECK(m.quality.inverted == 0);
  CHECK(m.finish.inverted_pillowed > 0);
  CHECK(m.mesh.hexes.size() > input.quads.size());
}

TEST_CASE("make_hex_mesh: a pillow round around inverted hexes that leaves more of them does not end the rounds",
          "[make_hex_mesh]") {
  // make_random_simple_surface(53), 2 padding layers: 1 hex inverted after
  // the untangling, 2 after the first pillow round, none after the second.
  // Rounds stop only after inverted_pillow_patience (2) rounds in a row
  // without a new fewest; with a patience of 1 this attempt keeps its one
  // inverted hex (the state before the rounds is kept, a note says so).
  Quad_surface s = make_random_simple_surface(53), s1 = s;
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
  REQUIRE(r);
  CHECK(r.value().validity.valid);
  CHECK(r.value().quality.inverted == 0);
  CHECK(r.value().finish.inverted_pillowed > 0);
  o.finish.inverted_pillow_patience = 1;
  Result<Make_hex_mesh_result> r1 = make_hex_mesh(s1, o);
  REQUIRE(r1);
  CHECK_FALSE(r1.value().validity.valid);
  CHECK(says(r1.value().finish.notes,
             "the pillows around inverted hexes left 2 inverted, more than the 1 after 0 round(s)"));
}

TEST_CASE("make_hex_mesh keeps the padding attempt with the fewest inverted hexes when none is valid",
          "[make_hex_mesh]") {
  // make_random_simple_surface(11) has a surface quad with a reflex corner:
  // the hex on it stays inverted with 2, 3 and 1 padding layers (1 inverted
  // hex with 2 layers, the first attempt). The result is that first attempt,
  // not the last one tried. (If the pipeline one day meshes this surface,
  // this test must move to another one that it cannot mesh.)
  Quad_surface s = make_random_simple_surface(11);
  REQUIRE_FALSE(reflex_quad_corners(s).empty());
  Result<Make_hex_mesh_result> r = make_hex_mesh(s);
  REQUIRE(r);
  const Make_hex_mesh_result& m = r.value();
  CHECK_FALSE(m.validity.valid);
  CHECK(m.quality.inverted == 1);
  CHECK(m.finish.padding_layers == 2);
  CHECK(says(m.finish.notes, "kept the mesh with 2 layer(s), which has the fewest inverted hexes (1)"));
}

TEST_CASE("make_hex_mesh smooths both ways from the weave's placement and keeps the less tangled one",
          "[make_hex_mesh]") {
  // Finish_options::plain_sweeps = -1 (the default): when the guarded
  // smoothing leaves hexes inverted, the first smoothing is redone with
  // unguarded sweeps first and the placement with fewer inverted hexes is
  // untangled. fig10 (measured: 31 inverted without, 11 with) takes the
  // sweeps; octagonal_spindle (3 without, 6 with) the guarded placement. In
  // both cases the mesh is exactly the one the explicit setting gives.
  for (const char* name : {"fig10", "octagonal_spindle"}) {
    INFO(name);
    auto run = [&](int sweeps) {
      Quad_surface s = load(data + "/corpus/small/" + name + ".off");
      Make_hex_mesh_options o;
      o.finish.plain_sweeps = sweeps;
      Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
      REQUIRE(r);
      CHECK(r.value().validity.valid);
      return r.value();
    };
    const Make_hex_mesh_result a = run(-1);
    const Finish_report& f = a.finish;
    CHECK(f.inverted_after_guarded > 0);
    CHECK(f.plain_sweeps == (f.inverted_after_plain < f.inverted_after_guarded ? 200 : 0));
    const Make_hex_mesh_result e = run(f.plain_sweeps);
    CHECK(e.finish.plain_sweeps == f.plain_sweeps);
    CHECK(e.finish.inverted_after_guarded == 0);  // no comparison when the setting is explicit
    CHECK(a.mesh.hexes == e.mesh.hexes);
    CHECK(a.mesh.points == e.mesh.points);
    if (std::string(name) == "fig10") CHECK(f.plain_sweeps == 200);
    if (std::string(name) == "octagonal_spindle") CHECK(f.plain_sweeps == 0);
  }
}

namespace {
// the surface with every coordinate multiplied by `f` and shifted by `t`
Quad_surface transformed(Quad_surface s, double f, double t = 0) {
  for (Point_3d& p : s.points)
    for (double& x : p) x = x * f + t;
  return s;
}
}  // namespace

TEST_CASE("make_hex_mesh does not depend on the units: scaled by 2^+-166, bit for bit; by 1e+-50, the same hexes",
          "[make_hex_mesh][scale]") {
  // Before the unit frame: a box scaled by 1e51 ended inverted (infinite
  // Jacobians), one scaled by 1e-15 was meshed but reported sj min 1e30
  // (Verdict's degenerate-size sentinel) and mean 0, and Eppstein's surface
  // gave 114 hexes at 1e-13 and 88 at 1e-14. A power-of-two factor gives
  // the same unit-frame surface bit for bit, so the same mesh times the
  // factor; another factor rounds the input differently in the last bits,
  // which the optimisation's line searches turn into a nearby optimum: the
  // same hexes, the quality to a few thousandths.
  for (const std::string name : {std::string("box"), std::string("eppstein"), std::string("fig10")}) {
    INFO(name);
    const Quad_surface base = name == "box" ? make_box_surface(3, 4, 5) : load(data + "/corpus/small/" + name + ".off");
    Quad_surface s0 = base;
    Result<Make_hex_mesh_result> r0 = make_hex_mesh(s0);
    REQUIRE(r0);
    REQUIRE(r0.value().validity.valid);
    const Hex_mesh& ref = r0.value().mesh;
    for (double f : {std::ldexp(1.0, 166), std::ldexp(1.0, -166), std::ldexp(1.0, -50), 1e50, 1e-50, 1e-15, 1e-13,
                     1e-14}) {
      INFO("scale " << f);
      Quad_surface s = transformed(base, f);
      const std::vector<Point_3d> in = s.points;
      Result<Make_hex_mesh_result> r = make_hex_mesh(s);
      REQUIRE(r);
      const Make_hex_mesh_result& m = r.value();
      CHECK(m.validity.valid);
      CHECK(m.quality.inverted == 0);
      REQUIRE(m.mesh.hexes == ref.hexes);
      int e = 0;
      if (std::frexp(f, &e) == 0.5) {
        // exact: the same mesh times f, every bit, and the same report
        bool same = m.mesh.points.size() == ref.points.size();
        for (std::size_t i = 0; same && i < ref.points.size(); ++i)
          for (int a = 0; a < 3; ++a) same = same && m.mesh.points[i][a] == ref.points[i][a] * f;
        CHECK(same);
        CHECK(m.quality.sj_min == r0.value().quality.sj_min);
        CHECK(m.quality.sj_mean == r0.value().quality.sj_mean);
      } else {
        // the report is the scale-free one (no sentinel), near the reference's
        CHECK(m.quality.sj_min == Approx(r0.value().quality.sj_min).margin(0.005));
        CHECK(m.quality.sj_mean == Approx(r0.value().quality.sj_mean).margin(0.005));
      }
      // the input's own nodes keep their coordinates bit for bit
      if (!m.simplify.modified) CHECK(s.points == in);
    }
  }
}

TEST_CASE("make_hex_mesh does not depend on where the part is", "[make_hex_mesh][scale]") {
  const Quad_surface base = load(data + "/corpus/small/schneiders_pyramid.off");
  Quad_surface s0 = base;
  Result<Make_hex_mesh_result> r0 = make_hex_mesh(s0);
  REQUIRE(r0);
  REQUIRE(r0.value().validity.valid);
  for (double t : {1e3, -7.5e5}) {
    INFO("shift " << t);
    Quad_surface s = transformed(base, 1, t);
    Result<Make_hex_mesh_result> r = make_hex_mesh(s);
    REQUIRE(r);
    CHECK(r.value().validity.valid);
    REQUIRE(r.value().mesh.hexes == r0.value().mesh.hexes);
    CHECK(r.value().quality.sj_min == Approx(r0.value().quality.sj_min).margin(0.005));
    // the mesh's boundary is exactly the returned surface's nodes
    CHECK(check_hex_mesh(r.value().mesh, &s, false).valid);
  }
}

TEST_CASE("make_hex_mesh with a fixed surface: an odd quad count is an input error, not a meshing failure",
          "[make_hex_mesh]") {
  Make_hex_mesh_options o;
  o.fixed_surface = true;
  Quad_surface odd = load(data + "/corpus/bad/odd_quad_count.off");
  REQUIRE(odd.quads.size() % 2 == 1);
  Result<Make_hex_mesh_result> r = make_hex_mesh(odd, o);
  REQUIRE_FALSE(r);
  CHECK(r.error().kind == Error_kind::odd_quad_count);
  CHECK(r.error().message.find("odd (" + std::to_string(odd.quads.size()) + ")") != std::string::npos);
}

TEST_CASE("make_hex_mesh: the stage visitor sees each stage begin and end, with the result so far",
          "[make_hex_mesh]") {
  struct Seen {
    Pipeline_stage stage;
    bool done;
    std::size_t hexes, surface_quads;
    bool simplified, woven, finished;
  };
  auto run = [](Quad_surface s, bool fixed) {
    std::vector<Seen> seen;
    Make_hex_mesh_options o;
    o.fixed_surface = fixed;
    o.finish.threads = 1;
    o.on_stage = [&](const Pipeline_event& e) {
      seen.push_back(Seen{e.stage, e.done, e.result.mesh.hexes.size(), e.surface.quads.size(),
                          e.result.simplify.modified, e.result.weave.complete, !e.result.finish.seconds.empty()});
    };
    Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
    return std::make_pair(std::move(r), seen);
  };
  // eppstein's loops self-intersect: the surface stage runs
  auto e = run(load(data + "/corpus/small/eppstein.off"), false);
  REQUIRE(e.first);
  const std::vector<Seen>& s = e.second;
  REQUIRE(s.size() == 6);
  const Pipeline_stage order[] = {Pipeline_stage::surface, Pipeline_stage::surface, Pipeline_stage::weave,
                                  Pipeline_stage::weave,   Pipeline_stage::finish,  Pipeline_stage::finish};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(s[i].stage == order[i]);
    CHECK(s[i].done == (i % 2 == 1));
  }
  CHECK_FALSE(s[0].simplified);  // begins before the change
  CHECK(s[1].simplified);        // ends with its report
  CHECK(s[1].surface_quads == e.first.value().simplify.quads);
  CHECK(s[2].hexes == 0);
  CHECK(s[3].woven);  // the weave's report and complex when it ends
  CHECK(s[3].hexes > 0);
  if (e.first.value().finish.resolved) CHECK(s[3].hexes == e.first.value().finish.resolve.hexes_before);
  CHECK_FALSE(s[4].finished);
  CHECK(s[5].finished);
  CHECK(s[5].hexes == e.first.value().mesh.hexes.size());
  CHECK(e.first.value().seconds.count("simplify") == 1);
  CHECK(e.first.value().seconds.count("weave") == 1);
  // a box needs no surface change: the surface stage ends without beginning
  auto b = run(make_box_surface(2, 2, 2), false);
  REQUIRE(b.first);
  REQUIRE(b.second.size() == 5);
  CHECK(b.second[0].stage == Pipeline_stage::surface);
  CHECK(b.second[0].done);
  CHECK_FALSE(b.second[0].simplified);
  CHECK(b.first.value().seconds.count("simplify") == 0);
  // a refused fixed surface (the cone's apex is in two quads): no stage at all
  auto f = run(load(data + "/heldout/cone.off"), true);
  CHECK_FALSE(f.first);
  CHECK(f.second.empty());
  // a fixed surface meshed through paired elements: the surface stage ends
  // without beginning, then the weave (of the layer's front) and the finish
  auto p = run(load(data + "/corpus/small/octagonal_spindle.off"), true);
  REQUIRE(p.first);
  REQUIRE(p.second.size() == 5);
  CHECK(p.second[0].stage == Pipeline_stage::surface);
  CHECK(p.second[0].done);
  CHECK_FALSE(p.second[0].simplified);
  CHECK(p.second[1].stage == Pipeline_stage::weave);
  CHECK(p.second[4].stage == Pipeline_stage::finish);
  CHECK(p.first.value().route == Mesh_route::paired_elements);
}

TEST_CASE("finish_hex_mesh: the nested stage options reach their stages", "[make_hex_mesh]") {
  // the first edge split pass: a lower valence bar splits more edges
  auto splits = [](std::size_t max_valence) {
    Quad_surface s = load(data + "/corpus/good/cylinder.off");
    Make_hex_mesh_options o;
    o.finish.threads = 1;
    o.finish.edge_splits.max_valence = max_valence;
    Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
    REQUIRE(r);
    return r.value().finish.edge_splits;
  };
  const std::size_t usual = splits(10), more = splits(6);
  CHECK(more > usual);
  // the polish: with no iterations and no optimisation passes it changes nothing
  Quad_surface s = load(data + "/corpus/small/eppstein.off");
  Make_hex_mesh_options o;
  o.finish.threads = 1;
  o.finish.polish.iterations = 0;
  o.finish.polish.optimize_passes = 0;
  Result<Make_hex_mesh_result> r = make_hex_mesh(s, o);
  REQUIRE(r);
  Quad_surface s2 = load(data + "/corpus/small/eppstein.off");
  Make_hex_mesh_options d;
  d.finish.threads = 1;
  Result<Make_hex_mesh_result> r2 = make_hex_mesh(s2, d);
  REQUIRE(r2);
  CHECK(r.value().mesh.hexes == r2.value().mesh.hexes);    // the same topology
  CHECK(r.value().mesh.points != r2.value().mesh.points);  // placed differently without the polish
}
