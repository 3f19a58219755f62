// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_READ_HEX_MESH_H
#define CGAL_WHISKER_WEAVING_IO_READ_HEX_MESH_H

/// \file IO/read_hex_mesh.h
/// Reading an all-hex mesh, with its blocks (`Hex_mesh::block`) and the
/// origins of its hexes (`Hex_mesh::origin`, legacy VTK only), from legacy
/// VTK (ASCII unstructured grid) or MEDIT (ASCII `.mesh`) files.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/internal/scanner.h>  // internal::Scanner
#include <CGAL/Whisker_weaving/IO/write_surface.h>  // internal::lower_extension

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// The tokens of a whole file (split by `Scanner`, without comments), with
/// strict number parsing (`strtod()`, `strtoll()`) and this reader's
/// messages ("'<path>' line N: cannot read ... from '<token>'").
class Hex_mesh_tokens {
 public:
  Hex_mesh_tokens(std::string text, std::string path) : text_(std::move(text)), path_(std::move(path)), s_(text_, 0) {}
  // the scanner points into text_
  Hex_mesh_tokens(const Hex_mesh_tokens&) = delete;
  Hex_mesh_tokens& operator=(const Hex_mesh_tokens&) = delete;

  /// the next token, across lines; false at the end of the file. With
  /// `set_skip_comments(true)`, a token starting with '#' starts a comment
  /// running to the end of its line.
  bool next(std::string& t) {
    for (;;) {
      const std::string_view v = s_.token();
      if (v.empty()) return false;
      if (skip_comments_ && v.front() == '#') {
        s_.next_line();
        continue;
      }
      token_line_ = s_.line();
      t.assign(v.data(), v.size());
      return true;
    }
  }
  /// the next token, without moving (`line()` is then its line)
  bool peek(std::string& t) {
    const Scanner save = s_;
    const bool ok = next(t);
    s_ = save;
    return ok;
  }
  void skip_line() { s_.next_line(); }
  /// skips the rest of the current line, then past the next empty (or
  /// blank) line: the end of a legacy VTK `METADATA` block
  void skip_past_blank_line() {
    s_.next_line();
    while (s_.bytes_left() > 0 && !s_.blank_line()) s_.next_line();
    s_.next_line();  // the blank line
  }
  void set_skip_comments(bool b) { skip_comments_ = b; }
  // errors are collected in `error`
  bool read_double(double& x, const char* what) {
    std::string t;
    if (!next(t)) return eof(what);
    char* end = nullptr;
    errno = 0;
    x = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') return bad(t, what);
    return true;
  }
  bool read_integer(long long& x, const char* what) {
    std::string t;
    if (!next(t)) return eof(what);
    char* end = nullptr;
    errno = 0;
    x = std::strtoll(t.c_str(), &end, 10);
    if (end == t.c_str() || *end != '\0') return bad(t, what);
    if (errno == ERANGE) return bad(t, what, " (out of range: integers must lie within +-9223372036854775807)");
    return true;
  }
  bool read_count(std::size_t& n, const char* what) {
    long long v;
    if (!read_integer(v, what)) return false;
    if (v < 0) return bad(std::to_string(v), what, " (negative)");
    n = static_cast<std::size_t>(v);
    return true;
  }
  /// Refuses a declared count of `n` entries, each at least `min_bytes`
  /// bytes long (separator included), that cannot fit in the rest of the
  /// file; call it before allocating anything from `n`.
  bool fits(std::size_t n, std::size_t min_bytes, const std::string& subject, const std::string& noun) {
    const std::size_t left = s_.bytes_left();
    const std::size_t room = (left + 1) / (min_bytes > 0 ? min_bytes : 1);
    if (n <= room) return true;
    error = Error(Error_kind::unreadable_file,
                  "'" + path_ + "' line " + std::to_string(line()) + ": " + subject + " declares " + std::to_string(n) +
                      " " + noun + ", but the " + std::to_string(left) + " bytes left of the " +
                      std::to_string(s_.size()) + "-byte file can hold at most " + std::to_string(room) +
                      " (at least " + std::to_string(min_bytes) + " bytes each; a wrong count, or truncated?)");
    return false;
  }
  /// line of the last token read or peeked (1-based)
  std::size_t line() const { return token_line_; }
  Error error;

