// fuzz_readers: a deterministic, seeded mutation fuzzer of the input readers.
//
// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Every mutant is written to a file and given to the library's public entry
// points, as the program does:
//   read_polygon_soup(path) -> validate_surface(soup) (both orientation modes)
//     -> check_even(), reflex_quad_corners() on a valid surface;
//   read_hex_mesh(path) for .vtk and .mesh mutants.
// Nothing is caught around them but std::bad_alloc (counted, tolerated): any
// other exception escaping is a failure, reported with the mutant. A result
// that breaks the documented contract is a failure too: an error without a
// kind or message, a "valid" surface with an index out of range or a
// non-finite coordinate, a hex mesh with the same. Built with
// -fsanitize=address,undefined (scripts/sanitize_check.sh) every sanitizer
// report aborts the run; the mutant's file is then left in the work folder
// and `current.txt` there names it and its mutations (UBSan does not run
// death callbacks; ASan's also prints it).
//
// Mutant i is a function of (--seed, i) only: `--only I` replays it.
//
// usage: fuzz_readers [--seed S] [--iterations N] [--work-dir DIR]
//                     [--from I] [--only I] [--keep] [--verbose] SEED_FILE...
//        fuzz_readers --write-seeds DIR SEED_FILE...            (seed files as made here)
//        fuzz_readers --write-libfuzzer-corpus DIR SEED_FILE... (same, prefixed by the flavour byte)
//        fuzz_readers --replay FILE...                          (run the checks on files)
//
// Seeds: every SEED_FILE as is (any supported extension, valid or not), and
// every SEED_FILE that is a valid surface converted to each input flavour:
// .off .obj .vtk (POLYDATA) with the library's writer write_quad_surface(),
// and, written here (the library writes no surface in these), an .obj with
// every index form, a .vtk UNSTRUCTURED_GRID, a .vtk 5.1 (OFFSETS /
// CONNECTIVITY), Gmsh 2.2 and 4.1 .msh and a MEDIT .mesh. Plus a 2x1x1 hex
// block written by write_hex_mesh() as .vtk, .mesh and .msh (Gmsh 4.1).
//
// With -DWW_LIBFUZZER the file is instead a libFuzzer target
// (LLVMFuzzerTestOneInput): byte 0 of the input picks the flavour, the rest
// is the file (see doc/Whisker_weaving/sanitize.md).

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <new>
#include <sstream>
#include <string>
#include <typeinfo>
#include <unistd.h>
#include <vector>

#if defined(__has_include)
#if __has_include(<sanitizer/common_interface_defs.h>)
#include <sanitizer/common_interface_defs.h>
#define WW_HAVE_SANITIZER_INTERFACE 1
#endif
#endif

namespace WW = CGAL::Whisker_weaving;
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------ checks

/// What the checks of one file found (for the statistics).
struct Outcome {
  std::string soup = "-";     // "ok" or the error kind of read_polygon_soup
  std::string surface = "-";  // "-" (not reached), "ok" or the error kind of validate_surface
  std::string hex = "-";      // "-" (not a .vtk/.mesh), "ok" or the error kind of read_hex_mesh
  std::vector<std::string> failures;
  bool bad_alloc = false;
};

