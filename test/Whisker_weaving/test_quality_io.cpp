// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Quality (Verdict scaled Jacobian), hex mesh validity, readers and writers.
// No CGAL headers in this translation unit.

#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/quality.h>

#include "test_util_blocks.h"
#include "test_util_files.h"

#include <catch2/catch.hpp>

#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
#include <exodusII.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace WW = CGAL::Whisker_weaving;
namespace fs = std::filesystem;
using WW::Hex_mesh;
using WW::Point_3d;

namespace {

std::array<Point_3d, 8> unit_cube() {
  return {{{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}, {{0, 0, 1}}, {{1, 0, 1}}, {{1, 1, 1}}, {{0, 1, 1}}}};
}

Hex_mesh one_hex(const std::array<Point_3d, 8>& p) {
  Hex_mesh m;
  m.points.assign(p.begin(), p.end());
  m.hexes.push_back({{0, 1, 2, 3, 4, 5, 6, 7}});
  return m;
}

bool mentions(const WW::Validity_report& r, const std::string& what) {
  for (const auto& p : r.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

std::string all_problems(const WW::Validity_report& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s;
}

using ww_test::Temp_dir;

}  // namespace

TEST_CASE("unit cube and scaled boxes have scaled Jacobian 1", "[quality]") {
  const auto c = unit_cube();
  CHECK(WW::scaled_jacobian(c) == 1.0);
  for (double j : WW::corner_jacobians(c)) CHECK(j == 1.0);
  auto b = c;
  for (auto& p : b) p = {{2 * p[0] + 3, 0.5 * p[1] - 1, 7 * p[2]}};
  CHECK(WW::scaled_jacobian(b) == Approx(1.0).epsilon(1e-15));
  for (double j : WW::corner_jacobians(b)) CHECK(j == Approx(7.0));
  Hex_mesh m = one_hex(c);
  CHECK(WW::scaled_jacobian(m, 0) == 1.0);
  CHECK_FALSE(WW::is_inverted(c));
}

TEST_CASE("known distortions", "[quality]") {
  SECTION("sheared parallelepiped: 1/|e3|") {
    auto p = unit_cube();
    for (auto& q : p) q[0] += 0.5 * q[2];
    CHECK(WW::scaled_jacobian(p) == Approx(1.0 / std::sqrt(1.25)).epsilon(1e-14));
    for (double j : WW::corner_jacobians(p)) CHECK(j == Approx(1.0));
  }
  SECTION("node 6 lifted to z=2: corner 6 gives 0.5") {
    auto p = unit_cube();
    p[6] = {{1, 1, 2}};
    CHECK(WW::scaled_jacobian(p) == Approx(0.5).epsilon(1e-14));
    const auto j = WW::corner_jacobians(p);
    CHECK(j[6] == Approx(2.0));
    CHECK(j[2] == Approx(2.0));
    CHECK(j[0] == Approx(1.0));
  }
  SECTION("mirrored cube is inverted with -1") {
    auto p = unit_cube();
    for (auto& q : p) q[0] = -q[0];
    CHECK(WW::scaled_jacobian(p) == -1.0);
    for (double j : WW::corner_jacobians(p)) CHECK(j == -1.0);
    CHECK(WW::is_inverted(p));
  }
  SECTION("a collapsed edge: Verdict's 1e30, but inverted") {
    auto p = unit_cube();
    p[1] = p[0];
    CHECK(WW::scaled_jacobian(p) == 1e30);
    CHECK(WW::is_inverted(p));
  }
  SECTION("a tiny but perfect cube is 1e30 in Verdict, not inverted (positive corners)") {
    auto p = unit_cube();
    for (auto& q : p)
      for (auto& x : q) x *= 1e-20;
    CHECK(WW::scaled_jacobian(p) == 1e30);
  }
  SECTION("one corner pushed through the opposite face") {
    auto p = unit_cube();
    p[0] = {{0.9, 0.9, 1.5}};
    CHECK(WW::scaled_jacobian(p) < 0);
    CHECK(WW::is_inverted(p));
  }
}

TEST_CASE("corner and hex condition numbers see what the scaled Jacobian does not", "[quality]") {
  const auto c = unit_cube();
  for (int k = 0; k < 8; ++k) CHECK(WW::corner_condition(c, k) == Approx(1.0).epsilon(1e-14));
  CHECK(WW::hex_condition(c) == Approx(1.0).epsilon(1e-14));
  // a box of sides 1 x 1 x t: kappa = sqrt(2 + t^2) sqrt(2 t^2 + 1) / (3 t) at every corner,
  // while its scaled Jacobian stays 1
  for (double t : {0.5, 1e-3, 1e-6}) {
    auto b = c;
    for (auto& p : b) p[2] *= t;
    CHECK(WW::scaled_jacobian(b) == Approx(1.0).epsilon(1e-12));
    const double kappa = std::sqrt(2 + t * t) * std::sqrt(2 * t * t + 1) / (3 * t);
    CHECK(WW::hex_condition(b) == Approx(kappa).epsilon(1e-12));
  }
  // one edge shrunk to 1e-6 of the others: scaled Jacobian still 1, condition about 5e5
  auto e = c;
  e[5] = {{1e-6, 0, 1}};
  e[1] = {{1e-6, 0, 0}};
  e[2] = {{1e-6, 1, 0}};
  e[6] = {{1e-6, 1, 1}};
  CHECK(WW::scaled_jacobian(e) == Approx(1.0).epsilon(1e-9));
  CHECK(WW::hex_condition(e) > 1e5);
  // an inverted corner: infinite
  auto m = c;
  for (auto& q : m) q[0] = -q[0];
  CHECK(std::isinf(WW::hex_condition(m)));
}

TEST_CASE("quality report", "[quality]") {
  Hex_mesh m = ww_test::make_block(2, 2, 2);
  auto r = WW::compute_quality(m);
  CHECK(r.hexes == 8);
  CHECK(r.sj_min == 1.0);
  CHECK(r.sj_mean == 1.0);
  CHECK(r.inverted == 0);
  CHECK(r.below_0_2 == 0);
  CHECK(r.condition_max == Approx(1.0).epsilon(1e-14));
  REQUIRE(r.histogram_edges.size() == 21);
  REQUIRE(r.sj_histogram.size() == 20);
  CHECK(r.sj_histogram.back() == 8);
  CHECK(r.histogram_edges.front() == -1.0);
  CHECK(r.histogram_edges.back() == 1.0);

  // invert one hex by pushing the centre node far through
  const int centre = ww_test::block_node(2, 2, 1, 1, 1);
  m.points[centre] = {{1.9, 1.9, 1.9}};
  r = WW::compute_quality(m);
  CHECK(r.inverted >= 1);
  CHECK(r.sj_min < 0);
  CHECK(r.below_0_2 >= r.inverted);
  CHECK(r.below_0_5 >= r.below_0_2);
  CHECK(std::isfinite(r.condition_max));  // over the hexes that are not inverted
  CHECK(r.condition_max > 1.0);
  std::size_t total = 0;
  for (auto c : r.sj_histogram) total += c;
  CHECK(total == 8);
  CHECK(r.sj.size() == 8);
}

TEST_CASE("validity: a 3x3x3 block is valid and conforms to its boundary", "[quality][validity]") {
  Hex_mesh m = ww_test::make_block(3, 3, 3);
  const auto s = ww_test::block_surface(m);
  REQUIRE(s.quads.size() == 54);
  auto r = WW::check_hex_mesh(m, &s);
  INFO(all_problems(r));
  CHECK(r.valid);
  CHECK(r.problems.empty());
  CHECK(r.euler_characteristic == 1);
  CHECK(r.boundary_euler_characteristic == 2);
  CHECK(r.boundary_quads == 54);
  CHECK(r.interior_faces == 3 * 3 * 2 * 3);
  CHECK(r.inverted_hexes == 0);
  CHECK(r.total() == 0);  // no defect of any kind counted
  CHECK(r.sj_min == 1.0);

  // jittered interior stays valid
  ww_test::jitter(m, 0.15, 7);
  r = WW::check_hex_mesh(m, &s);
  INFO(all_problems(r));
  CHECK(r.valid);

  // another surface does not conform
  Hex_mesh other = ww_test::make_block(3, 3, 3, 1.0, 1.0, 2.0);
  const auto s2 = ww_test::block_surface(other);
  r = WW::check_hex_mesh(m, &s2);
  CHECK_FALSE(r.valid);
  CHECK(mentions(r, "surface"));
  CHECK(r.surface_quads_missing_from_boundary > 0);
}

TEST_CASE("validity: defects are rejected and name the hexes", "[quality][validity]") {
  SECTION("flipped hex") {
    Hex_mesh m = ww_test::make_block(2, 2, 2);
    auto& h = m.hexes[5];
    h = {{h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]}};
    auto r = WW::check_hex_mesh(m);
    CHECK_FALSE(r.valid);
    CHECK(r.inverted_hexes == 1);
    CHECK(mentions(r, "hex 5 is inverted"));
    CHECK(r.inconsistently_oriented_faces == 3);
    // topologically it is still a valid complex (as for hexcheck --topology-only)
    auto t = WW::check_hex_mesh(m, nullptr, true);
    INFO(all_problems(t));
    CHECK(t.valid);
  }
  SECTION("repeated node") {
    Hex_mesh m = ww_test::make_block(2, 2, 2);
    m.hexes[3][6] = m.hexes[3][0];
    auto r = WW::check_hex_mesh(m, nullptr, true);
    CHECK_FALSE(r.valid);
    CHECK(mentions(r, "hex 3 has node"));
    CHECK(r.non_distinct_sup_cells == 1);
  }
  SECTION("two hexes sharing three nodes, not a face") {
    Hex_mesh m = one_hex(unit_cube());
    // second hex on top: shares nodes 4, 5, 6 of the first, not node 7
    const int b = static_cast<int>(m.points.size());
    m.points.push_back({{-0.2, 1.2, 1.1}});  // b: replaces 7 as corner 3
    m.points.push_back({{0, 0, 2}});         // b+1
    m.points.push_back({{1, 0, 2}});
    m.points.push_back({{1, 1, 2}});
    m.points.push_back({{0, 1, 2}});
    m.hexes.push_back({{4, 5, 6, b, b + 1, b + 2, b + 3, b + 4}});
    auto r = WW::check_hex_mesh(m, nullptr, true);
    CHECK_FALSE(r.valid);
    CHECK(mentions(r, "hex 0 and hex 1 share 3 nodes"));
    CHECK(r.non_simplicial_meets == 1);
  }
  SECTION("a face shared by three hexes") {
    Hex_mesh m = one_hex(unit_cube());
    const int b = static_cast<int>(m.points.size());
    for (int layer = 0; layer < 2; ++layer)
      for (const auto& q : {Point_3d{{0, 0, 2}}, Point_3d{{1, 0, 2}}, Point_3d{{1, 1, 2}}, Point_3d{{0, 1, 2}}})
        m.points.push_back({{q[0] + layer * 0.1, q[1], q[2] + layer}});
    m.hexes.push_back({{4, 5, 6, 7, b, b + 1, b + 2, b + 3}});
    m.hexes.push_back({{4, 5, 6, 7, b + 4, b + 5, b + 6, b + 7}});
    auto r = WW::check_hex_mesh(m, nullptr, true);
    CHECK_FALSE(r.valid);
    CHECK(mentions(r, "a face is shared by 3 hexes: 0 1 2"));
    CHECK(r.faces_in_more_than_two_hexes == 1);
  }
  SECTION("index out of range") {
    Hex_mesh m = ww_test::make_block(1, 1, 1);
    m.hexes[0][2] = 99;
    auto r = WW::check_hex_mesh(m);
    CHECK_FALSE(r.valid);
    CHECK(mentions(r, "hex 0 refers to node 99"));
  }
  SECTION("two blocks touching at an edge only are not a ball... but meet correctly") {
    Hex_mesh m = one_hex(unit_cube());
    // second cube sharing edge (5,6) (x=1, z=1) only
    const int b = static_cast<int>(m.points.size());
    for (const auto& q : {Point_3d{{2, 0, 1}}, Point_3d{{2, 1, 1}}, Point_3d{{1, 0, 2}}, Point_3d{{2, 0, 2}},
                          Point_3d{{2, 1, 2}}, Point_3d{{1, 1, 2}}})
      m.points.push_back(q);
    m.hexes.push_back({{5, b, b + 1, 6, b + 2, b + 3, b + 4, b + 5}});
    auto r = WW::check_hex_mesh(m, nullptr, true);
    CHECK_FALSE(r.valid);  // the boundary is not a manifold at the shared edge
    CHECK_FALSE(mentions(r, "share"));
    CHECK(mentions(r, "boundary edge"));
    CHECK(r.boundary_edges_not_in_two_boundary_quads > 0);
    CHECK(r.non_simplicial_meets == 0);
  }
  SECTION("empty mesh") {
    auto r = WW::check_hex_mesh(Hex_mesh());
    CHECK_FALSE(r.valid);
  }
}

TEST_CASE("writers produce every format, atomically", "[quality][io]") {
  Temp_dir tmp("ww-test-quality-io");
  Hex_mesh m = ww_test::make_block(2, 3, 2);
  ww_test::jitter(m, 0.2, 11, true);
  m.points[0][0] = 0.1 + 1e-17 * 3;  // something with many digits
  m.points[1][1] = 1.0 / 3.0;

  for (std::string ext : {".vtk", ".vtu", ".mesh", ".msh", ".VTK"}) {
    const fs::path p = tmp.dir / ("block" + ext);
    WW::Write_options o;
    o.scaled_jacobian = true;
    auto st = WW::write_hex_mesh(p.string(), m, o);
    INFO(ext << ": " << st.message);
    REQUIRE(st.ok());
    REQUIRE(fs::exists(p));
    CHECK(fs::file_size(p) > 100);
  }
  {
    const fs::path p = tmp.dir / "block.exo";
    auto st = WW::write_hex_mesh(p.string(), m);
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    INFO(st.message);
    REQUIRE(st.ok());
    std::ifstream in(p, std::ios::binary);
    char magic[3] = {0, 0, 0};
    in.read(magic, 3);
    CHECK(std::string(magic, 3) == "CDF");  // netCDF classic
    CHECK(WW::write_hex_mesh((tmp.dir / "block.e").string(), m).ok());
#else
    CHECK(st.kind == WW::Error_kind::unsupported_format);
    CHECK(st.message.find("Exodus") != std::string::npos);
    CHECK_FALSE(fs::exists(p));
#endif
  }
  CHECK(tmp.count_temporaries() == 0);

  SECTION("read back exactly (.vtk and .mesh)") {
    for (std::string ext : {".vtk", ".mesh"}) {
      auto r = WW::read_hex_mesh((tmp.dir / ("block" + ext)).string());
      INFO(ext << ": " << r.error().message);
      REQUIRE(r.ok());
      const Hex_mesh& back = r.value();
      CHECK(back.points == m.points);
      CHECK(back.hexes == m.hexes);
      if (ext == ".vtk") CHECK(back.on_surface == m.on_surface);
    }
  }
  SECTION("overwriting an existing file") {
    const fs::path p = tmp.dir / "block.vtk";
    Hex_mesh small = ww_test::make_block(1, 1, 1);
    REQUIRE(WW::write_hex_mesh(p.string(), small).ok());
    auto r = WW::read_hex_mesh(p.string());
    REQUIRE(r.ok());
    CHECK(r.value().hexes.size() == 1);
    CHECK(tmp.count_temporaries() == 0);
  }
  SECTION("unknown extension") {
    const fs::path p = tmp.dir / "block.stl";
    auto st = WW::write_hex_mesh(p.string(), m);
    CHECK(st.kind == WW::Error_kind::unsupported_format);
    CHECK(st.message.find(p.string()) != std::string::npos);
    CHECK_FALSE(fs::exists(p));
  }
  SECTION("non-existent directory: write_failed, nothing left") {
    const fs::path d = tmp.dir / "no" / "such" / "dir";
    for (std::string ext : {".vtk", ".vtu", ".mesh", ".msh"}) {
      const fs::path p = d / ("x" + ext);
      auto st = WW::write_hex_mesh(p.string(), m);
      CHECK(st.kind == WW::Error_kind::write_failed);
      CHECK(st.message.find(p.string()) != std::string::npos);
    }
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    auto st = WW::write_hex_mesh((d / "x.exo").string(), m);
    CHECK(st.kind == WW::Error_kind::write_failed);
#endif
    auto ss = WW::write_quad_surface((d / "x.off").string(), ww_test::block_surface(m));
    CHECK(ss.kind == WW::Error_kind::write_failed);
    CHECK_FALSE(fs::exists(tmp.dir / "no"));
  }
  SECTION("rename failure removes the temporary") {
    // the target is a non-empty directory: the temporary is written, the rename fails
    const fs::path p = tmp.dir / "taken.vtk";
    fs::create_directories(p / "inside");
    auto st = WW::write_hex_mesh(p.string(), m);
    CHECK(st.kind == WW::Error_kind::write_failed);
    CHECK(tmp.count_temporaries() == 0);
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    const fs::path e = tmp.dir / "taken.exo";
    fs::create_directories(e / "inside");
    CHECK(WW::write_hex_mesh(e.string(), m).kind == WW::Error_kind::write_failed);
    CHECK(tmp.count_temporaries() == 0);
#endif
  }
  SECTION("surface writer") {
    const auto s = ww_test::block_surface(m);
    for (std::string ext : {".off", ".obj", ".vtk"}) {
      const fs::path p = tmp.dir / ("surface" + ext);
      auto st = WW::write_quad_surface(p.string(), s);
      INFO(st.message);
      REQUIRE(st.ok());
      CHECK(fs::file_size(p) > 100);
    }
    std::ifstream in(tmp.dir / "surface.off");
    std::string head;
    std::size_t nv, nf;
    in >> head >> nv >> nf;
    CHECK(head == "OFF");
    CHECK(nv == s.points.size());
    CHECK(nf == s.quads.size());
    CHECK(WW::write_quad_surface((tmp.dir / "s.ply").string(), s).kind == WW::Error_kind::unsupported_format);
    CHECK(tmp.count_temporaries() == 0);
  }
}

TEST_CASE("reader errors", "[quality][io]") {
  Temp_dir tmp("ww-test-read");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(tmp.dir / name) << text;
    return (tmp.dir / name).string();
  };
  CHECK(WW::read_hex_mesh((tmp.dir / "missing.vtk").string()).error().kind == WW::Error_kind::unreadable_file);
  CHECK(WW::read_hex_mesh(write("empty.vtk", "")).error().kind == WW::Error_kind::unreadable_file);
  CHECK(WW::read_hex_mesh(write("garbage.vtk", "hello world\n")).error().kind == WW::Error_kind::unreadable_file);
  CHECK(WW::read_hex_mesh(write("x.stl", "solid")).error().kind == WW::Error_kind::unsupported_format);
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  CHECK(WW::read_hex_mesh(write("trunc.vtk", head + "POINTS 8 double\n0 0 0 1 0 0\n")).error().kind ==
        WW::Error_kind::unreadable_file);
  std::string pts = "POINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n";
  CHECK(WW::read_hex_mesh(write("tet.vtk", head + pts + "CELLS 1 5\n4 0 1 2 4\nCELL_TYPES 1\n10\n"))
            .error()
            .kind == WW::Error_kind::unsupported_format);
  CHECK(WW::read_hex_mesh(write("oor.vtk", head + pts + "CELLS 1 9\n8 0 1 2 3 4 5 6 8\nCELL_TYPES 1\n12\n"))
            .error()
            .kind == WW::Error_kind::index_out_of_range);
  auto nan = WW::read_hex_mesh(write("nan.vtk", head + "POINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 nan 1 1 0 1 1\n"
                                                       "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n"));
  CHECK(nan.error().kind == WW::Error_kind::non_finite_coordinate);
  // VTK 5.1 layout (what VTK 9 writes by default)
  auto v51 = WW::read_hex_mesh(write("v51.vtk", "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n" + pts +
                                                    "METADATA\nINFORMATION 0\n\nCELLS 2 8\nOFFSETS vtktypeint64\n0 8\n"
                                                    "CONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n"));
  INFO(v51.error().message);
  REQUIRE(v51.ok());
  CHECK(v51.value().hexes.size() == 1);
  CHECK(v51.value().hexes[0][7] == 7);
  CHECK(WW::read_hex_mesh(write("bad.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n")).error().kind ==
        WW::Error_kind::unreadable_file);
  auto med = WW::read_hex_mesh(write("ok.mesh", "MeshVersionFormatted 1\n# comment\nDimension\n3\nVertices\n8\n"
                                                "0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n"
                                                "Quadrilaterals\n1\n1 2 3 4 0\nHexahedra\n1\n1 2 3 4 5 6 7 8 0\nEnd\n"));
  INFO(med.error().message);
  REQUIRE(med.ok());
  CHECK(WW::check_hex_mesh(med.value()).valid);
}