 private:
  bool eof(const char* what) {
    error = Error(Error_kind::unreadable_file, "'" + path_ + "' is truncated: end of file while reading " + what);
    return false;
  }
  bool bad(const std::string& t, const char* what, const char* why = "") {
    error = Error(Error_kind::unreadable_file, "'" + path_ + "' line " + std::to_string(line()) + ": cannot read " +
                                                   what + " from '" + t.substr(0, 40) + "'" + why);
    return false;
  }
  std::string text_, path_;
  Scanner s_;                   // over text_, no comment character (see next())
  std::size_t token_line_ = 1;  // line of the last token read or peeked
  bool skip_comments_ = false;
};

inline Result<Hex_mesh> finish_hex_mesh(Hex_mesh m, const std::string& path) {
  for (std::size_t v = 0; v < m.points.size(); ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(m.points[v][k]))
        return Error(Error_kind::non_finite_coordinate,
                     "'" + path + "': node " + std::to_string(v) + " has a non-finite coordinate");
  for (std::size_t h = 0; h < m.hexes.size(); ++h)
    for (int i = 0; i < 8; ++i)
      if (m.hexes[h][i] < 0 || static_cast<std::size_t>(m.hexes[h][i]) >= m.points.size())
        return Error(Error_kind::index_out_of_range,
                     "'" + path + "': hex " + std::to_string(h) + " refers to node " +
                         std::to_string(m.hexes[h][i]) + " (corner " + std::to_string(i) +
                         "), but there are " + std::to_string(m.points.size()) + " nodes");
  if (!m.on_surface.empty() && m.on_surface.size() != m.points.size()) m.on_surface.clear();
  return m;
}

/// What the legacy VTK hex mesh reader (`read_legacy_vtk_hex_mesh()`) has
/// read so far: the mesh (points, blocks, origins, `on_surface`), the cells
/// and their types (checked and turned into hexes at the end), the section
/// of the attributes being read.
struct Legacy_vtk_hex_state {
  Hex_mesh m;
  std::vector<std::vector<long long>> cells;
  std::vector<long long> types;
  bool have_points = false, have_cells = false, have_types = false;
  enum { none, point_data, cell_data } section = none;
  std::size_t cell_data_count = 0;  ///< the count of CELL_DATA
  /// the cell data array `origin` read so far is one component of integers
  /// 1..5 (it is kept at the end when it also has one value per cell)
  bool origin_good = false;
};

/// the header of a legacy VTK file: "# vtk DataFile ...", a title, ASCII
/// (BINARY is refused as unsupported) and DATASET UNSTRUCTURED_GRID (any
/// other dataset is refused as unsupported)
inline Status read_legacy_vtk_hex_header(Hex_mesh_tokens& tok, const std::string& text, const std::string& path) {
  std::string t;
  if (text.compare(0, 5, "# vtk") != 0)
    return Error(Error_kind::unreadable_file, "'" + path + "' is not a legacy VTK file (no '# vtk DataFile' header)");
  tok.skip_line();  // header
  tok.skip_line();  // title
  if (!tok.next(t)) return Error(Error_kind::unreadable_file, "'" + path + "' is truncated after its header");
  if (t == "BINARY")
    return Error(Error_kind::unsupported_format, "'" + path + "' is a binary legacy VTK file: only ASCII is supported");
  if (t != "ASCII") return Error(Error_kind::unreadable_file, "'" + path + "': expected ASCII or BINARY, found '" + t + "'");
  if (!tok.next(t) || t != "DATASET")
    return Error(Error_kind::unreadable_file, "'" + path + "': expected DATASET");
  if (!tok.next(t)) return Error(Error_kind::unreadable_file, "'" + path + "' is truncated after DATASET");
  if (t != "UNSTRUCTURED_GRID")
    return Error(Error_kind::unsupported_format,
                 "'" + path + "' holds a " + t + ", not an UNSTRUCTURED_GRID of hexahedra");
  return Status();
}

