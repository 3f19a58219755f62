// Readers (every format) and validation (every corpus file, every defect).
// No CGAL includes: index-based core only.

#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include "test_util_blocks.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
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

TEST_CASE("Gmsh 4.1: faces of a surface that bounds none of the file's volumes are left out", "[readers]") {
  // the cube on surface 1 and one more quad on surface 2 (as a Boolean
  // fragment leaves of a cutting tool outside the volumes); `volume` is
  // the $Entities line of volume 1, or none
  const auto msh = [](const std::string& volume) {
    std::string t = cube_msh41();
    const auto replace = [&t](const std::string& from, const std::string& to) {
      t.replace(t.find(from), from.size(), to);
    };
    // (the line after the point is a curve)
    replace("$Entities\n1 0 1 0\n", std::string("$Entities\n1 1 2 ") + (volume.empty() ? "0" : "1") + "\n");
    replace("1 0 0 0 1 1 1 0 0\n", "1 0 0 0 1 1 1 0 0\n2 0 0 1 1 1 1 0 0\n" + volume);
    replace("$Elements\n3 8 1 8\n", "$Elements\n4 9 1 9\n");
    replace("$EndElements", "2 2 3 1\n9 5 6 7 8\n$EndElements");
    return t;
  };
  // volume 1 bounded by surface 1 (one physical tag, 7): the quad of surface 2 is left out
  check_cube(read_ok(write_file("cube41_volume.msh", msh("1 0 0 0 1 1 1 1 7 1 -1\n"))));
  // no volume: every face is kept (a quad surface file without volumes)
  CHECK(read_ok(write_file("cube41_sheet.msh", msh(""))).faces.size() == 7);
  // a volume line cut short is an error naming the section
  auto bad = WW::read_polygon_soup(write_file("cube41_bad_volume.msh", msh("1 0 0 0 1 1 1 1 7 3 1\n")));
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("bounding surfaces of a volume") != std::string::npos);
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
    // binary legacy VTK and Gmsh are read (read_surface_binary.h): these are truncated files
    CHECK(WW::read_polygon_soup(write_file("bin.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\n")).error().kind ==
          Error_kind::unreadable_file);
    CHECK(WW::read_polygon_soup(write_file("grid.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\n"))
              .error()
              .kind == Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n")).error().kind ==
          Error_kind::unsupported_format);
    CHECK(WW::read_polygon_soup(write_file("bin.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n")).error().kind ==
          Error_kind::unreadable_file);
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

// ====================================================================== issue 26: overflows, declared counts, scale

namespace {

/// reads `text` as `format` from a stream: the error (none if it reads)
WW::Error read_text_error(const std::string& text, const std::string& format) {
  std::istringstream in(text);
  auto r = WW::read_polygon_soup(in, format);
  return r.ok() ? WW::Error() : r.error();
}

/// the cube as a soup, its points scaled by `f`
WW::Polygon_soup scaled_cube_soup(double f) {
  WW::Polygon_soup s;
  for (const auto& p : cube_points) s.points.push_back({{p[0] * f, p[1] * f, p[2] * f}});
  for (const auto& q : cube_quads) s.faces.push_back({q[0], q[1], q[2], q[3]});
  return s;
}

/// a 2x2x2 box surface as a soup, its points scaled by `f`
WW::Polygon_soup scaled_box_soup(double f) {
  WW::Quad_surface b = WW::make_box_surface(2, 2, 2);
  WW::Polygon_soup s;
  for (const auto& p : b.points) s.points.push_back({{p[0] * f, p[1] * f, p[2] * f}});
  for (const auto& q : b.quads) s.faces.push_back({q[0], q[1], q[2], q[3]});
  return s;
}

/// A closed, manifold, genus-0 surface that encloses nothing: two 2x2 grids
/// in the plane z = 0 sharing their rim, each with its own centre vertex
/// (vertex 4 on top, 9 below). No quad is degenerate.
WW::Polygon_soup flat_pillow() {
  WW::Polygon_soup s;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) s.points.push_back({{double(i), double(j), 0}});
  s.points.push_back({{1, 1, 0}});  // 9: the centre of the bottom sheet
  auto v = [](int i, int j) { return static_cast<long long>(3 * j + i); };
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      s.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
      std::vector<long long> b = {v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)};
      for (auto& x : b)
        if (x == 4) x = 9;
      s.faces.push_back(b);
    }
  return s;
}

std::string soup_off(const WW::Polygon_soup& s) {
  std::ostringstream o;
  o.precision(17);
  o << "OFF\n" << s.points.size() << " " << s.faces.size() << " 0\n";
  for (const auto& p : s.points) o << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& f : s.faces) {
    o << f.size();
    for (long long x : f) o << " " << x;
    o << "\n";
  }
  return o.str();
}

