// Readers (every format) and validation (every corpus file, every defect).
// No CGAL includes: index-based core only.

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include "test_util_blocks.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace WW = CGAL::Whisker_weaving;
namespace fs = std::filesystem;
using WW::Error_kind;

namespace {

const std::string corpus = std::string(WW_TEST_DATA) + "/corpus";

std::string kind_name(Error_kind k) { return WW::to_string(k); }

WW::Polygon_soup read_ok(const std::string& path) {
  INFO("reading " << path);
  REQUIRE(fs::is_regular_file(path));
  auto r = WW::read_polygon_soup(path);
  INFO(r.error().message);
  REQUIRE(r.ok());
  return r.value();
}

WW::Validated_surface validate_ok(const WW::Polygon_soup& soup, const WW::Validation_options& o = {}) {
  auto r = WW::validate_surface(soup, o);
  INFO(kind_name(r.error().kind) << ": " << r.error().message);
  REQUIRE(r.ok());
  return r.value();
}

/// the first error of reading then validating `path`
WW::Error read_and_validate_error(const std::string& path) {
  auto r = WW::read_polygon_soup(path);
  if (!r.ok()) return r.error();
  auto v = WW::validate_surface(r.value());
  if (!v.ok()) return v.error();
  return WW::Error();
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// quads.size() / sum of enclosed volume (positive when outward)
double signed_volume(const WW::Quad_surface& s) {
  double v6 = 0;
  for (const auto& q : s.quads) {
    auto tri = [&](int a, int b, int c) {
      const auto &p = s.points[a], &r = s.points[b], &t = s.points[c];
      return p[0] * (r[1] * t[2] - r[2] * t[1]) - p[1] * (r[0] * t[2] - r[2] * t[0]) + p[2] * (r[0] * t[1] - r[1] * t[0]);
    };
    v6 += tri(q[0], q[1], q[2]) + tri(q[0], q[2], q[3]);
  }
  return v6 / 6;
}

/// a quad up to rotation of its corners (not reversal)
std::array<int, 4> canonical(std::array<int, 4> q) {
  std::array<int, 4> best = q;
  for (int r = 0; r < 4; ++r) {
    std::rotate(q.begin(), q.begin() + 1, q.end());
    best = (std::min)(best, q);
  }
  return best;
}

struct Readme_entry {
  std::size_t quads;
  int genus;
  bool even;
};

/// "- good/box_1x1x1.off — 6 quads, 3 loops, 0 self-int, genus 0, even True ..."
std::map<std::string, Readme_entry> read_readme() {
  std::ifstream in(corpus + "/README.md");
  REQUIRE(in.good());
  std::map<std::string, Readme_entry> m;
  std::regex line_re(R"(^- ((?:good|small|genus|bad)/[A-Za-z0-9_]+\.off) \S+ (\d+) quads, .*genus (\S+), even (True|False))");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch sm;
    if (std::regex_search(line, sm, line_re)) {
      Readme_entry e;
      e.quads = static_cast<std::size_t>(std::stoul(sm[2].str()));
      e.genus = sm[3].str() == "-" ? -1 : std::stoi(sm[3].str());
      e.even = sm[4].str() == "True";
      m[sm[1].str()] = e;
    }
  }
  return m;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> r;
  REQUIRE(fs::is_directory(dir));
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) r.push_back(e.path().filename().string());
  std::sort(r.begin(), r.end());
  return r;
}

// ------------------------------------------------------------ a unit cube
const std::vector<WW::Point_3d> cube_points = {{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}},
                                               {{0, 0, 1}}, {{1, 0, 1}}, {{1, 1, 1}}, {{0, 1, 1}}};
// outward (counter-clockwise seen from outside)
const std::vector<std::array<int, 4>> cube_quads = {{{0, 3, 2, 1}}, {{4, 5, 6, 7}}, {{0, 1, 5, 4}},
                                                    {{3, 7, 6, 2}}, {{0, 4, 7, 3}}, {{1, 2, 6, 5}}};

