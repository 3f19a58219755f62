// The concepts as documented (doc/Whisker_weaving/Concepts): a visitor or a
// policy written from its concept page alone compiles and is called as the
// page says; the vertex -> node maps of Quad_surface_graph.h and
// weave_surface_graph.h are right.
//
// Compiled with WW_CONCEPTS_COMPILE_FAIL=n (1 to 4) this file is a program
// that must NOT compile: the tests concepts_static_assert_* check that the
// compiler refuses it with the readable message of weave()'s static_assert.

#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/weave.h>

#ifdef WW_CONCEPTS_COMPILE_FAIL

#include <string>

namespace WW = CGAL::Whisker_weaving;

struct Misdeclared_visitor {  // on_curve_done with a parameter list the engine cannot call
  void on_curve_done(const std::string&) {}
};
struct No_accept_policy {  // accept() with the wrong parameter
  WW::Decision accept(int) const { return WW::Decision::accept(); }
};
struct Misdeclared_threshold_policy {  // high_valence_threshold() takes an argument
  WW::Decision accept(const WW::Operation_profile&) const { return WW::Decision::accept(); }
  int high_valence_threshold(int) const { return 0; }
};

int main() {
  const WW::Quad_surface s = WW::make_box_surface(2, 2, 2);
#if WW_CONCEPTS_COMPILE_FAIL == 1
  Misdeclared_visitor v;
  WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), v);
#elif WW_CONCEPTS_COMPILE_FAIL == 2
  WW::weave(s, No_accept_policy());
#elif WW_CONCEPTS_COMPILE_FAIL == 3
  WW::weave(s, Misdeclared_threshold_policy());
#elif WW_CONCEPTS_COMPILE_FAIL == 4
  const WW::Weave_visitor_base v;
  WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), v);
#endif
  return 0;
}

#else  // the Catch2 tests

#include <CGAL/Whisker_weaving/Quad_surface_graph.h>
#include <CGAL/Whisker_weaving/weave_surface_graph.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>

#include <boost/property_map/property_map.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace WW = CGAL::Whisker_weaving;
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Vertex = Mesh::Vertex_index;