bool finite(const WW::Point_3d& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

std::string kind_of(const WW::Error& e) { return WW::to_string(e.kind); }

void check_error(const WW::Error& e, const char* where, Outcome& out) {
  if (e.kind == WW::Error_kind::none) out.failures.push_back(std::string(where) + " failed with Error_kind::none");
  if (e.message.empty()) out.failures.push_back(std::string(where) + " gave an empty message (" + kind_of(e) + ")");
}

/// the exception being handled, in words
std::string current_exception_text() {
  try {
    throw;
  } catch (const std::exception& e) {
    return std::string(typeid(e).name()) + ": " + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

void check_surface_path(const std::string& path, Outcome& out) {
  WW::Result<WW::Polygon_soup> soup = WW::read_polygon_soup(path);
  if (!soup.ok()) {
    out.soup = kind_of(soup.error());
    check_error(soup.error(), "read_polygon_soup", out);
    return;
  }
  out.soup = "ok";
  for (int repair = 1; repair >= 0; --repair) {
    WW::Validation_options opt;
    opt.repair_orientation = repair != 0;
    WW::Result<WW::Validated_surface> v = WW::validate_surface(soup.value(), opt);
    if (repair) out.surface = v.ok() ? "ok" : kind_of(v.error());
    if (!v.ok()) {
      check_error(v.error(), "validate_surface", out);
      continue;
    }
    const WW::Quad_surface& s = v.value().surface;
    for (const auto& p : s.points)
      if (!finite(p)) {
        out.failures.push_back("validate_surface accepted a non-finite coordinate");
        break;
      }
    for (const auto& q : s.quads)
      for (int c : q)
        if (c < 0 || static_cast<std::size_t>(c) >= s.points.size()) {
          out.failures.push_back("validate_surface accepted a quad with node " + std::to_string(c) + " of " +
                                 std::to_string(s.points.size()));
          return;
        }
    if (v.value().report.quads != s.quads.size())
      out.failures.push_back("validate_surface: report.quads != the number of quads");
    WW::Status even = WW::check_even(v.value().report);
    if (!even.ok()) check_error(even, "check_even", out);
    (void)WW::reflex_quad_corners(s);
  }
}

void check_hex_path(const std::string& path, Outcome& out) {
  WW::Result<WW::Hex_mesh> m = WW::read_hex_mesh(path);
  if (!m.ok()) {
    out.hex = kind_of(m.error());
    check_error(m.error(), "read_hex_mesh", out);
    return;
  }
  out.hex = "ok";
  const WW::Hex_mesh& h = m.value();
  for (const auto& p : h.points)
    if (!finite(p)) {
      out.failures.push_back("read_hex_mesh accepted a non-finite coordinate");
      break;
    }
  for (const auto& c : h.hexes)
    for (int n : c)
      if (n < 0 || static_cast<std::size_t>(n) >= h.points.size()) {
        out.failures.push_back("read_hex_mesh accepted a hex with node " + std::to_string(n));
        return;
      }
  if (!h.on_surface.empty() && h.on_surface.size() != h.points.size())
    out.failures.push_back("read_hex_mesh: on_surface has the wrong size");
}

std::string lower_ext(const std::string& path) { return WW::internal::lower_extension(path); }

/// runs every check on the file at `path`; catches only std::bad_alloc (and,
/// to report it, any other exception, which is then a failure)
Outcome check_file(const std::string& path) {
  Outcome out;
  const std::string ext = lower_ext(path);
  try {
    check_surface_path(path, out);
  } catch (const std::bad_alloc&) {
    out.bad_alloc = true;
  } catch (...) {
    out.failures.push_back("exception escaped read_polygon_soup/validate_surface: " + current_exception_text());
  }
  if (ext == ".vtk" || ext == ".mesh") {
    try {
      check_hex_path(path, out);
    } catch (const std::bad_alloc&) {
      out.bad_alloc = true;
    } catch (...) {
      out.failures.push_back("exception escaped read_hex_mesh: " + current_exception_text());
    }
  }
  return out;
}

// ------------------------------------------------------------------ seeds

struct Seed {
  std::string name;  // where it comes from, e.g. "tetra_dice.off as msh22"
  std::string ext;   // ".off", ...
  std::string text;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool write_all(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  return !out.fail();
}

std::string num(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

std::string xyz(const WW::Point_3d& p) { return num(p[0]) + " " + num(p[1]) + " " + num(p[2]); }

std::string obj_all_index_forms(const WW::Quad_surface& s) {
  std::ostringstream o;
  o << "# every OBJ index form\nmtllib x.mtl\no part\n";
  for (const auto& p : s.points) o << "v " << xyz(p) << "\n";
  o << "vt 0 0\nvn 0 0 1\ng sides\ns off\n";
  const char* forms[] = {"%", "%/1", "%//1", "%/1/1"};
  std::size_t i = 0;
  const long long n = static_cast<long long>(s.points.size());
  for (const auto& q : s.quads) {
    o << "f";
    for (int k = 0; k < 4; ++k, ++i) {
      std::string idx = (i % 3 == 2) ? std::to_string(q[k] - n) : std::to_string(q[k] + 1);
      std::string f = forms[i % 4];
      f.replace(f.find('%'), 1, idx);
      o << " " << f;
    }
    o << "\n";
  }
  return o.str();
}

std::string vtk_points(const WW::Quad_surface& s, const char* version, const char* dataset) {
  std::ostringstream o;
  o << "# vtk DataFile Version " << version << "\nfuzz seed\nASCII\nDATASET " << dataset << "\nPOINTS "
    << s.points.size() << " double\n";
  for (const auto& p : s.points) o << xyz(p) << "\n";
  return o.str();
}

std::string vtk_ugrid(const WW::Quad_surface& s) {
  std::ostringstream o;
  o << vtk_points(s, "3.0", "UNSTRUCTURED_GRID");
  o << "CELLS " << s.quads.size() + 2 << " " << 5 * s.quads.size() + 5 << "\n1 0\n2 0 1\n";
  for (const auto& q : s.quads) o << "4 " << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  o << "CELL_TYPES " << s.quads.size() + 2 << "\n1\n3\n";
  for (std::size_t i = 0; i < s.quads.size(); ++i) o << "9\n";
  o << "POINT_DATA " << s.points.size() << "\nSCALARS s float 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) o << "0 ";
  o << "\n";
  return o.str();
}

std::string vtk_51(const WW::Quad_surface& s) {
  std::ostringstream o;
  o << vtk_points(s, "5.1", "POLYDATA") << "METADATA\nINFORMATION 0\n\n";
  o << "POLYGONS " << s.quads.size() + 1 << " " << 4 * s.quads.size() << "\nOFFSETS vtktypeint64\n";
  for (std::size_t i = 0; i <= s.quads.size(); ++i) o << 4 * i << " ";
  o << "\nCONNECTIVITY vtktypeint64\n";
  for (const auto& q : s.quads) o << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
  o << "CELL_DATA " << s.quads.size() << "\nSCALARS id int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < s.quads.size(); ++i) o << i << " ";
  o << "\n";
  return o.str();
}

std::string msh22(const WW::Quad_surface& s) {
  // node tags are not contiguous: tag = 10 * (index + 1)
  std::ostringstream o;
  o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"surface\"\n$EndPhysicalNames\n";
  o << "$Nodes\n" << s.points.size() << "\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) o << 10 * (i + 1) << " " << xyz(s.points[i]) << "\n";
  o << "$EndNodes\n$Elements\n" << s.quads.size() + 2 << "\n1 15 2 0 1 10\n2 1 2 0 1 10 20\n";
  std::size_t id = 3;
  for (const auto& q : s.quads) {
    o << id++ << " 3 2 1 1";
    for (int k = 0; k < 4; ++k) o << " " << 10 * (q[k] + 1);
    o << "\n";
  }
  o << "$EndElements\n$NodeData\n1\n\"x\"\n1\n0.0\n3\n0\n1\n1\n10 0\n$EndNodeData\n";
  return o.str();
}

std::string msh41(const WW::Quad_surface& s) {
  std::ostringstream o;
  const std::size_t n = s.points.size();
  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  o << "$Entities\n1 0 1 0\n1 0 0 0 0\n1 0 0 0 1 1 1 1 1 1\n$EndEntities\n";
  // block 1: node 1 on a point entity; block 2: the others on the surface, with parametric coordinates
  o << "$Nodes\n2 " << n << " 1 " << n << "\n0 1 0 1\n1\n" << xyz(s.points[0]) << "\n";
  o << "2 1 1 " << n - 1 << "\n";
  for (std::size_t i = 2; i <= n; ++i) o << i << "\n";
  for (std::size_t i = 1; i < n; ++i) o << xyz(s.points[i]) << " 0.5 0.5\n";
  o << "$EndNodes\n$Elements\n3 " << s.quads.size() + 2 << " 1 " << s.quads.size() + 2 << "\n";
  o << "0 1 15 1\n1 1\n1 1 1 1\n2 1 2\n2 1 3 " << s.quads.size() << "\n";
  std::size_t id = 3;
  for (const auto& q : s.quads) o << id++ << " " << q[0] + 1 << " " << q[1] + 1 << " " << q[2] + 1 << " " << q[3] + 1 << "\n";
  o << "$EndElements\n";
  return o.str();
}

std::string medit(const WW::Quad_surface& s) {
  std::ostringstream o;
  o << "MeshVersionFormatted 2\n\nDimension\n3\n\nVertices\n" << s.points.size() << "\n";
  for (const auto& p : s.points) o << xyz(p) << " 0\n";
  o << "# a comment\nEdges\n1\n1 2 0\nCorners\n1\n1\nQuadrilaterals\n" << s.quads.size() << "\n";
  for (const auto& q : s.quads) o << q[0] + 1 << " " << q[1] + 1 << " " << q[2] + 1 << " " << q[3] + 1 << " 3\n";
  o << "Normals\n1\n0 0 1\nEnd\n";
  return o.str();
}

/// the seeds of the library's writers: written to `dir`, read back
bool written_by_library(const fs::path& dir, const std::string& file, const WW::Quad_surface* s,
                        const WW::Hex_mesh* h, std::string& text) {
  const std::string path = (dir / file).string();
  WW::Status st = s ? WW::write_quad_surface(path, *s) : WW::write_hex_mesh(path, *h);
  if (!st.ok()) {
    std::fprintf(stderr, "fuzz_readers: cannot write the seed %s: %s\n", path.c_str(), st.message.c_str());
    return false;
  }
  text = read_all(path);
  fs::remove(path);
  return true;
}

WW::Hex_mesh hex_block() {
  // 2x1x1 unit hexes, nodes i + 3 j + 6 k
  WW::Hex_mesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) m.points.push_back({{double(i), double(j), double(k)}});
  for (int i = 0; i < 2; ++i) {
    auto id = [&](int a, int b, int c) { return (i + a) + 3 * b + 6 * c; };
    m.hexes.push_back({{id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0), id(0, 0, 1), id(1, 0, 1), id(1, 1, 1),
                        id(0, 1, 1)}});
  }
  m.on_surface.assign(m.points.size(), 1);
  return m;
}

std::vector<Seed> make_seeds(const std::vector<std::string>& files, const fs::path& work) {
  std::vector<Seed> seeds;
  for (const std::string& f : files) {
    const std::string base = fs::path(f).filename().string();
    seeds.push_back({base, lower_ext(f), read_all(f)});
    WW::Result<WW::Polygon_soup> soup = WW::read_polygon_soup(f);
    if (!soup.ok()) continue;
    WW::Result<WW::Validated_surface> v = WW::validate_surface(soup.value());
    if (!v.ok()) continue;
    const WW::Quad_surface& s = v.value().surface;
    std::string text;
    for (const char* e : {".off", ".obj", ".vtk"})
      if (written_by_library(work, "seed" + std::string(e), &s, nullptr, text))
        seeds.push_back({base + " written as " + e, e, text});
    seeds.push_back({base + " as obj (index forms)", ".obj", obj_all_index_forms(s)});
    seeds.push_back({base + " as vtk unstructured grid", ".vtk", vtk_ugrid(s)});
    seeds.push_back({base + " as vtk 5.1", ".vtk", vtk_51(s)});
    seeds.push_back({base + " as msh 2.2", ".msh", msh22(s)});
    seeds.push_back({base + " as msh 4.1", ".msh", msh41(s)});
    seeds.push_back({base + " as mesh", ".mesh", medit(s)});
  }
  const WW::Hex_mesh h = hex_block();
  std::string text;
  for (const char* e : {".vtk", ".mesh", ".msh"})
    if (written_by_library(work, "seed" + std::string(e), nullptr, &h, text))
      seeds.push_back({std::string("hex block written as ") + e, e, text});
  return seeds;
}

// ------------------------------------------------------------------ mutations

/// splitmix64: the same numbers on every platform (unlike std:: distributions)
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// uniform-ish in [0, n), n > 0
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  template <class T, std::size_t N>
  const T& pick(const T (&a)[N]) { return a[below(N)]; }
};

const char* const interesting_numbers[] = {
    "9223372036854775807", "-9223372036854775808", "9223372036854775808", "-9223372036854775809",
    "18446744073709551615", "99999999999999999999999", "2147483647", "-2147483648", "2147483648",
    "4294967295", "4294967296", "1099511627776", "16777217", "0", "-0", "-1", "1", "2", "3", "4", "5", "8",
    "9", "12", "1e308", "-1e308", "1e309", "1.7976931348623157e308", "1e150", "-1e150", "1e-320",
    "2.2250738585072014e-308", "nan", "-nan", "NaN", "inf", "-inf", "Infinity", "0x10", "1e", "--1", "+",
    "-", ".", "1.5", "4.1", "2.2", "5.1", "4", "3.0", "-2"};

const char* const interesting_tokens[] = {
    "$Nodes", "$EndNodes", "$Elements", "$EndElements", "$MeshFormat", "$EndMeshFormat", "$Entities",
    "OFF", "COFF", "NOFF", "4OFF", "BINARY", "POINTS", "POLYGONS", "CELLS", "CELL_TYPES", "OFFSETS",
    "CONNECTIVITY", "METADATA", "POINT_DATA", "CELL_DATA", "SCALARS", "LOOKUP_TABLE", "FIELD",
    "UNSTRUCTURED_GRID", "POLYDATA", "Vertices", "Quadrilaterals", "Triangles", "Hexahedra", "Dimension",
    "End", "v", "f", "fo", "\\", "#", "/", "//", " ", "\n", "\r\n", "\t", "\r", "\x80", "\xff"};

bool is_num_char(char c) { return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'; }

/// [begin, end) of the numbers in `t`: runs of number characters holding a digit
std::vector<std::pair<std::size_t, std::size_t>> numbers_in(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> r;
  std::size_t i = 0;
  while (i < t.size()) {
    if (!is_num_char(t[i])) {
      ++i;
      continue;
    }
    std::size_t b = i;
    bool digit = false;
    while (i < t.size() && is_num_char(t[i])) digit |= (t[i] >= '0' && t[i] <= '9'), ++i;
    if (digit) r.emplace_back(b, i);
  }
  return r;
}

/// line starts (the first is 0), and the end of the text
std::vector<std::size_t> line_starts(const std::string& t) {
  std::vector<std::size_t> r{0};
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] == '\n' && i + 1 < t.size()) r.push_back(i + 1);
  return r;
}

std::size_t line_end(const std::string& t, std::size_t b) {
  std::size_t e = t.find('\n', b);
  return e == std::string::npos ? t.size() : e + 1;
}

constexpr std::size_t max_mutant_size = std::size_t(1) << 20;

/// applies one random mutation to `t`; returns its name
std::string mutate_once(std::string& t, Rng& rng) {
  const std::size_t op = rng.below(100);
  if (t.empty()) {
    t = rng.pick(interesting_tokens);
    return "insert-into-empty";
  }
  if (op < 8) {  // bit flip
    std::size_t i = rng.below(t.size());
    t[i] = static_cast<char>(t[i] ^ (1 << rng.below(8)));
    return "bitflip@" + std::to_string(i);
  }
  if (op < 14) {  // random byte
    std::size_t i = rng.below(t.size());
    t[i] = static_cast<char>(rng.below(256));
    return "byte@" + std::to_string(i);
  }
  if (op < 22) {  // digit replacement
    std::vector<std::size_t> digits;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= '0' && t[i] <= '9') digits.push_back(i);
    if (!digits.empty()) {
      std::size_t i = digits[rng.below(digits.size())];
      t[i] = static_cast<char>('0' + rng.below(10));
      return "digit@" + std::to_string(i);
    }
  }
  if (op < 50) {  // a number replaced by an interesting one
    auto nums = numbers_in(t);
    if (!nums.empty()) {
      auto [b, e] = nums[rng.below(nums.size())];
      std::string v = rng.pick(interesting_numbers);
      t.replace(b, e - b, v);
      return "number@" + std::to_string(b) + "=" + v;
    }
  }
  if (op < 58) {  // a number +- small
    auto nums = numbers_in(t);
    if (!nums.empty()) {
      auto [b, e] = nums[rng.below(nums.size())];
      long long x = std::strtoll(t.substr(b, e - b).c_str(), nullptr, 10);
      long long d = static_cast<long long>(rng.below(5)) - 2;
      if (x > -1000000000 && x < 1000000000) {
        t.replace(b, e - b, std::to_string(x + d));
        return "delta@" + std::to_string(b) + "=" + std::to_string(d);
      }
    }
  }
  if (op < 64) {  // truncation
    std::size_t n = rng.below(t.size());
    t.resize(n);
    return "truncate@" + std::to_string(n);
  }
  auto lines = line_starts(t);
  if (op < 72) {  // line duplication (sometimes many times)
    std::size_t b = lines[rng.below(lines.size())], e = line_end(t, b);
    std::string line = t.substr(b, e - b);
    if (line.empty() || line.back() != '\n') line += '\n';
    std::size_t times = rng.below(4) == 0 ? 1 + rng.below(200) : 1;
    std::string rep;
    for (std::size_t k = 0; k < times && rep.size() + t.size() < max_mutant_size; ++k) rep += line;
    t.insert(e, rep);
    return "dupline@" + std::to_string(b) + "x" + std::to_string(times);
  }
  if (op < 80) {  // line deletion
    std::size_t b = lines[rng.below(lines.size())], e = line_end(t, b);
    t.erase(b, e - b);
    return "delline@" + std::to_string(b);
  }
  if (op < 84 && lines.size() > 1) {  // two lines swapped
    std::size_t i = rng.below(lines.size()), j = rng.below(lines.size());
    if (i > j) std::swap(i, j);
    if (i != j) {
      std::size_t bi = lines[i], ei = line_end(t, bi), bj = lines[j], ej = line_end(t, bj);
      std::string li = t.substr(bi, ei - bi), lj = t.substr(bj, ej - bj);
      if (lj.empty() || lj.back() != '\n') lj += '\n';
      t = t.substr(0, bi) + lj + t.substr(ei, bj - ei) + li + t.substr(ej);
      return "swaplines@" + std::to_string(i) + "," + std::to_string(j);
    }
  }
  if (op < 92) {  // an interesting token inserted
    std::size_t i = rng.below(t.size() + 1);
    std::string v = rng.pick(interesting_tokens);
    if (rng.below(2)) v = " " + v + " ";
    t.insert(i, v);
    return "token@" + std::to_string(i);
  }
  if (op < 96) {  // a chunk copied elsewhere
    std::size_t b = rng.below(t.size()), n = 1 + rng.below((std::min<std::size_t>)(t.size() - b, 256));
    std::string chunk = t.substr(b, n);
    std::size_t at = rng.below(t.size() + 1);
    t.insert(at, chunk);
    return "chunk@" + std::to_string(b) + "->" + std::to_string(at);
  }
  // a byte range erased
  std::size_t b = rng.below(t.size()), n = 1 + rng.below((std::min<std::size_t>)(t.size() - b, 64));
  t.erase(b, n);
  return "erase@" + std::to_string(b) + "+" + std::to_string(n);
}