// ---------------------------------------------------------------------------
// Blocks (Hex_mesh::block) in every writer and in the reader

namespace {

/// `a` followed by `b` shifted by `dx` along x; block 1 for a's hexes, 2 for b's
Hex_mesh two_blocks(const Hex_mesh& a, const Hex_mesh& b, double dx) {
  Hex_mesh m = a;
  const int off = static_cast<int>(a.points.size());
  for (auto p : b.points) {
    p[0] += dx;
    m.points.push_back(p);
  }
  m.on_surface.insert(m.on_surface.end(), b.on_surface.begin(), b.on_surface.end());
  for (auto h : b.hexes) {
    for (int& v : h) v += off;
    m.hexes.push_back(h);
  }
  m.block.assign(a.hexes.size(), 1);
  m.block.resize(m.hexes.size(), 2);
  return m;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

/// What a Gmsh 4.1 ASCII file says, read here independently of the writer.
struct Gmsh_file {
  std::map<int, std::string> physical_names;          // volume physical tag -> name
  std::map<int, std::vector<int>> entity_physicals;   // volume entity tag -> its physical tags
  std::map<long, Point_3d> nodes;                     // node tag -> coordinates
  std::map<long, int> node_entity;                    // node tag -> entity it is classified on
  std::vector<int> element_block_entities;            // entity of each element block, in file order
  std::map<long, std::pair<int, std::array<long, 8>>> elements;  // element tag -> (entity, nodes)
  std::vector<long> element_order;                    // element tags in file order
  std::size_t declared_elements = 0, declared_nodes = 0;
};

Gmsh_file read_gmsh41(const fs::path& p) {
  Gmsh_file g;
  std::ifstream in(p);
  std::string t;
  while (in >> t) {
    if (t == "$PhysicalNames") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        int dim, tag;
        std::string name;
        in >> dim >> tag >> name;
        if (dim == 3) g.physical_names[tag] = name;
      }
    } else if (t == "$Entities") {
      std::size_t np, nc, ns, nv;
      in >> np >> nc >> ns >> nv;
      REQUIRE(np + nc + ns == 0);
      for (std::size_t i = 0; i < nv; ++i) {
        int tag, nphys, nbound;
        double box[6];
        in >> tag;
        for (double& x : box) in >> x;
        in >> nphys;
        std::vector<int> phys(static_cast<std::size_t>(nphys));
        for (int& x : phys) in >> x;
        in >> nbound;
        for (int k = 0; k < nbound; ++k) {
          int b;
          in >> b;
        }
        g.entity_physicals[tag] = phys;
      }
    } else if (t == "$Nodes") {
      std::size_t nb, lo, hi;
      in >> nb >> g.declared_nodes >> lo >> hi;
      for (std::size_t b = 0; b < nb; ++b) {
        int dim, tag, param;
        std::size_t n;
        in >> dim >> tag >> param >> n;
        std::vector<long> tags(n);
        for (long& x : tags) in >> x;
        for (long x : tags) {
          Point_3d q;
          in >> q[0] >> q[1] >> q[2];
          CHECK(g.nodes.count(x) == 0);
          g.nodes[x] = q;
          g.node_entity[x] = tag;
        }
      }
    } else if (t == "$Elements") {
      std::size_t nb, lo, hi;
      in >> nb >> g.declared_elements >> lo >> hi;
      for (std::size_t b = 0; b < nb; ++b) {
        int dim, tag, type;
        std::size_t n;
        in >> dim >> tag >> type >> n;
        CHECK(dim == 3);
        CHECK(type == 5);
        g.element_block_entities.push_back(tag);
        for (std::size_t i = 0; i < n; ++i) {
          long e;
          std::array<long, 8> c;
          in >> e;
          for (long& x : c) in >> x;
          CHECK(g.elements.count(e) == 0);
          g.elements[e] = {tag, c};
          g.element_order.push_back(e);
        }
      }
    }
  }
  return g;
}

