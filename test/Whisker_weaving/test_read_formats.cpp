// The binary and XML surface readers (read_surface_binary.h): binary legacy
// VTK, VTK XML .vtu/.vtp (ascii, base64 binary, appended raw/base64, zlib),
// binary Gmsh 2.2/4.1, binary MEDIT .meshb. The files are built here byte by
// byte from the format specifications (an independent writer; the round trips
// against VTK, meshio and Gmsh are in py/test_input_formats.py), read back
// and compared with the cube they encode; then broken: truncated at every
// byte, counts made too large, flags changed. No CGAL includes.

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#if defined(CGAL_WHISKER_WEAVING_HAS_ZLIB)
#include <zlib.h>
#endif

namespace WW = CGAL::Whisker_weaving;
namespace fs = std::filesystem;
using WW::Error_kind;

namespace {

// ------------------------------------------------------------------ the cube

const std::vector<std::array<double, 3>> cube_points = {
    {{0, 0, 0}}, {{1.5, 0, 0}}, {{1.5, 1, 0}}, {{0, 1, 0}}, {{0, 0, 2.25}}, {{1.5, 0, 2.25}}, {{1.5, 1, 2.25}}, {{0, 1, 2.25}}};
const std::vector<std::array<int, 4>> cube_quads = {{{0, 3, 2, 1}}, {{4, 5, 6, 7}}, {{0, 1, 5, 4}},
                                                     {{1, 2, 6, 5}}, {{2, 3, 7, 6}}, {{3, 0, 4, 7}}};

void check_cube(const WW::Polygon_soup& s) {
  REQUIRE(s.points.size() == 8);
  REQUIRE(s.faces.size() == 6);
  for (std::size_t i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) CHECK(s.points[i][k] == cube_points[i][k]);
  for (std::size_t f = 0; f < 6; ++f) {
    REQUIRE(s.faces[f].size() == 4);
    for (int k = 0; k < 4; ++k) CHECK(s.faces[f][k] == cube_quads[f][k]);
  }
  auto v = WW::validate_surface(s);
  INFO(v.error().message);
  CHECK(v.ok());
}

// ------------------------------------------------------------------ bytes

template <class T>
void put(std::string& s, T v, bool big_endian = false) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  // this test assumes a little-endian machine (as the project's CI)
  if (big_endian)
    for (std::size_t i = sizeof(T); i-- > 0;) s += static_cast<char>(b[i]);
  else
    for (std::size_t i = 0; i < sizeof(T); ++i) s += static_cast<char>(b[i]);
}

std::string base64(const std::string& in) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string r;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    std::uint32_t w = std::uint32_t(static_cast<unsigned char>(in[i])) << 16;
    if (i + 1 < in.size()) w |= std::uint32_t(static_cast<unsigned char>(in[i + 1])) << 8;
    if (i + 2 < in.size()) w |= std::uint32_t(static_cast<unsigned char>(in[i + 2]));
    r += a[(w >> 18) & 63];
    r += a[(w >> 12) & 63];
    r += i + 1 < in.size() ? a[(w >> 6) & 63] : '=';
    r += i + 2 < in.size() ? a[w & 63] : '=';
  }
  return r;
}

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / "ww_test_read_formats";
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& bytes) {
  fs::path p = temp_dir() / name;
  std::ofstream out(p, std::ios::binary);
  out << bytes;
  return p.string();
}

WW::Result<WW::Polygon_soup> read_bytes(const std::string& name, const std::string& bytes) {
  return WW::read_polygon_soup(write_file(name, bytes));
}

bool contains(const std::string& s, const std::string& t) { return s.find(t) != std::string::npos; }

// ------------------------------------------------------------------ writers from the specifications