/// a fresh directory for the files the tests write, removed at exit
struct Temp_dir {
  fs::path path;
  Temp_dir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("ww_test_read_validate_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~Temp_dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

fs::path temp_dir() {
  static Temp_dir dir;
  return dir.path;
}

std::string write_file(const std::string& name, const std::string& content) {
  fs::path p = temp_dir() / name;
  std::ofstream out(p, std::ios::binary);
  REQUIRE(out.good());
  out << content;
  out.close();
  REQUIRE(out.good());
  return p.string();
}

std::string cube_off() {
  std::ostringstream o;
  o << "OFF\n# a cube\n8 6 0\n";
  for (const auto& p : cube_points) o << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& q : cube_quads) o << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  return o.str();
}

std::string cube_obj() {
  std::ostringstream o;
  o << "# a cube\nmtllib cube.mtl\no cube\n";
  for (const auto& p : cube_points) o << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  o << "vt 0 0\nvn 0 0 1\ng sides\ns off\n";
  // all index forms: a, a/b, a//c, a/b/c, and negative (relative) indices
  const char* forms[] = {"%", "%/1", "%//1", "%/1/1"};
  int i = 0;
  for (const auto& q : cube_quads) {
    o << "f";
    for (int k = 0; k < 4; ++k, ++i) {
      std::string idx = (i % 3 == 2) ? std::to_string(q[k] - 8) : std::to_string(q[k] + 1);
      std::string f = forms[i % 4];
      f.replace(f.find('%'), 1, idx);
      o << " " << f;
    }
    o << "\n";
  }
  return o.str();
}

std::string vtk_header(const char* dataset) {
  std::ostringstream o;
  o << "# vtk DataFile Version 3.0\na cube\nASCII\nDATASET " << dataset << "\nPOINTS 8 double\n";
  for (const auto& p : cube_points) o << p[0] << " " << p[1] << " " << p[2] << "\n";
  return o.str();
}

std::string cube_vtk_polydata() {
  std::ostringstream o;
  o << vtk_header("POLYDATA");
  o << "VERTICES 1 2\n1 0\n";
  o << "POLYGONS 6 30\n";
  for (const auto& q : cube_quads) o << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  o << "CELL_DATA 7\nSCALARS id int 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6\n";
  return o.str();
}

std::string cube_vtk_polydata_51() {
  std::ostringstream o;
  o << "# vtk DataFile Version 5.1\na cube\nASCII\nDATASET POLYDATA\nPOINTS 8 float\n";
  for (const auto& p : cube_points) o << p[0] << " " << p[1] << " " << p[2] << " ";
  o << "\nMETADATA\nINFORMATION 0\n\n";
  o << "POLYGONS 7 24\nOFFSETS vtktypeint64\n0 4 8 12 16 20 24\nCONNECTIVITY vtktypeint64\n";
  for (const auto& q : cube_quads) o << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  return o.str();
}

std::string cube_vtk_ugrid() {
  std::ostringstream o;
  o << vtk_header("UNSTRUCTURED_GRID");
  o << "CELLS 8 35\n1 0\n2 0 1\n";
  for (const auto& q : cube_quads) o << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  o << "CELL_TYPES 8\n1\n3\n9\n9\n9\n9\n9\n9\n";
  o << "POINT_DATA 8\nSCALARS s float 1\nLOOKUP_TABLE default\n0 0 0 0 0 0 0 0\n";
  return o.str();
}

std::string cube_msh22(bool with_triangle = false) {
  // node tags are not contiguous: tag = 10 * (index + 1)
  std::ostringstream o;
  o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  o << "$PhysicalNames\n1\n2 1 \"surface\"\n$EndPhysicalNames\n";
  o << "$Nodes\n8\n";
  for (std::size_t i = 0; i < cube_points.size(); ++i)
    o << 10 * (i + 1) << " " << cube_points[i][0] << " " << cube_points[i][1] << " " << cube_points[i][2] << "\n";
  o << "$EndNodes\n$Elements\n";
  std::size_t n = 2 + cube_quads.size() + (with_triangle ? 1 : 0);
  o << n << "\n";
  o << "1 15 2 0 1 10\n";     // a point
  o << "2 1 2 0 1 10 20\n";   // a line
  int id = 3;
  for (std::size_t f = 0; f < cube_quads.size(); ++f) {
    const auto& q = cube_quads[f];
    if (with_triangle && f == 0) {
      o << id++ << " 2 2 1 1 " << 10 * (q[0] + 1) << " " << 10 * (q[1] + 1) << " " << 10 * (q[2] + 1) << "\n";
      o << id++ << " 2 2 1 1 " << 10 * (q[0] + 1) << " " << 10 * (q[2] + 1) << " " << 10 * (q[3] + 1) << "\n";
      continue;
    }
    o << id++ << " 3 2 1 1";
    for (int k = 0; k < 4; ++k) o << " " << 10 * (q[k] + 1);
    o << "\n";
  }
  o << "$EndElements\n";
  return o.str();
}

std::string cube_msh41() {
  std::ostringstream o;
  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  o << "$Entities\n1 0 1 0\n1 0 0 0 0\n1 0 0 0 1 0 0 0\n1 0 0 0 1 1 1 0 0\n$EndEntities\n";
  o << "$Nodes\n2 8 1 8\n";
  // block 1: one node on a point entity; block 2: the others on the surface, parametric
  o << "0 1 0 1\n1\n" << cube_points[0][0] << " " << cube_points[0][1] << " " << cube_points[0][2] << "\n";
  o << "2 1 1 7\n";
  for (int i = 2; i <= 8; ++i) o << i << "\n";
  for (int i = 1; i < 8; ++i)
    o << cube_points[i][0] << " " << cube_points[i][1] << " " << cube_points[i][2] << " 0.5 0.5\n";
  o << "$EndNodes\n$Elements\n3 8 1 8\n";
  o << "0 1 15 1\n1 1\n";
  o << "1 1 1 1\n2 1 2\n";
  o << "2 1 3 6\n";
  int id = 3;
  for (const auto& q : cube_quads) o << id++ << " " << q[0] + 1 << " " << q[1] + 1 << " " << q[2] + 1 << " " << q[3] + 1 << "\n";
  o << "$EndElements\n";
  return o.str();
}

std::string cube_medit() {
  std::ostringstream o;
  o << "MeshVersionFormatted 2\n\nDimension\n3\n\nVertices\n8\n";
  for (const auto& p : cube_points) o << p[0] << " " << p[1] << " " << p[2] << " 0\n";
  o << "# a comment\nEdges\n1\n1 2 0\nCorners\n1\n1\n";
  o << "Quadrilaterals\n6\n";
  for (const auto& q : cube_quads) o << q[0] + 1 << " " << q[1] + 1 << " " << q[2] + 1 << " " << q[3] + 1 << " 3\n";
  o << "End\n";
  return o.str();
}

void check_cube(const WW::Polygon_soup& soup) {
  REQUIRE(soup.faces.size() == 6);
  auto v = validate_ok(soup);
  CHECK(v.report.quads == 6);
  CHECK(v.report.vertices == 8);
  CHECK(v.report.genus == 0);
  CHECK(v.report.even);
  CHECK_FALSE(v.report.was_inward);
  CHECK_FALSE(v.report.repaired_orientation);
  CHECK(signed_volume(v.surface) == Approx(1.0));
}

}  // namespace