/// checks that the Gmsh file `p` holds `m` with its blocks
void check_gmsh_blocks(const fs::path& p, const Hex_mesh& m) {
  const Gmsh_file g = read_gmsh41(p);
  std::vector<int> ids(m.block);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  CHECK(g.element_block_entities == ids);  // one element block per block, increasing
  REQUIRE(g.physical_names.size() == ids.size());
  REQUIRE(g.entity_physicals.size() == ids.size());
  for (int b : ids) {
    CHECK(g.physical_names.at(b) == "\"block_" + std::to_string(b) + "\"");
    CHECK(g.entity_physicals.at(b) == std::vector<int>{b});
  }
  REQUIRE(g.declared_nodes == m.points.size());
  REQUIRE(g.nodes.size() == m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    REQUIRE(g.nodes.count(static_cast<long>(i + 1)) == 1);
    CHECK(g.nodes.at(static_cast<long>(i + 1)) == m.points[i]);
  }
  REQUIRE(g.declared_elements == m.hexes.size());
  REQUIRE(g.elements.size() == m.hexes.size());
  for (std::size_t h = 0; h < m.hexes.size(); ++h) {
    const long tag = static_cast<long>(h + 1);
    REQUIRE(g.elements.count(tag) == 1);
    const auto& e = g.elements.at(tag);
    CHECK(e.first == m.block[h]);
    for (int k = 0; k < 8; ++k) CHECK(e.second[k] == m.hexes[h][k] + 1);
  }
  // within a block, mesh order; each node on the entity of the smallest block using it
  std::vector<long> expected_order;
  for (int b : ids)
    for (std::size_t h = 0; h < m.hexes.size(); ++h)
      if (m.block[h] == b) expected_order.push_back(static_cast<long>(h + 1));
  CHECK(g.element_order == expected_order);
  std::vector<int> smallest(m.points.size(), ids.empty() ? 1 : ids.front());
  std::vector<char> seen(m.points.size(), 0);
  for (int b : ids)
    for (std::size_t h = 0; h < m.hexes.size(); ++h)
      if (m.block[h] == b)
        for (int v : m.hexes[h])
          if (!seen[static_cast<std::size_t>(v)]) {
            seen[static_cast<std::size_t>(v)] = 1;
            smallest[static_cast<std::size_t>(v)] = b;
          }
  for (std::size_t i = 0; i < m.points.size(); ++i)
    CHECK(g.node_entity.at(static_cast<long>(i + 1)) == smallest[i]);
}