/// POINTS n type, then 3n coordinates; refuses a count that cannot fit in
/// the file or beyond INT_MAX, and a coordinate that is not a number.
/// False with `tok.error` on failure (as all the section readers below).
inline bool read_legacy_vtk_hex_points(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, const std::string& path) {
  std::string t;
  std::size_t n;
  if (!tok.read_count(n, "the number of points")) return false;
  if (!tok.next(t)) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "' is truncated after POINTS");
    return false;
  }
  if (!tok.fits(n, 6, "POINTS", "points")) return false;  // "0 0 0\n"
  if (n > static_cast<std::size_t>((std::numeric_limits<int>::max)())) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "': " + std::to_string(n) + " points are too many");
    return false;
  }
  st.m.points.resize(n);
  for (auto& p : st.m.points)
    for (int k = 0; k < 3; ++k)
      if (!tok.read_double(p[k], "a point coordinate")) return false;
  st.have_points = true;
  return true;
}

/// The body of "CELLS a b" in the layout of file version 5.x (after
/// OFFSETS, read by the caller): the type, `a` offsets, CONNECTIVITY, its
/// type, `b` node indices; `a - 1` cells. Refuses a missing CONNECTIVITY
/// and offsets out of order or range.
inline bool read_legacy_vtk_hex_offset_cells(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, std::size_t a,
                                             std::size_t b, const std::string& path) {
  std::string nt;
  tok.next(nt);  // type
  if (!tok.fits(a + b, 2, "CELLS", "offsets and connectivity entries")) return false;
  std::vector<long long> off(a), conn(b);
  for (auto& o : off)
    if (!tok.read_integer(o, "a cell offset")) return false;
  if (!tok.next(nt) || nt != "CONNECTIVITY") {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "': expected CONNECTIVITY after OFFSETS");
    return false;
  }
  tok.next(nt);  // type
  for (auto& c : conn)
    if (!tok.read_integer(c, "a cell node index")) return false;
  const std::size_t nc = a ? a - 1 : 0;
  st.cells.resize(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    if (off[i] < 0 || off[i] > off[i + 1] || static_cast<std::size_t>(off[i + 1]) > b) {
      tok.error = Error(Error_kind::unreadable_file, "'" + path + "': bad offsets of cell " + std::to_string(i));
      return false;
    }
    st.cells[i].assign(conn.begin() + off[i], conn.begin() + off[i + 1]);
  }
  return true;
}

/// The body of "CELLS a b" in the classic layout: `a` records "k i1 ...
/// ik", `b` integers in all. Refuses fewer integers than cells and a cell
/// larger than what is left of `b`.
inline bool read_legacy_vtk_hex_classic_cells(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, std::size_t a,
                                              std::size_t b, const std::string& path) {
  if (a > b) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "': CELLS declares " + std::to_string(a) +
                                                       " cells but a size of " + std::to_string(b) +
                                                       " integers, less than one per cell");
    return false;
  }
  st.cells.resize(a);
  std::size_t used = 0;  // <= b
  for (std::size_t i = 0; i < a; ++i) {
    std::size_t k;
    if (!tok.read_count(k, "the size of a cell")) return false;
    if (k >= b - used) {  // k + 1 > b - used, without overflow
      tok.error = Error(Error_kind::unreadable_file, "'" + path + "' line " + std::to_string(tok.line()) +
                                                         ": cell " + std::to_string(i) + " has " + std::to_string(k) +
                                                         " nodes: more than the CELLS size " + std::to_string(b) +
                                                         " allows");
      return false;
    }
    used += k + 1;
    st.cells[i].resize(k);
    for (auto& c : st.cells[i])
      if (!tok.read_integer(c, "a cell node index")) return false;
  }
  return true;
}

