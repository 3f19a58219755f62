// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_READ_SURFACE_H
#define CGAL_WHISKER_WEAVING_IO_READ_SURFACE_H

/// \file read_surface.h
/// Readers of polygon soups: OFF, OBJ, legacy VTK (POLYDATA and
/// UNSTRUCTURED_GRID, ASCII or binary), VTK XML `.vtu` and `.vtp`, Gmsh 2.2
/// and 4.1 (ASCII or binary), MEDIT `.mesh` and `.meshb`. The readers of
/// binary content are in `read_surface_binary.h` (included at the end).
///
/// The readers check the syntax only. What they read is a `Polygon_soup`:
/// the indices and the faces are checked afterwards by `validate_surface()`.
/// They never throw on bad input and never allocate from an unchecked count.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/IO/internal/scanner.h>  // internal::Scanner
#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <exception>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/stat.h>
#endif

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

#if defined(__unix__) || defined(__APPLE__)
/// what a file that is not a regular one is, in words ("a FIFO", ...)
inline const char* file_kind(mode_t m) {
  return S_ISDIR(m)    ? "a directory"
         : S_ISFIFO(m) ? "a FIFO"
         : S_ISCHR(m)  ? "a character device"
         : S_ISBLK(m)  ? "a block device"
         : S_ISSOCK(m) ? "a socket"
                       : "a special file";
}
#endif

// ------------------------------------------------------------------ scanning

/// At most this many elements are reserved up front, whatever a file's header claims.
constexpr std::size_t max_reservation = std::size_t(1) << 20;

inline std::size_t capped_reservation(long long count, std::size_t bytes_left, std::size_t bytes_per_item) {
  if (count <= 0) return 0;
  std::size_t c = static_cast<std::size_t>(count);
  c = (std::min)(c, bytes_left / (std::max<std::size_t>)(bytes_per_item, 1) + 1);
  return (std::min)(c, max_reservation);
}

inline std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

/// Shows a token in a message, shortened and with control characters hidden.
inline std::string quoted(std::string_view t) {
  std::string r = "'";
  std::size_t n = (std::min)(t.size(), std::size_t(40));
  for (std::size_t i = 0; i < n; ++i) {
    unsigned char c = static_cast<unsigned char>(t[i]);
    r += (c < 32 || c >= 127) ? '?' : static_cast<char>(c);
  }
  if (t.size() > n) r += "...";
  return r + "'";
}

