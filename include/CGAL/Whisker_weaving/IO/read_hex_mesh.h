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
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// whitespace tokenizer over a whole file, with strict number parsing
class Hex_mesh_tokens {
 public:
  Hex_mesh_tokens(std::string text, std::string path) : text_(std::move(text)), path_(std::move(path)) {}
  bool next(std::string& t) {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
    if (pos_ >= text_.size()) return false;
    if (skip_comments_ && text_[pos_] == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      return next(t);
    }
    const std::size_t b = pos_;
    token_ = b;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    t.assign(text_, b, pos_ - b);
    return true;
  }
  bool peek(std::string& t) {
    const std::size_t save = pos_;
    const bool ok = next(t);
    pos_ = save;
    return ok;
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) ++pos_;
  }
  /// skips the rest of the current line, then past the next empty (or
  /// blank) line: the end of a legacy VTK `METADATA` block
  void skip_past_blank_line() {
    skip_line();
    while (pos_ < text_.size()) {
      std::size_t e = pos_;
      while (e < text_.size() && text_[e] != '\n' && is_space(text_[e])) ++e;
      if (e >= text_.size() || text_[e] == '\n') {
        pos_ = e < text_.size() ? e + 1 : e;
        return;
      }
      skip_line();
    }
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
    const std::size_t left = text_.size() - (std::min)(pos_, text_.size());
    const std::size_t room = (left + 1) / (min_bytes > 0 ? min_bytes : 1);
    if (n <= room) return true;
    error = Error(Error_kind::unreadable_file,
                  "'" + path_ + "' line " + std::to_string(line()) + ": " + subject + " declares " + std::to_string(n) +
                      " " + noun + ", but the " + std::to_string(left) + " bytes left of the " +
                      std::to_string(text_.size()) + "-byte file can hold at most " + std::to_string(room) +
                      " (at least " + std::to_string(min_bytes) + " bytes each; a wrong count, or truncated?)");
    return false;
  }
  /// line of the last token read (1-based)
  std::size_t line() const {
    const std::size_t end = (std::min)(token_, text_.size());
    std::size_t n = 1;
    for (std::size_t i = 0; i < end; ++i) n += text_[i] == '\n' ? 1 : 0;
    return n;
  }
  Error error;

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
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
  std::size_t pos_ = 0;
  std::size_t token_ = 0;  // start of the last token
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