struct Mutant {
  std::size_t seed_index;
  std::string text;
  std::string ops;
};

Mutant make_mutant(std::uint64_t seed, std::size_t i, const std::vector<Seed>& seeds) {
  Rng rng{seed * 0x100000001B3ull ^ (0xA0761D6478BD642Full * (i + 1))};
  rng.next();
  Mutant m;
  m.seed_index = i % seeds.size();
  m.text = seeds[m.seed_index].text;
  const std::size_t k = 1 + (rng.below(4) == 0 ? rng.below(8) : rng.below(2));  // 1-2 mostly, up to 8
  for (std::size_t j = 0; j < k; ++j) {
    if (!m.ops.empty()) m.ops += " ";
    m.ops += mutate_once(m.text, rng);
    if (m.text.size() > max_mutant_size) m.text.resize(max_mutant_size);
  }
  return m;
}

// ------------------------------------------------------------------ the run

// what the death callback and the watchdog print
char g_current[1024] = "";

void print_current() {
  if (g_current[0] != '\0') {
    const char head[] = "\nfuzz_readers: the failing input is ";
    ssize_t r = write(2, head, sizeof(head) - 1);
    r = write(2, g_current, std::strlen(g_current));
    r = write(2, "\n", 1);
    (void)r;
  }
}