const std::string vtk_poly_head = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n";
const std::string vtk_grid_head = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const std::string square_points = "POINTS 4 double\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

}  // namespace

TEST_CASE("integers at the 64-bit limits are errors, not signed overflows", "[readers][overflow]") {
  SECTION("OBJ: a relative face index of -2^63") {
    WW::Error e = read_text_error("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -9223372036854775808 -1 -2 -3\n", "obj");
    INFO(e.message);
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "line 5"));
    CHECK(contains(e.message, "relative vertex index -9223372036854775808"));
    CHECK(contains(e.message, "only 4 vertices"));
  }
  SECTION("OBJ: an index beyond 64 bits") {
    WW::Error e = read_text_error("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 -9223372036854775809\n", "obj");
    INFO(e.message);
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "line 4"));
    CHECK(contains(e.message, "'-9223372036854775809' is out of range"));
  }
  SECTION("MEDIT: a vertex index of -2^63 (v - 1 would overflow)") {
    WW::Error e = read_text_error(
        "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n"
        "Quadrilaterals\n1\n1 2 -9223372036854775808 4 0\nEnd\n",
        "mesh");
    INFO(e.message);
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "line 11"));
    CHECK(contains(e.message, "vertex 3 of quadrilateral 1 is -9223372036854775808"));
    CHECK(contains(e.message, "start at 1"));
    // 0 is refused by the reader too, with its line
    WW::Error z = read_text_error(
        "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n1 1 0 0\nTriangles\n1\n0 1 2 0\nEnd\n",
        "mesh");
    CHECK(z.kind == Error_kind::index_out_of_range);
    CHECK(contains(z.message, "vertex 1 of triangle 1 is 0"));
  }
  SECTION("VTK: a cell size of 2^63 - 1 (used + 1 + k would overflow)") {
    for (const std::string& head : {vtk_poly_head + square_points + "POLYGONS 1 5\n",
                                    vtk_grid_head + square_points + "CELLS 1 5\n"}) {
      WW::Error e = read_text_error(head + "9223372036854775807 0 1 2 3\nCELL_TYPES 1\n9\n", "vtk");
      INFO(e.message);
      CHECK(e.kind == Error_kind::unreadable_file);
      CHECK(contains(e.message, "line 11"));
      CHECK(contains(e.message, "has 9223372036854775807 vertices: more than the section size 5 allows"));
    }
    // and as the declared section size itself
    WW::Error e = read_text_error(vtk_poly_head + square_points + "POLYGONS 1 9223372036854775807\n4 0 1 2 3\n", "vtk");
    INFO(e.message);
    CHECK(e.kind == Error_kind::unreadable_file);
    CHECK(contains(e.message, "POLYGONS declares 9223372036854775807 integers"));
  }
  SECTION("counts and indices beyond 64 bits name the line and the value") {
    struct Case {
      std::string format, text, line, value;
    };
    const std::vector<Case> cases = {
        {"off", "OFF\n9223372036854775808 1 0\n", "line 2", "'9223372036854775808' is out of range"},
        {"off", "9223372036854775808 1 0\n", "line 1", "'9223372036854775808' is out of range"},
        {"off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n", "line 6",
         "'99999999999999999999' is out of range"},
        {"vtk", vtk_poly_head + "POINTS 18446744073709551616 float\n", "line 5", "'18446744073709551616' is out of range"},
        {"msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n9223372036854775808 0 0 0\n$EndNodes\n", "line 6",
         "'9223372036854775808' is out of range"},
        {"mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n-9223372036854775809\n", "line 4",
         "'-9223372036854775809' is out of range"},
    };
    for (const auto& c : cases) {
      WW::Error e = read_text_error(c.text, c.format);
      INFO(c.format << ": " << e.message);
      CHECK(e.kind == Error_kind::unreadable_file);
      CHECK(contains(e.message, c.line));
      CHECK(contains(e.message, c.value));
    }
  }
  SECTION("an OFF index of -2^63 reaches validation, which names it") {
    auto r = WW::read_polygon_soup(write_file("minindex.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 -9223372036854775808\n"));
    REQUIRE(r.ok());
    WW::Error e = WW::validate_surface(r.value()).error();
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "face 0 refers to vertex -9223372036854775808"));
  }
  SECTION("Gmsh: a node tag of -2^63 is only a tag") {
    WW::Error e = read_text_error(
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n-9223372036854775808 0 0 0\n$EndNodes\n"
        "$Elements\n1\n1 3 0 -9223372036854775808 1 2 3\n$EndElements\n",
        "msh");
    INFO(e.message);
    CHECK(e.kind == Error_kind::index_out_of_range);
    CHECK(contains(e.message, "refers to node 1, which is not in $Nodes"));
  }
}