// ====================================================================== corpus

TEST_CASE("every bad corpus file fails with its own error kind and a message naming the defect") {
  struct Expect {
    Error_kind kind;
    std::vector<std::string> parts;
  };
  const std::map<std::string, Expect> expected = {
      {"degenerate_quad.off", {Error_kind::degenerate_quad, {"quad 7", "zero area"}}},
      {"empty.off", {Error_kind::unreadable_file, {"empty.off", "empty"}}},
      {"garbage.off", {Error_kind::unreadable_file, {"garbage.off", "line 4", "'x'"}}},
      {"has_triangles.off", {Error_kind::non_quad_face, {"face 0 has 3 vertices", "2 faces are not quads"}}},
      {"index_out_of_range.off",
       {Error_kind::index_out_of_range, {"face 0 refers to vertex 9 but there are only 4 vertices"}}},
      {"nan_coordinate.off", {Error_kind::non_finite_coordinate, {"vertex 5 has a NaN", "used by quad"}}},
      {"nonmanifold_edge.off", {Error_kind::non_manifold_edge, {"edge (3,7)", "4 quads", "non-manifold"}}},
      {"open_box.off", {Error_kind::open_boundary, {"only one quad", "hole"}}},
      {"two_components.off", {Error_kind::several_components, {"2 components (6 and 6 quads)"}}},
      {"unmerged_vertex.off", {Error_kind::open_boundary, {"only one quad", "seam", "vertices 0 and 26"}}},
  };
  const auto files = files_in(corpus + "/bad");
  REQUIRE(files.size() == expected.size() + 1);  // + odd_quad_count.off
  for (const auto& name : files) {
    if (name == "odd_quad_count.off") continue;
    INFO("bad/" << name);
    auto it = expected.find(name);
    REQUIRE(it != expected.end());  // a new bad file needs an expectation here
    WW::Error e = read_and_validate_error(corpus + "/bad/" + name);
    INFO(kind_name(e.kind) << ": " << e.message);
    CHECK(e.kind == it->second.kind);
    for (const auto& part : it->second.parts) CHECK(contains(e.message, part));
  }
}