inline Result<Hex_mesh> read_legacy_vtk_hex_mesh(const std::string& text, const std::string& path) {
  Hex_mesh_tokens tok(text, path);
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

  Hex_mesh m;
  std::vector<std::vector<long long>> cells;
  std::vector<long long> types;
  bool have_points = false, have_cells = false, have_types = false;
  enum { none, point_data, cell_data } section = none;
  std::size_t cell_data_count = 0;
  // the values of the cell data array `block` (SCALARS or FIELD array): integers >= 1
  auto read_blocks = [&](std::size_t n, std::size_t components) -> bool {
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
  };
  // the cell data array `origin` (`Hex_origin` values): kept when it is one
  // component of integers 1..5, one per cell, else ignored (as any other
  // cell data: files with another `origin` array read as before)
  bool origin_good = false;
  auto origin_value = [](const std::string& s, std::uint8_t& o) -> bool {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || !(v >= 1 && v <= 5) || v != std::floor(v)) return false;
    o = static_cast<std::uint8_t>(v);
    return true;
  };
  auto is_number = [](const std::string& s) {
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0';
  };
  while (tok.next(t)) {
    if (t == "POINTS") {
      std::size_t n;
      if (!tok.read_count(n, "the number of points")) return tok.error;
      if (!tok.next(t)) return Error(Error_kind::unreadable_file, "'" + path + "' is truncated after POINTS");
      if (!tok.fits(n, 6, "POINTS", "points")) return tok.error;  // "0 0 0\n"
      if (n > static_cast<std::size_t>((std::numeric_limits<int>::max)()))
        return Error(Error_kind::unreadable_file, "'" + path + "': " + std::to_string(n) + " points are too many");
      m.points.resize(n);
      for (auto& p : m.points)
        for (int k = 0; k < 3; ++k)
          if (!tok.read_double(p[k], "a point coordinate")) return tok.error;
      have_points = true;
    } else if (t == "CELLS") {
      std::size_t a, b;
      if (!tok.read_count(a, "the number of cells") || !tok.read_count(b, "the cell list size")) return tok.error;
      // both layouts hold at least `a` and at least `b` integers, 2 bytes each ("0\n")
      if (!tok.fits(a, 2, "CELLS", "cells") || !tok.fits(b, 2, "CELLS", "integers (its size)")) return tok.error;
      std::string nt;
      if (tok.peek(nt) && nt == "OFFSETS") {  // file version 5.x
        tok.next(nt);
        tok.next(nt);  // type
        if (!tok.fits(a + b, 2, "CELLS", "offsets and connectivity entries")) return tok.error;
        std::vector<long long> off(a), conn(b);
        for (auto& o : off)
          if (!tok.read_integer(o, "a cell offset")) return tok.error;
        if (!tok.next(nt) || nt != "CONNECTIVITY")
          return Error(Error_kind::unreadable_file, "'" + path + "': expected CONNECTIVITY after OFFSETS");
        tok.next(nt);  // type
        for (auto& c : conn)
          if (!tok.read_integer(c, "a cell node index")) return tok.error;
        const std::size_t nc = a ? a - 1 : 0;
        cells.resize(nc);
        for (std::size_t i = 0; i < nc; ++i) {
          if (off[i] < 0 || off[i] > off[i + 1] || static_cast<std::size_t>(off[i + 1]) > b)
            return Error(Error_kind::unreadable_file, "'" + path + "': bad offsets of cell " + std::to_string(i));
          cells[i].assign(conn.begin() + off[i], conn.begin() + off[i + 1]);
        }
      } else {
        if (a > b)
          return Error(Error_kind::unreadable_file, "'" + path + "': CELLS declares " + std::to_string(a) +
                                                        " cells but a size of " + std::to_string(b) +
                                                        " integers, less than one per cell");
        cells.resize(a);
        std::size_t used = 0;  // <= b
        for (std::size_t i = 0; i < a; ++i) {
          std::size_t k;
          if (!tok.read_count(k, "the size of a cell")) return tok.error;
          if (k >= b - used)  // k + 1 > b - used, without overflow
            return Error(Error_kind::unreadable_file, "'" + path + "' line " + std::to_string(tok.line()) +
                                                          ": cell " + std::to_string(i) + " has " + std::to_string(k) +
                                                          " nodes: more than the CELLS size " + std::to_string(b) +
                                                          " allows");
          used += k + 1;
          cells[i].resize(k);
          for (auto& c : cells[i])
            if (!tok.read_integer(c, "a cell node index")) return tok.error;
        }
      }
      have_cells = true;
    } else if (t == "CELL_TYPES") {
      std::size_t n;
      if (!tok.read_count(n, "the number of cell types")) return tok.error;
      if (!tok.fits(n, 2, "CELL_TYPES", "cell types")) return tok.error;
      types.resize(n);
      for (auto& c : types)
        if (!tok.read_integer(c, "a cell type")) return tok.error;
      have_types = true;
    } else if (t == "POINT_DATA") {
      section = point_data;
    } else if (t == "CELL_DATA") {
      section = cell_data;
      if (!tok.read_count(cell_data_count, "the number of CELL_DATA values")) return tok.error;
    } else if (t == "SCALARS" && section == cell_data) {
      std::string name, type, nt;
      if (!tok.next(name) || !tok.next(type)) break;
      std::size_t components = 1;
      if (tok.peek(nt) && !nt.empty() && std::isdigit(static_cast<unsigned char>(nt[0])))
        if (!tok.read_count(components, "the number of components")) return tok.error;
      if (tok.peek(nt) && nt == "LOOKUP_TABLE") {
        tok.next(nt);
        tok.next(nt);
      }
      if (name == "block" && !read_blocks(cell_data_count, components)) return tok.error;
      if (name == "origin") {
        // its values: the numbers that follow (what the loop would skip), at most one per cell
        m.origin.clear();
        origin_good = components == 1;
        std::string v;
        std::uint8_t o = 0;
        while (origin_good && m.origin.size() < cell_data_count && tok.peek(v) && is_number(v)) {
          tok.next(v);
          if (origin_value(v, o))
            m.origin.push_back(o);
          else
            origin_good = false;
        }
      }
    } else if (t == "FIELD" && section == cell_data) {
      std::string field_name;
      std::size_t arrays;
      if (!tok.next(field_name)) break;
      if (!tok.read_count(arrays, "the number of FIELD arrays")) return tok.error;
      for (std::size_t a = 0; a < arrays; ++a) {
        std::string name, type, nt;
        std::size_t components, tuples;
        if (!tok.next(name)) return Error(Error_kind::unreadable_file, "'" + path + "' is truncated in a FIELD");
        if (!tok.read_count(components, "the number of components of a FIELD array") ||
            !tok.read_count(tuples, "the number of tuples of a FIELD array"))
          return tok.error;
        if (!tok.next(type)) return Error(Error_kind::unreadable_file, "'" + path + "' is truncated in a FIELD");
        if (name == "block") {
          if (!read_blocks(tuples, components)) return tok.error;
        } else if (components > 0) {
          const std::string what = "FIELD array '" + name.substr(0, 40) + "'";
          if (tuples > (std::numeric_limits<std::size_t>::max)() / components)
            return Error(Error_kind::unreadable_file, "'" + path + "' line " + std::to_string(tok.line()) + ": " +
                                                          what + " declares " + std::to_string(tuples) +
                                                          " tuples of " + std::to_string(components) +
                                                          " components: too many");
          if (!tok.fits(tuples * components, 2, what, "values")) return tok.error;
          const bool origin = name == "origin";
          if (origin) {
            m.origin.clear();
            origin_good = components == 1;
          }
          for (std::size_t i = 0; i < tuples * components; ++i) {
            if (!tok.next(nt))
              return Error(Error_kind::unreadable_file, "'" + path + "' is truncated in FIELD array '" + name + "'");
            std::uint8_t o = 0;
            if (origin && origin_good) {
              if (origin_value(nt, o))
                m.origin.push_back(o);
              else
                origin_good = false;
            }
          }
        }
        if (tok.peek(nt) && nt == "METADATA") {
          tok.next(nt);
          tok.skip_past_blank_line();
        }
      }
    } else if (t == "SCALARS" && section == point_data) {
      std::string name, type, nt;
      if (!tok.next(name) || !tok.next(type)) break;
      if (tok.peek(nt) && !nt.empty() && std::isdigit(static_cast<unsigned char>(nt[0]))) tok.next(nt);
      if (tok.peek(nt) && nt == "LOOKUP_TABLE") {
        tok.next(nt);
        tok.next(nt);
      }
      if (name == "on_surface") {
        m.on_surface.resize(m.points.size());
        for (auto& c : m.on_surface) {
          double v;
          if (!tok.read_double(v, "an on_surface value")) return tok.error;
          c = v != 0 ? 1 : 0;
        }
      }
    }
  }
  if (!have_points) return Error(Error_kind::unreadable_file, "'" + path + "' has no POINTS");
  if (!have_cells || !have_types) return Error(Error_kind::unreadable_file, "'" + path + "' has no CELLS or no CELL_TYPES");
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
  if (!origin_good || m.origin.size() != m.hexes.size()) m.origin.clear();
  if (!m.block.empty() && m.block.size() != m.hexes.size())
    return Error(Error_kind::unreadable_file, "'" + path + "': the cell data array 'block' has " +
                                                  std::to_string(m.block.size()) + " values for " +
                                                  std::to_string(m.hexes.size()) + " cells");
  return finish_hex_mesh(std::move(m), path);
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
/// one value per cell, each an integer 1..5 (a `Hex_origin`); any other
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