inline bool parse_double(std::string_view t, double& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  auto r = std::from_chars(b, e, out, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` untouched on overflow/underflow: fall back to strtod
    std::string s(t);
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
  }
  return r.ec == std::errc() && r.ptr == e;
}

inline bool parse_integer(std::string_view t, long long& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const char* e = t.data() + t.size();
  auto r = std::from_chars(t.data(), e, out);
  return r.ec == std::errc() && r.ptr == e;
}

/// true when `t` is a decimal integer that does not fit in 64 bits (e.g. 2^63)
inline bool integer_out_of_range(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const char* e = t.data() + t.size();
  long long v = 0;
  auto r = std::from_chars(t.data(), e, v);
  return r.ec == std::errc::result_out_of_range && r.ptr == e;
}

/// "<what> 'token' is out of range (...)" for a too large integer
inline std::string out_of_range_message(const std::string& what, std::string_view t) {
  return what + " " + quoted(t) + " is out of range (integers must lie within +-9223372036854775807)";
}

inline Error parse_error(const Scanner& s, const std::string& what) {
  return Error(Error_kind::unreadable_file, "line " + std::to_string(s.line()) + ": " + what);
}

inline Error found_error(const Scanner& s, const std::string& expected, std::string_view found) {
  if (found.empty())
    return parse_error(s, "expected " + expected + " but the " +
                              std::string(s.bytes_left() == 0 ? "file ends (truncated?)" : "line ends"));
  return parse_error(s, "expected " + expected + ", found " + quoted(found));
}

/// reads a double token (across lines when `on_line` is false)
inline bool read_double(Scanner& s, bool on_line, double& v, const std::string& what, Error& err) {
  std::string_view t = on_line ? s.token_on_line() : s.token();
  if (parse_double(t, v)) return true;
  err = found_error(s, what, t);
  return false;
}

inline bool read_integer(Scanner& s, bool on_line, long long& v, const std::string& what, Error& err) {
  std::string_view t = on_line ? s.token_on_line() : s.token();
  if (parse_integer(t, v)) return true;
  err = integer_out_of_range(t) ? parse_error(s, out_of_range_message(what, t)) : found_error(s, what, t);
  return false;
}

/// Checks a declared count against what remains of the text: each of the
/// `count` entries takes at least `min_bytes` bytes (its separator included,
/// which the last one may lack), after `reserved` bytes that other declared
/// entries need. A count that cannot fit sets `err` (unless it is already
/// set) and returns false. Nothing is allocated from a declared count beyond
/// what fits: the reservations are capped by the bytes left.
inline bool check_declared_count(const Scanner& s, long long count, std::size_t min_bytes, std::size_t reserved,
                                 const std::string& subject, const std::string& noun, Error& err) {
  if (count <= 0 || !err.ok()) return true;
  const std::size_t left = s.bytes_left();
  const std::size_t room = reserved > left + 1 ? 0 : (left + 1 - reserved) / (std::max<std::size_t>)(min_bytes, 1);
  if (static_cast<unsigned long long>(count) <= room) return true;
  err = parse_error(s, subject + " declares " + std::to_string(count) + " " + noun + ", but the " +
                           std::to_string(left) + " bytes left of the " + std::to_string(s.size()) +
                           "-byte file can hold at most " + std::to_string(room) + " (at least " +
                           std::to_string(min_bytes) + " bytes each; a wrong count, or truncated?)");
  return false;
}

/// Runs the body of a reader, `body(scanner, too_many)`, where `too_many`
/// records the first declared count that cannot fit in the file (see
/// `check_declared_count()`); such a file is always refused, with that count
/// in the message. The body goes on reading what is there, without
/// reserving more than fits, so that the message can also give the first
/// error met after the count (e.g. a syntax error on a line that is not what
/// the count says: a wrong count, or a garbled file) unless the data just
/// runs out.
template <class Body>
Result<Polygon_soup> read_checked(const std::string& text, char comment, Body body) {
  Scanner s(text, comment);
  Error too_many;
  Result<Polygon_soup> r = body(s, too_many);
  if (too_many.ok()) return r;
  if (r.ok() || (s.bytes_left() == 0 && r.error().kind == Error_kind::unreadable_file)) return too_many;
  return Error(too_many.kind, too_many.message + "; the first error after it: " + r.error().message);
}

inline bool read_count(Scanner& s, bool on_line, long long& v, const std::string& what, Error& err) {
  if (!read_integer(s, on_line, v, what, err)) return false;
  if (v < 0) {
    err = parse_error(s, what + " is negative (" + std::to_string(v) + ")");
    return false;
  }
  return true;
}

inline const char* coordinate_name(int k) { return k == 0 ? "x" : (k == 1 ? "y" : "z"); }

inline Error empty_soup_error(const Polygon_soup& soup) {
  if (soup.points.empty() && soup.faces.empty())
    return Error(Error_kind::unreadable_file, "no vertices and no faces found");
  return Error();
}

// ------------------------------------------------------------------ OFF

inline Result<Polygon_soup> read_off_body(Scanner& s, Error& too_many) {
  Polygon_soup soup;
  Error err;
  if (s.at_end()) return Error(Error_kind::unreadable_file, "the file is empty");
  std::string_view head = s.token();
  long long nv = 0, nf = 0, ne = 0;
  long long dummy;
  if (parse_integer(head, dummy)) {
    // header keyword omitted: the counts come first
    nv = dummy;
    if (nv < 0) return parse_error(s, "the number of vertices is negative");
  } else {
    if (integer_out_of_range(head)) return parse_error(s, out_of_range_message("the number of vertices", head));
    std::string h(head);
    if (h.size() < 3 || !iequals(std::string_view(h).substr(h.size() - 3), "OFF"))
      return parse_error(s, "expected the OFF header keyword, found " + quoted(head));
    std::string prefix = h.substr(0, h.size() - 3);  // [ST][C][N][4][n]
    if (prefix.find('4') != std::string::npos || (!prefix.empty() && prefix.back() == 'n'))
      return Error(Error_kind::unsupported_format, "line " + std::to_string(s.line()) + ": " + quoted(head) +
                                                       " (not 3D) is not supported");
    std::string_view t = s.token_on_line();
    if (iequals(t, "BINARY"))
      return Error(Error_kind::unsupported_format, "binary OFF is not supported (only ASCII)");
    if (!t.empty()) {
      if (integer_out_of_range(t)) return parse_error(s, out_of_range_message("the number of vertices", t));
      if (!parse_integer(t, nv) || nv < 0) return found_error(s, "the number of vertices", t);
    } else if (!read_count(s, false, nv, "the number of vertices", err)) {
      return err;
    }
  }
  if (!read_count(s, false, nf, "the number of faces", err)) return err;
  if (!s.line_ends()) {
    std::string_view t = s.token_on_line();
    if (!parse_integer(t, ne))
      return integer_out_of_range(t) ? parse_error(s, out_of_range_message("the number of edges", t))
                                     : found_error(s, "the number of edges", t);
  }
  // a vertex takes at least 6 bytes ("0 0 0\n"), a face at least 2 ("0\n")
  if (check_declared_count(s, nv, 6, 0, "the OFF header", "vertices", too_many))
    check_declared_count(s, nf, 2, static_cast<std::size_t>(nv) * 6, "the OFF header",
                         "faces after its " + std::to_string(nv) + " vertices", too_many);
  s.next_line();

  soup.points.reserve(capped_reservation(nv, s.bytes_left(), 6));
  for (long long i = 0; i < nv; ++i) {
    if (s.at_end())
      return parse_error(s, "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
                                " vertices (truncated?)");
    Point_3d p;
    for (int k = 0; k < 3; ++k)
      if (!read_double(s, true, p[k],
                       std::string("the ") + coordinate_name(k) + " coordinate of vertex " + std::to_string(i), err))
        return err;
    soup.points.push_back(p);
    s.next_line();  // ignores colors, normals, texture coordinates
  }
  soup.faces.reserve(capped_reservation(nf, s.bytes_left(), 8));
  for (long long i = 0; i < nf; ++i) {
    if (s.at_end())
      return parse_error(s, "the file ends after " + std::to_string(i) + " of " + std::to_string(nf) +
                                " faces (truncated?)");
    long long n = 0;
    if (!read_count(s, true, n, "the number of vertices of face " + std::to_string(i), err)) return err;
    std::vector<long long> f;
    f.reserve(static_cast<std::size_t>((std::min)(n, 16LL)));
    for (long long k = 0; k < n; ++k) {
      long long v;
      if (!read_integer(s, true, v,
                        "vertex " + std::to_string(k + 1) + " of " + std::to_string(n) + " of face " +
                            std::to_string(i),
                        err))
        return err;
      f.push_back(v);
    }
    soup.faces.push_back(std::move(f));
    s.next_line();  // ignores face colors
  }
  err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

inline Result<Polygon_soup> read_off(const std::string& text) { return read_checked(text, '#', read_off_body); }

// ------------------------------------------------------------------ OBJ

inline Result<Polygon_soup> read_obj(const std::string& text) {
  Scanner s(text, '#');
  Polygon_soup soup;
  Error err;
  while (!s.at_end()) {
    std::string_view key = s.token_on_line();
    if (key == "v") {
      Point_3d p;
      for (int k = 0; k < 3; ++k)
        if (!read_double(s, true, p[k],
                         std::string("the ") + coordinate_name(k) + " coordinate of vertex " +
                             std::to_string(soup.points.size() + 1),
                         err))
          return err;
      soup.points.push_back(p);
    } else if (key == "f" || key == "fo") {
      std::vector<long long> f;
      for (std::string_view t = s.token_on_line(); !t.empty(); t = s.token_on_line()) {
        if (t == "\\") {  // line continuation
          s.next_line();
          continue;
        }
        std::string_view idx = t.substr(0, t.find('/'));
        long long v;
        if (!parse_integer(idx, v))
          return integer_out_of_range(idx)
                     ? Error(Error_kind::index_out_of_range,
                             "line " + std::to_string(s.line()) + ": " +
                                 out_of_range_message("a vertex index of face " + std::to_string(soup.faces.size() + 1), idx))
                     : found_error(s, "a vertex index in face " + std::to_string(soup.faces.size() + 1), t);
        long long n = static_cast<long long>(soup.points.size());
        if (v == 0)
          return Error(Error_kind::index_out_of_range,
                       "line " + std::to_string(s.line()) + ": face " + std::to_string(soup.faces.size() + 1) +
                           " has vertex index 0 (OBJ indices start at 1)");
        if (v < 0) {
          if (v < -n)  // not -v > n: -v overflows for -2^63
            return Error(Error_kind::index_out_of_range,
                         "line " + std::to_string(s.line()) + ": face " + std::to_string(soup.faces.size() + 1) +
                             " has relative vertex index " + std::to_string(v) + " but only " +
                             std::to_string(n) + " vertices are defined before it");
          v = n + v;
        } else {
          v = v - 1;
        }
        f.push_back(v);
        if (f.size() > (std::size_t(1) << 24))
          return parse_error(s, "face " + std::to_string(soup.faces.size() + 1) + " has too many vertices");
      }
      if (f.empty()) return parse_error(s, "face " + std::to_string(soup.faces.size() + 1) + " has no vertices");
      soup.faces.push_back(std::move(f));
    } else if (key == "vt" || key == "vn" || key == "vp" || key == "g" || key == "o" || key == "s" ||
               key == "usemtl" || key == "mtllib" || key == "l" || key == "p" || key == "usemap" ||
               key == "maplib" || key == "mg" || key == "lod" || key == "shadow_obj" || key == "trace_obj" ||
               key == "bevel" || key == "c_interp" || key == "d_interp" || key == "call" || key == "csh") {
      // not geometry of a polygon surface: ignored
    } else {
      return parse_error(s, "unknown OBJ keyword " + quoted(key));
    }
    s.next_line();
  }
  err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

// ------------------------------------------------------------------ VTK legacy

/// Cells of a VTK legacy cell section (POLYGONS, CELLS, ...), either layout.
inline bool read_vtk_cells(Scanner& s, const std::string& section, std::vector<std::vector<long long>>& cells,
                           Error& err, Error& too_many) {
  long long n = 0, size = 0;
  if (!read_count(s, true, n, "the number of " + section, err)) return false;
  if (!read_count(s, true, size, "the size of " + section, err)) return false;
  // both layouts hold at least `n` and at least `size` integers of 2 bytes ("0\n") each
  std::string keyword = section;
  for (char& ch : keyword) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (check_declared_count(s, n, 2, 0, keyword, "cells", too_many))
    check_declared_count(s, size, 2, 0, keyword, "integers (its size)", too_many);
  // VTK >= 5.1: OFFSETS / CONNECTIVITY arrays
  const Scanner before = s;
  if (iequals(s.token(), "OFFSETS")) {
    s.token_on_line();  // data type
    check_declared_count(s, size, 2, static_cast<std::size_t>(n) * 2, keyword,
                         "connectivity entries after " + std::to_string(n) + " offsets", too_many);
    std::vector<long long> offsets;
    offsets.reserve(capped_reservation(n, s.bytes_left(), 2));
    for (long long i = 0; i < n; ++i) {
      long long o;
      if (!read_integer(s, false, o, "offset " + std::to_string(i) + " of " + section, err)) return false;
      if (o < 0 || (!offsets.empty() && o < offsets.back()) || o > size) {
        err = parse_error(s, "offset " + std::to_string(i) + " of " + section + " is out of order or range (" +
                                 std::to_string(o) + ")");
        return false;
      }
      offsets.push_back(o);
    }
    std::string_view c = s.token();
    if (!iequals(c, "CONNECTIVITY")) {
      err = found_error(s, "CONNECTIVITY after the OFFSETS of " + section, c);
      return false;
    }
    s.token_on_line();  // data type
    std::vector<long long> conn;
    conn.reserve(capped_reservation(size, s.bytes_left(), 2));
    for (long long i = 0; i < size; ++i) {
      long long v;
      if (!read_integer(s, false, v, "connectivity entry " + std::to_string(i) + " of " + section, err))
        return false;
      conn.push_back(v);
    }
    if (!offsets.empty() && offsets.back() != size) {
      err = parse_error(s, "the last offset of " + section + " (" + std::to_string(offsets.back()) +
                               ") differs from the connectivity size " + std::to_string(size));
      return false;
    }
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
      cells.emplace_back(conn.begin() + offsets[i], conn.begin() + offsets[i + 1]);
    return true;
  }
  // classic layout: n records "k i1 ... ik", size = total number of integers
  s = before;
  if (n > size) {
    err = parse_error(s, section + " declares " + std::to_string(n) + " cells but a size of " + std::to_string(size) +
                             " integers, less than one per cell");
    return false;
  }
  long long used = 0;
  cells.reserve(cells.size() + capped_reservation(n, s.bytes_left(), 4));
  for (long long i = 0; i < n; ++i) {
    long long k;
    if (!read_integer(s, false, k, "the vertex count of cell " + std::to_string(i) + " of " + section, err))
      return false;
    if (k < 0 || k > size - used - 1) {  // 0 <= used <= size: no overflow (unlike used + 1 + k)
      err = parse_error(s, "cell " + std::to_string(i) + " of " + section + " has " + std::to_string(k) +
                               " vertices: more than the section size " + std::to_string(size) + " allows");
      return false;
    }
    used += 1 + k;
    std::vector<long long> c;
    c.reserve(static_cast<std::size_t>((std::min)(k, 16LL)));
    for (long long j = 0; j < k; ++j) {
      long long v;
      if (!read_integer(s, false, v, "vertex " + std::to_string(j) + " of cell " + std::to_string(i) + " of " + section,
                        err))
        return false;
      c.push_back(v);
    }
    cells.push_back(std::move(c));
  }
  return true;
}

/// Adds a surface cell of VTK type `t` (a legacy or XML file's cell type) to
/// `soup`: quads, triangles and polygons as they are (validation reports
/// what is not a quad), pixels in cyclic order, quadratic faces by their
/// corners; counts volume cells in `solid_cells`; ignores vertices and lines.
inline void add_vtk_cell(long long t, std::vector<long long>& c, Polygon_soup& soup, std::size_t& solid_cells) {
  if (t == 9 || t == 5 || t == 7) {  // VTK_QUAD, VTK_TRIANGLE, VTK_POLYGON
    soup.faces.push_back(std::move(c));
  } else if (t == 8 && c.size() == 4) {  // VTK_PIXEL: raster order
    soup.faces.push_back({c[0], c[1], c[3], c[2]});
  } else if (t == 22 && c.size() >= 3) {  // VTK_QUADRATIC_TRIANGLE: corners
    soup.faces.push_back({c[0], c[1], c[2]});
  } else if ((t == 23 || t == 28) && c.size() >= 4) {  // VTK_QUADRATIC_QUAD, VTK_BIQUADRATIC_QUAD
    soup.faces.push_back({c[0], c[1], c[2], c[3]});
  } else if (t >= 10) {
    ++solid_cells;
  }  // vertices, lines, polylines: ignored
}

/// Adds the cells of a POLYDATA section (`sec` in lower case: "polygons",
/// "triangle_strips", "vertices", "lines") to `soup`: polygons as they are,
/// strips as triangles (for validation to report), vertices and lines ignored.
inline void add_polydata_cells(const std::string& sec, std::vector<std::vector<long long>>& c, Polygon_soup& soup) {
  if (sec == "polygons") {
    for (auto& f : c) soup.faces.push_back(std::move(f));
  } else if (sec == "triangle_strips") {
    for (const auto& st : c)
      for (std::size_t i = 0; i + 2 < st.size(); ++i)
        soup.faces.push_back(i % 2 == 0 ? std::vector<long long>{st[i], st[i + 1], st[i + 2]}
                                        : std::vector<long long>{st[i + 1], st[i], st[i + 2]});
  }
}

/// The end of a legacy VTK reader (ASCII or binary): the cells of an
/// UNSTRUCTURED_GRID with their types go into the soup, and a file without
/// points, cell types or any surface cell is refused.
inline Result<Polygon_soup> finish_vtk_soup(bool ugrid, bool have_points, bool have_types, Polygon_soup soup,
                                            std::vector<std::vector<long long>>& cells,
                                            const std::vector<long long>& cell_types) {
  if (!have_points) return Error(Error_kind::unreadable_file, "no POINTS section");
  if (ugrid) {
    if (!have_types) return Error(Error_kind::unreadable_file, "no CELL_TYPES section");
    if (cell_types.size() != cells.size())
      return Error(Error_kind::unreadable_file, std::to_string(cells.size()) + " cells but " +
                                                    std::to_string(cell_types.size()) + " cell types");
    std::size_t solid_cells = 0;
    for (std::size_t i = 0; i < cells.size(); ++i) add_vtk_cell(cell_types[i], cells[i], soup, solid_cells);
    if (soup.faces.empty() && solid_cells > 0)
      return Error(Error_kind::unreadable_file, "no surface cells, only " + std::to_string(solid_cells) +
                                                    " volume cells: give the boundary surface as quads");
  }
  Error err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

inline Result<Polygon_soup> read_vtk_body(Scanner& s, Error& too_many) {
  Polygon_soup soup;
  Error err;
  if (s.at_end()) return Error(Error_kind::unreadable_file, "the file is empty");
  std::string_view l1 = s.rest_of_line();
  if (lower(l1).find("# vtk datafile") != 0)
    return Error(Error_kind::unreadable_file, "line 1: expected '# vtk DataFile Version ...', found " + quoted(l1));
  if (s.bytes_left() == 0) return parse_error(s, "the file ends after the first line (truncated?)");
  s.rest_of_line();  // title
  std::string_view enc = s.token();
  if (!iequals(enc, "ASCII")) return found_error(s, "ASCII or BINARY", enc);  // BINARY: read_vtk_binary()
  std::string_view ds = s.token();
  if (!iequals(ds, "DATASET")) return found_error(s, "DATASET", ds);
  std::string_view type = s.token_on_line();
  bool polydata = iequals(type, "POLYDATA");
  bool ugrid = iequals(type, "UNSTRUCTURED_GRID");
  if (!polydata && !ugrid)
    return Error(Error_kind::unsupported_format, "line " + std::to_string(s.line()) + ": VTK dataset " +
                                                     quoted(type) + " is not supported (only POLYDATA and UNSTRUCTURED_GRID)");
  std::vector<std::vector<long long>> cells;
  std::vector<long long> cell_types;
  bool have_points = false, have_types = false;
  while (!s.at_end()) {
    std::string_view key = s.token();
    if (iequals(key, "POINTS")) {
      long long n;
      if (!read_count(s, true, n, "the number of points", err)) return err;
      s.token_on_line();  // data type
      check_declared_count(s, n, 6, 0, "POINTS", "points", too_many);  // "0 0 0\n"
      soup.points.reserve(capped_reservation(n, s.bytes_left(), 6));
      for (long long i = 0; i < n; ++i) {
        Point_3d p;
        for (int k = 0; k < 3; ++k)
          if (!read_double(s, false, p[k],
                           std::string("the ") + coordinate_name(k) + " coordinate of point " + std::to_string(i), err))
            return err;
        soup.points.push_back(p);
      }
      have_points = true;
    } else if (polydata && (iequals(key, "POLYGONS") || iequals(key, "VERTICES") || iequals(key, "LINES") ||
                            iequals(key, "TRIANGLE_STRIPS"))) {
      std::string sec = lower(key);
      std::vector<std::vector<long long>> c;
      if (!read_vtk_cells(s, sec, c, err, too_many)) return err;
      add_polydata_cells(sec, c, soup);
    } else if (ugrid && iequals(key, "CELLS")) {
      if (!read_vtk_cells(s, "cells", cells, err, too_many)) return err;
    } else if (ugrid && iequals(key, "CELL_TYPES")) {
      long long n;
      if (!read_count(s, true, n, "the number of cell types", err)) return err;
      check_declared_count(s, n, 2, 0, "CELL_TYPES", "cell types", too_many);
      cell_types.reserve(capped_reservation(n, s.bytes_left(), 2));
      for (long long i = 0; i < n; ++i) {
        long long t;
        if (!read_integer(s, false, t, "the type of cell " + std::to_string(i), err)) return err;
        cell_types.push_back(t);
      }
      have_types = true;
    } else if (iequals(key, "METADATA")) {
      // VTK 5.1: a block of lines ending with a blank line
      s.next_line();
      while (s.bytes_left() > 0 && !s.blank_line()) s.next_line();
    } else if (iequals(key, "POINT_DATA") || iequals(key, "CELL_DATA") || iequals(key, "FIELD")) {
      break;  // attributes: not needed
    } else {
      return parse_error(s, "unexpected VTK keyword " + quoted(key));
    }
  }
  return finish_vtk_soup(ugrid, have_points, have_types, std::move(soup), cells, cell_types);
}

// the readers of binary content (read_surface_binary.h)
inline Result<Polygon_soup> read_vtk_binary(const std::string& text);
inline Result<Polygon_soup> read_msh_binary(const std::string& text);
inline Result<Polygon_soup> read_vtk_xml(const std::string& text, const std::string& format);
inline Result<Polygon_soup> read_meshb(const std::string& text);

/// true when the third line of a legacy VTK file (its encoding) is BINARY
inline bool vtk_is_binary(const std::string& text) {
  std::size_t a = text.find('\n');
  std::size_t b = a == std::string::npos ? a : text.find('\n', a + 1);
  if (b == std::string::npos) return false;
  const std::string third = text.substr(b + 1, 64);
  Scanner s(third, 0);
  return iequals(s.token(), "BINARY");
}

inline Result<Polygon_soup> read_vtk(const std::string& text) {
  if (vtk_is_binary(text)) return read_vtk_binary(text);
  return read_checked(text, 0, read_vtk_body);
}

// ------------------------------------------------------------------ Gmsh

/// a surface element of a Gmsh file: its element tag, its corner node tags
/// and the tag of its surface entity (format 4.1; -1 when unknown)
struct Msh_raw_face {
  long long element;
  std::vector<long long> tags;
  long long surface = -1;
};

/// The end of both Gmsh readers (ASCII and binary): both sections must have
/// been seen, then every element's node tags become point indices through
/// `node_index` (a tag not in $Nodes is named) and the soup must not be empty.
/// When $Entities gave volumes bounded by surfaces (`volume_surfaces` not
/// empty), the elements of a surface entity that bounds none of them are
/// left out (what a Boolean fragment leaves of a cutting tool outside the
/// volumes: open sheets, not part of any region's boundary).
inline Result<Polygon_soup> msh_resolve_faces(Polygon_soup& soup, const std::vector<Msh_raw_face>& raw,
                                              const std::unordered_map<long long, long long>& node_index,
                                              bool have_nodes, bool have_elements,
                                              const std::unordered_set<long long>& volume_surfaces = {}) {
  if (!have_nodes) return Error(Error_kind::unreadable_file, "no $Nodes section");
  if (!have_elements) return Error(Error_kind::unreadable_file, "no $Elements section");
  soup.faces.reserve(raw.size());
  for (const Msh_raw_face& f : raw) {
    if (!volume_surfaces.empty() && f.surface >= 0 && volume_surfaces.count(f.surface) == 0) continue;
    std::vector<long long> face;
    for (long long t : f.tags) {
      auto it = node_index.find(t);
      if (it == node_index.end())
        return Error(Error_kind::index_out_of_range, "element " + std::to_string(f.element) + " refers to node " +
                                                         std::to_string(t) + ", which is not in $Nodes");
      face.push_back(it->second);
    }
    soup.faces.push_back(std::move(face));
  }
  Error err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return std::move(soup);
}

/// splits the current line into tokens; false at the end of the text
inline bool line_tokens(Scanner& s, std::vector<std::string_view>& toks) {
  toks.clear();
  while (s.bytes_left() > 0 && s.line_ends()) s.next_line();
  if (s.bytes_left() == 0) return false;
  for (std::string_view t = s.token_on_line(); !t.empty(); t = s.token_on_line()) toks.push_back(t);
  return true;
}

/// The ASCII Gmsh reader (`read_msh_body()`, formats 2.2 and 4.1): the
/// scanner, the tokens of the current line and what has been read so far,
/// with one function per section. The functions return an `Error` (ok when
/// there is none) that the reader returns as is.
struct Msh_text_reader {
  Msh_text_reader(Scanner& scanner, Error& too_many_counts) : s(scanner), too_many(too_many_counts) {}

  Scanner& s;
  Error& too_many;  ///< the first declared count that cannot fit (see `read_checked()`)
  int major = 0;    ///< the format: 2 (2.2) or 4 (4.1)
  Polygon_soup soup;
  std::vector<std::string_view> tk;                     ///< the tokens of the current line
  std::vector<long long> iv;                            ///< the integers read by `ints()`
  std::unordered_map<long long, long long> node_index;  ///< node tag -> point index
  std::vector<Msh_raw_face> raw;                        ///< the surface elements, by node tags
  std::unordered_set<long long> volume_surfaces;        ///< $Entities: the surfaces bounding a volume
  bool have_nodes = false, have_elements = false;

  Error line_err(const std::string& m) const { return parse_error(s, m); }
  Error truncated(const std::string& where) const {
    return line_err("the file ends inside " + where + " (truncated?)");
  }
  /// the tokens `from` .. `from + count - 1` of the current line as integers, into `iv`
  Error ints(std::size_t from, std::size_t count, const std::string& what) {
    iv.clear();
    if (tk.size() < from + count)
      return line_err("expected " + std::to_string(from + count) + " numbers (" + what + "), found " +
                      std::to_string(tk.size()));
    for (std::size_t i = from; i < from + count; ++i) {
      long long v;
      if (!parse_integer(tk[i], v))
        return line_err(integer_out_of_range(tk[i]) ? out_of_range_message("an integer (" + what + ")", tk[i])
                                                    : "expected an integer (" + what + "), found " + quoted(tk[i]));
      iv.push_back(v);
    }
    return Error();
  }
  /// A declared count: negative is an error; too large for the file is
  /// recorded in `too_many` (the reading goes on, see `read_checked()`).
  bool count_ok(long long n, std::size_t min_bytes, std::size_t reserved, const std::string& subject,
                const std::string& noun, Error& e) {
    if (n < 0) {
      e = line_err(subject + " declares a negative number of " + noun + " (" + std::to_string(n) + ")");
      return false;
    }
    check_declared_count(s, n, min_bytes, reserved, subject, noun, too_many);
    return true;
  }
  /// Element `tag` of Gmsh `type`, its node tags from token `first` of
  /// `nodes_tokens`: the corners of a surface element go into `raw`; points,
  /// lines and volumes are ignored.
  Error add_element(long long tag, long long type, const std::vector<std::string_view>& nodes_tokens,
                    std::size_t first) {
    std::size_t corners = 0;
    if (type == 3 || type == 10 || type == 16) corners = 4;      // quad, quad9, quad8
    else if (type == 2 || type == 9) corners = 3;                // triangle, triangle6
    else return Error();                                         // points, lines, volumes: ignored
    std::size_t need = (type == 3 ? 4 : type == 10 ? 9 : type == 16 ? 8 : type == 2 ? 3 : 6);
    if (nodes_tokens.size() < first + need)
      return line_err("element " + std::to_string(tag) + " of type " + std::to_string(type) + " needs " +
                      std::to_string(need) + " nodes, found " + std::to_string(nodes_tokens.size() - first));
    Msh_raw_face f{tag, {}};
    for (std::size_t i = 0; i < corners; ++i) {
      long long v;
      if (!parse_integer(nodes_tokens[first + i], v))
        return line_err(integer_out_of_range(nodes_tokens[first + i])
                            ? out_of_range_message("a node tag of element " + std::to_string(tag), nodes_tokens[first + i])
                            : "expected a node tag of element " + std::to_string(tag) + ", found " +
                                  quoted(nodes_tokens[first + i]));
      f.tags.push_back(v);
    }
    raw.push_back(std::move(f));
    return Error();
  }
  /// node `tag` at `p`; a tag defined twice is an error
  Error add_node(long long tag, const Point_3d& p) {
    if (!node_index.emplace(tag, static_cast<long long>(soup.points.size())).second)
      return line_err("node " + std::to_string(tag) + " is defined twice");
    soup.points.push_back(p);
    return Error();
  }
  /// the coordinates x y z from token `from` of the current line
  Error read_xyz(std::size_t from, Point_3d& p, const std::string& what) const {
    if (tk.size() < from + 3)
      return line_err("expected 3 coordinates of " + what + ", found " + std::to_string(tk.size() - (std::min)(tk.size(), from)));
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tk[from + k], p[k]))
        return line_err(std::string("expected the ") + coordinate_name(k) + " coordinate of " + what + ", found " +
                        quoted(tk[from + k]));
    return Error();
  }

  /// The $MeshFormat section: version 2.x or 4.1 (sets `major`), file type
  /// 0 (ASCII; 1 is read by `read_msh_binary()`), then $EndMeshFormat.
  /// Refuses Gmsh format 1 ($NOD / $NOE) and other versions (unsupported).
  Error read_format() {
    line_tokens(s, tk);
    if (tk.empty() || tk[0] != "$MeshFormat") {
      if (!tk.empty() && (tk[0] == "$NOD" || tk[0] == "$NOE"))
        return Error(Error_kind::unsupported_format, "Gmsh format 1 is not supported (only 2.2 and 4.1)");
      return line_err("expected $MeshFormat, found " + quoted(tk.empty() ? std::string_view() : tk[0]));
    }
    s.next_line();
    if (!line_tokens(s, tk) || tk.size() < 2) return line_err("expected the Gmsh format version line");
    double version = 0;
    long long file_type = 0;
    if (!parse_double(tk[0], version)) return line_err("expected the Gmsh format version, found " + quoted(tk[0]));
    if (!parse_integer(tk[1], file_type)) return line_err("expected the Gmsh file type, found " + quoted(tk[1]));
    if (file_type != 0)  // 1 (binary) is read by read_msh_binary()
      return line_err("the Gmsh file type is " + std::string(tk[1]) + " (0 for ASCII, 1 for binary)");
    major = version >= 2.0 && version < 3.0 ? 2 : (version > 4.05 && version < 4.15 ? 4 : 0);
    if (major == 0)
      return Error(Error_kind::unsupported_format,
                   "Gmsh format version " + std::string(tk[0]) + " is not supported (only 2.2 and 4.1)");
    s.next_line();
    if (!line_tokens(s, tk) || tk[0] != "$EndMeshFormat")
      return line_err("expected $EndMeshFormat, found " + quoted(tk.empty() ? std::string_view() : tk[0]));
    s.next_line();
    return Error();
  }

  /// The body of $Nodes, format 2.2: the count, then "tag x y z" lines.
  /// Refuses a negative count, a malformed line, a tag defined twice.
  Error read_nodes_2() {
    Error e;
    if (!line_tokens(s, tk)) return truncated("$Nodes");
    if (!(e = ints(0, 1, "number of nodes")).ok()) return e;
    long long n = iv[0];
    if (!count_ok(n, 8, 0, "$Nodes", "nodes", e)) return e;  // "1 0 0 0\n"
    s.next_line();
    soup.points.reserve(capped_reservation(n, s.bytes_left(), 8));
    for (long long i = 0; i < n; ++i) {
      if (!line_tokens(s, tk)) return truncated("$Nodes");
      if (!(e = ints(0, 1, "node tag")).ok()) return e;
      Point_3d p;
      if (!(e = read_xyz(1, p, "node " + std::to_string(iv[0]))).ok()) return e;
      if (!(e = add_node(iv[0], p)).ok()) return e;
      s.next_line();
    }
    return Error();
  }

  /// The body of $Nodes, format 4.1: "numEntityBlocks numNodes minNodeTag
  /// maxNodeTag", then per block its header line, its node tags (one a
  /// line) and their coordinates (one node a line; parametric coordinates
  /// after x y z ignored). Refuses negative counts, malformed lines, a tag
  /// defined twice.
  Error read_nodes_4() {
    Error e;
    if (!line_tokens(s, tk)) return truncated("$Nodes");
    if (!(e = ints(0, 4, "numEntityBlocks numNodes minNodeTag maxNodeTag")).ok()) return e;
    long long blocks = iv[0], total = iv[1];
    // a block header takes at least 8 bytes ("0 0 0 0\n"), a node 8 (its tag "1\n" and "0 0 0\n")
    if (!count_ok(blocks, 8, 0, "$Nodes", "entity blocks", e) ||
        !count_ok(total, 8, static_cast<std::size_t>(blocks) * 8, "$Nodes",
                  "nodes in " + std::to_string(blocks) + " blocks", e))
      return e;
    s.next_line();
    soup.points.reserve(capped_reservation(total, s.bytes_left(), 8));
    for (long long b = 0; b < blocks; ++b) {
      if (!line_tokens(s, tk)) return truncated("$Nodes");
      if (!(e = ints(0, 4, "entityDim entityTag parametric numNodesInBlock")).ok()) return e;
      long long n = iv[3];
      bool parametric = iv[2] != 0;
      if (!count_ok(n, 8, 0, "the $Nodes block " + std::to_string(b + 1), "nodes", e)) return e;
      s.next_line();
      std::vector<long long> tags;
      tags.reserve(capped_reservation(n, s.bytes_left(), 2));
      for (long long i = 0; i < n; ++i) {
        if (!line_tokens(s, tk)) return truncated("$Nodes");
        if (!(e = ints(0, 1, "node tag")).ok()) return e;
        tags.push_back(iv[0]);
        s.next_line();
      }
      (void)parametric;  // parametric coordinates follow x y z on the same line: ignored
      for (long long i = 0; i < n; ++i) {
        if (!line_tokens(s, tk)) return truncated("$Nodes");
        Point_3d p;
        if (!(e = read_xyz(0, p, "node " + std::to_string(tags[static_cast<std::size_t>(i)]))).ok()) return e;
        if (!(e = add_node(tags[static_cast<std::size_t>(i)], p)).ok()) return e;
        s.next_line();
      }
    }
    return Error();
  }

  /// The body of $Elements, format 2.2: the count, then "tag type ntags
  /// tags... nodes..." lines. Refuses a negative count, a malformed line, a
  /// number of tags beyond 1000, a surface element with too few nodes.
  Error read_elements_2() {
    Error e;
    if (!line_tokens(s, tk)) return truncated("$Elements");
    if (!(e = ints(0, 1, "number of elements")).ok()) return e;
    long long n = iv[0];
    if (!count_ok(n, 8, 0, "$Elements", "elements", e)) return e;  // "1 15 0 1\n"
    s.next_line();
    raw.reserve(capped_reservation(n, s.bytes_left(), 8));
    for (long long i = 0; i < n; ++i) {
      if (!line_tokens(s, tk)) return truncated("$Elements");
      if (!(e = ints(0, 3, "element tag, type and number of tags")).ok()) return e;
      if (iv[2] < 0 || iv[2] > 1000) return line_err("bad number of tags " + std::to_string(iv[2]));
      if (!(e = add_element(iv[0], iv[1], tk, 3 + static_cast<std::size_t>(iv[2]))).ok()) return e;
      s.next_line();
    }
    return Error();
  }

  /// The body of $Elements, format 4.1: "numEntityBlocks numElements
  /// minElementTag maxElementTag", then per block its header line
  /// ("entityDim entityTag elementType numElementsInBlock") and its "tag
  /// nodes..." lines. Refuses negative counts, malformed lines, a surface
  /// element with too few nodes.
  Error read_elements_4() {
    Error e;
    if (!line_tokens(s, tk)) return truncated("$Elements");
    if (!(e = ints(0, 4, "numEntityBlocks numElements minElementTag maxElementTag")).ok()) return e;
    long long blocks = iv[0], total = iv[1];
    // a block header takes at least 8 bytes, an element 4 ("1 1\n")
    if (!count_ok(blocks, 8, 0, "$Elements", "entity blocks", e) ||
        !count_ok(total, 4, static_cast<std::size_t>(blocks) * 8, "$Elements",
                  "elements in " + std::to_string(blocks) + " blocks", e))
      return e;
    s.next_line();
    raw.reserve(capped_reservation(total, s.bytes_left(), 8));
    for (long long b = 0; b < blocks; ++b) {
      if (!line_tokens(s, tk)) return truncated("$Elements");
      if (!(e = ints(0, 4, "entityDim entityTag elementType numElementsInBlock")).ok()) return e;
      long long type = iv[2], n = iv[3];
      const long long surface = iv[0] == 2 ? iv[1] : -1;
      if (!count_ok(n, 4, 0, "the $Elements block " + std::to_string(b + 1), "elements", e)) return e;
      s.next_line();
      for (long long i = 0; i < n; ++i) {
        if (!line_tokens(s, tk)) return truncated("$Elements");
        if (!(e = ints(0, 1, "element tag")).ok()) return e;
        const std::size_t before = raw.size();
        if (!(e = add_element(iv[0], type, tk, 1)).ok()) return e;
        if (raw.size() > before) raw.back().surface = surface;
        s.next_line();
      }
    }
    return Error();
  }

  /// The body of $Entities, format 4.1: "numPoints numCurves numSurfaces
  /// numVolumes", one line per entity; of a volume's line ("tag minX minY
  /// minZ maxX maxY maxZ numPhysicalTags physicalTag... numBoundingSurfaces
  /// surfaceTag...") the bounding surfaces go into `volume_surfaces`.
  /// Refuses negative counts and malformed volume lines.
  Error read_entities_4() {
    Error e;
    if (!line_tokens(s, tk)) return truncated("$Entities");
    if (!(e = ints(0, 4, "numPoints numCurves numSurfaces numVolumes")).ok()) return e;
    for (int k = 0; k < 4; ++k)
      if (iv[std::size_t(k)] < 0) return line_err("$Entities declares a negative number of entities");
    const std::array<long long, 3> skip{{iv[0], iv[1], iv[2]}};
    const long long volumes = iv[3];
    s.next_line();
    for (long long n : skip)  // the points, curves and surfaces: one line each
      for (long long i = 0; i < n; ++i) {
        if (!line_tokens(s, tk)) return truncated("$Entities");
        s.next_line();
      }
    for (long long i = 0; i < volumes; ++i) {
      if (!line_tokens(s, tk)) return truncated("$Entities");
      if (!(e = ints(7, 1, "numPhysicalTags of a volume")).ok()) return e;
      const long long phys = iv[0];
      if (phys < 0 || std::size_t(phys) > tk.size()) return line_err("a volume of $Entities has a bad numPhysicalTags");
      const std::size_t at = 8 + std::size_t(phys);
      if (!(e = ints(at, 1, "numBoundingSurfaces of a volume")).ok()) return e;
      const long long n = iv[0];
      if (n < 0 || std::size_t(n) > tk.size()) return line_err("a volume of $Entities has a bad numBoundingSurfaces");
      if (!(e = ints(at + 1, std::size_t(n), "the bounding surfaces of a volume")).ok()) return e;
      for (long long t : iv) volume_surfaces.insert(t < 0 ? -t : t);
      s.next_line();
    }
    return Error();
  }

  /// Skips to the line after "$End<name>": the rest of a section (all of
  /// one this reader does not need). After $Nodes and $Elements that line
  /// must come next: anything else means that their counts are wrong.
  Error skip_to_section_end(const std::string& name) {
    std::string end = "$End" + name;
    for (;;) {
      if (!line_tokens(s, tk)) return truncated("$" + name + " (no " + end + ")");
      bool found = tk[0] == end;
      if (!found && (name == "Nodes" || name == "Elements"))
        return line_err("expected " + end + ", found " + quoted(tk[0]) + " (the counts in $" + name +
                        " do not match its content)");
      s.next_line();
      if (found) break;
    }
    return Error();
  }
};

inline Result<Polygon_soup> read_msh_body(Scanner& s, Error& too_many) {
  if (s.at_end()) return Error(Error_kind::unreadable_file, "the file is empty");
  Msh_text_reader r(s, too_many);
  Error e = r.read_format();
  if (!e.ok()) return e;
  std::vector<std::string_view>& tk = r.tk;
  while (line_tokens(s, tk)) {
    std::string_view sec = tk[0];
    s.next_line();
    if (sec.empty() || sec[0] != '$') return r.line_err("expected a section such as $Nodes, found " + quoted(sec));
    std::string name(sec.substr(1));
    if (name == "Nodes") {
      if (!(e = r.major == 2 ? r.read_nodes_2() : r.read_nodes_4()).ok()) return e;
      r.have_nodes = true;
    } else if (name == "Elements") {
      if (!(e = r.major == 2 ? r.read_elements_2() : r.read_elements_4()).ok()) return e;
      r.have_elements = true;
    } else if (name == "Entities" && r.major == 4) {
      if (!(e = r.read_entities_4()).ok()) return e;
    }
    // skip to the end of the section (also the rest of $Nodes/$Elements, e.g. $EndNodes)
    if (!(e = r.skip_to_section_end(name)).ok()) return e;
  }
  return msh_resolve_faces(r.soup, r.raw, r.node_index, r.have_nodes, r.have_elements, r.volume_surfaces);
}

/// true when the $MeshFormat line of a Gmsh file says binary (file type 1)
inline bool msh_is_binary(const std::string& text) {
  const std::string head = text.substr(0, 256);
  Scanner s(head, 0);
  std::vector<std::string_view> tk;
  if (!line_tokens(s, tk) || tk[0] != "$MeshFormat") return false;
  s.next_line();
  return line_tokens(s, tk) && tk.size() >= 2 && tk[1] == "1";
}

inline Result<Polygon_soup> read_msh(const std::string& text) {
  if (msh_is_binary(text)) return read_msh_binary(text);
  return read_checked(text, 0, read_msh_body);
}

// ------------------------------------------------------------------ MEDIT

inline Result<Polygon_soup> read_medit_body(Scanner& s, Error& too_many) {
  Polygon_soup soup;
  Error err;
  if (s.at_end()) return Error(Error_kind::unreadable_file, "the file is empty");
  long long dim = 3;
  bool have_vertices = false, saw_header = false;
  // keyword -> number of integers per record (excluding Vertices/Triangles/Quadrilaterals)
  auto record_size = [&](const std::string& k) -> long long {
    if (k == "edges") return 3;
    if (k == "tetrahedra") return 5;
    if (k == "hexahedra") return 9;
    if (k == "prisms") return 7;
    if (k == "pyramids") return 6;
    if (k == "corners" || k == "ridges" || k == "requiredvertices" || k == "requirededges" ||
        k == "requiredtriangles" || k == "requiredquadrilaterals")
      return 1;
    if (k == "normals" || k == "tangents") return dim;
    if (k == "normalatvertices" || k == "tangentatvertices") return 2;
    if (k == "normalattrianglevertices" || k == "normalatquadrilateralvertices" || k == "tangentatedges") return 3;
    return -1;
  };
  while (!s.at_end()) {
    std::string_view key = s.token();
    std::string k = lower(key);
    if (k == "meshversionformatted") {
      long long v;
      if (!read_integer(s, false, v, "the MeshVersionFormatted number", err)) return err;
      saw_header = true;
    } else if (k == "dimension") {
      if (!read_integer(s, false, dim, "the dimension", err)) return err;
      if (dim != 2 && dim != 3) return parse_error(s, "dimension " + std::to_string(dim) + " is not supported");
    } else if (k == "vertices") {
      long long n;
      if (!read_count(s, false, n, "the number of vertices", err)) return err;
      // dim coordinates and a reference, 2 bytes each at least
      check_declared_count(s, n, static_cast<std::size_t>(dim + 1) * 2, 0, std::string(key), "vertices", too_many);
      soup.points.reserve(capped_reservation(n, s.bytes_left(), 8));
      for (long long i = 0; i < n; ++i) {
        Point_3d p{{0, 0, 0}};
        for (int c = 0; c < dim; ++c)
          if (!read_double(s, false, p[c],
                           std::string("the ") + coordinate_name(c) + " coordinate of vertex " + std::to_string(i + 1),
                           err))
            return err;
        long long ref;
        if (!read_integer(s, false, ref, "the reference of vertex " + std::to_string(i + 1), err)) return err;
        soup.points.push_back(p);
      }
      have_vertices = true;
    } else if (k == "triangles" || k == "quadrilaterals") {
      long long n;
      std::size_t m = k == "triangles" ? 3 : 4;
      std::string what = k == "triangles" ? "triangle " : "quadrilateral ";
      if (!read_count(s, false, n, "the number of " + k, err)) return err;
      check_declared_count(s, n, (m + 1) * 2, 0, std::string(key), k, too_many);
      soup.faces.reserve(soup.faces.size() + capped_reservation(n, s.bytes_left(), 8));
      for (long long i = 0; i < n; ++i) {
        std::vector<long long> f(m);
        for (std::size_t j = 0; j < m; ++j) {
          long long v;
          if (!read_integer(s, false, v, "vertex " + std::to_string(j + 1) + " of " + what + std::to_string(i + 1), err))
            return err;
          if (v < 1)  // and v - 1 would overflow for -2^63
            return Error(Error_kind::index_out_of_range,
                         "line " + std::to_string(s.line()) + ": vertex " + std::to_string(j + 1) + " of " + what +
                             std::to_string(i + 1) + " is " + std::to_string(v) + " (MEDIT indices start at 1)");
          f[j] = v - 1;  // MEDIT indices start at 1
        }
        long long ref;
        if (!read_integer(s, false, ref, "the reference of " + what + std::to_string(i + 1), err)) return err;
        soup.faces.push_back(std::move(f));
      }
    } else if (k == "end") {
      break;
    } else {
      long long rs = record_size(k);
      if (rs < 0) {
        if (!saw_header) return parse_error(s, "expected MeshVersionFormatted, found " + quoted(key));
        return parse_error(s, "unknown MEDIT keyword " + quoted(key));
      }
      long long n;
      if (!read_count(s, false, n, "the number of " + std::string(key), err)) return err;
      check_declared_count(s, n, static_cast<std::size_t>(rs) * 2, 0, std::string(key), "entries", too_many);
      for (long long i = 0; i < n; ++i)
        for (long long j = 0; j < rs; ++j) {
          double v;
          if (!read_double(s, false, v, "entry " + std::to_string(i + 1) + " of " + std::string(key), err))
            return err;
        }
    }
  }
  if (!have_vertices) return Error(Error_kind::unreadable_file, "no Vertices section");
  err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

inline Result<Polygon_soup> read_medit(const std::string& text) { return read_checked(text, '#', read_medit_body); }

inline std::string normalized_format(std::string f) {
  f = lower(f);
  if (!f.empty() && f[0] == '.') f.erase(0, 1);
  if (f == "medit") f = "mesh";
  if (f == "gmsh") f = "msh";
  return f;
}

inline std::string extension_of(const std::string& path) {
  std::size_t slash = path.find_last_of("/\\");
  std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

inline Result<Polygon_soup> read_text(const std::string& text, const std::string& format) {
  if (format == "off") return read_off(text);
  if (format == "obj") return read_obj(text);
  if (format == "vtk") return read_vtk(text);
  if (format == "msh") return read_msh(text);
  if (format == "mesh") return read_medit(text);
  if (format == "meshb") return read_meshb(text);
  if (format == "vtu" || format == "vtp") return read_vtk_xml(text, format);
  return Error(Error_kind::unsupported_format, "");
}

/// true for a format name (normalized) that read_text() reads
inline bool is_readable_format(const std::string& f) {
  return f == "off" || f == "obj" || f == "vtk" || f == "vtu" || f == "vtp" || f == "msh" || f == "mesh" ||
         f == "meshb";
}

inline const char* supported_formats() {
  return ".off, .obj, .vtk (legacy, ASCII or binary), .vtu, .vtp (VTK XML), .msh (Gmsh 2.2/4.1, ASCII or "
         "binary), .mesh, .meshb (MEDIT, ASCII or binary)";
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Reads a polygon soup from a stream in the given format: `"off"`, `"obj"`,
/// `"vtk"` (legacy POLYDATA or UNSTRUCTURED_GRID, ASCII or binary), `"vtu"`
/// and `"vtp"` (VTK XML UnstructuredGrid and PolyData: data arrays in ascii,
/// binary or appended format, raw or base64, zlib-compressed when the
/// library is built with `CGAL_WHISKER_WEAVING_HAS_ZLIB`), `"msh"` (Gmsh 2.2
/// or 4.1, ASCII or binary), `"mesh"` (MEDIT) or `"meshb"` (binary MEDIT,
/// versions 1 to 4); a leading dot and upper case are accepted. A stream
/// must be opened in binary mode for the binary formats.
/// Only surface cells are kept: quads, and triangles and other polygons so
/// that `validate_surface()` can report them; points, lines and volume cells
/// are ignored. Higher-order faces keep their corners.
///
/// \returns the soup, or an `Error` of kind `unsupported_format` (unknown
/// format, unsupported version, encoding or compressor) or `unreadable_file`
/// (empty, truncated or malformed input, an integer beyond 64 bits, a declared
/// count that cannot fit in the input, malformed base64 or zlib data; the
/// message gives the line number, or the byte offset in binary content),
/// or `index_out_of_range` for an OBJ index 0 or below the vertices defined
/// before it, a MEDIT index below 1, or a Gmsh node tag that is not defined.
inline Result<Polygon_soup> read_polygon_soup(std::istream& in, const std::string& format) {
  std::string f = internal::normalized_format(format);
  if (!internal::is_readable_format(f))
    return Error(Error_kind::unsupported_format,
                 "unsupported format '" + format + "' (supported: " + internal::supported_formats() + ")");
  if (!in) return Error(Error_kind::unreadable_file, "the " + f + " input stream is not readable");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception& ex) {
    return Error(Error_kind::unreadable_file, "reading the " + f + " input failed: " + ex.what());
  }
  if (in.bad()) return Error(Error_kind::unreadable_file, "reading the " + f + " input failed");
  if (text.empty()) return Error(Error_kind::unreadable_file, "the " + f + " input is empty");
  return internal::read_text(text, f);
}

/// \ingroup PkgWhiskerWeavingRef
/// Reads a polygon soup from a file, choosing the format from the extension
/// (`.off`, `.obj`, `.vtk`, `.vtu`, `.vtp`, `.msh`, `.mesh`, `.meshb`, any
/// case); binary or ASCII content of `.vtk` and `.msh` is told by its header.
///
/// \returns the soup, or an `Error`: `unsupported_format` for an unknown
/// extension or an unsupported version, encoding or compressor;
/// `unreadable_file` for a missing, empty, truncated or malformed file (the
/// message names the file and the line or the byte offset) or one that is not a regular file (a directory, FIFO or
/// device: refused without opening it); `index_out_of_range` for an OBJ index 0
/// (or a relative one before the first vertex), a MEDIT index below 1 or an
/// undefined Gmsh node tag.
inline Result<Polygon_soup> read_polygon_soup(const std::string& path) {
#if defined(__unix__) || defined(__APPLE__)
  {
    // only a regular file: opening a FIFO would block, a device (/dev/zero)
    // would be read without end (checked before opening, which never blocks,
    // and before the extension, which a device usually lacks)
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      return Error(Error_kind::unreadable_file,
                   "cannot read '" + path + "': it is " + internal::file_kind(st.st_mode) + ", not a regular file");
  }
#endif
  const std::string ext = internal::extension_of(path);
  const std::string f = internal::normalized_format(ext);
  if (!internal::is_readable_format(f))
    return Error(Error_kind::unsupported_format,
                 "cannot read '" + path + "': unsupported format " +
                     (ext.empty() ? std::string("(no file extension)") : "'" + ext + "'") +
                     " (supported: " + internal::supported_formats() + ")");
  errno = 0;
  std::ifstream in(path, std::ios::in | std::ios::binary);
  if (!in) {
    int e = errno;
    return Error(Error_kind::unreadable_file,
                 "cannot open '" + path + "'" + (e != 0 ? std::string(": ") + std::strerror(e) : std::string()));
  }
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception& ex) {
    return Error(Error_kind::unreadable_file, "cannot read '" + path + "': " + ex.what());
  }
  if (in.bad()) return Error(Error_kind::unreadable_file, "cannot read '" + path + "': read error (a directory?)");
  if (text.empty()) return Error(Error_kind::unreadable_file, "cannot read '" + path + "': the file is empty");
  Result<Polygon_soup> r = internal::read_text(text, f);
  if (!r.ok()) return Error(r.error().kind, "cannot read '" + path + "': " + r.error().message);
  return r;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#include <CGAL/Whisker_weaving/IO/read_surface_binary.h>

#endif