TEST_CASE("odd_quad_count.off validates but is odd, and check_even rejects it") {
  auto v = validate_ok(read_ok(corpus + "/bad/odd_quad_count.off"));
  CHECK(v.report.quads == 23);
  CHECK_FALSE(v.report.even);
  CHECK(v.report.genus == 0);
  CHECK(v.report.vertices == 25);  // vertex 4 is unused: dropped
  CHECK(v.surface.points.size() == 25);
  CHECK(std::any_of(v.report.notes.begin(), v.report.notes.end(), [](const std::string& n) { return contains(n, "unused"); }));
  WW::Status s = WW::check_even(v.report);
  CHECK(s.kind == Error_kind::odd_quad_count);
  CHECK(contains(s.message, "23 quads"));
  CHECK(contains(s.message, "odd"));
}

TEST_CASE("the torus is rejected: genus 1") {
  WW::Error e = read_and_validate_error(corpus + "/genus/torus.off");
  INFO(e.message);
  REQUIRE(fs::is_regular_file(corpus + "/genus/torus.off"));
  CHECK(e.kind == Error_kind::genus_not_zero);
  CHECK(contains(e.message, "genus 1"));
}

TEST_CASE("every good and small corpus file validates with the counts of the README") {
  const auto readme = read_readme();
  std::size_t checked = 0;
  for (const std::string dir : {"good", "small"}) {
    const auto files = files_in(corpus + "/" + dir);
    REQUIRE(!files.empty());
    for (const auto& name : files) {
      const std::string key = dir + "/" + name;
      INFO(key);
      auto it = readme.find(key);
      REQUIRE(it != readme.end());
      auto v = validate_ok(read_ok(corpus + "/" + key));
      CHECK(v.report.quads == it->second.quads);
      CHECK(v.surface.quads.size() == it->second.quads);
      CHECK(v.report.vertices == v.surface.points.size());
      CHECK(v.report.genus == 0);
      CHECK(it->second.genus == 0);
      CHECK(v.report.even);
      CHECK(WW::check_even(v.report).ok());
      CHECK_FALSE(v.report.was_inward);
      CHECK(signed_volume(v.surface) > 0);
      // a closed genus-0 quad surface: V = F + 2
      CHECK(v.report.vertices == v.report.quads + 2);
      if (name != "box_2x2x2_one_flipped.off") {
        CHECK_FALSE(v.report.repaired_orientation);
        CHECK(v.report.flipped_quads == 0);
      }
      ++checked;
    }
  }
  CHECK(checked == 16);
}

