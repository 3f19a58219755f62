// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Cell data ("fields") in every hex mesh format that carries them (issue 25):
// scaled_jacobian, condition, block and origin in .vtk, .vtu and .msh
// (Gmsh $ElementData), and in Exodus II the element blocks, the boundary
// side set and node set, the interface side sets and the element variables.
// The files are read back here by small parsers written apart from the
// writers (and Exodus by libexodus itself).

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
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
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace WW = CGAL::Whisker_weaving;
using WW::Hex_mesh;
using WW::Point_3d;

namespace {

using ww_test::Temp_dir;

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// A 2x2x2 grid of unit hexes with the centre node moved (so that the eight
/// hexes have different qualities), block 1 for x < 1 and block 3 for x > 1
/// (hexes of a block not contiguous in mesh order), and origins 1..5 in turn.
Hex_mesh grid_mesh() {
  Hex_mesh m = ww_test::make_block(2, 2, 2);
  const std::size_t centre = static_cast<std::size_t>(ww_test::block_node(2, 2, 1, 1, 1));
  m.points[centre] = Point_3d{{1.2, 0.9, 1.1}};
  m.block.resize(m.hexes.size());
  m.origin.resize(m.hexes.size());
  for (std::size_t h = 0; h < m.hexes.size(); ++h) {
    m.block[h] = h % 2 == 0 ? 1 : 3;  // make_block: x fastest
    m.origin[h] = static_cast<std::uint8_t>(h % 5 + 1);
  }
  return m;
}

/// a mirrored (inverted) unit cube and a good one beside it
Hex_mesh inverted_mesh() {
  Hex_mesh m = ww_test::make_block(2, 1, 1);
  for (Point_3d& p : m.points)
    if (p[0] < 0.5) p[0] = 1.5;  // the first hex is now mirrored
  return m;
}

/// the number after `pos` in `text`, moving `pos` past it
double number_at(const std::string& text, std::size_t& pos) {
  while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
  const std::size_t b = pos;
  while (pos < text.size() && !std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
  const std::string t = text.substr(b, pos - b);
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  REQUIRE(!t.empty());
  REQUIRE(*end == '\0');
  return v;
}

/// legacy VTK: the cell data arrays (SCALARS and FIELD arrays) and their types
struct Vtk_cell_data {
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, std::string> types;
  std::string scalars;  // the name of the SCALARS array
};

Vtk_cell_data read_vtk_cell_data(const std::string& text) {
  Vtk_cell_data r;
  const std::size_t cd = text.find("CELL_DATA ");
  if (cd == std::string::npos) return r;
  std::size_t pos = cd + 10;
  const std::size_t n = static_cast<std::size_t>(number_at(text, pos));
  std::istringstream in(text.substr(pos));
  std::string t;
  while (in >> t) {
    if (t == "POINT_DATA") break;
    if (t == "SCALARS") {
      std::string name, type, lut, table;
      int comps = 0;
      in >> name >> type >> comps >> lut >> table;
      CHECK(comps == 1);
      CHECK(lut == "LOOKUP_TABLE");
      r.scalars = name;
      r.types[name] = type;
      auto& a = r.arrays[name];
      a.resize(n);
      for (double& v : a) in >> v;
    } else if (t == "FIELD") {
      std::string fname;
      std::size_t k = 0;
      in >> fname >> k;
      for (std::size_t i = 0; i < k; ++i) {
        std::string name, type;
        std::size_t comps = 0, tuples = 0;
        in >> name >> comps >> tuples >> type;
        CHECK(comps == 1);
        CHECK(tuples == n);
        r.types[name] = type;
        auto& a = r.arrays[name];
        a.resize(tuples);
        for (double& v : a) in >> v;
      }
    }
  }
  REQUIRE((in.good() || in.eof()));
  return r;
}

/// VTU: the values of `<DataArray type=... Name="name">` inside `<CellData>`
struct Vtu_cell_data {
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, std::string> types;
  std::string scalars;
};

Vtu_cell_data read_vtu_cell_data(const std::string& text) {
  Vtu_cell_data r;
  const std::size_t b = text.find("<CellData");
  if (b == std::string::npos) return r;
  const std::size_t e = text.find("</CellData>", b);
  REQUIRE(e != std::string::npos);
  const std::string head = text.substr(b, text.find('>', b) - b);
  const std::size_t s = head.find("Scalars=\"");
  if (s != std::string::npos) r.scalars = head.substr(s + 9, head.find('"', s + 9) - s - 9);
  for (std::size_t p = text.find("<DataArray", b); p < e; p = text.find("<DataArray", p + 1)) {
    const std::size_t close = text.find('>', p);
    const std::string tag = text.substr(p, close - p);
    auto attr = [&](const std::string& a) {
      const std::size_t q = tag.find(a + "=\"");
      REQUIRE(q != std::string::npos);
      return tag.substr(q + a.size() + 2, tag.find('"', q + a.size() + 2) - q - a.size() - 2);
    };
    const std::string name = attr("Name");
    r.types[name] = attr("type");
    const std::size_t end = text.find("</DataArray>", close);
    std::istringstream in(text.substr(close + 1, end - close - 1));
    double v;
    while (in >> v) r.arrays[name].push_back(v);
    CHECK(in.eof());
  }
  return r;
}

/// Gmsh 4.1: per $ElementData, its name, tags and values by element tag;
/// and the element tags in the order of $Elements
struct Msh_element_data {
  std::map<std::string, std::map<long, double>> fields;
  std::map<std::string, std::vector<long>> row_order;
  std::map<std::string, std::vector<double>> real_tags;
  std::map<std::string, std::vector<long>> int_tags;
  std::vector<long> element_order;
  std::vector<std::string> names;  // in file order
};

Msh_element_data read_msh_element_data(const std::string& text) {
  Msh_element_data r;
  std::istringstream in(text);
  std::string t;
  while (in >> t) {
    if (t == "$Elements") {
      std::size_t nb, n, lo, hi;
      in >> nb >> n >> lo >> hi;
      for (std::size_t b = 0; b < nb; ++b) {
        int dim, tag, type;
        std::size_t k;
        in >> dim >> tag >> type >> k;
        REQUIRE(type == 5);
        for (std::size_t i = 0; i < k; ++i) {
          long e, v;
          in >> e;
          for (int c = 0; c < 8; ++c) in >> v;
          r.element_order.push_back(e);
        }
      }
    } else if (t == "$ElementData") {
      int ns = 0, nr = 0, ni = 0;
      in >> ns;
      REQUIRE(ns == 1);
      std::string name;
      in >> name;
      REQUIRE(name.size() >= 2);
      REQUIRE(name.front() == '"');
      REQUIRE(name.back() == '"');
      name = name.substr(1, name.size() - 2);
      r.names.push_back(name);
      in >> nr;
      for (int i = 0; i < nr; ++i) {
        double x;
        in >> x;
        r.real_tags[name].push_back(x);
      }
      in >> ni;
      for (int i = 0; i < ni; ++i) {
        long x;
        in >> x;
        r.int_tags[name].push_back(x);
      }
      REQUIRE(ni >= 3);
      REQUIRE(r.int_tags[name][1] == 1);  // one component
      const long rows = r.int_tags[name][2];
      for (long i = 0; i < rows; ++i) {
        long e;
        double v;
        in >> e >> v;
        CHECK(r.fields[name].count(e) == 0);
        r.fields[name][e] = v;
        r.row_order[name].push_back(e);
      }
      in >> t;
      REQUIRE(t == "$EndElementData");
    }
  }
  return r;
}

/// the expected values of the four fields of `m`, by mesh index
std::vector<double> sj_of(const Hex_mesh& m) {
  std::vector<double> v;
  for (std::size_t h = 0; h < m.hexes.size(); ++h) v.push_back(WW::scaled_jacobian(m, h));
  return v;
}

/// the condition of hex h as the files must hold it: Verdict's value
double condition_of(const Hex_mesh& m, std::size_t h) {
  std::array<Point_3d, 8> p;
  for (int i = 0; i < 8; ++i) p[i] = m.points[static_cast<std::size_t>(m.hexes[h][i])];
  for (double j : WW::corner_jacobians(p))
    if (!(j > 1e-30)) return 1e30 / 3;
  return WW::hex_condition(p);
}

std::vector<double> condition_of(const Hex_mesh& m) {
  std::vector<double> v;
  for (std::size_t h = 0; h < m.hexes.size(); ++h) v.push_back(condition_of(m, h));
  return v;
}

template <class T>
std::vector<double> as_doubles(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

WW::Write_options all_fields() {
  WW::Write_options o;
  o.scaled_jacobian = true;
  o.condition = true;
  return o;
}

}  // namespace

TEST_CASE("fields: the test mesh is what the checks assume", "[io][fields]") {
  const Hex_mesh m = grid_mesh();
  REQUIRE(m.hexes.size() == 8);
  const std::vector<double> sj = sj_of(m), cond = condition_of(m);
  std::set<double> distinct(sj.begin(), sj.end());
  CHECK(distinct.size() >= 2);  // the moved centre node: not all the same
  for (std::size_t h = 0; h < 8; ++h) {
    CHECK(sj[h] > 0);
    CHECK(sj[h] < 1);
    CHECK(cond[h] > 1);
    CHECK(std::isfinite(cond[h]));
  }
  // an unmoved unit cube: both are exactly 1
  const Hex_mesh cube = ww_test::make_block(1, 1, 1);
  CHECK(WW::scaled_jacobian(cube, 0) == 1);
  CHECK(condition_of(cube, 0) == Approx(1).epsilon(1e-15));
}

TEST_CASE("fields: .vtk, .vtu and .msh carry scaled_jacobian, condition, block and origin", "[io][fields]") {
  Temp_dir tmp("ww-test-fields");
  const Hex_mesh m = grid_mesh();
  const std::size_t n = m.hexes.size();
  const std::vector<double> sj = sj_of(m), cond = condition_of(m);
  for (const std::string ext : {".vtk", ".vtu", ".msh"}) {
    INFO(ext);
    const fs::path p = tmp.dir / ("grid" + ext);
    const WW::Status st = WW::write_hex_mesh(p.string(), m, all_fields());
    INFO(st.message);
    REQUIRE(st.ok());
    const std::string text = file_text(p);
    CHECK(text.find("inf") == std::string::npos);
    CHECK(text.find("nan") == std::string::npos);
    if (ext == ".vtk") {
      const Vtk_cell_data d = read_vtk_cell_data(text);
      CHECK(count_of(text, "CELL_DATA") == 1);
      CHECK(d.scalars == "scaled_jacobian");
      CHECK(count_of(text, "FIELD FieldData 3\n") == 1);
      CHECK(d.types.at("scaled_jacobian") == "double");
      CHECK(d.types.at("condition") == "double");
      CHECK(d.types.at("block") == "int");
      CHECK(d.types.at("origin") == "unsigned_char");
      CHECK(d.arrays.at("scaled_jacobian") == sj);  // max_digits10: exact
      CHECK(d.arrays.at("condition") == cond);
      CHECK(d.arrays.at("block") == as_doubles(m.block));
      CHECK(d.arrays.at("origin") == as_doubles(m.origin));
      // the order of the arrays: scaled_jacobian, condition, block, origin, then the point data
      const std::size_t a = text.find("SCALARS scaled_jacobian"), b = text.find("\ncondition 1 8 double\n"),
                        c = text.find("\nblock 1 8 int\n"), e = text.find("\norigin 1 8 unsigned_char\n"),
                        f = text.find("POINT_DATA");
      CHECK(a < b);
      CHECK(b < c);
      CHECK(c < e);
      CHECK(e < f);
    } else if (ext == ".vtu") {
      const Vtu_cell_data d = read_vtu_cell_data(text);
      CHECK(d.scalars == "scaled_jacobian");
      CHECK(d.types.at("scaled_jacobian") == "Float64");
      CHECK(d.types.at("condition") == "Float64");
      CHECK(d.types.at("block") == "Int32");
      CHECK(d.types.at("origin") == "UInt8");
      CHECK(d.arrays.at("scaled_jacobian") == sj);
      CHECK(d.arrays.at("condition") == cond);
      CHECK(d.arrays.at("block") == as_doubles(m.block));
      CHECK(d.arrays.at("origin") == as_doubles(m.origin));
      CHECK(d.arrays.size() == 4);
    } else {
      const Msh_element_data d = read_msh_element_data(text);
      CHECK(d.names == std::vector<std::string>({"scaled_jacobian", "condition", "block", "origin"}));
      // with blocks the elements are grouped by block: 1 3 5 7 then 2 4 6 8
      CHECK(d.element_order == std::vector<long>({1, 3, 5, 7, 2, 4, 6, 8}));
      for (const auto& name : d.names) {
        INFO(name);
        CHECK(d.real_tags.at(name) == std::vector<double>({0}));
        CHECK(d.int_tags.at(name) == std::vector<long>({0, 1, 8}));
        CHECK(d.row_order.at(name) == d.element_order);  // rows in the order of $Elements
        REQUIRE(d.fields.at(name).size() == n);
        for (std::size_t h = 0; h < n; ++h) {
          const long tag = static_cast<long>(h + 1);  // element tag = mesh index + 1
          const double v = d.fields.at(name).at(tag);
          if (name == "scaled_jacobian") CHECK(v == sj[h]);
          if (name == "condition") CHECK(v == cond[h]);
          if (name == "block") CHECK(v == m.block[h]);
          if (name == "origin") CHECK(v == m.origin[h]);
        }
      }
    }
    // the same mesh and options give the same bytes
    const fs::path q = tmp.dir / ("again" + ext);
    REQUIRE(WW::write_hex_mesh(q.string(), m, all_fields()).ok());
    CHECK(file_text(q) == text);
  }
  CHECK(tmp.count_temporaries() == 0);
}

TEST_CASE("fields: without blocks the .msh element data follow the mesh order", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-noblock");
  Hex_mesh m = grid_mesh();
  m.block.clear();
  const fs::path p = tmp.dir / "g.msh";
  REQUIRE(WW::write_hex_mesh(p.string(), m, all_fields()).ok());
  const Msh_element_data d = read_msh_element_data(file_text(p));
  CHECK(d.names == std::vector<std::string>({"scaled_jacobian", "condition", "origin"}));
  CHECK(d.element_order == std::vector<long>({1, 2, 3, 4, 5, 6, 7, 8}));
  const std::vector<double> sj = sj_of(m);
  for (std::size_t h = 0; h < m.hexes.size(); ++h) {
    CHECK(d.fields.at("scaled_jacobian").at(static_cast<long>(h + 1)) == sj[h]);
    CHECK(d.fields.at("origin").at(static_cast<long>(h + 1)) == m.origin[h]);
  }
}

TEST_CASE("fields: the options choose the arrays", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-options");
  const Hex_mesh m = grid_mesh();
  SECTION("defaults: block and origin, no quality") {
    for (const std::string ext : {".vtk", ".vtu", ".msh"}) {
      INFO(ext);
      const fs::path p = tmp.dir / ("d" + ext);
      REQUIRE(WW::write_hex_mesh(p.string(), m).ok());
      const std::string text = file_text(p);
      CHECK(count_of(text, "scaled_jacobian") == 0);
      CHECK(count_of(text, "condition") == 0);
      CHECK(count_of(text, "origin") == 1);
      CHECK(count_of(text, "block") >= 1);
    }
    const Vtk_cell_data d = read_vtk_cell_data(file_text(tmp.dir / "d.vtk"));
    CHECK(d.scalars.empty());
    CHECK(count_of(file_text(tmp.dir / "d.vtk"), "FIELD FieldData 2\n") == 1);
    CHECK(d.arrays.at("origin") == as_doubles(m.origin));
    CHECK(read_vtu_cell_data(file_text(tmp.dir / "d.vtu")).scalars.empty());
  }
  SECTION("condition alone: a FIELD array, no active scalars") {
    WW::Write_options o;
    o.condition = true;
    o.origin = false;
    Hex_mesh plain = m;
    plain.block.clear();
    for (const std::string ext : {".vtk", ".vtu", ".msh"}) {
      const fs::path p = tmp.dir / ("c" + ext);
      REQUIRE(WW::write_hex_mesh(p.string(), plain, o).ok());
      const std::string text = file_text(p);
      CHECK(count_of(text, "origin") == 0);
      CHECK(count_of(text, "block") == 0);
      CHECK(count_of(text, "condition") == 1);
    }
    const Vtk_cell_data d = read_vtk_cell_data(file_text(tmp.dir / "c.vtk"));
    CHECK(d.scalars.empty());
    CHECK(d.arrays.at("condition") == condition_of(plain));
    const Vtu_cell_data u = read_vtu_cell_data(file_text(tmp.dir / "c.vtu"));
    CHECK(u.scalars.empty());
    CHECK(u.arrays.at("condition") == condition_of(plain));
    CHECK(count_of(file_text(tmp.dir / "c.vtu"), "<CellData>\n") == 1);
  }
  SECTION("origin = false leaves Hex_mesh::origin out, .mesh never has fields") {
    WW::Write_options o = all_fields();
    o.origin = false;
    REQUIRE(WW::write_hex_mesh((tmp.dir / "n.vtu").string(), m, o).ok());
    CHECK(count_of(file_text(tmp.dir / "n.vtu"), "origin") == 0);
    REQUIRE(WW::write_hex_mesh((tmp.dir / "n.mesh").string(), m, all_fields()).ok());
    const std::string medit = file_text(tmp.dir / "n.mesh");
    CHECK(count_of(medit, "origin") == 0);
    CHECK(count_of(medit, "scaled") == 0);
  }
}

TEST_CASE("fields: an inverted hex has finite values, as Verdict gives them", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-inverted");
  const Hex_mesh m = inverted_mesh();
  REQUIRE(m.hexes.size() == 2);
  CHECK(WW::scaled_jacobian(m, 0) == -1);
  CHECK(WW::scaled_jacobian(m, 1) == 1);
  for (const std::string ext : {".vtk", ".vtu", ".msh"}) {
    INFO(ext);
    const fs::path p = tmp.dir / ("inv" + ext);
    REQUIRE(WW::write_hex_mesh(p.string(), m, all_fields()).ok());
    const std::string text = file_text(p);
    CHECK(text.find("inf") == std::string::npos);
    CHECK(count_of(text, "\n3.3333333333333332e+29\n") + count_of(text, " 3.3333333333333332e+29\n") == 1);
  }
  const Vtk_cell_data d = read_vtk_cell_data(file_text(tmp.dir / "inv.vtk"));
  CHECK(d.arrays.at("condition")[0] == 1e30 / 3);
  CHECK(d.arrays.at("condition")[1] == Approx(1).epsilon(1e-15));
  CHECK(d.arrays.at("scaled_jacobian") == std::vector<double>({-1, 1}));
}

TEST_CASE("fields: a bad Hex_mesh::origin is refused, nothing written", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-bad");
  Hex_mesh short_origin = grid_mesh(), zero = grid_mesh(), seven = grid_mesh();
  short_origin.origin.pop_back();
  zero.origin[2] = 0;
  seven.origin[5] = 7;  // Hex_origin values are 1..6
  std::vector<std::string> exts = {".vtk", ".vtu", ".msh"};
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
  exts.push_back(".exo");
#endif
  for (const std::string& ext : exts) {
    INFO(ext);
    const fs::path p = tmp.dir / ("bad" + ext);
    WW::Status st = WW::write_hex_mesh(p.string(), short_origin);
    INFO(st.message);
    CHECK(st.kind == WW::Error_kind::write_failed);
    CHECK(st.message.find("origin has 7 entries for 8 hexes") != std::string::npos);
    CHECK(st.message.find(p.string()) != std::string::npos);
    st = WW::write_hex_mesh(p.string(), zero);
    CHECK(st.kind == WW::Error_kind::write_failed);
    CHECK(st.message.find("hex 2 has origin 0") != std::string::npos);
    st = WW::write_hex_mesh(p.string(), seven);
    CHECK(st.message.find("hex 5 has origin 7") != std::string::npos);
    CHECK_FALSE(fs::exists(p));
    // not written: not checked
    WW::Write_options o;
    o.origin = false;
    CHECK(WW::write_hex_mesh(p.string(), seven, o).ok());
    CHECK(count_of(file_text(p), "origin") == 0);
  }
  // MEDIT carries no origins: not checked either
  CHECK(WW::write_hex_mesh((tmp.dir / "seven.mesh").string(), seven).ok());
  CHECK(tmp.count_temporaries() == 0);
}

TEST_CASE("fields: the .vtk reader reads origin back, and ignores other origin arrays", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-read");
  const Hex_mesh m = grid_mesh();
  for (const WW::Write_options& o : {WW::Write_options(), all_fields()}) {
    const fs::path p = tmp.dir / "r.vtk";
    REQUIRE(WW::write_hex_mesh(p.string(), m, o).ok());
    auto r = WW::read_hex_mesh(p.string());
    INFO(r.error().message);
    REQUIRE(r.ok());
    CHECK(r.value().points == m.points);
    CHECK(r.value().hexes == m.hexes);
    CHECK(r.value().block == m.block);
    CHECK(r.value().origin == m.origin);
  }
  // written by other programs: SCALARS origin of another type; arrays that are not origins
  const std::string head =
      "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
      "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 1\n12\n";
  struct Case {
    const char* data;
    std::vector<std::uint8_t> origin;
  };
  const Case cases[] = {
      {"CELL_DATA 1\nSCALARS origin float 1\nLOOKUP_TABLE default\n4\n", {4}},
      {"CELL_DATA 1\nSCALARS origin int\nLOOKUP_TABLE default\n2\nPOINT_DATA 8\nSCALARS on_surface int 1\nLOOKUP_TABLE default\n"
       "1 1 1 1 1 1 1 1\n",
       {2}},
      {"CELL_DATA 1\nFIELD FieldData 1\norigin 1 1 double\n5\n", {5}},
      {"CELL_DATA 1\nSCALARS origin double 1\nLOOKUP_TABLE default\n0.5\n", {}},
      {"CELL_DATA 1\nSCALARS origin int 1\nLOOKUP_TABLE default\n9\n", {}},
      {"CELL_DATA 1\nFIELD FieldData 1\norigin 3 1 double\n1 2 3\n", {}},
      {"CELL_DATA 1\nFIELD FieldData 2\norigin 1 1 double\n7\nblock 1 1 int\n2\n", {}},
      {"CELL_DATA 1\nSCALARS origin int 1\nLOOKUP_TABLE default\nPOINT_DATA 8\nSCALARS on_surface int 1\n"
       "LOOKUP_TABLE default\n1 1 1 1 1 1 1 1\n",
       {}},
  };
  for (const Case& c : cases) {
    INFO(c.data);
    const fs::path p = tmp.dir / "other.vtk";
    {
      std::ofstream out(p);
      out << head << c.data;
    }
    auto r = WW::read_hex_mesh(p.string());
    INFO(r.error().message);
    REQUIRE(r.ok());
    CHECK(r.value().origin == c.origin);
    CHECK(r.value().hexes.size() == 1);
  }
  // the point data after an origin array is still read
  {
    const fs::path p = tmp.dir / "other.vtk";
    std::ofstream(p) << head << cases[1].data;
    CHECK(WW::read_hex_mesh(p.string()).value().on_surface.size() == 8);
    std::ofstream(p) << head << cases[7].data;
    CHECK(WW::read_hex_mesh(p.string()).value().on_surface.size() == 8);
  }
}

TEST_CASE("fields: an empty mesh has no cell data", "[io][fields]") {
  Temp_dir tmp("ww-test-fields-empty");
  const Hex_mesh empty;
  for (const std::string ext : {".vtk", ".vtu", ".msh"}) {
    const fs::path p = tmp.dir / ("e" + ext);
    REQUIRE(WW::write_hex_mesh(p.string(), empty, all_fields()).ok());
    const std::string text = file_text(p);
    CHECK(count_of(text, "CELL_DATA") == 0);
    CHECK(count_of(text, "CellData") == 0);
    CHECK(count_of(text, "ElementData") == 0);
  }
}

#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS)
namespace {

/// the nodes (1-based, Exodus order) of side `s` (1..6) of a HEX8 whose
/// nodes are `c` (1-based), from the Exodus II manual's table
std::array<int, 4> exodus_side_nodes(const std::array<int, 8>& c, int s) {
  static const int t[6][4] = {{1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {1, 5, 8, 4}, {1, 4, 3, 2}, {5, 6, 7, 8}};
  REQUIRE(s >= 1);
  REQUIRE(s <= 6);
  std::array<int, 4> r;
  for (int i = 0; i < 4; ++i) r[i] = c[static_cast<std::size_t>(t[s - 1][i] - 1)];
  return r;
}

struct Exodus_file {
  int nodes = 0, elements = 0, blocks = 0, node_sets = 0, side_sets = 0;
  std::vector<int> block_ids;
  std::vector<std::array<int, 8>> conn;  // by file element (0-based), 1-based nodes
  std::vector<int> block_of;             // block id of each file element
  std::vector<Point_3d> points;
  std::vector<int> side_set_ids, node_set_ids;
  std::vector<std::string> side_set_names, node_set_names;
  std::map<int, std::vector<std::pair<int, int>>> sides;  // side set id -> (element, side)
  std::map<int, std::vector<int>> node_set;               // node set id -> nodes
  std::vector<std::string> variables;
  int time_steps = 0;
  double time = -1;
  std::map<std::string, std::vector<double>> values;  // variable -> value by file element
};

std::vector<std::string> exodus_names(int exoid, ex_entity_type type, int n) {
  std::vector<std::vector<char>> buf(static_cast<std::size_t>(n), std::vector<char>(256, 0));
  std::vector<char*> p;
  for (auto& b : buf) p.push_back(b.data());
  if (n) REQUIRE(ex_get_names(exoid, type, p.data()) >= 0);
  return std::vector<std::string>(p.begin(), p.end());
}

Exodus_file read_exodus(const fs::path& path) {
  Exodus_file f;
  int cpu_ws = static_cast<int>(sizeof(double)), io_ws = 0;
  float version = 0;
  const int exoid = ex_open(path.string().c_str(), EX_READ, &cpu_ws, &io_ws, &version);
  REQUIRE(exoid >= 0);
  char title[MAX_LINE_LENGTH + 1] = {0};
  int dim = 0;
  REQUIRE(ex_get_init(exoid, title, &dim, &f.nodes, &f.elements, &f.blocks, &f.node_sets, &f.side_sets) >= 0);
  f.block_ids.resize(static_cast<std::size_t>(f.blocks));
  if (f.blocks) REQUIRE(ex_get_ids(exoid, EX_ELEM_BLOCK, f.block_ids.data()) >= 0);
  for (int id : f.block_ids) {
    char type[MAX_STR_LENGTH + 1] = {0};
    int n = 0, npe = 0, ne = 0, nf = 0, na = 0;
    REQUIRE(ex_get_block(exoid, EX_ELEM_BLOCK, id, type, &n, &npe, &ne, &nf, &na) >= 0);
    REQUIRE(npe == 8);
    std::vector<int> c(8 * static_cast<std::size_t>(n));
    REQUIRE(ex_get_conn(exoid, EX_ELEM_BLOCK, id, c.data(), nullptr, nullptr) >= 0);
    for (int e = 0; e < n; ++e) {
      std::array<int, 8> a;
      for (int k = 0; k < 8; ++k) a[k] = c[8 * static_cast<std::size_t>(e) + k];
      f.conn.push_back(a);
      f.block_of.push_back(id);
    }
  }
  std::vector<double> x(static_cast<std::size_t>(f.nodes)), y(x), z(x);
  if (f.nodes) REQUIRE(ex_get_coord(exoid, x.data(), y.data(), z.data()) >= 0);
  for (std::size_t i = 0; i < x.size(); ++i) f.points.push_back(Point_3d{{x[i], y[i], z[i]}});
  f.side_set_ids.resize(static_cast<std::size_t>(f.side_sets));
  if (f.side_sets) REQUIRE(ex_get_ids(exoid, EX_SIDE_SET, f.side_set_ids.data()) >= 0);
  f.side_set_names = exodus_names(exoid, EX_SIDE_SET, f.side_sets);
  for (int id : f.side_set_ids) {
    int n = 0, nd = 0;
    REQUIRE(ex_get_set_param(exoid, EX_SIDE_SET, id, &n, &nd) >= 0);
    std::vector<int> e(static_cast<std::size_t>(n)), s(static_cast<std::size_t>(n));
    if (n) REQUIRE(ex_get_set(exoid, EX_SIDE_SET, id, e.data(), s.data()) >= 0);
    for (int i = 0; i < n; ++i) f.sides[id].emplace_back(e[static_cast<std::size_t>(i)], s[static_cast<std::size_t>(i)]);
  }
  f.node_set_ids.resize(static_cast<std::size_t>(f.node_sets));
  if (f.node_sets) REQUIRE(ex_get_ids(exoid, EX_NODE_SET, f.node_set_ids.data()) >= 0);
  f.node_set_names = exodus_names(exoid, EX_NODE_SET, f.node_sets);
  for (int id : f.node_set_ids) {
    int n = 0, nd = 0;
    REQUIRE(ex_get_set_param(exoid, EX_NODE_SET, id, &n, &nd) >= 0);
    f.node_set[id].resize(static_cast<std::size_t>(n));
    if (n) REQUIRE(ex_get_set(exoid, EX_NODE_SET, id, f.node_set[id].data(), nullptr) >= 0);
  }
  int nv = 0;
  REQUIRE(ex_get_variable_param(exoid, EX_ELEM_BLOCK, &nv) >= 0);
  if (nv) {
    std::vector<std::vector<char>> buf(static_cast<std::size_t>(nv), std::vector<char>(256, 0));
    std::vector<char*> p;
    for (auto& b : buf) p.push_back(b.data());
    REQUIRE(ex_get_variable_names(exoid, EX_ELEM_BLOCK, nv, p.data()) >= 0);
    f.variables.assign(p.begin(), p.end());
  }
  f.time_steps = static_cast<int>(ex_inquire_int(exoid, EX_INQ_TIME));
  if (f.time_steps >= 1) REQUIRE(ex_get_time(exoid, 1, &f.time) >= 0);
  for (int v = 0; v < nv; ++v) {
    auto& vals = f.values[f.variables[static_cast<std::size_t>(v)]];
    for (int id : f.block_ids) {
      const auto n = std::count(f.block_of.begin(), f.block_of.end(), id);
      std::vector<double> b(static_cast<std::size_t>(n));
      REQUIRE(ex_get_var(exoid, 1, EX_ELEM_BLOCK, v + 1, id, n, b.data()) >= 0);
      vals.insert(vals.end(), b.begin(), b.end());
    }
  }
  ex_close(exoid);
  return f;
}

/// the faces of `f`'s elements by sorted node set -> (element 1-based, side)
std::map<std::array<int, 4>, std::vector<std::pair<int, int>>> exodus_faces(const Exodus_file& f) {
  std::map<std::array<int, 4>, std::vector<std::pair<int, int>>> faces;
  for (std::size_t e = 0; e < f.conn.size(); ++e)
    for (int s = 1; s <= 6; ++s) {
      std::array<int, 4> k = exodus_side_nodes(f.conn[e], s);
      std::sort(k.begin(), k.end());
      faces[k].emplace_back(static_cast<int>(e + 1), s);
    }
  return faces;
}

/// (face centre - element centre) . face normal of side s of element e (1-based)
double outwardness(const Exodus_file& f, int e, int s) {
  const std::array<int, 8>& c = f.conn[static_cast<std::size_t>(e - 1)];
  const std::array<int, 4> q = exodus_side_nodes(c, s);
  auto P = [&](int node) { return f.points[static_cast<std::size_t>(node - 1)]; };
  Point_3d hc{{0, 0, 0}}, fc{{0, 0, 0}};
  for (int v : c)
    for (int k = 0; k < 3; ++k) hc[k] += P(v)[k] / 8;
  for (int v : q)
    for (int k = 0; k < 3; ++k) fc[k] += P(v)[k] / 4;
  // Newell normal of the quad, in its node order
  double nrm[3] = {0, 0, 0};
  for (int i = 0; i < 4; ++i) {
    const Point_3d a = P(q[i]), b = P(q[(i + 1) % 4]);
    nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
    nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
    nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return (fc[0] - hc[0]) * nrm[0] + (fc[1] - hc[1]) * nrm[1] + (fc[2] - hc[2]) * nrm[2];
}

}  // namespace

TEST_CASE("fields: Exodus boundary side set and node set, interfaces, element variables", "[io][fields][exodus]") {
  Temp_dir tmp("ww-test-fields-exo");
  const Hex_mesh m = grid_mesh();
  const fs::path p = tmp.dir / "grid.exo";
  {
    const WW::Status st = WW::write_hex_mesh(p.string(), m, all_fields());
    INFO(st.message);
    REQUIRE(st.ok());
  }
  const Exodus_file f = read_exodus(p);
  REQUIRE(f.elements == 8);
  CHECK(f.block_ids == std::vector<int>({1, 3}));
  // side sets: 1 "boundary", 2 "interface_1_3"; node set 1 "boundary"
  CHECK(f.side_set_ids == std::vector<int>({1, 2}));
  CHECK(f.side_set_names == std::vector<std::string>({"boundary", "interface_1_3"}));
  CHECK(f.node_set_ids == std::vector<int>({1}));
  CHECK(f.node_set_names == std::vector<std::string>({"boundary"}));
  const auto faces = exodus_faces(f);
  // the boundary: 24 faces of a 2x2x2 box, each a face of one element only, outward
  const auto& boundary = f.sides.at(1);
  CHECK(boundary.size() == 24);
  std::set<int> nodes;
  std::set<std::array<int, 4>> seen;
  for (const auto& es : boundary) {
    std::array<int, 4> k = exodus_side_nodes(f.conn[static_cast<std::size_t>(es.first - 1)], es.second);
    for (int v : k) nodes.insert(v);
    std::sort(k.begin(), k.end());
    CHECK(faces.at(k).size() == 1);
    CHECK(seen.insert(k).second);
    CHECK(outwardness(f, es.first, es.second) > 0);
  }
  std::size_t faces_used_once = 0;
  for (const auto& kv : faces) faces_used_once += kv.second.size() == 1 ? 1 : 0;
  CHECK(faces_used_once == boundary.size());
  CHECK(std::is_sorted(boundary.begin(), boundary.end()));
  // the boundary nodes: 26 (all but the centre node)
  CHECK(f.node_set.at(1).size() == 26);
  CHECK(std::set<int>(f.node_set.at(1).begin(), f.node_set.at(1).end()) == nodes);
  CHECK(std::is_sorted(f.node_set.at(1).begin(), f.node_set.at(1).end()));
  // the interface x = 1 between blocks 1 and 3: 4 faces, given from the block 1 side
  const auto& iface = f.sides.at(2);
  CHECK(iface.size() == 4);
  for (const auto& es : iface) {
    CHECK(f.block_of[static_cast<std::size_t>(es.first - 1)] == 1);
    std::array<int, 4> k = exodus_side_nodes(f.conn[static_cast<std::size_t>(es.first - 1)], es.second);
    std::sort(k.begin(), k.end());
    REQUIRE(faces.at(k).size() == 2);
    std::set<int> blocks;
    for (const auto& u : faces.at(k)) blocks.insert(f.block_of[static_cast<std::size_t>(u.first - 1)]);
    CHECK(blocks == std::set<int>({1, 3}));
    CHECK(outwardness(f, es.first, es.second) > 0);
    for (int v : k) CHECK(std::abs(f.points[static_cast<std::size_t>(v - 1)][0] - 1) < 0.25);  // on x ~ 1
  }
  // element variables at one time step, time 0; the file's elements are grouped by block
  CHECK(f.variables == std::vector<std::string>({"scaled_jacobian", "condition", "origin"}));
  CHECK(f.time_steps == 1);
  CHECK(f.time == 0);
  const std::vector<std::size_t> mesh_index = {0, 2, 4, 6, 1, 3, 5, 7};
  const std::vector<double> sj = sj_of(m), cond = condition_of(m);
  for (std::size_t e = 0; e < 8; ++e) {
    const std::size_t h = mesh_index[e];
    for (int c = 0; c < 8; ++c) CHECK(f.conn[e][c] == m.hexes[h][c] + 1);
    CHECK(f.values.at("scaled_jacobian")[e] == sj[h]);
    CHECK(f.values.at("condition")[e] == cond[h]);
    CHECK(f.values.at("origin")[e] == m.origin[h]);
  }
  // the same bytes again
  const fs::path q = tmp.dir / "again.exo";
  REQUIRE(WW::write_hex_mesh(q.string(), m, all_fields()).ok());
  CHECK(file_text(q) == file_text(p));
  CHECK(tmp.count_temporaries() == 0);
}

TEST_CASE("fields: Exodus without blocks or options: sets, no interfaces, no time step", "[io][fields][exodus]") {
  Temp_dir tmp("ww-test-fields-exo-plain");
  Hex_mesh m = ww_test::make_block(3, 2, 1);
  const fs::path p = tmp.dir / "plain.e";
  REQUIRE(WW::write_hex_mesh(p.string(), m).ok());
  const Exodus_file f = read_exodus(p);
  CHECK(f.block_ids == std::vector<int>({1}));
  CHECK(f.side_set_names == std::vector<std::string>({"boundary"}));
  // a 3x2x1 box: 2 * (3*2 + 3*1 + 2*1) = 22 faces, (4*3*2) nodes all on the boundary
  CHECK(f.sides.at(1).size() == 22);
  CHECK(f.node_set.at(1).size() == 24);
  CHECK(f.variables.empty());
  CHECK(f.time_steps == 0);
  for (const auto& es : f.sides.at(1)) CHECK(outwardness(f, es.first, es.second) > 0);
  // three blocks in a row: interfaces 1_2 and 2_5, none between 1 and 5 (they do not touch)
  m.block = {1, 2, 5, 1, 2, 5};
  REQUIRE(WW::write_exodus((tmp.dir / "row.exo").string(), m).ok());
  const Exodus_file r = read_exodus(tmp.dir / "row.exo");
  CHECK(r.side_set_names == std::vector<std::string>({"boundary", "interface_1_2", "interface_2_5"}));
  CHECK(r.side_set_ids == std::vector<int>({1, 2, 3}));
  CHECK(r.sides.at(1).size() == 22);
  CHECK(r.sides.at(2).size() == 2);
  CHECK(r.sides.at(3).size() == 2);
  for (const auto& es : r.sides.at(3)) CHECK(r.block_of[static_cast<std::size_t>(es.first - 1)] == 2);
  // the empty mesh: no sets at all
  REQUIRE(WW::write_exodus((tmp.dir / "empty.exo").string(), Hex_mesh()).ok());
  const Exodus_file e = read_exodus(tmp.dir / "empty.exo");
  CHECK(e.side_sets == 0);
  CHECK(e.node_sets == 0);
}

TEST_CASE("fields: the Exodus side numbers of the hex faces", "[io][fields][exodus]") {
  // each local face of hex_faces() is the Exodus side with the same nodes
  const std::array<int, 8> c = {{1, 2, 3, 4, 5, 6, 7, 8}};
  for (int lf = 0; lf < 6; ++lf) {
    std::array<int, 4> a = WW::hex_faces()[static_cast<std::size_t>(lf)], b = exodus_side_nodes(c, WW::exodus_hex8_side(lf));
    for (int& v : a) ++v;
    // the same cycle (same orientation), up to a rotation
    bool same = false;
    for (int r = 0; r < 4; ++r) {
      bool all = true;
      for (int i = 0; i < 4; ++i) all = all && a[static_cast<std::size_t>(i)] == b[static_cast<std::size_t>((i + r) % 4)];
      same = same || all;
    }
    INFO("local face " << lf << " -> side " << WW::exodus_hex8_side(lf));
    CHECK(same);
  }
}

TEST_CASE("fields: a hex with a node out of range is refused by the Exodus writer", "[io][fields][exodus]") {
  Temp_dir tmp("ww-test-fields-exo-bad");
  Hex_mesh m = ww_test::make_block(1, 1, 2);
  m.hexes[1][6] = 99;
  const fs::path p = tmp.dir / "bad.exo";
  const WW::Status st = WW::write_hex_mesh(p.string(), m);
  CHECK(st.kind == WW::Error_kind::write_failed);
  CHECK(st.message.find("hex 1 refers to node 99 (corner 6)") != std::string::npos);
  CHECK_FALSE(fs::exists(p));
  CHECK(tmp.count_temporaries() == 0);
}
#endif