#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
/// checks with libexodus that the Exodus file `p` holds `m`: element blocks
/// of ids the block ids (or one block of id 1 without blocks), in increasing
/// order, named "block_<id>", the hexes grouped by block in mesh order, and
/// the element number map giving the mesh index + 1
void check_exodus_blocks(const fs::path& p, const Hex_mesh& m) {
  int cpu_ws = static_cast<int>(sizeof(double)), io_ws = 0;
  float version = 0;
  const int exoid = ex_open(p.string().c_str(), EX_READ, &cpu_ws, &io_ws, &version);
  REQUIRE(exoid >= 0);
  char title[MAX_LINE_LENGTH + 1] = {0};
  int dim = 0, nn = 0, ne = 0, nb = 0, nns = 0, nss = 0;
  REQUIRE(ex_get_init(exoid, title, &dim, &nn, &ne, &nb, &nns, &nss) >= 0);
  CHECK(dim == 3);
  CHECK(static_cast<std::size_t>(nn) == m.points.size());
  CHECK(static_cast<std::size_t>(ne) == m.hexes.size());
  std::vector<int> ids(m.block);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (m.block.empty()) ids = {1};
  REQUIRE(static_cast<std::size_t>(nb) == ids.size());
  std::vector<int> file_ids(ids.size());
  REQUIRE(ex_get_ids(exoid, EX_ELEM_BLOCK, file_ids.data()) >= 0);
  CHECK(file_ids == ids);
  std::vector<std::vector<char>> buf(ids.size(), std::vector<char>(256, 0));
  std::vector<char*> names;
  for (auto& b : buf) names.push_back(b.data());
  REQUIRE(ex_get_names(exoid, EX_ELEM_BLOCK, names.data()) >= 0);
  std::vector<long> order;  // mesh index of each file element
  for (std::size_t k = 0; k < ids.size(); ++k) {
    CHECK(std::string(names[k]) == (m.block.empty() ? std::string() : "block_" + std::to_string(ids[k])));
    char type[MAX_STR_LENGTH + 1] = {0};
    int n = 0, npe = 0, nedge = 0, nface = 0, nattr = 0;
    REQUIRE(ex_get_block(exoid, EX_ELEM_BLOCK, ids[k], type, &n, &npe, &nedge, &nface, &nattr) >= 0);
    CHECK(std::string(type) == "HEX8");
    CHECK(npe == 8);
    std::vector<int> conn(8 * static_cast<std::size_t>(n));
    REQUIRE(ex_get_conn(exoid, EX_ELEM_BLOCK, ids[k], conn.data(), nullptr, nullptr) >= 0);
    std::size_t e = 0;
    for (std::size_t h = 0; h < m.hexes.size(); ++h) {
      if (!m.block.empty() && m.block[h] != ids[k]) continue;
      REQUIRE(e < static_cast<std::size_t>(n));
      for (int c = 0; c < 8; ++c) CHECK(conn[8 * e + c] == m.hexes[h][c] + 1);
      order.push_back(static_cast<long>(h + 1));
      ++e;
    }
    CHECK(e == static_cast<std::size_t>(n));
  }
  std::vector<int> map(m.hexes.size());
  REQUIRE(ex_get_id_map(exoid, EX_ELEM_MAP, map.data()) >= 0);  // 1..n when there is none
  CHECK(std::vector<long>(map.begin(), map.end()) == order);
  std::vector<double> x(m.points.size()), y(m.points.size()), z(m.points.size());
  REQUIRE(ex_get_coord(exoid, x.data(), y.data(), z.data()) >= 0);
  for (std::size_t i = 0; i < m.points.size(); ++i) CHECK((Point_3d{{x[i], y[i], z[i]}}) == m.points[i]);
  ex_close(exoid);
}
#endif