TEST_CASE("box_2x2x2_one_flipped: one quad is reversed") {
  const auto soup = read_ok(corpus + "/good/box_2x2x2_one_flipped.off");
  auto v = validate_ok(soup);
  CHECK(v.report.repaired_orientation);
  CHECK(v.report.flipped_quads == 1);
  CHECK_FALSE(v.report.was_inward);
  CHECK(signed_volume(v.surface) == Approx(1.0));
  // every edge is now used once in each direction
  std::set<std::pair<int, int>> directed;
  for (const auto& q : v.surface.quads)
    for (int k = 0; k < 4; ++k) CHECK(directed.insert({q[k], q[(k + 1) % 4]}).second);

  WW::Validation_options no_repair;
  no_repair.repair_orientation = false;
  auto r = WW::validate_surface(soup, no_repair);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().kind == Error_kind::inconsistent_orientation);
  CHECK(contains(r.error().message, "1 quad is oriented against its neighbours"));
}

TEST_CASE("an inward box is reversed as a whole") {
  WW::Polygon_soup soup = read_ok(corpus + "/good/box_2x2x2.off");
  const auto outward = validate_ok(soup);
  REQUIRE(signed_volume(outward.surface) > 0);
  for (auto& f : soup.faces) std::reverse(f.begin(), f.end());
  for (bool repair : {true, false}) {
    WW::Validation_options o;
    o.repair_orientation = repair;
    auto v = validate_ok(soup, o);
    CHECK(v.report.was_inward);
    CHECK_FALSE(v.report.repaired_orientation);
    CHECK(v.report.flipped_quads == 0);
    CHECK(signed_volume(v.surface) == Approx(signed_volume(outward.surface)));
    REQUIRE(v.surface.quads.size() == outward.surface.quads.size());
    for (std::size_t i = 0; i < v.surface.quads.size(); ++i)
      CHECK(canonical(v.surface.quads[i]) == canonical(outward.surface.quads[i]));
  }
  // an inward box with one quad flipped: the majority decides
  std::reverse(soup.faces[5].begin(), soup.faces[5].end());
  auto v = validate_ok(soup);
  CHECK(v.report.was_inward);
  CHECK(v.report.flipped_quads == 1);
  CHECK(signed_volume(v.surface) == Approx(signed_volume(outward.surface)));
}

// ====================================================================== validation, synthetic

TEST_CASE("validation of synthetic defects") {
  WW::Polygon_soup cube;
  cube.points = cube_points;
  for (const auto& q : cube_quads) cube.faces.push_back({q[0], q[1], q[2], q[3]});
  check_cube(cube);

  SECTION("empty") {
    CHECK(WW::validate_surface(WW::Polygon_soup{}).error().kind == Error_kind::unreadable_file);
  }
  SECTION("negative index") {
    auto s = cube;
    s.faces[2][1] = -1;
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "face 2 refers to vertex -1"));
  }
  SECTION("infinite coordinate") {
    auto s = cube;
    s.points[6][2] = HUGE_VAL;
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::non_finite_coordinate);
    CHECK(contains(e.message, "vertex 6 has an infinite z coordinate"));
  }
  SECTION("NaN coordinate of an unused vertex is ignored") {
    auto s = cube;
    s.points.push_back({{std::nan(""), 0, 0}});
    auto v = validate_ok(s);
    CHECK(v.report.vertices == 8);
    CHECK(v.report.notes.size() == 1);
  }
  SECTION("pentagon") {
    auto s = cube;
    s.faces[4].push_back(1);
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::non_quad_face);
    CHECK(contains(e.message, "face 4 has 5 vertices; 1 face is not a quad"));
  }
  SECTION("repeated vertex") {
    auto s = cube;
    s.faces[1][2] = s.faces[1][0];
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::degenerate_quad);
    CHECK(contains(e.message, "quad 1"));
    CHECK(contains(e.message, "twice"));
  }
  SECTION("duplicated quad") {
    auto s = cube;
    s.faces.push_back(s.faces[3]);
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::degenerate_quad);
    CHECK(contains(e.message, "quads 3 and 6"));
  }
  SECTION("non-manifold vertex: two cubes sharing a corner") {
    auto s = cube;
    for (const auto& p : cube_points) s.points.push_back({{p[0] + 1, p[1] + 1, p[2] + 1}});
    for (const auto& q : cube_quads) {
      std::vector<long long> f;
      for (int k = 0; k < 4; ++k) f.push_back(q[k] == 0 ? 6 : q[k] + 8);  // corner 0 of the second is corner 6 of the first
      s.faces.push_back(f);
    }
    auto e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::non_manifold_vertex);
    CHECK(contains(e.message, "vertex 6"));
    CHECK(contains(e.message, "2 separate fans"));
  }
  SECTION("orientation repair disabled") {
    auto s = cube;
    std::reverse(s.faces[0].begin(), s.faces[0].end());
    WW::Validation_options o;
    o.repair_orientation = false;
    CHECK(WW::validate_surface(s, o).error().kind == Error_kind::inconsistent_orientation);
    auto v = validate_ok(s);
    CHECK(v.report.flipped_quads == 1);
  }
  SECTION("a Klein bottle is not orientable") {
    // a 4x4 grid, columns glued cyclically, the last row glued to the first with a flip
    const int n = 4;
    auto vid = [&](int i, int j) {
      if (i == n) { i = 0; j = (n - j) % n; }
      return static_cast<long long>(i * n + (j % n));
    };
    WW::Polygon_soup s;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < n * n; ++k) s.points.push_back({{u(rng), u(rng), u(rng)}});
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) s.faces.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
    auto e = WW::validate_surface(s).error();
    INFO(e.message);
    CHECK(e.kind == Error_kind::inconsistent_orientation);
    CHECK(contains(e.message, "not orientable"));
  }
  SECTION("check_even accepts an even count") {
    auto v = validate_ok(cube);
    CHECK(WW::check_even(v.report).ok());
  }
}

