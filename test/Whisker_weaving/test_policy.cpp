// The local rules (paper §4.2): each rule of Default_weaving_policy rejects
// what it should, on profiles the engine builds from small fronts and on
// hand-built ones; the restart schedule switches rule sets off.
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {
// wraps the default policy and records what it was asked and what it said
struct Recording {
  Default_weaving_policy rules;
  std::vector<std::pair<Operation_profile, Decision>>* log;
  Decision accept(const Operation_profile& p) const {
    Decision d = rules.accept(p);
    log->push_back({p, d});
    return d;
  }
  int high_valence_threshold() const { return rules.high_valence_threshold(); }
};

Operation_profile surface_pair(Operation_kind k, const Point_3d& n0, const Point_3d& n1) {
  Operation_profile p;
  p.kind = k;
  p.faces = 2;
  p.surface_faces = 2;
  p.normal[0] = n0;
  p.normal[1] = n1;
  double d = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
  p.max_normal_angle_deg = p.min_normal_angle_deg = std::acos(std::max(-1.0, std::min(1.0, d))) * 180 / 3.14159265358979;
  return p;
}
}  // namespace

TEST_CASE("on a box the engine proposes corner hexes the geometry rules accept", "[policy]") {
  std::vector<std::pair<Operation_profile, Decision>> log;
  Recording pol{Default_weaving_policy(), &log};
  Weave_result r = weave(make_box_surface(1, 1, 1), pol);
  REQUIRE(r.report.complete);
  REQUIRE(!log.empty());
  // the first operation is a cross on three surface quads meeting at 90 degrees
  const Operation_profile& first = log.front().first;
  REQUIRE(first.kind == Operation_kind::cross);
  REQUIRE(first.surface_faces == 3);
  REQUIRE(first.max_normal_angle_deg == Approx(90.0));
  REQUIRE(first.min_normal_angle_deg == Approx(90.0));
  for (auto& e : log) REQUIRE(e.second.accepted);
  // joins of the last hex glue hex faces to surface quads: one surface face each
  for (auto& e : log)
    if (e.first.kind == Operation_kind::auto_join) REQUIRE(e.first.surface_faces == 1);
}

TEST_CASE("geometry rules: flat or sharply folded surface pairs are refused", "[policy]") {
  Default_weaving_policy pol;
  // two coplanar surface quads: a flat hex
  Operation_profile flat = surface_pair(Operation_kind::blind_chord, {{0, 0, 1}}, {{0, 0, 1}});
  REQUIRE_FALSE(pol.accept(flat).accepted);
  REQUIRE(std::string(pol.accept(flat).reason) == "boundary faces too flat for a hex");
  // nearly opposite normals: the surface folds back
  Operation_profile fold = surface_pair(Operation_kind::blind_chord, {{0, 0, 1}}, {{0, 0.17, -0.985}});
  REQUIRE_FALSE(pol.accept(fold).accepted);
  // a box edge is fine
  REQUIRE(pol.accept(surface_pair(Operation_kind::blind_chord, {{0, 0, 1}}, {{1, 0, 0}})).accepted);
  // rules off: everything geometric goes
  flat.rules.geometry = false;
  REQUIRE(pol.accept(flat).accepted);
  // the thresholds are options
  Default_weaving_policy lax;
  lax.min_boundary_angle_deg = 0;
  Operation_profile flat2 = surface_pair(Operation_kind::blind_chord, {{0, 0, 1}}, {{0, 0, 1}});
  REQUIRE(lax.accept(flat2).accepted);
}

TEST_CASE("connectivity rules: no hex glued to itself, no surface-to-surface join", "[policy]") {
  Default_weaving_policy pol;
  Operation_profile same;
  same.kind = Operation_kind::cross;
  same.faces = 3;
  same.owner_hex = {{5, 5, -1}};
  same.same_hex = true;
  REQUIRE_FALSE(pol.accept(same).accepted);
  same.rules.connectivity = false;
  REQUIRE(pol.accept(same).accepted);

  Operation_profile ss;
  ss.kind = Operation_kind::join;
  ss.faces = 2;
  ss.surface_faces = 2;
  REQUIRE_FALSE(pol.accept(ss).accepted);

  Operation_profile through;
  through.kind = Operation_kind::auto_join;
  through.faces = 2;
  through.surface_faces = 1;
  through.merges_surface_nodes = true;
  REQUIRE_FALSE(pol.accept(through).accepted);
  REQUIRE(std::string(pol.accept(through).reason) == "identifies two surface nodes");
}

TEST_CASE("connectivity rules: a join may not make two hexes share two faces", "[policy]") {
  Operation_profile j;
  j.kind = Operation_kind::auto_join;
  j.faces = 2;
  j.owner_hex = {{3, 7, -1}};
  REQUIRE(Default_weaving_policy().accept(j).accepted);
  j.faces_already_shared = 1;
  REQUIRE_FALSE(Default_weaving_policy().accept(j).accepted);
  REQUIRE(std::string(Default_weaving_policy().accept(j).reason) == "two hexes would share two faces");
  Default_weaving_policy lax;
  lax.max_faces_shared = 2;
  REQUIRE(lax.accept(j).accepted);
  j.faces_already_shared = 2;
  REQUIRE_FALSE(lax.accept(j).accepted);
}