TEST_CASE("declared counts that cannot fit in the file are refused at once", "[readers][counts]") {
  const std::string pad(1000, '\n');  // a 1 KB file
  struct Case {
    std::string name, text, needle;
  };
  const std::vector<Case> cases = {
      {"off_vertices.off", "OFF\n1000000000000 1 0\n0 0 0\n" + pad, "the OFF header declares 1000000000000 vertices"},
      {"off_noheader.off", "1000000000000 1 0\n0 0 0\n" + pad, "the OFF header declares 1000000000000 vertices"},
      {"off_faces.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n" + pad,
       "the OFF header declares 1000000000000 faces after its 3 vertices"},
      {"vtk_points.vtk", vtk_poly_head + "POINTS 999999999999 float\n0 0 0\n" + pad, "POINTS declares 999999999999 points"},
      {"vtk_polygons.vtk", vtk_poly_head + square_points + "POLYGONS 999999999999 5\n4 0 1 2 3\n" + pad,
       "POLYGONS declares 999999999999 cells"},
      {"vtk_size.vtk", vtk_poly_head + square_points + "POLYGONS 1 999999999999\n4 0 1 2 3\n" + pad,
       "POLYGONS declares 999999999999 integers"},
      {"vtk_offsets.vtk",
       "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\n" + square_points +
           "POLYGONS 2 20\nOFFSETS vtktypeint64\n0 20\nCONNECTIVITY vtktypeint64\n0 1 2 3\n",
       "POLYGONS declares 20 connectivity entries after 2 offsets"},
      {"vtk_cells.vtk", vtk_grid_head + square_points + "CELLS 999999999999 5\n4 0 1 2 3\n" + pad,
       "CELLS declares 999999999999 cells"},
      {"vtk_types.vtk", vtk_grid_head + square_points + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 999999999999\n9\n" + pad,
       "CELL_TYPES declares 999999999999 cell types"},
      {"msh22_nodes.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n999999999999\n1 0 0 0\n" + pad,
       "$Nodes declares 999999999999 nodes"},
      {"msh22_elements.msh",
       "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n999999999999\n1 3 0 1 1 1 1\n" + pad,
       "$Elements declares 999999999999 elements"},
      {"msh41_nodes.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 999999999999 1 999999999999\n2 1 0 1\n1\n0 0 0\n" + pad,
       "$Nodes declares 999999999999 nodes in 1 blocks"},
      {"msh41_blocks.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n999999999999 1 1 1\n2 1 0 1\n1\n0 0 0\n" + pad,
       "$Nodes declares 999999999999 entity blocks"},
      {"msh41_block.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 999999999999\n1\n0 0 0\n" + pad,
       "the $Nodes block 1 declares 999999999999 nodes"},
      {"msh41_elements.msh",
       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 1\n1\n0 0 0\n$EndNodes\n"
       "$Elements\n1 999999999999 1 999999999999\n2 1 3 999999999999\n1 1 1 1 1\n" + pad,
       "$Elements declares 999999999999 elements in 1 blocks"},
      {"medit_vertices.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n999999999999\n0 0 0 0\n" + pad,
       "Vertices declares 999999999999 vertices"},
      {"medit_quads.mesh",
       "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 0\nQuadrilaterals\n999999999999\n1 1 1 1 0\n" + pad,
       "Quadrilaterals declares 999999999999 quadrilaterals"},
      {"medit_edges.mesh", "MeshVersionFormatted 2\nDimension 3\nEdges\n999999999999\n1 1 0\n" + pad,
       "Edges declares 999999999999 entries"},
  };
  const auto start = std::chrono::steady_clock::now();
  for (const auto& c : cases) {
    const std::string path = write_file(c.name, c.text);
    auto r = WW::read_polygon_soup(path);
    INFO(c.name << ": " << r.error().message);
    CHECK(r.error().kind == Error_kind::unreadable_file);
    CHECK(contains(r.error().message, c.needle));
    CHECK(contains(r.error().message, std::to_string(c.text.size()) + "-byte file"));
    CHECK(contains(r.error().message, "line "));
  }
  // the refusal comes from the header, before any reading or allocation
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));

  SECTION("the first error after an oversized count is given too") {
    // garbage.off of the corpus: 3 vertices declared, 2 lines left, the second garbled
    WW::Error e = read_text_error("OFF\n3 1 0\n0 0 0\n1 x 0\n", "off");
    INFO(e.message);
    CHECK(e.kind == Error_kind::unreadable_file);
    CHECK(contains(e.message, "line 2: the OFF header declares 3 vertices"));
    CHECK(contains(e.message, "the first error after it: line 4: expected the y coordinate of vertex 1, found 'x'"));
    // a count too large for the points that follow: the next keyword is where numbers were expected
    WW::Error v = read_text_error(vtk_poly_head + "POINTS 999999999999 float\n" + square_points.substr(16) +
                                      "POLYGONS 1 5\n4 0 1 2 3\n",
                                  "vtk");
    INFO(v.message);
    CHECK(contains(v.message, "line 5: POINTS declares 999999999999 points"));
    CHECK(contains(v.message, "found 'POLYGONS'"));
    // a count that is not used to read (Gmsh 4.1's total number of nodes) still refuses the file
    WW::Error g = read_text_error(
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 999999999999 1 1\n2 1 0 1\n1\n0 0 0\n$EndNodes\n"
        "$Elements\n1 1 1 1\n2 1 3 1\n1 1 1 1 1\n$EndElements\n",
        "msh");
    INFO(g.message);
    CHECK(contains(g.message, "line 5: $Nodes declares 999999999999 nodes in 1 blocks"));
  }
  SECTION("a count that fits exactly is accepted") {
    // 3 vertices of 6 bytes, the last without its newline: 17 bytes after the header
    auto r = WW::read_polygon_soup(write_file("exact.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0"));
    INFO(r.error().message);
    REQUIRE(r.ok());
    CHECK(r.value().points.size() == 3);
  }
}