// ====================================================================== readers

TEST_CASE("every reader format reads a cube back") {
  SECTION("OFF") { check_cube(read_ok(write_file("cube.off", cube_off()))); }
  SECTION("OFF, upper-case extension, counts on the header line, colours") {
    std::string t = cube_off();
    t.replace(0, t.find("8 6 0\n") + 6, "COFF 8 6 0\n");
    std::string colored;
    std::istringstream in(t);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) colored += line + (n++ > 0 ? " 0.5 0.5 0.5 1\n" : "\n");
    check_cube(read_ok(write_file("cube_color.OFF", colored)));
  }
  SECTION("OBJ") { check_cube(read_ok(write_file("cube.obj", cube_obj()))); }
  SECTION("VTK polydata") { check_cube(read_ok(write_file("cube.vtk", cube_vtk_polydata()))); }
  SECTION("VTK 5.1 polydata (offsets, connectivity)") {
    check_cube(read_ok(write_file("cube51.vtk", cube_vtk_polydata_51())));
  }
  SECTION("VTK unstructured grid") { check_cube(read_ok(write_file("cube_ugrid.vtk", cube_vtk_ugrid()))); }
  SECTION("Gmsh 2.2") { check_cube(read_ok(write_file("cube22.msh", cube_msh22()))); }
  SECTION("Gmsh 4.1") { check_cube(read_ok(write_file("cube41.msh", cube_msh41()))); }
  SECTION("MEDIT") { check_cube(read_ok(write_file("cube.mesh", cube_medit()))); }
  SECTION("from a stream") {
    std::istringstream in(cube_obj());
    auto r = WW::read_polygon_soup(in, "OBJ");
    REQUIRE(r.ok());
    check_cube(r.value());
    std::istringstream in2(cube_medit());
    auto r2 = WW::read_polygon_soup(in2, ".mesh");
    REQUIRE(r2.ok());
    check_cube(r2.value());
  }
}

TEST_CASE("readers keep triangles so that validation reports them") {
  auto soup = read_ok(write_file("cube_tri.msh", cube_msh22(true)));
  CHECK(soup.faces.size() == 7);
  auto e = WW::validate_surface(soup).error();
  CHECK(e.kind == Error_kind::non_quad_face);
  CHECK(contains(e.message, "2 faces are not quads"));

  std::string vtk = vtk_header("UNSTRUCTURED_GRID") + "CELLS 2 8\n3 0 1 2\n3 0 2 3\nCELL_TYPES 2\n5\n5\n";
  auto s2 = read_ok(write_file("tri.vtk", vtk));
  CHECK(s2.faces.size() == 2);
  CHECK(WW::validate_surface(s2).error().kind == Error_kind::non_quad_face);
}