namespace {

// ---------------------------------------------------------------- visitors
// written from the WeaveVisitor page: every member optional

struct Empty_visitor {};

/// a few members only, none from Weave_visitor_base
struct Progress_only {
  std::size_t started_quads = 0, started_curves = 0, curve_calls = 0, last_done = 0, last_hexes = 0;
  int finished_calls = 0;
  bool complete = false;
  std::size_t finished_hexes = 0;
  void on_started(std::size_t quads, std::size_t curves) {
    started_quads = quads;
    started_curves = curves;
  }
  // parameters converted from the engine's std::size_t, as the page allows
  void on_curve_done(int, int curves_done, int, long hexes) {
    ++curve_calls;
    last_done = std::size_t(curves_done);
    last_hexes = std::size_t(hexes);
  }
  void on_finished(bool c, std::size_t hexes) {
    ++finished_calls;
    complete = c;
    finished_hexes = hexes;
  }
};

/// the member the old page called "reserved" and required in practice
struct Kick_back_only {
  std::size_t calls = 0;
  long undone = 0;
  void on_kicked_back(int, int operations_undone) {
    ++calls;
    undone += operations_undone;
  }
};

/// every member, through the base, to compare with
struct Full_recorder : WW::Weave_visitor_base {
  std::size_t started = 0, accepted = 0, rejected = 0, kicked = 0, restarts = 0, curves = 0, finished = 0;
  void on_started(std::size_t, std::size_t) { ++started; }
  void on_operation_accepted(const WW::Operation_profile&) { ++accepted; }
  void on_operation_rejected(const WW::Operation_profile&, const char*) { ++rejected; }
  void on_kicked_back(int, int) { ++kicked; }
  void on_restart(int, const WW::Rule_state&) { ++restarts; }
  void on_curve_done(int, std::size_t, std::size_t, std::size_t) { ++curves; }
  void on_finished(bool, std::size_t) { ++finished; }
};

/// an overloaded member (the detection does not take its address): still called
struct Overloaded_visitor {
  int finished = 0;
  void on_finished(bool, std::size_t) { ++finished; }
  void on_finished(const std::string&) {}
};

// ---------------------------------------------------------------- policies
// written from the WeavingPolicy page: accept() only

/// the default rules, without high_valence_threshold(), accept() not const
struct Accept_only {
  WW::Default_weaving_policy rules;
  std::size_t* calls;
  WW::Decision accept(const WW::Operation_profile& p) {
    ++*calls;
    return rules.accept(p);
  }
};

/// the default rules with the optional member, counting its calls
struct With_threshold {
  WW::Default_weaving_policy rules;
  int threshold;
  std::size_t* threshold_calls;
  WW::Decision accept(const WW::Operation_profile& p) const { return rules.accept(p); }
  int high_valence_threshold() const {
    ++*threshold_calls;
    return threshold;
  }
};

void require_same_mesh(const WW::Weave_result& a, const WW::Weave_result& b) {
  REQUIRE(a.report.complete == b.report.complete);
  REQUIRE(a.mesh.hexes == b.mesh.hexes);
  REQUIRE(a.mesh.points == b.mesh.points);
  REQUIRE(a.surface_node_map == b.surface_node_map);
  REQUIRE(a.report.proposed == b.report.proposed);
  REQUIRE(a.report.rejected == b.report.rejected);
}

/// the box surface 2x2x2 as a Surface_mesh whose vertices are added in the
/// reverse order of the surface's points, so that the face visit order is
/// not the order of vertices(g)
Mesh reversed_box(const WW::Quad_surface& s) {
  Mesh g;
  const std::size_t n = s.points.size();
  std::vector<Vertex> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = n - 1 - k;
    v[i] = g.add_vertex(Point(s.points[i][0], s.points[i][1], s.points[i][2]));
  }
  g.add_vertex(Point(100, 100, 100));  // isolated: in no face, never mapped
  for (const auto& q : s.quads) {
    std::array<Vertex, 4> f{{v[q[0]], v[q[1]], v[q[2]], v[q[3]]}};
    REQUIRE(CGAL::Euler::add_face(f, g) != Mesh::null_face());
  }
  return g;
}

bool same_point(const WW::Point_3d& a, const Point& b) { return a[0] == b.x() && a[1] == b.y() && a[2] == b.z(); }

}  // namespace

// ---------------------------------------------------------------- the traits behind the static_asserts

TEST_CASE("concepts: the detection finds exactly the members a visitor or a policy declares", "[concepts]") {
  using namespace WW::internal;
  STATIC_REQUIRE_FALSE(is_detected_v<Calls_on_started, Empty_visitor>);
  STATIC_REQUIRE_FALSE(is_detected_v<Calls_on_kicked_back, Empty_visitor>);
  STATIC_REQUIRE(is_detected_v<Calls_on_started, Progress_only>);
  STATIC_REQUIRE(is_detected_v<Calls_on_curve_done, Progress_only>);
  STATIC_REQUIRE_FALSE(is_detected_v<Calls_on_restart, Progress_only>);
  STATIC_REQUIRE(is_detected_v<Calls_on_kicked_back, Kick_back_only>);
  STATIC_REQUIRE(is_detected_v<Calls_on_kicked_back, WW::Weave_visitor_base>);
  STATIC_REQUIRE(is_detected_v<Calls_on_finished, Overloaded_visitor>);
  // a member of the name but a signature the engine cannot call: refused by check_weave_visitor()
  struct Misdeclared {
    void on_restart(const std::string&) {}
  };
  STATIC_REQUIRE(is_detected_v<Names_on_restart, Misdeclared>);
  STATIC_REQUIRE_FALSE(is_detected_v<Calls_on_restart, Misdeclared>);
  STATIC_REQUIRE_FALSE(absent_or_callable_v<Names_on_restart, Calls_on_restart, Misdeclared>);
  STATIC_REQUIRE(absent_or_callable_v<Names_on_restart, Calls_on_restart, Empty_visitor>);
  // policies
  STATIC_REQUIRE(policy_accepts_v<Accept_only>);
  STATIC_REQUIRE(policy_accepts_v<WW::Null_weaving_policy>);
  STATIC_REQUIRE_FALSE(policy_accepts_v<Empty_visitor>);
  STATIC_REQUIRE_FALSE(is_detected_v<Calls_high_valence_threshold, Accept_only>);
  STATIC_REQUIRE(is_detected_v<Calls_high_valence_threshold, With_threshold>);
  STATIC_REQUIRE(is_detected_v<Calls_high_valence_threshold, WW::Default_weaving_policy>);
  struct Returns_bool {
    bool accept(const WW::Operation_profile&) const { return true; }
  };
  STATIC_REQUIRE_FALSE(policy_accepts_v<Returns_bool>);  // a bool is not a Decision
}