// The files the writers gave before blocks existed (hex_mesh_convert built
// from the code of that time, on the mesh of `small_mesh()`): without blocks
// they must not change by a byte.
const char* const expected_vtk = R"(# vtk DataFile Version 3.0
hex mesh written by Whisker weaving
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 12 double
0.10000000000000003 0 0
1 0.33333333333333331 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
0 0 2
1 0 2
0 1 2
1 1 2
CELLS 2 18
8 0 1 3 2 4 5 7 6
8 4 5 7 6 8 9 11 10
CELL_TYPES 2
12
12
POINT_DATA 12
SCALARS on_surface int 1
LOOKUP_TABLE default
1
1
1
1
1
1
1
1
1
1
1
1
)";
const char* const expected_vtk_sj = R"(# vtk DataFile Version 3.0
hex mesh written by Whisker weaving
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 12 double
0.10000000000000003 0 0
1 0.33333333333333331 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
0 0 2
1 0 2
0 1 2
1 1 2
CELLS 2 18
8 0 1 3 2 4 5 7 6
8 4 5 7 6 8 9 11 10
CELL_TYPES 2
12
12
CELL_DATA 2
SCALARS scaled_jacobian double 1
LOOKUP_TABLE default
0.88962658706614517
1
POINT_DATA 12
SCALARS on_surface int 1
LOOKUP_TABLE default
1
1
1
1
1
1
1
1
1
1
1
1
)";
const char* const expected_vtu = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid>
<Piece NumberOfPoints="12" NumberOfCells="2">
<PointData Scalars="on_surface">
<DataArray type="Int32" Name="on_surface" format="ascii">
1
1
1
1
1
1
1
1
1
1
1
1
</DataArray>
</PointData>
<Points>
<DataArray type="Float64" NumberOfComponents="3" format="ascii">
0.10000000000000003 0 0
1 0.33333333333333331 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
0 0 2
1 0 2
0 1 2
1 1 2
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">
0 1 3 2 4 5 7 6
4 5 7 6 8 9 11 10
</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">
8
16
</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">
12
12
</DataArray>
</Cells>
</Piece>
</UnstructuredGrid>
</VTKFile>
)";
const char* const expected_vtu_sj = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid>
<Piece NumberOfPoints="12" NumberOfCells="2">
<PointData Scalars="on_surface">
<DataArray type="Int32" Name="on_surface" format="ascii">
1
1
1
1
1
1
1
1
1
1
1
1
</DataArray>
</PointData>
<CellData Scalars="scaled_jacobian">
<DataArray type="Float64" Name="scaled_jacobian" format="ascii">
0.88962658706614517
1
</DataArray>
</CellData>
<Points>
<DataArray type="Float64" NumberOfComponents="3" format="ascii">
0.10000000000000003 0 0
1 0.33333333333333331 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
0 0 2
1 0 2
0 1 2
1 1 2
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="ascii">
0 1 3 2 4 5 7 6
4 5 7 6 8 9 11 10
</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">
8
16
</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">
12
12
</DataArray>
</Cells>
</Piece>
</UnstructuredGrid>
</VTKFile>
)";
const char* const expected_mesh = R"(MeshVersionFormatted 2
Dimension 3
Vertices
12
0.10000000000000003 0 0 1
1 0.33333333333333331 0 1
0 1 0 1
1 1 0 1
0 0 1 1
1 0 1 1
0 1 1 1
1 1 1 1
0 0 2 1
1 0 2 1
0 1 2 1
1 1 2 1
Hexahedra
2
1 2 4 3 5 6 8 7 0
5 6 8 7 9 10 12 11 0
End
)";
const char* const expected_msh = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 0 1
1 0 0 0 1 1 2 0 0
$EndEntities
$Nodes
1 12 1 12
3 1 0 12
1
2
3
4
5
6
7
8
9
10
11
12
0.10000000000000003 0 0
1 0.33333333333333331 0
0 1 0
1 1 0
0 0 1
1 0 1
0 1 1
1 1 1
0 0 2
1 0 2
0 1 2
1 1 2
$EndNodes
$Elements
1 2 1 2
3 1 5 2
1 1 2 4 3 5 6 8 7
2 5 6 8 7 9 10 12 11
$EndElements
)";