TEST_CASE("reader errors") {
  SECTION("missing file") {
    auto r = WW::read_polygon_soup((temp_dir() / "no_such_file.off").string());
    CHECK(r.error().kind == Error_kind::unreadable_file);
    CHECK(contains(r.error().message, "no_such_file.off"));
  }
  SECTION("unknown extension") {
    auto r = WW::read_polygon_soup(write_file("cube.stl", "solid x\n"));
    CHECK(r.error().kind == Error_kind::unsupported_format);
    CHECK(contains(r.error().message, ".stl"));
    CHECK(WW::read_polygon_soup(write_file("noext", "OFF\n")).error().kind == Error_kind::unsupported_format);
    std::istringstream in("x");
    CHECK(WW::read_polygon_soup(in, "ply").error().kind == Error_kind::unsupported_format);
  }
  SECTION("empty files of every format") {
    for (const std::string ext : {"off", "obj", "vtk", "msh", "mesh"}) {
      auto r = WW::read_polygon_soup(write_file("empty." + ext, ""));
      INFO(ext << ": " << r.error().message);
      CHECK(r.error().kind == Error_kind::unreadable_file);
      CHECK(contains(r.error().message, "empty"));
    }
  }
  SECTION("truncated files: the message gives the line") {
    struct Case {
      std::string name, text;
    };
    std::vector<Case> cases = {
        {"t.off", cube_off().substr(0, cube_off().find("4 0 3"))},
        {"t.vtk", cube_vtk_polydata().substr(0, cube_vtk_polydata().find("4 3 7"))},
        {"t.msh", cube_msh22().substr(0, cube_msh22().find("5 3 2"))},
        {"t41.msh", cube_msh41().substr(0, cube_msh41().find("$EndNodes"))},
        {"t.mesh", cube_medit().substr(0, cube_medit().find("Quadrilaterals") + 20)},
    };
    for (const auto& c : cases) {
      auto r = WW::read_polygon_soup(write_file(c.name, c.text));
      INFO(c.name << ": " << r.error().message);
      CHECK(r.error().kind == Error_kind::unreadable_file);
      CHECK(contains(r.error().message, c.name));
      CHECK(contains(r.error().message, "line"));
    }
  }
  SECTION("bogus counts do not allocate or crash") {
    auto r = WW::read_polygon_soup(write_file("huge.off", "OFF\n999999999999999 999999999999 0\n0 0 0\n"));
    CHECK(r.error().kind == Error_kind::unreadable_file);
    CHECK(contains(r.error().message, "truncated"));
    auto r2 = WW::read_polygon_soup(write_file("overflow.off", "OFF\n99999999999999999999999 1 0\n"));
    CHECK(r2.error().kind == Error_kind::unreadable_file);
    auto r3 = WW::read_polygon_soup(write_file("neg.off", "OFF\n-5 1 0\n"));
    CHECK(r3.error().kind == Error_kind::unreadable_file);
    auto r4 = WW::read_polygon_soup(write_file("huge.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 999999999999999999 float\n0 0 0\n"));
    CHECK(r4.error().kind == Error_kind::unreadable_file);
    auto r5 = WW::read_polygon_soup(write_file("huge.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 999999999999999 1 999999999999999\n2 1 0 999999999999999\n"));
    CHECK(r5.error().kind == Error_kind::unreadable_file);
    auto r6 = WW::read_polygon_soup(write_file("huge.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n99999999999999999\n0 0 0 0\n"));
    CHECK(r6.error().kind == Error_kind::unreadable_file);
  }
  SECTION("unsupported variants") {
    CHECK(WW::read_polygon_soup(write_file("bin.off", "OFF BINARY\n")).error().kind == Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("bin.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\n")).error().kind ==
          Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("grid.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"))
              .error()
              .kind == Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n")).error().kind ==
          Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("bin.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n")).error().kind ==
          Error_kind::unsupported_format);
  }
  SECTION("bad indices found by the readers") {
    auto r = WW::read_polygon_soup(write_file("zero.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n"));
    CHECK(r.error().kind == Error_kind::index_out_of_range);
    CHECK(contains(r.error().message, "line 4"));
    auto r2 = WW::read_polygon_soup(write_file("rel.obj", "v 0 0 0\nf -1 -2 -3\n"));
    CHECK(r2.error().kind == Error_kind::index_out_of_range);
    std::string msh = cube_msh22();
    msh.replace(msh.find(" 80\n"), 4, " 99\n");
    auto r3 = WW::read_polygon_soup(write_file("badtag.msh", msh));
    CHECK(r3.error().kind == Error_kind::index_out_of_range);
    CHECK(contains(r3.error().message, "node 99"));
    // an index past the end is left to validation
    auto r4 = WW::read_polygon_soup(write_file("past.obj", "v 0 0 0\nf 1 2 3 4\n"));
    REQUIRE(r4.ok());
    CHECK(WW::validate_surface(r4.value()).error().kind == Error_kind::index_out_of_range);
  }
  SECTION("a volume mesh is not a surface") {
    std::string vtk = vtk_header("UNSTRUCTURED_GRID") + "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n";
    auto r = WW::read_polygon_soup(write_file("hex.vtk", vtk));
    CHECK(r.error().kind == Error_kind::unreadable_file);
    CHECK(contains(r.error().message, "volume"));
  }
}