extern "C" void on_alarm(int) {
  const char m[] = "\nfuzz_readers: one input took more than the time limit (a hang?)";
  ssize_t r = write(2, m, sizeof(m) - 1);
  (void)r;
  print_current();
  _exit(3);
}

std::string g_current_file;  // <work>/current.txt: g_current, for a run that dies

void set_current(const std::string& s) {
  std::snprintf(g_current, sizeof(g_current), "%s", s.c_str());
  if (!g_current_file.empty()) write_all(g_current_file, s + "\n");
}

int usage() {
  std::fprintf(stderr,
               "usage: fuzz_readers [--seed S] [--iterations N] [--work-dir DIR] [--from I] [--only I] [--keep]\n"
               "                    [--time-limit SECONDS] [--verbose] SEED_FILE...\n"
               "       fuzz_readers --write-seeds DIR SEED_FILE...\n"
               "       fuzz_readers --write-libfuzzer-corpus DIR SEED_FILE...\n"
               "       fuzz_readers --replay FILE...\n");
  return 2;
}

const char* const libfuzzer_flavours[] = {".off", ".obj", ".vtk", ".msh", ".mesh", ".vtu", ".vtp", ".meshb"};

}  // namespace

#ifdef WW_LIBFUZZER

// ------------------------------------------------------------------ libFuzzer
// Byte 0 picks the extension (libfuzzer_flavours[byte % 8]), the rest is the
// file. The file goes through the same checks; a failure aborts (a crash for
// libFuzzer), std::bad_alloc is ignored.

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const std::string dir = [] {
    fs::path d = fs::temp_directory_path() / ("ww_libfuzzer_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d.string();
  }();
  const std::string path = dir + "/input" + libfuzzer_flavours[data[0] % 8];
  if (!write_all(path, std::string(reinterpret_cast<const char*>(data) + 1, size - 1))) std::abort();
  Outcome o = check_file(path);
  if (!o.failures.empty()) {
    for (const auto& f : o.failures) std::fprintf(stderr, "fuzz_readers: FAILURE: %s\n", f.c_str());
    std::abort();
  }
  return 0;
}