// with scaled_jacobian: the same, followed by its $ElementData (issue 25)
const std::string expected_msh_sj = std::string(expected_msh) + R"($ElementData
1
"scaled_jacobian"
1
0
3
0
1
2
1 0.88962658706614517
2 1
$EndElementData
)";

/// a 1 x 1 x 2 block with a few many-digit coordinates (all nodes on the surface)
Hex_mesh small_mesh() {
  Hex_mesh m = ww_test::make_block(1, 1, 2);
  m.points[0][0] = 0.1 + 1e-17 * 3;
  m.points[1][1] = 1.0 / 3.0;
  return m;
}

}  // namespace

TEST_CASE("blocks: every writer carries Hex_mesh::block, the reader reads it back", "[quality][io][blocks]") {
  Temp_dir tmp("ww-test-blocks");
  Hex_mesh a = ww_test::make_block(2, 2, 1), b = ww_test::make_block(1, 2, 3, 0.5, 1.0 / 3.0, 0.25);
  ww_test::jitter(b, 0.05, 3, true);
  const Hex_mesh m = two_blocks(a, b, 5.0);
  REQUIRE(m.hexes.size() == 10);
  REQUIRE(m.block == std::vector<int>({1, 1, 1, 1, 2, 2, 2, 2, 2, 2}));

  for (bool sj : {false, true}) {
    INFO("scaled_jacobian " << sj);
    WW::Write_options o;
    o.scaled_jacobian = sj;
    const std::string tag = sj ? "-sj" : "";
    for (std::string ext : {".vtk", ".vtu", ".mesh", ".msh"}) {
      auto st = WW::write_hex_mesh((tmp.dir / ("two" + tag + ext)).string(), m, o);
      INFO(ext << ": " << st.message);
      REQUIRE(st.ok());
    }
    // read back: .vtk (cell data `block`) and .mesh (references)
    for (std::string ext : {".vtk", ".mesh"}) {
      auto r = WW::read_hex_mesh((tmp.dir / ("two" + tag + ext)).string());
      INFO(ext << ": " << r.error().message);
      REQUIRE(r.ok());
      CHECK(r.value().points == m.points);
      CHECK(r.value().hexes == m.hexes);
      CHECK(r.value().block == m.block);
      if (ext == ".vtk") CHECK(r.value().on_surface == m.on_surface);
    }
    // .vtk: one CELL_DATA section holding both arrays
    const std::string vtk = file_text(tmp.dir / ("two" + tag + ".vtk"));
    CHECK(count_of(vtk, "CELL_DATA") == 1);
    CHECK(count_of(vtk, "CELL_DATA 10\n") == 1);
    CHECK(count_of(vtk, "FIELD FieldData 1\nblock 1 10 int\n1\n1\n1\n1\n2\n2\n2\n2\n2\n2\nPOINT_DATA") == 1);
    CHECK(count_of(vtk, "SCALARS scaled_jacobian double 1") == (sj ? 1u : 0u));
    if (sj) CHECK(vtk.find("SCALARS scaled_jacobian") < vtk.find("FIELD FieldData"));
    // .vtu: Int32 `block` in the one CellData
    const std::string vtu = file_text(tmp.dir / ("two" + tag + ".vtu"));
    CHECK(count_of(vtu, "<CellData") == 1);
    CHECK(count_of(vtu, sj ? "<CellData Scalars=\"scaled_jacobian\">\n" : "<CellData>\n") == 1);
    CHECK(count_of(vtu, "<DataArray type=\"Int32\" Name=\"block\" format=\"ascii\">\n1\n1\n1\n1\n2\n2\n2\n2\n2\n2\n"
                        "</DataArray>\n</CellData>\n") == 1);
    CHECK(count_of(vtu, "Name=\"scaled_jacobian\"") == (sj ? 1u : 0u));
    // .msh: entities, physical groups and element blocks per block
    check_gmsh_blocks(tmp.dir / ("two" + tag + ".msh"), m);
  }
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
  {
    const fs::path p = tmp.dir / "two.exo";
    auto st = WW::write_hex_mesh(p.string(), m);
    INFO(st.message);
    REQUIRE(st.ok());
    check_exodus_blocks(p, m);
  }
#endif
  CHECK(tmp.count_temporaries() == 0);

  SECTION("block ids not 1..n, blocks sharing nodes, hexes of a block not contiguous") {
    Hex_mesh s = ww_test::make_block(3, 2, 2);
    s.block.resize(s.hexes.size());
    for (std::size_t h = 0; h < s.hexes.size(); ++h) s.block[h] = h % 3 == 1 ? 2 : (h % 3 == 2 ? 9 : 5);
    for (std::string ext : {".vtk", ".vtu", ".mesh", ".msh"})
      REQUIRE(WW::write_hex_mesh((tmp.dir / ("shared" + ext)).string(), s).ok());
    for (std::string ext : {".vtk", ".mesh"}) {
      auto r = WW::read_hex_mesh((tmp.dir / ("shared" + ext)).string());
      REQUIRE(r.ok());
      CHECK(r.value().hexes == s.hexes);
      CHECK(r.value().block == s.block);
    }
    check_gmsh_blocks(tmp.dir / "shared.msh", s);
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    REQUIRE(WW::write_hex_mesh((tmp.dir / "shared.e").string(), s).ok());
    check_exodus_blocks(tmp.dir / "shared.e", s);
#endif
  }
  SECTION("all hexes in block 1 is not the same as no blocks") {
    Hex_mesh one = ww_test::make_block(1, 1, 2);
    one.block.assign(one.hexes.size(), 1);
    REQUIRE(WW::write_hex_mesh((tmp.dir / "one.vtk").string(), one).ok());
    REQUIRE(WW::write_hex_mesh((tmp.dir / "one.mesh").string(), one).ok());
    CHECK(count_of(file_text(tmp.dir / "one.vtk"), "block 1 2 int") == 1);
    CHECK(WW::read_hex_mesh((tmp.dir / "one.vtk").string()).value().block == one.block);
    CHECK(WW::read_hex_mesh((tmp.dir / "one.mesh").string()).value().block == one.block);
  }
  SECTION("a block array of the wrong size or with ids < 1 is refused, nothing written") {
    Hex_mesh bad = m;
    bad.block.pop_back();
    Hex_mesh zero = m;
    zero.block[3] = 0;
    std::vector<std::string> exts = {".vtk", ".vtu", ".mesh", ".msh"};
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    exts.push_back(".exo");
#endif
    for (const std::string& ext : exts) {
      const fs::path p = tmp.dir / ("bad" + ext);
      auto st = WW::write_hex_mesh(p.string(), bad);
      INFO(ext << ": " << st.message);
      CHECK(st.kind == WW::Error_kind::write_failed);
      CHECK(st.message.find("9 entries for 10 hexes") != std::string::npos);
      CHECK(st.message.find(p.string()) != std::string::npos);
      auto sz = WW::write_hex_mesh(p.string(), zero);
      CHECK(sz.kind == WW::Error_kind::write_failed);
      CHECK(sz.message.find("hex 3 has block 0") != std::string::npos);
      CHECK_FALSE(fs::exists(p));
    }
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
    CHECK(WW::write_exodus((tmp.dir / "bad2.exo").string(), zero).kind == WW::Error_kind::write_failed);
    CHECK_FALSE(fs::exists(tmp.dir / "bad2.exo"));
#endif
    CHECK(tmp.count_temporaries() == 0);
  }
}