/// legacy VTK, BINARY (big-endian); `v51`: OFFSETS/CONNECTIVITY layout, else "n size" records
std::string legacy_vtk(bool polydata, bool v51, bool double_points = true) {
  std::string s = std::string("# vtk DataFile Version ") + (v51 ? "5.1" : "4.2") + "\ncube\nBINARY\nDATASET " +
                  (polydata ? "POLYDATA" : "UNSTRUCTURED_GRID") + "\n";
  s += "POINTS 8 " + std::string(double_points ? "double" : "float") + "\n";
  for (const auto& p : cube_points)
    for (double x : p) {
      if (double_points) put(s, x, true);
      else put(s, static_cast<float>(x), true);
    }
  s += "\n";
  const std::string key = polydata ? "POLYGONS" : "CELLS";
  if (v51) {
    s += key + " 7 24\nOFFSETS vtktypeint64\n";
    for (std::int64_t o = 0; o <= 24; o += 4) put(s, o, true);
    s += "\nCONNECTIVITY vtktypeint64\n";
    for (const auto& q : cube_quads)
      for (int v : q) put(s, std::int64_t(v), true);
  } else {
    s += key + " 6 30\n";
    for (const auto& q : cube_quads) {
      put(s, std::int32_t(4), true);
      for (int v : q) put(s, std::int32_t(v), true);
    }
  }
  s += "\n";
  if (!polydata) {
    s += "CELL_TYPES 6\n";
    for (int i = 0; i < 6; ++i) put(s, std::int32_t(9), true);
    s += "\n";
  }
  s += "POINT_DATA 8\nSCALARS x float 1\nLOOKUP_TABLE default\n";
  for (int i = 0; i < 8; ++i) put(s, 1.0f, true);
  s += "\n";
  return s;
}

/// Gmsh 2.2 binary: nodes tagged 10..17, quads in two element blocks, a line and a point too
std::string msh22(bool big_endian = false) {
  std::string s = "$MeshFormat\n2.2 1 8\n";
  put(s, std::int32_t(1), big_endian);
  s += "\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"skin\"\n$EndPhysicalNames\n$Nodes\n8\n";
  for (int i = 0; i < 8; ++i) {
    put(s, std::int32_t(10 + i), big_endian);
    for (double x : cube_points[static_cast<std::size_t>(i)]) put(s, x, big_endian);
  }
  s += "\n$EndNodes\n$Elements\n8\n";
  // a point (type 15) with 2 tags
  put(s, std::int32_t(15), big_endian), put(s, std::int32_t(1), big_endian), put(s, std::int32_t(2), big_endian);
  put(s, std::int32_t(1), big_endian), put(s, std::int32_t(0), big_endian), put(s, std::int32_t(1), big_endian);
  put(s, std::int32_t(10), big_endian);
  // quads 0-1 (2 tags), then quads 2-5 (3 tags)
  for (int blk = 0; blk < 2; ++blk) {
    const int ntags = blk == 0 ? 2 : 3, first = blk == 0 ? 0 : 2, n = blk == 0 ? 2 : 4;
    put(s, std::int32_t(3), big_endian), put(s, std::int32_t(n), big_endian), put(s, std::int32_t(ntags), big_endian);
    for (int e = first; e < first + n; ++e) {
      put(s, std::int32_t(100 + e), big_endian);
      for (int t = 0; t < ntags; ++t) put(s, std::int32_t(1), big_endian);
      for (int v : cube_quads[static_cast<std::size_t>(e)]) put(s, std::int32_t(10 + v), big_endian);
    }
  }
  // a line (type 1)
  put(s, std::int32_t(1), big_endian), put(s, std::int32_t(1), big_endian), put(s, std::int32_t(0), big_endian);
  put(s, std::int32_t(200), big_endian), put(s, std::int32_t(10), big_endian), put(s, std::int32_t(11), big_endian);
  s += "\n$EndElements\n";
  return s;
}