/// CELLS a b, in either layout; refuses counts that cannot fit in the file
inline bool read_legacy_vtk_hex_cells(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, const std::string& path) {
  std::size_t a, b;
  if (!tok.read_count(a, "the number of cells") || !tok.read_count(b, "the cell list size")) return false;
  // both layouts hold at least `a` and at least `b` integers, 2 bytes each ("0\n")
  if (!tok.fits(a, 2, "CELLS", "cells") || !tok.fits(b, 2, "CELLS", "integers (its size)")) return false;
  std::string nt;
  bool ok;
  if (tok.peek(nt) && nt == "OFFSETS") {  // file version 5.x
    tok.next(nt);
    ok = read_legacy_vtk_hex_offset_cells(tok, st, a, b, path);
  } else {
    ok = read_legacy_vtk_hex_classic_cells(tok, st, a, b, path);
  }
  if (ok) st.have_cells = true;
  return ok;
}

/// CELL_TYPES n, then n integers; refuses a count that cannot fit in the file
inline bool read_legacy_vtk_hex_cell_types(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st) {
  std::size_t n;
  if (!tok.read_count(n, "the number of cell types")) return false;
  if (!tok.fits(n, 2, "CELL_TYPES", "cell types")) return false;
  st.types.resize(n);
  for (auto& c : st.types)
    if (!tok.read_integer(c, "a cell type")) return false;
  st.have_types = true;
  return true;
}

/// the `n` values of the cell data array `block` (SCALARS or FIELD array)
/// into `m.block`: one component of integers 1..INT_MAX, else refused
inline bool read_legacy_vtk_hex_blocks(Hex_mesh_tokens& tok, Hex_mesh& m, std::size_t n, std::size_t components,
                                       const std::string& path) {
  if (components != 1) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "' line " + std::to_string(tok.line()) +
                                                       ": the cell data array 'block' has " +
                                                       std::to_string(components) + " components, not 1");
    return false;
  }
  if (!tok.fits(n, 2, "the cell data array 'block'", "values")) return false;
  m.block.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double v;
    if (!tok.read_double(v, "a block value")) return false;
    if (!(v >= 1 && v <= static_cast<double>((std::numeric_limits<int>::max)()) && v == std::floor(v))) {
      std::ostringstream vs;
      vs << v;
      tok.error = Error(Error_kind::unreadable_file,
                        "'" + path + "' line " + std::to_string(tok.line()) + ": cell " + std::to_string(i) +
                            " has block " + vs.str() + ": block ids are integers 1, 2, ...");
      return false;
    }
    m.block[i] = static_cast<int>(v);
  }
  return true;
}

/// a value of the cell data array `origin` (`Hex_origin`): true for an integer 1..6
inline bool legacy_vtk_origin_value(const std::string& s, std::uint8_t& o) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !(v >= 1 && v <= 6) || v != std::floor(v)) return false;
  o = static_cast<std::uint8_t>(v);
  return true;
}

/// true when `s` is a number (as `strtod()` reads it)
inline bool legacy_vtk_is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

/// SCALARS name type [components] [LOOKUP_TABLE t] in CELL_DATA: `block` is
/// read (`read_legacy_vtk_hex_blocks()`); `origin` is kept when it is one
/// component of integers 1..5, one per cell, else ignored (as any other
/// cell data, whose values the main loop skips: files with another
/// `origin` array read as before)
inline bool read_legacy_vtk_hex_cell_scalars(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, const std::string& path) {
  std::string name, type, nt;
  if (!tok.next(name) || !tok.next(type)) return true;  // the end of the file: the main loop ends
  std::size_t components = 1;
  if (tok.peek(nt) && !nt.empty() && std::isdigit(static_cast<unsigned char>(nt[0])))
    if (!tok.read_count(components, "the number of components")) return false;
  if (tok.peek(nt) && nt == "LOOKUP_TABLE") {
    tok.next(nt);
    tok.next(nt);
  }
  if (name == "block" && !read_legacy_vtk_hex_blocks(tok, st.m, st.cell_data_count, components, path)) return false;
  if (name == "origin") {
    // its values: the numbers that follow (what the loop would skip), at most one per cell
    st.m.origin.clear();
    st.origin_good = components == 1;
    std::string v;
    std::uint8_t o = 0;
    while (st.origin_good && st.m.origin.size() < st.cell_data_count && tok.peek(v) && legacy_vtk_is_number(v)) {
      tok.next(v);
      if (legacy_vtk_origin_value(v, o))
        st.m.origin.push_back(o);
      else
        st.origin_good = false;
    }
  }
  return true;
}