// ---------------------------------------------------------------- visitors through weave()

TEST_CASE("concepts: a visitor with no member at all runs through weave()", "[concepts][visitor]") {
  const WW::Quad_surface s = WW::make_box_surface(2, 2, 2);
  Empty_visitor e;
  const WW::Weave_result r = WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), e);
  REQUIRE(r.report.complete);
  REQUIRE(r.mesh.hexes.size() == 8);
  require_same_mesh(r, WW::weave(s, WW::Default_weaving_policy()));
}

TEST_CASE("concepts: a visitor with only some members gets the same calls as a full one", "[concepts][visitor]") {
  const WW::Quad_surface s = WW::make_box_surface(3, 2, 2);
  Progress_only p;
  Full_recorder f;
  const WW::Weave_result rp = WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), p);
  const WW::Weave_result rf = WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), f);
  require_same_mesh(rp, rf);
  REQUIRE(rp.report.complete);
  REQUIRE(p.started_quads == s.quads.size());
  REQUIRE(p.started_curves == rp.report.curves);
  REQUIRE(p.started_curves > 0);
  REQUIRE(p.curve_calls == f.curves);
  REQUIRE(p.curve_calls > 0);
  REQUIRE(p.last_done == rp.report.curves_shrunk);
  REQUIRE(p.last_hexes == rp.mesh.hexes.size());
  REQUIRE(p.finished_calls == 1);
  REQUIRE(p.complete);
  REQUIRE(p.finished_hexes == 12);
  REQUIRE(f.started == 1);
  REQUIRE(f.finished == 1);
  REQUIRE(f.accepted == rf.report.accepted);
  REQUIRE(f.rejected == rf.report.rejected);
}

TEST_CASE("concepts: on_kicked_back() alone is called once per kicked-back cell", "[concepts][visitor]") {
  // seed 2 of the random simple surfaces: the default rules kick cells back
  // (and the weave restarts once)
  const WW::Quad_surface s = WW::make_random_simple_surface(2);
  Kick_back_only k;
  Full_recorder f;
  const WW::Weave_result rk = WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), k);
  const WW::Weave_result rf = WW::weave(s, WW::Default_weaving_policy(), WW::Weave_options(), f);
  require_same_mesh(rk, rf);
  REQUIRE(rk.report.complete);
  REQUIRE(rk.report.kicked_back_cells > 0);
  REQUIRE(k.calls == rk.report.kicked_back_cells);
  REQUIRE(f.kicked == rk.report.kicked_back_cells);
  REQUIRE(k.undone >= 0);
  REQUIRE(f.restarts == std::size_t(rf.report.restarts));
  REQUIRE(f.restarts > 0);
}

TEST_CASE("concepts: an overloaded member is detected and called", "[concepts][visitor]") {
  Overloaded_visitor o;
  const WW::Weave_result r =
      WW::weave(WW::make_box_surface(2, 2, 2), WW::Default_weaving_policy(), WW::Weave_options(), o);
  REQUIRE(r.report.complete);
  REQUIRE(o.finished == 1);
}

// ---------------------------------------------------------------- policies through weave()