TEST_CASE("blocks: without blocks the files are byte for byte what they were", "[quality][io][blocks]") {
  Temp_dir tmp("ww-test-noblocks");
  const Hex_mesh m = small_mesh();
  REQUIRE(m.block.empty());
  struct Case {
    const char* ext;
    bool sj;
    const char* expected;
  };
  for (const Case& c : {Case{".vtk", false, expected_vtk}, Case{".vtk", true, expected_vtk_sj},
                        Case{".vtu", false, expected_vtu}, Case{".vtu", true, expected_vtu_sj},
                        Case{".mesh", false, expected_mesh}, Case{".mesh", true, expected_mesh},
                        Case{".msh", false, expected_msh}, Case{".msh", true, expected_msh_sj.c_str()}}) {
    INFO(c.ext << " scaled_jacobian " << c.sj);
    WW::Write_options o;
    o.scaled_jacobian = c.sj;
    const fs::path p = tmp.dir / (std::string("small") + (c.sj ? "-sj" : "") + c.ext);
    REQUIRE(WW::write_hex_mesh(p.string(), m, o).ok());
    const std::string text = file_text(p);
    CHECK(text == c.expected);
    CHECK(text.find("block") == std::string::npos);
    auto r = WW::read_hex_mesh(p.string());
    if (std::string(c.ext) == ".vtk" || std::string(c.ext) == ".mesh") {
      REQUIRE(r.ok());
      CHECK(r.value().block.empty());  // references 0: no blocks
    }
  }
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
  REQUIRE(WW::write_hex_mesh((tmp.dir / "small.exo").string(), m).ok());
  check_exodus_blocks(tmp.dir / "small.exo", m);  // one unnamed block of id 1, mesh order
#endif
}