/// one array of a FIELD in CELL_DATA: "name components tuples type", its
/// values, an optional METADATA block. `block` is read
/// (`read_legacy_vtk_hex_blocks()`), `origin` kept as in SCALARS, the
/// values of any other array skipped; refuses a truncated array and a
/// count that cannot fit in the file.
inline bool read_legacy_vtk_hex_field_array(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, const std::string& path) {
  std::string name, type, nt;
  std::size_t components, tuples;
  if (!tok.next(name)) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "' is truncated in a FIELD");
    return false;
  }
  if (!tok.read_count(components, "the number of components of a FIELD array") ||
      !tok.read_count(tuples, "the number of tuples of a FIELD array"))
    return false;
  if (!tok.next(type)) {
    tok.error = Error(Error_kind::unreadable_file, "'" + path + "' is truncated in a FIELD");
    return false;
  }
  if (name == "block") {
    if (!read_legacy_vtk_hex_blocks(tok, st.m, tuples, components, path)) return false;
  } else if (components > 0) {
    const std::string what = "FIELD array '" + name.substr(0, 40) + "'";
    if (tuples > (std::numeric_limits<std::size_t>::max)() / components) {
      tok.error = Error(Error_kind::unreadable_file, "'" + path + "' line " + std::to_string(tok.line()) + ": " +
                                                         what + " declares " + std::to_string(tuples) +
                                                         " tuples of " + std::to_string(components) +
                                                         " components: too many");
      return false;
    }
    if (!tok.fits(tuples * components, 2, what, "values")) return false;
    const bool origin = name == "origin";
    if (origin) {
      st.m.origin.clear();
      st.origin_good = components == 1;
    }
    for (std::size_t i = 0; i < tuples * components; ++i) {
      if (!tok.next(nt)) {
        tok.error = Error(Error_kind::unreadable_file, "'" + path + "' is truncated in FIELD array '" + name + "'");
        return false;
      }
      std::uint8_t o = 0;
      if (origin && st.origin_good) {
        if (legacy_vtk_origin_value(nt, o))
          st.m.origin.push_back(o);
        else
          st.origin_good = false;
      }
    }
  }
  if (tok.peek(nt) && nt == "METADATA") {
    tok.next(nt);
    tok.skip_past_blank_line();
  }
  return true;
}

/// FIELD name n in CELL_DATA: its `n` arrays (`read_legacy_vtk_hex_field_array()`)
inline bool read_legacy_vtk_hex_cell_field(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st, const std::string& path) {
  std::string field_name;
  std::size_t arrays;
  if (!tok.next(field_name)) return true;  // the end of the file: the main loop ends
  if (!tok.read_count(arrays, "the number of FIELD arrays")) return false;
  for (std::size_t a = 0; a < arrays; ++a)
    if (!read_legacy_vtk_hex_field_array(tok, st, path)) return false;
  return true;
}

/// SCALARS name type [components] [LOOKUP_TABLE t] in POINT_DATA: the
/// values of `on_surface` (one per point, nonzero: on the surface) are
/// read; those of other arrays are left to the main loop, which skips them
inline bool read_legacy_vtk_hex_point_scalars(Hex_mesh_tokens& tok, Legacy_vtk_hex_state& st) {
  std::string name, type, nt;
  if (!tok.next(name) || !tok.next(type)) return true;  // the end of the file: the main loop ends
  if (tok.peek(nt) && !nt.empty() && std::isdigit(static_cast<unsigned char>(nt[0]))) tok.next(nt);
  if (tok.peek(nt) && nt == "LOOKUP_TABLE") {
    tok.next(nt);
    tok.next(nt);
  }
  if (name == "on_surface") {
    st.m.on_surface.resize(st.m.points.size());
    for (auto& c : st.m.on_surface) {
      double v;
      if (!tok.read_double(v, "an on_surface value")) return false;
      c = v != 0 ? 1 : 0;
    }
  }
  return true;
}