TEST_CASE("concepts: a policy with accept() only weaves as the default policy", "[concepts][policy]") {
  for (unsigned seed : {2u, 5u, 12u}) {
    INFO("random simple surface " << seed);
    const WW::Quad_surface s = WW::make_random_simple_surface(seed);
    std::size_t calls = 0;
    const WW::Weave_result a = WW::weave(s, Accept_only{WW::Default_weaving_policy(), &calls});
    const WW::Weave_result d = WW::weave(s, WW::Default_weaving_policy());
    require_same_mesh(a, d);
    REQUIRE(calls == a.report.proposed);  // the engine's copy shares the counter through the pointer
    REQUIRE(calls > 0);
    REQUIRE(a.report.rejected > 0);       // the rules were really applied
  }
}

TEST_CASE("concepts: the engine calls high_valence_threshold() when the policy has it", "[concepts][policy]") {
  const WW::Quad_surface s = WW::make_random_simple_surface(5);
  std::size_t calls = 0;
  // threshold 0: the rule is off, the same weave as a policy without the member
  const WW::Weave_result off = WW::weave(s, With_threshold{WW::Default_weaving_policy(), 0, &calls});
  REQUIRE(calls > 0);  // called, although the old page said it never was
  std::size_t ignored = 0;
  require_same_mesh(off, WW::weave(s, Accept_only{WW::Default_weaving_policy(), &ignored}));
  // a positive threshold: the same weave as Default_weaving_policy::high_valence
  for (int t : {4, 6, 12}) {
    INFO("threshold " << t);
    calls = 0;
    const WW::Weave_result on = WW::weave(s, With_threshold{WW::Default_weaving_policy(), t, &calls});
    REQUIRE(calls > 0);
    WW::Default_weaving_policy d;
    d.high_valence = t;
    require_same_mesh(on, WW::weave(s, d));
  }
  // and it matters: a low threshold changes the weave
  calls = 0;
  const WW::Weave_result low = WW::weave(s, With_threshold{WW::Default_weaving_policy(), 4, &calls});
  CHECK((low.mesh.hexes != off.mesh.hexes || low.report.proposed != off.report.proposed));
}

// ---------------------------------------------------------------- the vertex -> node maps

TEST_CASE("concepts: quad_surface_from_graph() gives the node of each vertex", "[concepts][graph]") {
  const WW::Quad_surface box = WW::make_box_surface(2, 2, 2);
  Mesh g = reversed_box(box);
  auto [node, created] = g.add_property_map<Vertex, std::size_t>("v:ww_node", std::size_t(-1));
  REQUIRE(created);
  auto v = WW::quad_surface_from_graph(g, get(CGAL::vertex_point, g), WW::Validation_options(), node);
  INFO(v.error().message);
  REQUIRE(v.ok());
  const WW::Quad_surface& s = v.value().surface;
  REQUIRE(s.points.size() == box.points.size());
  std::set<std::size_t> seen;
  std::size_t differs_from_vertices_order = 0;
  for (Vertex x : g.vertices()) {
    if (g.is_isolated(x)) {
      REQUIRE(node[x] == std::size_t(-1));  // isolated vertices are not written
      continue;
    }
    REQUIRE(node[x] < s.points.size());
    REQUIRE(same_point(s.points[node[x]], g.point(x)));
    seen.insert(node[x]);
    if (node[x] != std::size_t(x)) ++differs_from_vertices_order;
  }
  REQUIRE(seen.size() == s.points.size());  // a bijection onto the nodes
  // as documented: not the order of vertices(g), but the face visit order
  REQUIRE(differs_from_vertices_order > 0);
  std::map<Vertex, std::size_t> expected;
  for (auto f : faces(g))
    for (auto h : halfedges_around_face(halfedge(f, g), g)) expected.emplace(target(h, g), expected.size());
  for (const auto& e : expected) REQUIRE(node[e.first] == e.second);
  // the quads of the surface are the faces of g, through the map
  std::set<std::array<int, 4>> quads;
  for (const auto& q : s.quads) {
    std::array<int, 4> k = q;
    std::sort(k.begin(), k.end());
    quads.insert(k);
  }
  for (auto f : faces(g)) {
    std::array<int, 4> k{};
    int i = 0;
    for (auto h : halfedges_around_face(halfedge(f, g), g)) k[std::size_t(i++)] = int(node[target(h, g)]);
    std::sort(k.begin(), k.end());
    REQUIRE(quads.count(k) == 1);
  }
  // polygon_soup_from_graph() numbers the same way
  std::map<Vertex, int> soup_node;
  const WW::Polygon_soup soup =
      WW::polygon_soup_from_graph(g, get(CGAL::vertex_point, g), boost::make_assoc_property_map(soup_node));
  REQUIRE(soup_node.size() == s.points.size());
  for (const auto& e : soup_node) REQUIRE(std::size_t(e.second) == node[e.first]);
  REQUIRE(soup.points == s.points);
}