#else

int main(int argc, char** argv) {
  std::uint64_t seed = 20260101;
  std::size_t iterations = 2000;
  long long only = -1;
  std::size_t from = 0;
  bool keep = false, verbose = false;
  unsigned time_limit = 60;
  std::string work_dir, write_seeds, write_corpus;
  bool replay = false;
  std::vector<std::string> files;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "fuzz_readers: %s needs a value\n", a.c_str());
        std::exit(usage());
      }
      return args[++i];
    };
    if (a == "--seed") seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--iterations") iterations = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--from") from = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--only") only = std::strtoll(value().c_str(), nullptr, 10);
    else if (a == "--work-dir") work_dir = value();
    else if (a == "--time-limit") time_limit = static_cast<unsigned>(std::strtoul(value().c_str(), nullptr, 10));
    else if (a == "--keep") keep = true;
    else if (a == "--verbose") verbose = true;
    else if (a == "--replay") replay = true;
    else if (a == "--write-seeds") write_seeds = value();
    else if (a == "--write-libfuzzer-corpus") write_corpus = value();
    else if (a == "-h" || a == "--help") return usage(), 0;
    else if (!a.empty() && a[0] == '-') return usage();
    else files.push_back(a);
  }
  if (files.empty()) return usage();

#ifdef WW_HAVE_SANITIZER_INTERFACE
  __sanitizer_set_death_callback(print_current);