/// The end of the legacy VTK reader: POINTS, CELLS and CELL_TYPES must have
/// been read, with one type per cell; every cell must be a hexahedron (type
/// 12, else unsupported) of 8 nodes in range. The origins are dropped
/// unless good and one per hex; blocks must be one per hex.
inline Result<Hex_mesh> finish_legacy_vtk_hex_mesh(Legacy_vtk_hex_state& st, const std::string& path) {
  Hex_mesh& m = st.m;
  const std::vector<std::vector<long long>>& cells = st.cells;
  const std::vector<long long>& types = st.types;
  if (!st.have_points) return Error(Error_kind::unreadable_file, "'" + path + "' has no POINTS");
  if (!st.have_cells || !st.have_types)
    return Error(Error_kind::unreadable_file, "'" + path + "' has no CELLS or no CELL_TYPES");
  if (types.size() != cells.size())
    return Error(Error_kind::unreadable_file, "'" + path + "': " + std::to_string(cells.size()) + " cells but " +
                                                  std::to_string(types.size()) + " cell types");
  m.hexes.resize(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (types[i] != 12)
      return Error(Error_kind::unsupported_format, "'" + path + "': cell " + std::to_string(i) + " has VTK type " +
                                                       std::to_string(types[i]) + ", only hexahedra (12) are supported");
    if (cells[i].size() != 8)
      return Error(Error_kind::unreadable_file, "'" + path + "': hexahedron " + std::to_string(i) + " has " +
                                                    std::to_string(cells[i].size()) + " nodes, not 8");
    for (int k = 0; k < 8; ++k) {
      const long long v = cells[i][k];
      if (v < 0 || static_cast<std::size_t>(v) >= m.points.size())
        return Error(Error_kind::index_out_of_range, "'" + path + "': hex " + std::to_string(i) + " refers to node " +
                                                         std::to_string(v) + ", but there are " +
                                                         std::to_string(m.points.size()) + " nodes");
      m.hexes[i][k] = static_cast<int>(v);
    }
  }
  if (!st.origin_good || m.origin.size() != m.hexes.size()) m.origin.clear();
  if (!m.block.empty() && m.block.size() != m.hexes.size())
    return Error(Error_kind::unreadable_file, "'" + path + "': the cell data array 'block' has " +
                                                  std::to_string(m.block.size()) + " values for " +
                                                  std::to_string(m.hexes.size()) + " cells");
  return finish_hex_mesh(std::move(m), path);
}

/// Reads a legacy VTK ASCII UNSTRUCTURED_GRID of hexahedra: the header,
/// then the sections by keyword (POINTS, CELLS, CELL_TYPES, the attributes
/// of POINT_DATA and CELL_DATA that it keeps); any other token is skipped.
inline Result<Hex_mesh> read_legacy_vtk_hex_mesh(const std::string& text, const std::string& path) {
  Hex_mesh_tokens tok(text, path);
  {
    Status header = read_legacy_vtk_hex_header(tok, text, path);
    if (!header.ok()) return header;
  }
  Legacy_vtk_hex_state st;
  std::string t;
  while (tok.next(t)) {
    bool ok = true;
    if (t == "POINTS") {
      ok = read_legacy_vtk_hex_points(tok, st, path);
    } else if (t == "CELLS") {
      ok = read_legacy_vtk_hex_cells(tok, st, path);
    } else if (t == "CELL_TYPES") {
      ok = read_legacy_vtk_hex_cell_types(tok, st);
    } else if (t == "POINT_DATA") {
      st.section = Legacy_vtk_hex_state::point_data;
    } else if (t == "CELL_DATA") {
      st.section = Legacy_vtk_hex_state::cell_data;
      ok = tok.read_count(st.cell_data_count, "the number of CELL_DATA values");
    } else if (t == "SCALARS" && st.section == Legacy_vtk_hex_state::cell_data) {
      ok = read_legacy_vtk_hex_cell_scalars(tok, st, path);
    } else if (t == "FIELD" && st.section == Legacy_vtk_hex_state::cell_data) {
      ok = read_legacy_vtk_hex_cell_field(tok, st, path);
    } else if (t == "SCALARS" && st.section == Legacy_vtk_hex_state::point_data) {
      ok = read_legacy_vtk_hex_point_scalars(tok, st);
    }
    if (!ok) return tok.error;
  }
  return finish_legacy_vtk_hex_mesh(st, path);
}

