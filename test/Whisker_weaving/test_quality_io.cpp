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

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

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

struct Temp_dir {
  fs::path dir;
  explicit Temp_dir(const std::string& name) {
    std::random_device rd;
    dir = fs::temp_directory_path() / (name + "-" + std::to_string(rd()));
    fs::create_directories(dir);
  }
  ~Temp_dir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::size_t count_temporaries() const {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.path().filename().string().find(".ww-tmp-") != std::string::npos) ++n;
    return n;
  }
};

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