/// Gmsh 4.1 binary with size_t of `ds` bytes: $Entities, two node blocks (one parametric), a line block
std::string msh41(int ds = 8, bool big_endian = false) {
  auto sz = [&](std::string& s, std::uint64_t v) {
    if (ds == 8) put(s, v, big_endian);
    else put(s, static_cast<std::uint32_t>(v), big_endian);
  };
  auto i32 = [&](std::string& s, int v) { put(s, std::int32_t(v), big_endian); };
  std::string s = "$MeshFormat\n4.1 1 " + std::to_string(ds) + "\n";
  i32(s, 1);
  s += "\n$EndMeshFormat\n$Entities\n";
  sz(s, 0), sz(s, 0), sz(s, 1), sz(s, 0);  // one surface
  i32(s, 1);
  for (double b : {0.0, 0.0, 0.0, 1.5, 1.0, 2.25}) put(s, b, big_endian);
  sz(s, 0), sz(s, 0);  // no physical tags, no bounding curves
  s += "\n$EndEntities\n$Nodes\n";
  sz(s, 2), sz(s, 8), sz(s, 1), sz(s, 8);
  // block 1: nodes 1-3 on a surface, parametric (u v follow x y z)
  i32(s, 2), i32(s, 1), i32(s, 1), sz(s, 3);
  for (int i = 0; i < 3; ++i) sz(s, std::uint64_t(i + 1));
  for (int i = 0; i < 3; ++i) {
    for (double x : cube_points[static_cast<std::size_t>(i)]) put(s, x, big_endian);
    put(s, 0.25, big_endian), put(s, 0.5, big_endian);
  }
  // block 2: nodes 4-8
  i32(s, 2), i32(s, 1), i32(s, 0), sz(s, 5);
  for (int i = 3; i < 8; ++i) sz(s, std::uint64_t(i + 1));
  for (int i = 3; i < 8; ++i)
    for (double x : cube_points[static_cast<std::size_t>(i)]) put(s, x, big_endian);
  s += "\n$EndNodes\n$Elements\n";
  sz(s, 2), sz(s, 7), sz(s, 1), sz(s, 7);
  i32(s, 1), i32(s, 1), i32(s, 1), sz(s, 1);  // a line
  sz(s, 1), sz(s, 1), sz(s, 2);
  i32(s, 2), i32(s, 1), i32(s, 3), sz(s, 6);  // the quads
  for (int e = 0; e < 6; ++e) {
    sz(s, std::uint64_t(e + 2));
    for (int v : cube_quads[static_cast<std::size_t>(e)]) sz(s, std::uint64_t(v + 1));
  }
  s += "\n$EndElements\n$NodeData\n1\n\"x\"\n1\n0\n3\n0\n1\n1\n";
  i32(s, 1), put(s, 2.0, big_endian);
  s += "\n$EndNodeData\n";
  return s;
}

/// binary MEDIT, version 1-4, with Corners (skipped by its position) and a triangle-free quad section
std::string meshb(int version, bool big_endian = false) {
  const bool i64 = version == 4, p64 = version >= 3, r64 = version >= 2;
  std::string s;
  auto i32 = [&](long long v) { put(s, std::int32_t(v), big_endian); };
  auto integer = [&](long long v) {
    if (i64) put(s, std::int64_t(v), big_endian);
    else put(s, std::int32_t(v), big_endian);
  };
  auto pos = [&](std::size_t v) {
    if (p64) put(s, std::int64_t(v), big_endian);
    else put(s, std::int32_t(v), big_endian);
  };
  auto next_after = [&](std::size_t data_bytes) { return s.size() + (p64 ? 8 : 4) + data_bytes; };
  i32(1), i32(version);
  i32(3), pos(next_after(4)), i32(3);  // Dimension 3
  const std::size_t isz = i64 ? 8 : 4, rsz = r64 ? 8 : 4;
  i32(4), pos(next_after(isz + 8 * (3 * rsz + isz))), integer(8);
  for (const auto& p : cube_points) {
    for (double x : p) {
      if (r64) put(s, x, big_endian);
      else put(s, static_cast<float>(x), big_endian);
    }
    integer(7);
  }
  i32(13), pos(next_after(isz + 2 * isz)), integer(2), integer(1), integer(2);  // Corners: skipped
  i32(7), pos(next_after(isz + 6 * 5 * isz)), integer(6);
  for (const auto& q : cube_quads) {
    for (int v : q) integer(v + 1);
    integer(3);
  }
  i32(54), pos(0);
  return s;
}