TEST_CASE("the hex mesh reader refuses overflowing and oversized declared counts", "[readers][counts]") {
  const std::string pad(1000, '\n');
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const std::string pts = "POINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n";
  const std::string medit = "MeshVersionFormatted 2\nDimension 3\n";
  struct Case {
    std::string name, text, needle;
  };
  const std::vector<Case> cases = {
      {"hex_points.vtk", head + "POINTS 999999999999 double\n0 0 0\n" + pad, "POINTS declares 999999999999 points"},
      {"hex_cells.vtk", head + pts + "CELLS 999999999999 9\n8 0 1 2 3 4 5 6 7\n" + pad, "CELLS declares 999999999999 cells"},
      {"hex_size.vtk", head + pts + "CELLS 1 999999999999\n8 0 1 2 3 4 5 6 7\n" + pad, "CELLS declares 999999999999 integers"},
      {"hex_cellsize.vtk", head + pts + "CELLS 1 9\n18446744073709551615 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n",
       "'18446744073709551615' (out of range"},
      {"hex_cellsize2.vtk", head + pts + "CELLS 2 9\n9223372036854775807 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n",
       "cell 0 has 9223372036854775807 nodes: more than the CELLS size 9 allows"},
      {"hex_types.vtk", head + pts + "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 999999999999\n12\n" + pad,
       "CELL_TYPES declares 999999999999 cell types"},
      {"hex_vertices.mesh", medit + "Vertices\n999999999999\n0 0 0 0\n" + pad, "Vertices declares 999999999999 vertices"},
      {"hex_hexes.mesh", medit + "Vertices\n1\n0 0 0 0\nHexahedra\n999999999999\n1 1 1 1 1 1 1 1 0\n" + pad,
       "Hexahedra declares 999999999999 hexahedra"},
      // n * 3 tokens would overflow: 2^62 edges
      {"hex_edges.mesh", medit + "Edges\n4611686018427387904\n1 1 0\n" + pad, "Edges declares 4611686018427387904 entries"},
      {"hex_index.mesh", medit + "Vertices\n1\n0 0 0 0\nHexahedra\n1\n-9223372036854775808 1 1 1 1 1 1 1 0\n",
       "refers to node -9223372036854775808"},
  };
  for (const auto& c : cases) {
    auto r = WW::read_hex_mesh(write_file(c.name, c.text));
    INFO(c.name << ": " << r.error().message);
    REQUIRE_FALSE(r.ok());
    CHECK(contains(r.error().message, c.needle));
    CHECK(contains(r.error().message, c.name));
  }
}