TEST_CASE("the engine flags a join that would glue two faces of hexes already glued", "[policy]") {
  // On random pillowed surfaces, every operation the engine marks same_hex is
  // refused by the default policy, and the weave still completes by relaxing rules.
  std::size_t flagged = 0;
  for (std::uint32_t seed = 0; seed < 100; ++seed) {
    std::vector<std::pair<Operation_profile, Decision>> log;
    Recording pol{Default_weaving_policy(), &log};
    Weave_result r = weave(make_random_simple_surface(seed), pol);
    REQUIRE(r.report.complete);
    for (auto& e : log) {
      if ((e.first.same_hex || e.first.faces_already_shared > 0) && e.first.rules.connectivity) {
        ++flagged;
        REQUIRE_FALSE(e.second.accepted);
      }
      if (e.first.rules.geometry && e.first.surface_faces >= 2 && e.first.kind != Operation_kind::join &&
          e.first.kind != Operation_kind::auto_join && e.first.min_normal_angle_deg < 40)
        REQUIRE_FALSE(e.second.accepted);
    }
  }
  // the rule was exercised: some operations were flagged (and refused)
  CHECK(flagged > 0);
}

TEST_CASE("the restart schedule switches geometry, then connectivity rules off", "[policy]") {
  // a policy that refuses every operation while any rule set is on
  struct Stubborn {
    Decision accept(const Operation_profile& p) const {
      return (p.rules.geometry || p.rules.connectivity) ? Decision::reject("no") : Decision::accept();
    }
  };
  struct Rec : Weave_visitor_base {
    std::vector<Rule_state> restarts;
    void on_restart(int, const Rule_state& r) { restarts.push_back(r); }
  } vis;
  Quad_surface s = make_box_surface(2, 2, 2);
  for (bool scratch : {false, true}) {
    vis.restarts.clear();
    Weave_options o;
    o.restart_from_scratch = scratch;
    Weave_result r = weave(s, Stubborn(), o, vis);
    REQUIRE(r.report.complete);
    REQUIRE(r.mesh.hexes.size() == 8);
    REQUIRE(r.report.restarts == 2);
    REQUIRE(vis.restarts.size() == 2);
    REQUIRE_FALSE(vis.restarts[0].geometry);
    REQUIRE(vis.restarts[0].connectivity);
    REQUIRE_FALSE(vis.restarts[1].geometry);
    REQUIRE_FALSE(vis.restarts[1].connectivity);
    REQUIRE_FALSE(r.report.rules_at_end.geometry);
    REQUIRE_FALSE(r.report.rules_at_end.connectivity);
  }
}

TEST_CASE("node-valence cap: the engine counts the hexes at the busiest node, the rule refuses above the cap",
          "[policy]") {
  // a regular box: every interior node ends in exactly 8 hexes, and no
  // operation ever makes a node busier than that
  std::vector<std::pair<Operation_profile, Decision>> log;
  Recording pol{Default_weaving_policy(), &log};
  pol.rules.max_hexes_per_node = 8;
  Weave_result r = weave(make_box_surface(3, 3, 3), pol);
  REQUIRE(r.report.complete);
  REQUIRE(r.mesh.hexes.size() == 27);
  int busiest = 0;
  for (auto& e : log) {
    busiest = std::max(busiest, e.first.node_hexes_after);
    REQUIRE(e.second.accepted);
  }
  CHECK(busiest == 8);
  // hand-built profiles: above the cap is refused, unless the cap's rule is off
  Default_weaving_policy capped;
  capped.max_hexes_per_node = 8;
  Operation_profile p;
  p.kind = Operation_kind::cross;
  p.node_hexes_after = 9;
  CHECK_FALSE(capped.accept(p).accepted);
  CHECK(std::string(capped.accept(p).reason) == "a node would be in too many hexes");
  p.rules.node_valence = false;
  CHECK(capped.accept(p).accepted);
  p.rules.node_valence = true;
  p.node_hexes_after = 8;
  CHECK(capped.accept(p).accepted);
  CHECK(Default_weaving_policy().accept(Operation_profile{}).accepted);  // off by default
}

TEST_CASE("per-curve relaxation: only the stuck curves lose their rules, one step per restart", "[policy]") {
  // a cap of 7 hexes per node cannot be met by the interior node of a 2x2x2
  // box: the curves that get stuck are relaxed step by step until the weave
  // completes, without the global schedule
  Default_weaving_policy capped;
  capped.max_hexes_per_node = 7;
  Weave_options o;
  o.relax_stuck_curves_only = true;
  Weave_result r = weave(make_box_surface(2, 2, 2), capped, o);
  REQUIRE(r.report.complete);
  CHECK(r.mesh.hexes.size() == 8);
  CHECK(r.report.curve_relaxations >= 1);
  CHECK(r.report.restarts == 0);
  CHECK(r.report.rules_at_end.geometry);
  // without it, the global schedule turns the rules off for every curve
  Weave_result g = weave(make_box_surface(2, 2, 2), capped);
  REQUIRE(g.report.complete);
  CHECK(g.report.curve_relaxations == 0);
  CHECK(g.report.restarts >= 1);
}