TEST_CASE("blocks: the reader takes them from VTK cell data and MEDIT references", "[quality][io][blocks]") {
  Temp_dir tmp("ww-test-read-blocks");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(tmp.dir / name) << text;
    return (tmp.dir / name).string();
  };
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const std::string pts =
      "POINTS 12 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1 0 0 2 1 0 2 1 1 2 0 1 2\n";
  const std::string cells = "CELLS 2 18\n8 0 1 2 3 4 5 6 7\n8 4 5 6 7 8 9 10 11\nCELL_TYPES 2\n12 12\n";
  auto blocks = [&](const std::string& name, const std::string& cell_data) {
    auto r = WW::read_hex_mesh(write(name, head + pts + cells + cell_data));
    INFO(name << ": " << r.error().message);
    return r;
  };
  SECTION("SCALARS, with or without the number of components, of any numeric type") {
    CHECK(blocks("s1.vtk", "CELL_DATA 2\nSCALARS block int 1\nLOOKUP_TABLE default\n3 1\n").value().block ==
          std::vector<int>({3, 1}));
    CHECK(blocks("s2.vtk", "CELL_DATA 2\nSCALARS block float\nLOOKUP_TABLE default\n2.0 7\n").value().block ==
          std::vector<int>({2, 7}));
    // after another array, and with point data after it
    CHECK(blocks("s3.vtk", "CELL_DATA 2\nSCALARS q double 1\nLOOKUP_TABLE default\n0.5 0.25\n"
                           "SCALARS block int 1\nLOOKUP_TABLE default\n1 2\nPOINT_DATA 12\n"
                           "SCALARS on_surface int 1\nLOOKUP_TABLE default\n1 1 1 1 0 0 0 0 1 1 1 1\n")
              .value()
              .block == std::vector<int>({1, 2}));
    // `block` in the point data is not the hexes' block
    CHECK(blocks("s4.vtk", "POINT_DATA 12\nSCALARS block int 1\nLOOKUP_TABLE default\n1 1 1 1 1 1 1 1 2 2 2 2\n")
              .value()
              .block.empty());
  }
  SECTION("FIELD arrays, as VTK 9 writes them (METADATA included)") {
    CHECK(blocks("f1.vtk", "CELL_DATA 2\nFIELD FieldData 1\nblock 1 2 int\n1 2\n").value().block ==
          std::vector<int>({1, 2}));
    auto f2 = blocks("f2.vtk", "CELL_DATA 2\nFIELD FieldData 3\nvec 3 2 double\n1 2 3 4 5 6\n"
                               "METADATA\nCOMPONENT_NAMES\nX\nY\nZ\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION "
                               "vtkDataArray\nDATA 2 3.7 8.8\n\nnone 0 2 int\nblock 1 2 vtktypeint64\n4 4\n"
                               "METADATA\nINFORMATION 0\n\nPOINT_DATA 12\n");
    REQUIRE(f2.ok());
    CHECK(f2.value().block == std::vector<int>({4, 4}));
    // the VTK 5.1 layout
    auto v51 = WW::read_hex_mesh(write(
        "f3.vtk", "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n" + pts +
                      "CELLS 3 16\nOFFSETS vtktypeint64\n0 8 16\nCONNECTIVITY vtktypeint64\n0 1 2 3 4 5 6 7\n"
                      "4 5 6 7 8 9 10 11\nCELL_TYPES 2\n12\n12\n\nCELL_DATA 2\nFIELD FieldData 1\nblock 1 2 int\n"
                      "1 2 \n"));
    INFO(v51.error().message);
    REQUIRE(v51.ok());
    CHECK(v51.value().block == std::vector<int>({1, 2}));
  }
  SECTION("bad block arrays are errors naming the file") {
    for (const std::string& cd :
         {std::string("CELL_DATA 2\nSCALARS block int 1\nLOOKUP_TABLE default\n1 0\n"),
          std::string("CELL_DATA 2\nSCALARS block double 1\nLOOKUP_TABLE default\n1 1.5\n"),
          std::string("CELL_DATA 2\nSCALARS block double 1\nLOOKUP_TABLE default\n1 -2\n"),
          std::string("CELL_DATA 2\nSCALARS block double 1\nLOOKUP_TABLE default\n1 1e10\n"),
          std::string("CELL_DATA 2\nSCALARS block int 2\nLOOKUP_TABLE default\n1 1 1 1\n"),
          std::string("CELL_DATA 2\nSCALARS block int 1\nLOOKUP_TABLE default\n1\n"),
          std::string("CELL_DATA 2\nFIELD FieldData 1\nblock 1 3 int\n1 1 1\n"),
          std::string("CELL_DATA 2\nFIELD FieldData 1\nblock 1 2 int\n1\n"),
          std::string("CELL_DATA 2\nFIELD FieldData 2\nx 1 99999999999999 int\n1 1\nblock 1 2 int\n1 1\n"),
          std::string("CELL_DATA 2\nFIELD FieldData 1\nx 4611686018427387904 8 int\n1 1\n"),
          std::string("CELL_DATA 2\nSCALARS block int 1\nLOOKUP_TABLE default\n1 x\n")}) {
      const std::string path = write("bad.vtk", head + pts + cells + cd);
      auto r = WW::read_hex_mesh(path);
      INFO(cd << " -> " << (r.ok() ? std::string("ok") : r.error().message));
      REQUIRE_FALSE(r.ok());
      CHECK(r.error().kind == WW::Error_kind::unreadable_file);
      CHECK(r.error().message.find(path) != std::string::npos);
    }
  }
  SECTION("MEDIT references are the blocks when all of them are >= 1") {
    const std::string v = "MeshVersionFormatted 2\nDimension 3\nVertices\n12\n0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n"
                          "0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n0 0 2 0\n1 0 2 0\n1 1 2 0\n0 1 2 0\n";
    auto medit = [&](const std::string& name, const std::string& r0, const std::string& r1) {
      auto r = WW::read_hex_mesh(write(name, v + "Hexahedra\n2\n1 2 3 4 5 6 7 8 " + r0 + "\n5 6 7 8 9 10 11 12 " + r1 +
                                                 "\nEnd\n"));
      INFO(r.error().message);
      REQUIRE(r.ok());
      return r.value().block;
    };
    CHECK(medit("r1.mesh", "3", "1") == std::vector<int>({3, 1}));
    CHECK(medit("r2.mesh", "0", "0").empty());   // what write_hex_mesh() writes without blocks
    CHECK(medit("r3.mesh", "0", "2").empty());   // 0 is no block id: the references are not blocks
    CHECK(medit("r4.mesh", "2", "-1").empty());
    CHECK(medit("r5.mesh", "2", "99999999999").empty());  // beyond int
  }
}