TEST_CASE("concepts: quad_surface_from_graph() writes no node when the surface is refused", "[concepts][graph]") {
  Mesh open;
  std::vector<Vertex> v;
  for (int i = 0; i < 4; ++i) v.push_back(open.add_vertex(Point(i & 1, i >> 1, 0)));
  open.add_face(v[0], v[1], v[3], v[2]);
  std::map<Vertex, std::size_t> node;
  auto r = WW::quad_surface_from_graph(open, get(CGAL::vertex_point, open), WW::Validation_options(),
                                       boost::make_assoc_property_map(node));
  REQUIRE_FALSE(r.ok());
  REQUIRE(node.empty());
  auto w = WW::weave_surface_graph(open, WW::Default_weaving_policy(), WW::Weave_options(),
                                   boost::make_assoc_property_map(node));
  REQUIRE_FALSE(w.ok());
  REQUIRE(node.empty());
}

TEST_CASE("concepts: weave_surface_graph() gives the mesh node of each vertex", "[concepts][graph]") {
  const WW::Quad_surface box = WW::make_box_surface(2, 2, 2);
  Mesh g = reversed_box(box);
  auto node = g.add_property_map<Vertex, std::size_t>("v:ww_node", std::size_t(-1)).first;
  auto w = WW::weave_surface_graph(g, WW::Default_weaving_policy(), WW::Weave_options(), node);
  INFO(w.error().message);
  REQUIRE(w.ok());
  const WW::Weave_result& r = w.value();
  REQUIRE(r.report.complete);
  REQUIRE(r.mesh.hexes.size() == 8);
  REQUIRE(r.degeneracies.through_cells == 0);
  // the same weave as without the map
  auto plain = WW::weave_surface_graph(g, WW::Default_weaving_policy());
  REQUIRE(plain.ok());
  require_same_mesh(r, plain.value());
  // every vertex of a face: its mesh node is at its point, on the surface, in a hex
  std::vector<int> hexes_at(r.mesh.points.size(), 0);
  for (const auto& h : r.mesh.hexes)
    for (int n : h) ++hexes_at[std::size_t(n)];
  std::set<std::size_t> seen;
  for (Vertex x : g.vertices()) {
    if (g.is_isolated(x)) {
      REQUIRE(node[x] == std::size_t(-1));
      continue;
    }
    REQUIRE(node[x] < r.mesh.points.size());
    REQUIRE(same_point(r.mesh.points[node[x]], g.point(x)));
    REQUIRE(r.mesh.on_surface[node[x]] == 1);
    REQUIRE(hexes_at[node[x]] > 0);
    seen.insert(node[x]);
  }
  REQUIRE(seen.size() == box.points.size());
  // the 2x2x2 box: the corners of the box are in one hex, its centre (not a surface node) in eight
  std::size_t corners = 0;
  for (Vertex x : g.vertices())
    if (!g.is_isolated(x) && hexes_at[node[x]] == 1) ++corners;
  REQUIRE(corners == 8);
}

#endif  // WW_CONCEPTS_COMPILE_FAIL