TEST_CASE("readers survive mutated input without throwing") {
  const std::vector<std::pair<std::string, std::string>> texts = {
      {"off", cube_off()},          {"obj", cube_obj()},        {"vtk", cube_vtk_polydata()},
      {"vtk", cube_vtk_polydata_51()}, {"vtk", cube_vtk_ugrid()}, {"msh", cube_msh22()},
      {"msh", cube_msh41()},        {"mesh", cube_medit()}};
  std::mt19937 rng(12345);
  const std::string alphabet = "0123456789 -+.eE\n\t#/$xnaiNF";
  std::size_t ok = 0, failed = 0;
  for (const auto& t : texts)
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = t.second;
      int edits = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < edits && !s.empty(); ++k) {
        std::size_t pos = rng() % s.size();
        switch (rng() % 4) {
          case 0: s[pos] = alphabet[rng() % alphabet.size()]; break;
          case 1: s.erase(pos, 1 + rng() % 8); break;
          case 2: s.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;
          case 3: s.resize(pos); break;
        }
      }
      std::istringstream in(s);
      bool good = false;
      REQUIRE_NOTHROW([&] {
        auto r = WW::read_polygon_soup(in, t.first);
        if (r.ok()) {
          auto v = WW::validate_surface(r.value());
          good = true;
          (void)v;
        }
      }());
      (good ? ok : failed) += 1;
    }
  CHECK(ok > 0);
  CHECK(failed > 0);
}

TEST_CASE("reflex_quad_corners finds a quad made non-convex, and none on a box", "[validate]") {
  CGAL::Whisker_weaving::Quad_surface s = CGAL::Whisker_weaving::make_box_surface(2, 2, 2);
  CHECK(CGAL::Whisker_weaving::reflex_quad_corners(s).empty());
  // the centre node of the top face, moved towards a corner past the
  // diagonal of one of its quads: that quad's corner there becomes reflex
  const std::size_t c = ww_test::point_at(s.points, 1, 1, 2, 1e-12);
  REQUIRE(c < s.points.size());
  s.points[c][0] = 1.9;
  s.points[c][1] = 1.9;
  const auto r = CGAL::Whisker_weaving::reflex_quad_corners(s);
  REQUIRE(!r.empty());
  for (const auto& x : r) {
    CHECK(x.node == static_cast<int>(c));
    CHECK(x.sine < 0);
    CHECK(s.quads[x.quad][static_cast<std::size_t>(x.corner)] == static_cast<int>(c));
  }
}