inline Result<Hex_mesh> read_medit_hex_mesh(const std::string& text, const std::string& path) {
  Hex_mesh_tokens tok(text, path);
  tok.set_skip_comments(true);
  Hex_mesh m;
  std::string t;
  std::size_t dim = 3;
  bool have_vertices = false;
  bool refs_are_blocks = true;  // every hexahedron reference is >= 1 (and fits an int)
  auto skip = [&](std::size_t per_entity, const char* what) -> bool {
    std::size_t n;
    if (!tok.read_count(n, what)) return false;
    // n * per_entity could overflow: check n first
    if (!tok.fits(n, 2 * per_entity, what, "entries")) return false;
    for (std::size_t i = 0; i < n * per_entity; ++i) {
      std::string x;
      if (!tok.next(x)) {
        tok.error = Error(Error_kind::unreadable_file, "'" + path + "' is truncated in a " + what + " section");
        return false;
      }
    }
    return true;
  };
  if (!tok.peek(t) || t != "MeshVersionFormatted")
    return Error(Error_kind::unreadable_file, "'" + path + "' is not a MEDIT file (no MeshVersionFormatted)");
  while (tok.next(t)) {
    if (t == "MeshVersionFormatted") {
      long long v;
      if (!tok.read_integer(v, "the mesh version")) return tok.error;
    } else if (t == "Dimension") {
      if (!tok.read_count(dim, "the dimension")) return tok.error;
      if (dim != 3)
        return Error(Error_kind::unsupported_format, "'" + path + "' has dimension " + std::to_string(dim) + ", not 3");
    } else if (t == "Vertices") {
      std::size_t n;
      if (!tok.read_count(n, "the number of vertices")) return tok.error;
      if (!tok.fits(n, 8, "Vertices", "vertices")) return tok.error;  // "0 0 0 0\n"
      if (n > static_cast<std::size_t>((std::numeric_limits<int>::max)()))
        return Error(Error_kind::unreadable_file, "'" + path + "': " + std::to_string(n) + " vertices are too many");
      m.points.resize(n);
      for (auto& p : m.points) {
        for (int k = 0; k < 3; ++k)
          if (!tok.read_double(p[k], "a vertex coordinate")) return tok.error;
        long long ref;
        if (!tok.read_integer(ref, "a vertex reference")) return tok.error;
      }
      have_vertices = true;
    } else if (t == "Hexahedra") {
      std::size_t n;
      if (!tok.read_count(n, "the number of hexahedra")) return tok.error;
      if (!tok.fits(n, 18, "Hexahedra", "hexahedra")) return tok.error;  // 8 nodes and a reference
      m.hexes.resize(n);
      for (std::size_t h = 0; h < n; ++h) {
        for (int k = 0; k < 8; ++k) {
          long long v;
          if (!tok.read_integer(v, "a hexahedron node index")) return tok.error;
          if (v < 1 || static_cast<std::size_t>(v) > m.points.size())
            return Error(Error_kind::index_out_of_range, "'" + path + "': hex " + std::to_string(h) + " refers to node " +
                                                             std::to_string(v) + " (1-based), but there are " +
                                                             std::to_string(m.points.size()) + " vertices");
          m.hexes[h][k] = static_cast<int>(v - 1);
        }
        long long ref;
        if (!tok.read_integer(ref, "a hexahedron reference")) return tok.error;
        if (ref < 1 || ref > (std::numeric_limits<int>::max)()) refs_are_blocks = false;
        if (refs_are_blocks) m.block.push_back(static_cast<int>(ref));
      }
    } else if (t == "Tetrahedra" || t == "Prisms" || t == "Pyramids") {
      std::size_t n;
      if (!tok.read_count(n, "a number of cells")) return tok.error;
      if (n > 0)
        return Error(Error_kind::unsupported_format,
                     "'" + path + "' has " + std::to_string(n) + " " + t + ": only hexahedra are supported");
    } else if (t == "Triangles") {
      if (!skip(4, "Triangles")) return tok.error;
    } else if (t == "Quadrilaterals") {
      if (!skip(5, "Quadrilaterals")) return tok.error;
    } else if (t == "Edges") {
      if (!skip(3, "Edges")) return tok.error;
    } else if (t == "Corners" || t == "Ridges" || t == "RequiredVertices" || t == "RequiredEdges" ||
               t == "RequiredTriangles" || t == "RequiredQuadrilaterals") {
      if (!skip(1, t.c_str())) return tok.error;
    } else if (t == "Normals" || t == "Tangents") {
      if (!skip(dim, t.c_str())) return tok.error;
    } else if (t == "NormalAtVertices" || t == "TangentAtVertices" || t == "TangentAtEdges") {
      if (!skip(2, t.c_str())) return tok.error;
    } else if (t == "NormalAtTriangleVertices" || t == "NormalAtQuadrilateralVertices") {
      if (!skip(3, t.c_str())) return tok.error;
    } else if (t == "End") {
      break;
    }
    // anything else is skipped token by token (as hexcheck.py does)
  }
  if (!have_vertices) return Error(Error_kind::unreadable_file, "'" + path + "' has no Vertices");
  if (!refs_are_blocks || m.block.size() != m.hexes.size()) m.block.clear();
  return finish_hex_mesh(std::move(m), path);
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Reads an all-hex mesh, the format chosen by the extension (case insensitive):
///  - `.vtk`: legacy VTK ASCII `UNSTRUCTURED_GRID` (file versions up to 4.2
///    and 5.x with OFFSETS/CONNECTIVITY), cells of type 12 only; the point
///    data `SCALARS on_surface` is read into `Hex_mesh::on_surface` when present;
///  - `.mesh`: MEDIT ASCII (`Vertices`, `Hexahedra`, 1-based; surface
///    elements are skipped; vertex references are ignored).
///
/// Blocks (`Hex_mesh::block`, as `write_hex_mesh()` writes them):
///  - `.vtk`: the cell data array named `block`, one component, given as
///    `SCALARS block <type> [1]` or as an array of a `FIELD` (as VTK's
///    writer gives an array that is not the active scalars), of any numeric
///    type; its values must be integers from 1 to `INT_MAX`, one per cell
///    (else `Error_kind::unreadable_file`). Other cell data is skipped;
///    without a `block` array, `block` stays empty;
///  - `.mesh`: the hexahedron references are the blocks when every one of
///    them is >= 1; when any is 0 or negative (`write_hex_mesh()` writes 0
///    without blocks) the references are ignored and `block` stays empty.
///
/// Origins (`Hex_mesh::origin`, as `write_hex_mesh()` writes them): in
/// `.vtk`, the cell data array named `origin` (`SCALARS` or `FIELD` array,
/// any numeric type) is read into `origin` when it has one component and
/// one value per cell, each an integer 1..6 (a `Hex_origin`); any other
/// `origin` array is skipped like other cell data (`origin` stays empty), so
/// that files of other programs read as they always did. `.mesh` has no
/// origins.
///
/// Node order is taken as is (both formats use the VTK hexahedron order).
/// \return the mesh, or `Error_kind::unreadable_file` (missing, truncated,
/// garbage), `Error_kind::unsupported_format` (other extension, binary VTK,
/// other cell types), `Error_kind::index_out_of_range`,
/// `Error_kind::non_finite_coordinate`; messages name the file.
inline Result<Hex_mesh> read_hex_mesh(const std::string& path) {
  const std::string ext = internal::lower_extension(path);
  if (ext != ".vtk" && ext != ".mesh")
    return Error(Error_kind::unsupported_format,
                 "cannot read '" + path + "': unknown hex mesh extension '" + ext + "' (supported: .vtk, .mesh)");
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) return Error(Error_kind::unreadable_file, "cannot open '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  if (text.empty()) return Error(Error_kind::unreadable_file, "'" + path + "' is empty");
  if (ext == ".vtk") return internal::read_legacy_vtk_hex_mesh(text, path);
  return internal::read_medit_hex_mesh(text, path);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