TEST_CASE("huge coordinates are named, not reported as zero areas", "[validate][scale]") {
  SECTION("a vertex at 1e150") {
    auto s = scaled_cube_soup(1);
    s.points[6][2] = 1e150;
    WW::Error e = WW::validate_surface(s).error();
    INFO(kind_name(e.kind) << ": " << e.message);
    CHECK(e.kind == Error_kind::non_finite_coordinate);
    CHECK(contains(e.message, "vertex 6 at (1, 1, 1e+150)"));
    CHECK(contains(e.message, "a z coordinate of 1e+150"));
    CHECK(contains(e.message, "overflow"));
    CHECK_FALSE(contains(e.message, "zero area"));
    // from a file too
    WW::Error f = read_and_validate_error(write_file("huge_coordinate.off", soup_off(s)));
    CHECK(f.kind == Error_kind::non_finite_coordinate);
    CHECK(contains(f.message, "vertex 6"));
    // negative, on x
    s.points[6][2] = 1;
    s.points[3][0] = -3e200;
    e = WW::validate_surface(s).error();
    CHECK(e.kind == Error_kind::non_finite_coordinate);
    CHECK(contains(e.message, "vertex 3 at (-3e+200, 1, 0) has an x coordinate of -3e+200"));
  }
  SECTION("an outlier vertex within range: zero area relative to the bounding box, which is shown") {
    auto s = scaled_cube_soup(1);
    s.points[6][2] = 1e80;
    WW::Error e = WW::validate_surface(s).error();
    INFO(e.message);
    CHECK(e.kind == Error_kind::degenerate_quad);
    CHECK(contains(e.message, "zero area relative to the bounding box"));
    CHECK(contains(e.message, "1e+80"));
  }
  SECTION("a huge coordinate of an unused vertex is ignored") {
    auto s = scaled_cube_soup(1);
    s.points.push_back({{1e300, 0, 0}});
    auto v = validate_ok(s);
    CHECK(v.report.vertices == 8);
  }
}

TEST_CASE("a uniformly scaled surface is accepted at any scale, and oriented as at scale 1", "[validate][scale]") {
  const auto reference = validate_ok(scaled_box_soup(1));
  for (double f : {1e50, 1e-50, 4e99, 1e-200}) {
    INFO("scale " << f);
    auto soup = scaled_box_soup(f);
    auto v = validate_ok(soup);
    CHECK(v.report.quads == 24);
    CHECK(v.report.vertices == 26);
    CHECK_FALSE(v.report.was_inward);
    CHECK(v.report.flipped_quads == 0);
    CHECK(v.surface.quads == reference.surface.quads);
    CHECK(v.report.notes.empty());
    // inward: reversed as a whole, as at scale 1
    for (auto& q : soup.faces) std::reverse(q.begin(), q.end());
    auto w = validate_ok(soup);
    CHECK(w.report.was_inward);
    for (std::size_t i = 0; i < w.surface.quads.size(); ++i)
      CHECK(canonical(w.surface.quads[i]) == canonical(reference.surface.quads[i]));
  }
  // the volume is positive (where it is representable)
  CHECK(signed_volume(validate_ok(scaled_box_soup(1e50)).surface) > 0);
  CHECK(signed_volume(validate_ok(scaled_box_soup(1e-50)).surface) > 0);
  // a degenerate quad is still found at a tiny scale
  auto tiny = scaled_cube_soup(1e-200);
  tiny.points[5] = tiny.points[1];  // quads on the x = 1 face and others collapse
  CHECK(WW::validate_surface(tiny).error().kind == Error_kind::degenerate_quad);
}

TEST_CASE("a flat surface is rejected: it encloses no volume", "[validate][volume]") {
  const WW::Polygon_soup pillow = flat_pillow();
  for (double f : {1.0, 1e50, 1e-50}) {
    WW::Polygon_soup s = pillow;
    for (auto& p : s.points)
      for (double& x : p) x *= f;
    WW::Error e = WW::validate_surface(s).error();
    INFO("scale " << f << ": " << kind_name(e.kind) << ": " << e.message);
    CHECK(e.kind == Error_kind::degenerate_quad);
    CHECK(contains(e.message, "the surface encloses no volume: "));
    CHECK(contains(e.message, "flat"));
  }
  // from a file, as the CLI reads it
  WW::Error e = read_and_validate_error(write_file("flat.off", soup_off(pillow)));
  CHECK(e.kind == Error_kind::degenerate_quad);
  CHECK(contains(e.message, "encloses no volume"));
  // lifted a little, it encloses a volume again and is accepted, outward
  WW::Polygon_soup lifted = pillow;
  lifted.points[4][2] = 0.5;
  lifted.points[9][2] = -0.5;
  auto v = validate_ok(lifted);
  CHECK(signed_volume(v.surface) > 0);
  CHECK_FALSE(v.report.was_inward);
  for (auto& q : lifted.faces) std::reverse(q.begin(), q.end());
  auto w = validate_ok(lifted);
  CHECK(w.report.was_inward);
  CHECK(signed_volume(w.surface) == Approx(signed_volume(v.surface)));
}