#endif
  std::signal(SIGALRM, on_alarm);

  if (replay) {
    int bad = 0;
    for (const auto& f : files) {
      set_current(f);
      alarm(time_limit);
      Outcome o = check_file(f);
      alarm(0);
      std::printf("%s: soup %s, surface %s, hex %s%s\n", f.c_str(), o.soup.c_str(), o.surface.c_str(), o.hex.c_str(),
                  o.bad_alloc ? ", bad_alloc" : "");
      for (const auto& x : o.failures) std::printf("  FAILURE: %s\n", x.c_str()), bad = 1;
    }
    return bad;
  }

  fs::path work = work_dir.empty() ? fs::temp_directory_path() / ("fuzz_readers_" + std::to_string(getpid()))
                                   : fs::path(work_dir);
  std::error_code ec;
  fs::create_directories(work, ec);
  if (!fs::is_directory(work)) {
    std::fprintf(stderr, "fuzz_readers: cannot create the work folder %s\n", work.string().c_str());
    return 2;
  }
  for (const auto& f : files)
    if (!fs::is_regular_file(f)) {
      std::fprintf(stderr, "fuzz_readers: no seed file %s\n", f.c_str());
      return 2;
    }
  const std::vector<Seed> seeds = make_seeds(files, work);
  g_current_file = (work / "current.txt").string();

  if (!write_seeds.empty() || !write_corpus.empty()) {
    const bool prefixed = write_seeds.empty();
    const fs::path out = prefixed ? fs::path(write_corpus) : fs::path(write_seeds);
    fs::create_directories(out);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      std::string text = seeds[i].text;
      if (prefixed) {
        const std::size_t flavour =
            std::find(std::begin(libfuzzer_flavours), std::end(libfuzzer_flavours), seeds[i].ext) -
            std::begin(libfuzzer_flavours);
        text.insert(text.begin(), static_cast<char>(flavour % 8));
      }
      const std::string name = "seed" + std::to_string(i) + (prefixed ? std::string(".bin") : seeds[i].ext);
      write_all((out / name).string(), text);
      std::printf("%s: %s\n", name.c_str(), seeds[i].name.c_str());
    }
    return 0;
  }

  // the seeds themselves first: they must pass the checks
  int failed = 0;
  std::size_t bad_allocs = 0;
  std::map<std::string, std::map<std::string, std::size_t>> stats;  // flavour -> outcome -> count
  auto record = [&](const std::string& what, const Seed& s, const Outcome& o, const std::string& file) {
    stats[s.ext]["soup " + o.soup]++;
    if (o.surface != "-") stats[s.ext]["surface " + o.surface]++;
    if (o.hex != "-") stats[s.ext]["hex " + o.hex]++;
    if (o.bad_alloc) ++bad_allocs;
    if (!o.failures.empty()) {
      ++failed;
      std::printf("FAILURE on %s (seed %s; file %s):\n", what.c_str(), s.name.c_str(), file.c_str());
      for (const auto& f : o.failures) std::printf("  %s\n", f.c_str());
    }
  };
  for (std::size_t i = 0; i < seeds.size() && only < 0 && from == 0; ++i) {
    const std::string path = (work / ("seed-" + std::to_string(i) + seeds[i].ext)).string();
    write_all(path, seeds[i].text);
    set_current(path + " (seed " + std::to_string(i) + ": " + seeds[i].name + ")");
    alarm(time_limit);
    Outcome o = check_file(path);
    alarm(0);
    if (verbose)
      std::printf("seed %zu %s: soup %s, surface %s, hex %s\n", i, seeds[i].name.c_str(), o.soup.c_str(),
                  o.surface.c_str(), o.hex.c_str());
    record("seed " + std::to_string(i), seeds[i], o, path);
    if (o.failures.empty() && !keep) fs::remove(path);
  }

  const auto start = std::chrono::steady_clock::now();
  double slowest = 0;
  std::string slowest_what;
  const std::size_t first = only >= 0 ? static_cast<std::size_t>(only) : from;
  const std::size_t last = only >= 0 ? first + 1 : iterations;
  const std::size_t progress_every = (std::max<std::size_t>)(500, (last - (std::min)(first, last)) / 10);
  for (std::size_t i = first; i < last; ++i) {
    Mutant m = make_mutant(seed, i, seeds);
    const Seed& s = seeds[m.seed_index];
    const std::string path = (work / ("mutant-" + std::to_string(i) + s.ext)).string();
    if (!write_all(path, m.text)) {
      std::fprintf(stderr, "fuzz_readers: cannot write %s\n", path.c_str());
      return 2;
    }
    const std::string what = "mutant " + std::to_string(i) + " of seed " + std::to_string(m.seed_index) + " (" +
                             s.name + "), mutations: " + m.ops;
    set_current(path + ": " + what + " [replay: fuzz_readers --replay " + path + ", or --seed " +
                std::to_string(seed) + " --only " + std::to_string(i) + " with the same seed files]");
    const auto t0 = std::chrono::steady_clock::now();
    alarm(time_limit);
    Outcome o = check_file(path);
    alarm(0);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (dt > slowest) slowest = dt, slowest_what = what;
    if (verbose)
      std::printf("%zu %s: soup %s, surface %s, hex %s, %.4f s\n", i, m.ops.c_str(), o.soup.c_str(),
                  o.surface.c_str(), o.hex.c_str(), dt);
    record(what, s, o, path);
    if (o.failures.empty() && !keep) fs::remove(path);
    if (!verbose && only < 0 && (i + 1 - first) % progress_every == 0) {
      std::printf("  %zu/%zu mutants, %.1f s\n", i + 1, last,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
  }
  set_current("(finished)");
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf("fuzz_readers: seed %llu, %zu seed inputs, %zu mutants in %.1f s (slowest %.3f s: %s)\n",
              static_cast<unsigned long long>(seed), seeds.size(), last - first, total, slowest,
              slowest_what.c_str());
  for (const auto& [flavour, m] : stats) {
    std::printf("  %-5s", flavour.c_str());
    for (const auto& [k, n] : m) std::printf(" [%s: %zu]", k.c_str(), n);
    std::printf("\n");
  }
  if (bad_allocs) std::printf("  std::bad_alloc (tolerated): %zu\n", bad_allocs);
  std::printf("fuzz_readers: %d failure(s)\n", failed);
  if (!keep && failed == 0) {
    fs::remove(g_current_file, ec);
    if (work_dir.empty()) fs::remove_all(work, ec);
  }
  return failed ? 1 : 0;
}

#endif