/// VTK XML: `fmt` "ascii", "binary" (base64 inline) or "appended" (`raw` or base64), header UInt32 or UInt64
std::string vtk_xml(bool polydata, const std::string& fmt, bool raw = true, bool header64 = false,
                    bool big_endian = false, bool zlib = false) {
  std::string appended;
  auto block = [&](const std::string& bytes) {
    std::string h, body = bytes;
    auto hv = [&](std::uint64_t v) {
      if (header64) put(h, v, big_endian);
      else put(h, static_cast<std::uint32_t>(v), big_endian);
    };
#if defined(CGAL_WHISKER_WEAVING_HAS_ZLIB)
    if (zlib) {  // vtkZLibDataCompressor layout: 2 blocks of 64 bytes at most
      const std::size_t bs = 64;
      std::vector<std::string> parts;
      for (std::size_t i = 0; i < bytes.size(); i += bs) {
        std::string in = bytes.substr(i, bs);
        uLongf n = compressBound(static_cast<uLong>(in.size()));
        std::string out(n, '\0');
        compress(reinterpret_cast<Bytef*>(&out[0]), &n, reinterpret_cast<const Bytef*>(in.data()),
                 static_cast<uLong>(in.size()));
        out.resize(n);
        parts.push_back(out);
      }
      hv(parts.size()), hv(bs), hv(bytes.size() % bs);
      body.clear();
      for (const auto& p : parts) hv(p.size()), body += p;
    } else
#endif
    {
      (void)zlib;
      hv(bytes.size());
    }
    return std::make_pair(h, body);
  };
  auto array = [&](const std::string& type, const std::string& name, int comps, const std::string& bytes,
                   const std::string& ascii) {
    std::string s = "<DataArray type=\"" + type + "\" Name=\"" + name + "\"" +
                    (comps > 1 ? " NumberOfComponents=\"" + std::to_string(comps) + "\"" : std::string()) +
                    " format=\"" + fmt + "\"";
    if (fmt == "ascii") return s + ">\n" + ascii + "\n<InformationKey name=\"x\"><Value>7 7</Value></InformationKey>\n</DataArray>\n";
    auto hb = block(bytes);
    if (fmt == "binary")  // the header encoded apart when compressed (as VTK does), else with the data
      return s + ">\n  " + (zlib ? base64(hb.first) + base64(hb.second) : base64(hb.first + hb.second)) +
             "\n</DataArray>\n";
    s += " offset=\"" + std::to_string(appended.size()) + "\"/>\n";
    appended += raw ? hb.first + hb.second : (zlib ? base64(hb.first) + base64(hb.second) : base64(hb.first + hb.second));
    return s;
  };
  std::string pts, pa, conn, ca, offs, oa, types, ta;
  for (const auto& p : cube_points)
    for (double x : p) put(pts, x, big_endian), pa += std::to_string(x) + " ";
  for (const auto& q : cube_quads)
    for (int v : q) put(conn, std::int64_t(v), big_endian), ca += std::to_string(v) + " ";
  for (int o = 4; o <= 24; o += 4) put(offs, std::int32_t(o), big_endian), oa += std::to_string(o) + " ";
  for (int i = 0; i < 6; ++i) types += static_cast<char>(9), ta += "9 ";
  std::string s = "<?xml version=\"1.0\"?>\n<!-- written by test_read_formats -->\n<VTKFile type=\"" +
                  std::string(polydata ? "PolyData" : "UnstructuredGrid") + "\" version=\"1.0\" byte_order=\"" +
                  (big_endian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" + (header64 ? "UInt64" : "UInt32") +
                  "\"" + (zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n";
  s += polydata ? "<PolyData>\n<Piece NumberOfPoints=\"8\" NumberOfPolys=\"6\">\n"
                : "<UnstructuredGrid>\n<Piece NumberOfPoints=\"8\" NumberOfCells=\"6\">\n";
  s += "<PointData></PointData>\n<Points>\n" + array("Float64", "Points", 3, pts, pa) + "</Points>\n";
  s += polydata ? "<Polys>\n" : "<Cells>\n";
  s += array("Int64", "connectivity", 1, conn, ca) + array("Int32", "offsets", 1, offs, oa);
  if (!polydata) s += array("UInt8", "types", 1, types, ta);
  s += polydata ? "</Polys>\n</Piece>\n</PolyData>\n" : "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  if (fmt == "appended")
    s += "<AppendedData encoding=\"" + std::string(raw ? "raw" : "base64") + "\">\n   _" + appended + "\n</AppendedData>\n";
  return s + "</VTKFile>\n";
}

/// every prefix shorter than `keep_from` bytes is refused, without a throw
void check_truncations(const std::string& name, const std::string& bytes, std::size_t keep_from) {
  std::size_t refused = 0;
  for (std::size_t cut = 0; cut < keep_from; ++cut) {
    std::istringstream in(bytes.substr(0, cut));
    const std::string ext = name.substr(name.rfind('.') + 1);
    bool bad = true;
    REQUIRE_NOTHROW([&] {
      auto r = WW::read_polygon_soup(in, ext);
      bad = !r.ok() || !WW::validate_surface(r.value()).ok();
      if (!r.ok() && r.error().message.empty()) bad = false;  // an error must say something
    }());
    INFO(name << " cut at byte " << cut << " of " << bytes.size());
    CHECK(bad);
    refused += bad;
  }
  CHECK(refused == keep_from);
}

}  // namespace

TEST_CASE("binary legacy VTK") {
  check_cube(read_bytes("classic_pd.vtk", legacy_vtk(true, false)).value());
  check_cube(read_bytes("classic_ug.vtk", legacy_vtk(false, false)).value());
  check_cube(read_bytes("v51_pd.vtk", legacy_vtk(true, true)).value());
  check_cube(read_bytes("v51_ug.VTK", legacy_vtk(false, true, false)).value());
  SECTION("truncated anywhere before the last newline") {
    std::string f = legacy_vtk(false, true);
    std::size_t end = f.find("POINT_DATA");
    check_truncations("t.vtk", f, end - 1);
  }
  SECTION("counts that do not fit, a little-endian file, a bad type") {
    std::string f = legacy_vtk(false, false);
    std::string g = f;
    g.replace(g.find("POINTS 8"), 8, "POINTS 9000000000");
    auto r = read_bytes("count.vtk", g);
    CHECK(r.error().kind == Error_kind::unreadable_file);
    CHECK(contains(r.error().message, "POINTS declares 9000000000 points"));
    CHECK(contains(r.error().message, "count.vtk"));
    CHECK(contains(r.error().message, "byte "));
    g = f;
    g.replace(g.find("CELLS 6 30"), 10, "CELLS 6 31");
    CHECK(!read_bytes("size.vtk", g).ok());
    // the cell sizes read little-endian: a cell of 67108864 vertices
    g = f;
    std::size_t c = g.find("CELLS 6 30\n") + 11;
    g[c] = 4, g[c + 3] = 0;
    r = read_bytes("le.vtk", g);
    CHECK(contains(r.error().message, "cell 0 of CELLS has 67108864 vertices"));
    g = f;
    g.replace(g.find("8 double"), 8, "8 quad64");
    CHECK(read_bytes("type.vtk", g).error().kind == Error_kind::unsupported_format);
  }
}

TEST_CASE("binary Gmsh 2.2 and 4.1") {
  check_cube(read_bytes("c22.msh", msh22()).value());
  check_cube(read_bytes("c22be.msh", msh22(true)).value());
  check_cube(read_bytes("c41.msh", msh41()).value());
  check_cube(read_bytes("c41_4.msh", msh41(4)).value());
  check_cube(read_bytes("c41be.msh", msh41(8, true)).value());
  SECTION("truncated anywhere") {
    check_truncations("t22.msh", msh22(), msh22().size() - 1);
    check_truncations("t41.msh", msh41(), msh41().find("$NodeData") - 1);
  }
  SECTION("bad counts, endianness, types") {
    std::string f = msh22();
    std::string g = f;
    g.replace(g.find("$Nodes\n8\n"), 9, "$Nodes\n80\n");
    auto r = read_bytes("n.msh", g);
    CHECK(contains(r.error().message, "$Nodes declares 80 nodes of 28 bytes each"));
    g = f;
    g.replace(g.find("$Elements\n8\n"), 12, "$Elements\n9\n");  // one element more than the blocks hold
    r = read_bytes("e.msh", g);
    CHECK(!r.ok());
    CHECK(contains(r.error().message, "byte "));
    g = f;
    std::size_t one = g.find("2.2 1 8\n") + 8;
    g[one] = 2;
    r = read_bytes("endian.msh", g);
    CHECK(contains(r.error().message, "endianness check integer of $MeshFormat is 2"));
    g = f;
    g.replace(g.find("2.2 1 8"), 7, "2.2 1 4");
    CHECK(read_bytes("ds.msh", g).error().kind == Error_kind::unsupported_format);
    g = f;
    std::size_t el = g.find("$Elements\n8\n") + 12;
    g[el] = 99;  // element type 99
    r = read_bytes("type.msh", g);
    CHECK(r.error().kind == Error_kind::unsupported_format);
    CHECK(contains(r.error().message, "element type 99"));
    g = msh41();
    std::size_t nodes = g.find("$Nodes\n") + 7;
    g[nodes + 8] = 9;  // numNodes 9 of 8
    r = read_bytes("n41.msh", g);
    CHECK(!r.ok());
    g = msh41();
    g[nodes + 8 + 6] = 1;  // numNodes 2^48 + 8
    r = read_bytes("huge41.msh", g);
    CHECK(contains(r.error().message, "$Nodes declares 281474976710664 nodes"));
    g = f;
    g.replace(g.find("$EndNodes"), 9, "$EndNode$");
    CHECK(contains(read_bytes("end.msh", g).error().message, "expected $EndNodes"));
    // an undefined node tag
    g = msh22();
    std::size_t q = g.find("$Elements\n8\n") + 12 + 28 + 12 + 4 + 8;
    g[q] = 99;
    r = read_bytes("tag.msh", g);
    CHECK(r.error().kind == Error_kind::index_out_of_range);
    CHECK(contains(r.error().message, "node 99"));
  }
}

TEST_CASE("binary MEDIT .meshb") {
  for (int v = 1; v <= 4; ++v) {
    INFO("version " << v);
    check_cube(read_bytes("c" + std::to_string(v) + ".meshb", meshb(v)).value());
    check_cube(read_bytes("c" + std::to_string(v) + "be.meshb", meshb(v, true)).value());
  }
  SECTION("truncated anywhere") {
    for (int v = 1; v <= 4; ++v) check_truncations("t.meshb", meshb(v), meshb(v).size());
  }
  SECTION("bad header, counts, positions") {
    std::string f = meshb(3);
    std::string g = f;
    g[4] = 5;
    auto r = read_bytes("v.meshb", g);
    CHECK(r.error().kind == Error_kind::unsupported_format);
    CHECK(contains(r.error().message, "version 5"));
    g = f;
    g[0] = 2;
    CHECK(contains(read_bytes("code.meshb", g).error().message, "expected the binary MEDIT code 1"));
    g = f;
    std::size_t vc = 8 + 4 + 8 + 4 + 4 + 8;  // Vertices count
    g[vc + 3] = 0x10;
    r = read_bytes("count.meshb", g);
    CHECK(contains(r.error().message, "Vertices declares 268435464 vertices"));
    g = f;
    std::size_t corners = f.size() - (4 + 8) - (4 + 8 + 4 + 6 * 20) - (4 + 8 + 4 + 2 * 4);  // End, Quadrilaterals, Corners
    g[corners + 4 + 5] = 1;  // its next position beyond the end
    r = read_bytes("pos.meshb", g);
    CHECK(contains(r.error().message, "beyond the end"));
    g = f;
    for (int k = 0; k < 8; ++k) g[corners + 4 + static_cast<std::size_t>(k)] = 0;
    CHECK(contains(read_bytes("zero.meshb", g).error().message, "cannot be skipped"));
    CHECK(read_bytes("ascii.meshb", "MeshVersionFormatted 2\nDimension 3\n").error().kind ==
          Error_kind::unsupported_format);
    CHECK(contains(read_bytes("short.meshb", "\x01\x00").error().message, "too short"));
  }
}

TEST_CASE("VTK XML .vtu and .vtp") {
  for (bool pd : {false, true}) {
    const std::string ext = pd ? ".vtp" : ".vtu";
    INFO(ext);
    check_cube(read_bytes("ascii" + ext, vtk_xml(pd, "ascii")).value());
    check_cube(read_bytes("bin" + ext, vtk_xml(pd, "binary")).value());
    check_cube(read_bytes("bin64" + ext, vtk_xml(pd, "binary", true, true)).value());
    check_cube(read_bytes("binbe" + ext, vtk_xml(pd, "binary", true, false, true)).value());
    check_cube(read_bytes("raw" + ext, vtk_xml(pd, "appended", true)).value());
    check_cube(read_bytes("raw64be" + ext, vtk_xml(pd, "appended", true, true, true)).value());
    check_cube(read_bytes("b64" + ext, vtk_xml(pd, "appended", false)).value());
  }
  SECTION("zlib-compressed data") {
#if defined(CGAL_WHISKER_WEAVING_HAS_ZLIB)
    check_cube(read_bytes("z.vtu", vtk_xml(false, "binary", true, false, false, true)).value());
    check_cube(read_bytes("z.vtp", vtk_xml(true, "appended", true, true, false, true)).value());
    check_cube(read_bytes("zb.vtu", vtk_xml(false, "appended", false, false, true, true)).value());
    std::string f = vtk_xml(false, "appended", true, false, false, true);
    std::size_t a = f.find('_', f.find("<AppendedData")) + 1;
    std::string g = f;
    // the points: 192 bytes in 3 blocks, a header of 6 UInt32; then the first zlib stream
    g[a + 24 + 5] = static_cast<char>(g[a + 24 + 5] ^ 0x55);
    auto r = read_bytes("broken.vtu", g);
    INFO(r.error().message);
    CHECK(contains(r.error().message, "does not decompress"));
    CHECK(contains(r.error().message, "Points"));
    g = f;
    g[a + 4] = 0, g[a + 5] = 0, g[a + 6] = 0, g[a + 7] = 0x7F;  // block size 2^31
    r = read_bytes("bs.vtu", g);
    CHECK(!r.ok());
    check_truncations("tz.vtu", f, f.size() - 1);
#else
    // no zlib in this build: the file is refused as such
    std::string f = vtk_xml(false, "binary");
    f.replace(f.find("header_type"), 0, "compressor=\"vtkZLibDataCompressor\" ");
    auto r = read_bytes("z.vtu", f);
    CHECK(r.error().kind == Error_kind::unsupported_format);
    CHECK(contains(r.error().message, "zlib"));
#endif
  }
  SECTION("truncated anywhere") {
    check_truncations("t.vtu", vtk_xml(false, "ascii"), vtk_xml(false, "ascii").size() - 1);
    check_truncations("t.vtp", vtk_xml(true, "appended", true), vtk_xml(true, "appended", true).size() - 1);
    check_truncations("t64.vtu", vtk_xml(false, "appended", false), vtk_xml(false, "appended", false).size() - 1);
    check_truncations("tb.vtu", vtk_xml(false, "binary"), vtk_xml(false, "binary").size() - 1);
  }
  SECTION("bad content") {
    std::string f = vtk_xml(false, "binary");
    std::string g = f;
    g.replace(g.find("NumberOfPoints=\"8\""), 18, "NumberOfPoints=\"9\"");
    auto r = read_bytes("np.vtu", g);
    CHECK(contains(r.error().message, "expected 216"));
    g = f;
    std::size_t b = g.find("format=\"binary\">\n  ") + 19;
    g[b + 3] = '!';
    r = read_bytes("b64.vtu", g);
    INFO(r.error().message);
    CHECK(contains(r.error().message, "invalid character '!' in base64 data"));
    CHECK(contains(r.error().message, "line 8"));
    g = f;
    g.replace(g.find("UnstructuredGrid\""), 17, "ImageData\"");
    CHECK(read_bytes("img.vtu", g).error().kind == Error_kind::unsupported_format);
    g = f;
    g.replace(g.find("Float64"), 7, "Float16");
    CHECK(read_bytes("f16.vtu", g).error().kind == Error_kind::unsupported_format);
    g = f;
    g.replace(g.find("</Cells>"), 8, "</Cels>");
    CHECK(contains(read_bytes("tag.vtu", g).error().message, "</Cels> closes <Cells>"));
    g = vtk_xml(false, "appended", true);
    g.replace(g.find("offset=\"0\""), 10, "offset=\"99999\"");
    CHECK(contains(read_bytes("off.vtu", g).error().message, "beyond the end"));
    g = vtk_xml(false, "appended", true);
    std::size_t a = g.find('_', g.find("<AppendedData")) + 1;
    g[a + 2] = 0x10;  // the first array's byte count: 1 MB
    r = read_bytes("hdr.vtu", g);
    CHECK(contains(r.error().message, "declares 1048768 bytes"));
    g = vtk_xml(false, "ascii");
    g.replace(g.find("0 3 2 1"), 1, "9");
    r = read_bytes("idx.vtu", g);
    CHECK(r.error().kind == Error_kind::index_out_of_range);
    std::string deep = "<VTKFile type=\"PolyData\">";
    for (int i = 0; i < 200; ++i) deep += "<a>";
    CHECK(contains(read_bytes("deep.vtp", deep).error().message, "nested"));
  }
}

TEST_CASE("binary readers survive mutated input") {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"vtk", legacy_vtk(false, true)}, {"vtk", legacy_vtk(true, false)}, {"msh", msh22()},
      {"msh", msh41()},                 {"meshb", meshb(2)},             {"meshb", meshb(4)},
      {"vtu", vtk_xml(false, "binary")}, {"vtp", vtk_xml(true, "appended", true)},
      {"vtu", vtk_xml(false, "appended", false, true)}};
  std::mt19937 rng(2025);
  std::size_t ok = 0, failed = 0;
  for (const auto& f : files)
    for (int trial = 0; trial < 300; ++trial) {
      std::string s = f.second;
      const int edits = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < edits; ++k) {
        std::size_t p = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[p] = static_cast<char>(rng() & 0xFF); break;
          case 1: s[p] = static_cast<char>(s[p] ^ (1 << (rng() % 8))); break;
          case 2: s.erase(p, 1 + rng() % 4); break;
        }
        if (s.empty()) s = "x";
      }
      std::istringstream in(s);
      REQUIRE_NOTHROW([&] {
        auto r = WW::read_polygon_soup(in, f.first);
        if (r.ok()) {
          WW::validate_surface(r.value());
          ++ok;
        } else {
          CHECK(!r.error().message.empty());
          ++failed;
        }
      }());
    }
  CHECK(failed > 0);
  INFO(ok << " mutated files read, " << failed << " refused");
  CHECK(ok + failed == files.size() * 300);
}
