// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_READ_SURFACE_BINARY_H
#define CGAL_WHISKER_WEAVING_IO_READ_SURFACE_BINARY_H

/// \file read_surface_binary.h
/// Readers of polygon soups with binary content, used by
/// `read_polygon_soup()` (`read_surface.h`, which includes this header):
/// binary legacy VTK (big-endian), VTK XML `.vtu` / `.vtp` (data arrays in
/// ascii, base64 binary or appended raw/base64 format, optionally compressed
/// by `vtkZLibDataCompressor`), binary Gmsh 2.2 and 4.1, binary MEDIT
/// `.meshb` (versions 1 to 4).
///
/// Like the text readers they check the syntax only, never throw on bad
/// input and never allocate from a count that the bytes left cannot hold.
/// Messages give the byte offset of a defect in binary content (and the line
/// of an XML element).
///
/// zlib-compressed VTK XML data is read only when the macro
/// `CGAL_WHISKER_WEAVING_HAS_ZLIB` is defined (and zlib is linked);
/// otherwise such a file is refused with an error of kind `unsupported_format`.

#include <CGAL/Whisker_weaving/IO/read_surface.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#if defined(CGAL_WHISKER_WEAVING_HAS_ZLIB)
#include <zlib.h>
#endif

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

// ------------------------------------------------------------------ bytes

/// "byte N: <what>": an error in binary content, at byte offset N of the file
inline Error byte_error(std::size_t pos, const std::string& what) {
  return Error(Error_kind::unreadable_file, "byte " + std::to_string(pos) + ": " + what);
}

/// The type of the numbers of a binary array: `size` bytes, a real
/// (IEEE 754 float or double) or a signed or unsigned integer.
struct Number_type {
  int size = 0;  ///< 0: unknown type
  bool real = false;
  bool is_signed = true;
  const char* name = "";
};

/// A cursor over the bytes of a file: numbers in a given byte order, and the
/// ASCII lines and tokens between binary blocks.
class Byte_cursor {
 public:
  explicit Byte_cursor(const std::string& data, std::size_t pos = 0) : d_(data), p_(pos) {}

  bool big_endian = false;  ///< byte order of the numbers

  std::size_t pos() const { return p_; }
  std::size_t size() const { return d_.size(); }
  std::size_t left() const { return p_ < d_.size() ? d_.size() - p_ : 0; }
  void seek(std::size_t p) { p_ = (std::min)(p, d_.size()); }
  bool skip(std::size_t n) {
    if (n > left()) return false;
    p_ += n;
    return true;
  }
  /// true when the bytes at the cursor are `s`
  bool starts_with(std::string_view s) const { return left() >= s.size() && d_.compare(p_, s.size(), s) == 0; }

  /// an unsigned integer of n = 1, 2, 4 or 8 bytes; false when fewer are left
  bool get_unsigned(int n, std::uint64_t& v) {
    if (static_cast<std::size_t>(n) > left()) return false;
    v = 0;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t b = static_cast<unsigned char>(d_[p_ + static_cast<std::size_t>(big_endian ? i : n - 1 - i)]);
      v = (v << 8) | b;
    }
    p_ += static_cast<std::size_t>(n);
    return true;
  }
  /// a two's complement integer of n = 1, 2, 4 or 8 bytes
  bool get_signed(int n, long long& v) {
    std::uint64_t u;
    if (!get_unsigned(n, u)) return false;
    if (n < 8 && (u >> (8 * n - 1)) != 0) u |= ~std::uint64_t(0) << (8 * n);  // sign extension
    std::int64_t s;
    std::memcpy(&s, &u, sizeof s);
    v = s;
    return true;
  }
  /// an IEEE 754 float (n = 4) or double (n = 8)
  bool get_real(int n, double& v) {
    std::uint64_t u;
    if ((n != 4 && n != 8) || !get_unsigned(n, u)) return false;
    if (n == 4) {
      std::uint32_t u32 = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &u32, sizeof f);
      v = f;
    } else {
      std::memcpy(&v, &u, sizeof v);
    }
    return true;
  }
  /// a number of type `t` as a double
  bool get_number(const Number_type& t, double& v) {
    if (t.real) return get_real(t.size, v);
    if (t.is_signed) {
      long long s;
      if (!get_signed(t.size, s)) return false;
      v = static_cast<double>(s);
      return true;
    }
    std::uint64_t u;
    if (!get_unsigned(t.size, u)) return false;
    v = static_cast<double>(u);
    return true;
  }
  /// an integer of integer type `t`; `too_large` is set for an unsigned value beyond 2^63 - 1
  bool get_integer(const Number_type& t, long long& v, bool& too_large) {
    too_large = false;
    if (t.is_signed) return get_signed(t.size, v);
    std::uint64_t u;
    if (!get_unsigned(t.size, u)) return false;
    if (u > static_cast<std::uint64_t>((std::numeric_limits<long long>::max)())) {
      too_large = true;
      return false;
    }
    v = static_cast<long long>(u);
    return true;
  }

  /// skips blanks and newlines (between an ASCII line and what follows it)
  void skip_space() {
    while (p_ < d_.size() && is_space(d_[p_])) ++p_;
  }
  /// the next token on the current line (blanks before it skipped); empty at the end of the line
  std::string_view token_on_line() {
    while (p_ < d_.size() && is_blank(d_[p_])) ++p_;
    std::size_t b = p_;
    while (p_ < d_.size() && !is_space(d_[p_])) ++p_;
    return std::string_view(d_.data() + b, p_ - b);
  }
  /// consumes the rest of the current line and its newline; false when it is not blank
  bool end_line() {
    while (p_ < d_.size() && is_blank(d_[p_])) ++p_;
    if (p_ >= d_.size()) return true;
    if (d_[p_] != '\n') return false;
    ++p_;
    return true;
  }
  /// the rest of the current line without its newline (and '\r'); moves past the newline
  std::string_view line() {
    std::size_t b = p_;
    while (p_ < d_.size() && d_[p_] != '\n') ++p_;
    std::string_view r(d_.data() + b, p_ - b);
    if (p_ < d_.size()) ++p_;
    if (!r.empty() && r.back() == '\r') r.remove_suffix(1);
    return r;
  }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  static bool is_space(char c) { return is_blank(c) || c == '\n' || c == '\f' || c == '\v'; }
  const std::string& d_;
  std::size_t p_;
};

/// Checks that `count` items of `bytes_each` bytes fit in what is left after
/// the cursor; else sets `err` ("... declares N <noun> of B bytes each, but
/// only L bytes are left").
inline bool check_binary_count(const Byte_cursor& c, long long count, std::size_t bytes_each,
                               const std::string& subject, const std::string& noun, Error& err) {
  if (count < 0) {
    err = byte_error(c.pos(), subject + " declares a negative number of " + noun + " (" + std::to_string(count) + ")");
    return false;
  }
  const std::size_t room = c.left() / (std::max<std::size_t>)(bytes_each, 1);
  if (static_cast<unsigned long long>(count) <= room) return true;
  err = byte_error(c.pos(), subject + " declares " + std::to_string(count) + " " + noun + " of " +
                                std::to_string(bytes_each) + " bytes each, but only " + std::to_string(c.left()) +
                                " bytes are left of the " + std::to_string(c.size()) +
                                "-byte file (room for " + std::to_string(room) + "; a wrong count, or truncated?)");
  return false;
}

inline Error binary_truncated(const Byte_cursor& c, const std::string& where) {
  return byte_error(c.pos(), "the file ends inside " + where + " (truncated?)");
}

// ------------------------------------------------------------------ legacy VTK, binary

/// the number type of a legacy VTK data type name ("float", "vtktypeint64", ...)
inline Number_type legacy_vtk_type(std::string_view n) {
  const std::string s = lower(n);
  if (s == "float") return {4, true, true, "float"};
  if (s == "double") return {8, true, true, "double"};
  if (s == "char") return {1, false, true, "char"};
  if (s == "unsigned_char" || s == "bit") return {s == "bit" ? 0 : 1, false, false, "unsigned_char"};
  if (s == "short") return {2, false, true, "short"};
  if (s == "unsigned_short") return {2, false, false, "unsigned_short"};
  if (s == "int" || s == "vtktypeint32") return {4, false, true, "int"};
  if (s == "unsigned_int" || s == "vtktypeuint32") return {4, false, false, "unsigned_int"};
  // VTK writes long and vtkIdType as 8 bytes on LP64 systems
  if (s == "long" || s == "vtktypeint64" || s == "vtkidtype") return {8, false, true, "vtktypeint64"};
  if (s == "unsigned_long" || s == "vtktypeuint64") return {8, false, false, "vtktypeuint64"};
  return {};
}

/// The binary legacy VTK reader (`read_vtk_binary()`): the cursor (the
/// format's numbers are big-endian), what has been read so far, one
/// function per part of the file. The functions return false with `err`
/// set on failure.
struct Vtk_binary_reader {
  explicit Vtk_binary_reader(const std::string& text) : c(text) {
    c.big_endian = true;  // the legacy format's binary data is big-endian
  }

  Byte_cursor c;
  Polygon_soup soup;
  Error err;
  bool polydata = false, ugrid = false;  ///< the dataset
  std::vector<std::vector<long long>> cells;  ///< of an UNSTRUCTURED_GRID
  std::vector<long long> cell_types;
  bool have_points = false, have_types = false;

  /// The first lines: "# vtk DataFile Version ...", a title, BINARY alone
  /// on its line, "DATASET POLYDATA" or "DATASET UNSTRUCTURED_GRID" (any
  /// other dataset is refused as unsupported).
  bool read_head() {
    std::string_view l1 = c.line();
    if (lower(l1).find("# vtk datafile") != 0)
      return (err = Error(Error_kind::unreadable_file,
                          "line 1: expected '# vtk DataFile Version ...', found " + quoted(l1))),
             false;
    c.line();  // title
    c.skip_space();
    if (!iequals(c.token_on_line(), "BINARY") || !c.end_line())
      return (err = byte_error(c.pos(), "expected BINARY alone on the third line")), false;
    c.skip_space();
    std::size_t at = c.pos();
    if (!iequals(c.token_on_line(), "DATASET")) return (err = byte_error(at, "expected DATASET")), false;
    std::string_view type = c.token_on_line();
    polydata = iequals(type, "POLYDATA");
    ugrid = iequals(type, "UNSTRUCTURED_GRID");
    if (!polydata && !ugrid)
      return (err = Error(Error_kind::unsupported_format, "byte " + std::to_string(at) + ": VTK dataset " +
                                                              quoted(type) +
                                                              " is not supported (only POLYDATA and UNSTRUCTURED_GRID)")),
             false;
    if (!c.end_line()) return (err = byte_error(c.pos(), "unexpected text after DATASET " + std::string(type))), false;
    return true;
  }

  /// "KEYWORD a b" line: reads the integers a (and b when `b` is given; both
  /// >= 0), the data type name when `dtype` is given, then the newline
  bool header(const std::string& key, std::size_t kpos, long long& a, long long* b, std::string_view* dtype) {
    std::string_view t = c.token_on_line();
    if (!parse_integer(t, a) || a < 0) {
      err = byte_error(kpos, "expected the count after " + key + ", found " + quoted(t));
      return false;
    }
    if (b != nullptr) {
      t = c.token_on_line();
      if (!parse_integer(t, *b) || *b < 0) {
        err = byte_error(kpos, "expected the size after " + key + ", found " + quoted(t));
        return false;
      }
    }
    if (dtype != nullptr) *dtype = c.token_on_line();
    if (!c.end_line()) {
      err = byte_error(c.pos(), "unexpected text at the end of the " + key + " line");
      return false;
    }
    return true;
  }

  /// `n` integers of the type named `dtype` into `out`; refuses a real or
  /// unknown type (unsupported), a count the bytes left cannot hold, an
  /// unsigned value beyond 2^63 - 1
  bool read_ints(std::string_view dtype, long long n, const std::string& what, std::vector<long long>& out) {
    Number_type t = legacy_vtk_type(dtype);
    if (t.size == 0 || t.real) {
      err = Error(Error_kind::unsupported_format, "byte " + std::to_string(c.pos()) + ": " + what +
                                                      " has data type " + quoted(dtype) + " (an integer type expected)");
      return false;
    }
    if (!check_binary_count(c, n, static_cast<std::size_t>(t.size), what, "integers", err)) return false;
    out.clear();
    out.reserve(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      long long v;
      bool big = false;
      if (!c.get_integer(t, v, big)) {
        err = byte_error(c.pos(), "integer " + std::to_string(i) + " of " + what + " is beyond 2^63 - 1");
        return false;
      }
      out.push_back(v);
    }
    return true;
  }

  /// POINTS n type, then 3n numbers of that type; refuses an unknown type
  /// (unsupported) and a count the bytes left cannot hold
  bool read_points(std::size_t kpos) {
    long long n;
    std::string_view dt;
    if (!header("POINTS", kpos, n, nullptr, &dt)) return false;
    Number_type t = legacy_vtk_type(dt);
    if (t.size == 0)
      return (err = Error(Error_kind::unsupported_format,
                          "byte " + std::to_string(kpos) + ": POINTS has data type " + quoted(dt) + " (not supported)")),
             false;
    if (n > 0 && !check_binary_count(c, n, 3 * static_cast<std::size_t>(t.size), "POINTS", "points", err))
      return false;
    soup.points.reserve(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      Point_3d p;
      for (int k = 0; k < 3; ++k) c.get_number(t, p[k]);  // the count was checked
      soup.points.push_back(p);
    }
    have_points = true;
    return true;
  }

  /// The cells of a section in the layout of VTK >= 5.1 (at "OFFSETS"):
  /// "OFFSETS type", `n` offsets, "CONNECTIVITY type", `size` entries.
  /// Refuses a missing CONNECTIVITY, offsets out of order or range, a last
  /// offset that is not `size`.
  bool read_offset_cells(const std::string& key, long long n, long long size,
                         std::vector<std::vector<long long>>& cells_out) {
    std::vector<long long> a, b;
    c.token_on_line();
    std::string_view ot = c.token_on_line();
    if (!c.end_line()) return (err = byte_error(c.pos(), "unexpected text after OFFSETS")), false;
    if (!read_ints(ot, n, "the OFFSETS of " + key, a)) return false;
    c.skip_space();
    std::size_t cp = c.pos();
    if (!c.starts_with("CONNECTIVITY"))
      return (err = byte_error(cp, "expected CONNECTIVITY after the OFFSETS of " + key)), false;
    c.token_on_line();
    std::string_view ct = c.token_on_line();
    if (!c.end_line()) return (err = byte_error(c.pos(), "unexpected text after CONNECTIVITY")), false;
    if (!read_ints(ct, size, "the CONNECTIVITY of " + key, b)) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i] < (i == 0 ? 0 : a[i - 1]) || a[i] > size)
        return (err = byte_error(cp, "offset " + std::to_string(i) + " of " + key + " is out of order or range (" +
                                         std::to_string(a[i]) + ")")),
               false;
    if (!a.empty() && a.back() != size)
      return (err = byte_error(cp, "the last offset of " + key + " (" + std::to_string(a.back()) +
                                       ") differs from the connectivity size " + std::to_string(size))),
             false;
    for (std::size_t i = 0; i + 1 < a.size(); ++i) cells_out.emplace_back(b.begin() + a[i], b.begin() + a[i + 1]);
    return true;
  }

  /// A cell section (POLYGONS n size, CELLS n size, ...), either layout;
  /// classic: n records "k i1 ... ik" of 32-bit integers, `size` integers in
  /// all, a record running past them refused.
  bool read_cells(const std::string& key, std::size_t kpos, std::vector<std::vector<long long>>& cells_out) {
    long long n = 0, size = 0;
    if (!header(key, kpos, n, &size, nullptr)) return false;
    if (c.starts_with("OFFSETS")) return read_offset_cells(key, n, size, cells_out);
    // classic layout: n records "k i1 ... ik" of 32-bit integers, `size` integers in all
    std::vector<long long> a;
    const std::size_t data = c.pos();
    if (!read_ints("int", size, key, a)) return false;
    std::size_t k = 0;
    for (long long i = 0; i < n; ++i) {
      if (k >= a.size() || a[k] < 0 || static_cast<unsigned long long>(a[k]) > a.size() - k - 1)
        return (err = byte_error(data + 4 * k, "cell " + std::to_string(i) + " of " + key +
                                                   (k >= a.size() ? std::string(" lies beyond the section size ")
                                                                  : " has " + std::to_string(a[k]) +
                                                                        " vertices: more than the section size ") +
                                                   std::to_string(size) + " allows")),
               false;
      const std::size_t m = static_cast<std::size_t>(a[k]);
      cells_out.emplace_back(a.begin() + static_cast<std::ptrdiff_t>(k + 1),
                             a.begin() + static_cast<std::ptrdiff_t>(k + 1 + m));
      k += 1 + m;
    }
    return true;
  }
};

/// Reads a binary legacy VTK file: the head, then the sections by keyword
/// up to the attributes (POINT_DATA, CELL_DATA, FIELD: not needed); an
/// unknown keyword is refused.
inline Result<Polygon_soup> read_vtk_binary(const std::string& text) {
  Vtk_binary_reader r(text);
  if (!r.read_head()) return r.err;
  Byte_cursor& c = r.c;
  for (;;) {
    c.skip_space();
    if (c.left() == 0) break;
    const std::size_t kpos = c.pos();
    std::string_view key = c.token_on_line();
    if (iequals(key, "POINTS")) {
      if (!r.read_points(kpos)) return r.err;
    } else if (r.polydata && (iequals(key, "POLYGONS") || iequals(key, "VERTICES") || iequals(key, "LINES") ||
                              iequals(key, "TRIANGLE_STRIPS"))) {
      std::vector<std::vector<long long>> cs;
      if (!r.read_cells(std::string(key), kpos, cs)) return r.err;
      add_polydata_cells(lower(key), cs, r.soup);
    } else if (r.ugrid && iequals(key, "CELLS")) {
      if (!r.read_cells("CELLS", kpos, r.cells)) return r.err;
    } else if (r.ugrid && iequals(key, "CELL_TYPES")) {
      long long n;
      if (!r.header("CELL_TYPES", kpos, n, nullptr, nullptr)) return r.err;
      if (!r.read_ints("int", n, "CELL_TYPES", r.cell_types)) return r.err;
      r.have_types = true;
    } else if (iequals(key, "METADATA")) {
      // VTK 5.1: ASCII lines ending with a blank line
      c.line();
      while (c.left() > 0 && !c.line().empty()) {
      }
    } else if (iequals(key, "POINT_DATA") || iequals(key, "CELL_DATA") || iequals(key, "FIELD")) {
      break;  // attributes: not needed
    } else {
      return byte_error(kpos, "unexpected VTK keyword " + quoted(key));
    }
  }
  return finish_vtk_soup(r.ugrid, r.have_points, r.have_types, std::move(r.soup), r.cells, r.cell_types);
}

// ------------------------------------------------------------------ Gmsh, binary

/// number of nodes of a Gmsh element type; -1 for a type this reader does not know
inline int gmsh_nodes_of_type(long long t) {
  static const int n[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20, 15, 13, 9, 10,
                          12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
  if (t >= 1 && t <= 31) return n[t];
  if (t == 92) return 64;   // 64-node third order hexahedron
  if (t == 93) return 125;  // 125-node fourth order hexahedron
  return -1;
}

/// The binary Gmsh reader (`read_msh_binary()`, formats 2.2 and 4.1): the
/// cursor, the format, what has been read so far, one function per
/// section. The functions return false with `err` set on failure.
struct Msh_binary_reader {
  explicit Msh_binary_reader(const std::string& t) : text(t), c(t) {}

  const std::string& text;
  Byte_cursor c;
  Polygon_soup soup;
  Error err;
  int major = 0;         ///< the format: 2 (2.2) or 4 (4.1)
  int size_t_bytes = 4;  ///< the size of a Gmsh size_t: 4, or the data size of format 4.1
  std::unordered_map<long long, long long> node_index;  ///< node tag -> point index
  std::vector<Msh_raw_face> raw;                        ///< the surface elements, by node tags
  std::unordered_set<long long> volume_surfaces;        ///< $Entities: the surfaces bounding a volume
  bool have_nodes = false, have_elements = false;

  /// The $MeshFormat section: "version 1 data-size" (version 2.x or 4.1,
  /// data size 8, or 4 in 4.1; others are unsupported), the endianness
  /// check integer (1, or 1 byte-swapped: a big-endian file), $EndMeshFormat.
  bool read_format() {
    c.skip_space();
    if (c.line() != "$MeshFormat") return (err = byte_error(0, "expected $MeshFormat")), false;
    std::size_t at = c.pos();
    std::string_view vt = c.token_on_line(), ft = c.token_on_line(), st = c.token_on_line();
    double version = 0;
    long long ds = 0;
    if (!parse_double(vt, version))
      return (err = byte_error(at, "expected the Gmsh format version, found " + quoted(vt))), false;
    if (ft != "1") return (err = byte_error(at, "expected the Gmsh file type 1 (binary), found " + quoted(ft))), false;
    if (!parse_integer(st, ds)) return (err = byte_error(at, "expected the Gmsh data size, found " + quoted(st))), false;
    if (!c.end_line()) return (err = byte_error(c.pos(), "unexpected text at the end of the $MeshFormat line")), false;
    major = version >= 2.0 && version < 3.0 ? 2 : (version > 4.05 && version < 4.15 ? 4 : 0);
    if (major == 0)
      return (err = Error(Error_kind::unsupported_format,
                          "Gmsh format version " + std::string(vt) + " is not supported (only 2.2 and 4.1)")),
             false;
    if ((major == 2 && ds != 8) || (major == 4 && ds != 8 && ds != 4))
      return (err = Error(Error_kind::unsupported_format,
                          "byte " + std::to_string(at) + ": Gmsh data size " + std::to_string(ds) +
                              " is not supported (" + (major == 2 ? "8" : "4 or 8") + " expected)")),
             false;
    size_t_bytes = major == 4 ? static_cast<int>(ds) : 4;
    at = c.pos();
    std::uint64_t one = 0;
    if (!c.get_unsigned(4, one)) return (err = binary_truncated(c, "$MeshFormat")), false;
    if (one == 0x01000000u) {
      c.big_endian = true;  // written on a big-endian machine
    } else if (one != 1) {
      return (err = byte_error(at, "the endianness check integer of $MeshFormat is " + std::to_string(one) +
                                       ", not 1 (nor 1 byte-swapped): not a binary Gmsh file, or a corrupted one")),
             false;
    }
    c.skip_space();
    at = c.pos();
    if (c.line() != "$EndMeshFormat") return (err = byte_error(at, "expected $EndMeshFormat")), false;
    return true;
  }

  /// a Gmsh size_t (`size_t_bytes` bytes); beyond 2^63 - 1 is refused
  bool size_value(long long& v, const std::string& what) {
    std::uint64_t u;
    if (!c.get_unsigned(size_t_bytes, u)) return (err = binary_truncated(c, what)), false;
    if (u > static_cast<std::uint64_t>((std::numeric_limits<long long>::max)()))
      return (err = byte_error(c.pos() - static_cast<std::size_t>(size_t_bytes), what + " is " + std::to_string(u) +
                                                                                     ", beyond 2^63 - 1")),
             false;
    v = static_cast<long long>(u);
    return true;
  }
  /// a 4-byte int
  bool int_value(long long& v, const std::string& what) {
    if (!c.get_signed(4, v)) return (err = binary_truncated(c, what)), false;
    return true;
  }
  /// node `tag` at `p` (read at byte `pos`); a tag defined twice is refused
  bool add_node(long long tag, const Point_3d& p, std::size_t pos) {
    if (!node_index.emplace(tag, static_cast<long long>(soup.points.size())).second)
      return (err = byte_error(pos, "node " + std::to_string(tag) + " is defined twice")), false;
    soup.points.push_back(p);
    return true;
  }
  /// the nodes of one element of `type`; keeps the corners of surface elements
  void add_element(long long tag, long long type, const std::vector<long long>& nodes) {
    std::size_t corners = (type == 3 || type == 10 || type == 16) ? 4 : (type == 2 || type == 9) ? 3 : 0;
    if (corners > 0) raw.push_back({tag, std::vector<long long>(nodes.begin(), nodes.begin() + corners)});
  }
  /// the number of nodes of an element of `type` (header at byte `pos`);
  /// a type this reader does not know cannot be skipped: unsupported
  bool node_count_of(long long type, std::size_t pos, int& nn) {
    nn = gmsh_nodes_of_type(type);
    if (nn < 0)
      return (err = Error(Error_kind::unsupported_format,
                          "byte " + std::to_string(pos) + ": Gmsh element type " + std::to_string(type) +
                              " is not known to this reader (its number of nodes is needed to skip it)")),
             false;
    return true;
  }
  /// "$End<name>" alone on a line, after optional newlines
  bool expect_end(const std::string& name) {
    c.skip_space();
    std::size_t p = c.pos();
    std::string_view l = c.line();
    if (l != "$End" + name)
      return (err = byte_error(p, "expected $End" + name + ", found " + quoted(l) + " (the counts in $" + name +
                                      " do not match its content)")),
             false;
    return true;
  }

  /// The body of $Nodes, format 2.2: the count (an ASCII line), then per
  /// node an int tag and 3 doubles. Refuses a count the bytes left cannot
  /// hold, a tag defined twice.
  bool read_nodes_2() {
    std::size_t p = c.pos();
    std::string_view t = c.line();
    long long n;
    if (!parse_integer(t, n) || n < 0)
      return (err = byte_error(p, "expected the number of nodes, found " + quoted(t))), false;
    if (!check_binary_count(c, n, 28, "$Nodes", "nodes", err)) return false;  // int tag, 3 doubles
    soup.points.reserve(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      long long tag;
      Point_3d q;
      std::size_t np = c.pos();
      c.get_signed(4, tag);
      for (int k = 0; k < 3; ++k) c.get_real(8, q[k]);
      if (!add_node(tag, q, np)) return false;
    }
    return true;
  }

  /// The body of $Nodes, format 4.1: "numEntityBlocks numNodes minNodeTag
  /// maxNodeTag", then per block "entityDim entityTag parametric
  /// numNodesInBlock", its node tags, their coordinates (parametric ones
  /// ignored). Refuses counts the bytes left cannot hold, a bad dimension
  /// or parametric flag, blocks holding more or fewer nodes than the
  /// header says, a tag defined twice.
  bool read_nodes_4() {
    long long blocks, total, mn, mx;
    if (!size_value(blocks, "the $Nodes header") || !size_value(total, "the $Nodes header") ||
        !size_value(mn, "the $Nodes header") || !size_value(mx, "the $Nodes header"))
      return false;
    const std::size_t sb = static_cast<std::size_t>(size_t_bytes);
    if (!check_binary_count(c, blocks, 12 + sb, "$Nodes", "entity blocks", err) ||
        !check_binary_count(c, total, sb + 24, "$Nodes", "nodes", err))
      return false;
    soup.points.reserve(static_cast<std::size_t>(total));
    long long seen = 0;
    for (long long b = 0; b < blocks; ++b) {
      const std::string what = "the $Nodes block " + std::to_string(b + 1);
      long long dim, etag, parametric, n;
      if (!int_value(dim, what) || !int_value(etag, what) || !int_value(parametric, what) || !size_value(n, what))
        return false;
      if (dim < 0 || dim > 3 || (parametric != 0 && parametric != 1))
        return (err = byte_error(c.pos(), what + " has entity dimension " + std::to_string(dim) +
                                              " and parametric flag " + std::to_string(parametric) +
                                              " (0-3 and 0 or 1 expected)")),
               false;
      const std::size_t ncoord = 3 + (parametric != 0 ? static_cast<std::size_t>(dim) : 0);
      if (!check_binary_count(c, n, sb + 8 * ncoord, what, "nodes", err)) return false;
      if (n > total - seen)
        return (err = byte_error(c.pos(), what + " holds " + std::to_string(n) + " nodes: more than the " +
                                              std::to_string(total) + " of the $Nodes header")),
               false;
      seen += n;
      std::vector<long long> tags(static_cast<std::size_t>(n));
      for (auto& tg : tags)
        if (!size_value(tg, "a node tag of " + what)) return false;
      for (long long i = 0; i < n; ++i) {
        std::size_t np = c.pos();
        Point_3d q;
        double uvw;
        for (int k = 0; k < 3; ++k) c.get_real(8, q[k]);
        for (std::size_t k = 3; k < ncoord; ++k) c.get_real(8, uvw);  // parametric coordinates: ignored
        if (!add_node(tags[static_cast<std::size_t>(i)], q, np)) return false;
      }
    }
    if (seen != total)
      return (err = byte_error(c.pos(), "the $Nodes header declares " + std::to_string(total) + " nodes but its " +
                                            std::to_string(blocks) + " blocks hold " + std::to_string(seen))),
             false;
    return true;
  }

  /// The body of $Elements, format 2.2: the count (an ASCII line), then
  /// element headers "type follow ntags" (4-byte ints), each followed by
  /// `follow` records "tag tags... nodes...". Refuses an unknown element
  /// type, a header announcing more elements than remain, more than 1000
  /// tags, records the bytes left cannot hold.
  bool read_elements_2() {
    std::vector<long long> nodes;
    std::size_t p = c.pos();
    std::string_view t = c.line();
    long long n;
    if (!parse_integer(t, n) || n < 0)
      return (err = byte_error(p, "expected the number of elements, found " + quoted(t))), false;
    if (!check_binary_count(c, n, 8, "$Elements", "elements", err)) return false;  // a tag and a node at least
    raw.reserve(static_cast<std::size_t>(n));
    long long done = 0;
    while (done < n) {
      const std::size_t hp = c.pos();
      long long type, follow, ntags;
      if (!int_value(type, "an element header of $Elements") || !int_value(follow, "an element header") ||
          !int_value(ntags, "an element header"))
        return false;
      int nn;
      if (!node_count_of(type, hp, nn)) return false;
      if (follow < 1 || follow > n - done)
        return (err = byte_error(hp, "the element header declares " + std::to_string(follow) + " elements, but " +
                                         std::to_string(n - done) + " of the " + std::to_string(n) +
                                         " of $Elements remain")),
               false;
      if (ntags < 0 || ntags > 1000)
        return (err = byte_error(hp, "bad number of tags " + std::to_string(ntags) + " in an element header")), false;
      const std::size_t rec = 4 * (1 + static_cast<std::size_t>(ntags) + static_cast<std::size_t>(nn));
      if (!check_binary_count(c, follow, rec, "the element header at byte " + std::to_string(hp), "elements", err))
        return false;
      nodes.resize(static_cast<std::size_t>(nn));
      for (long long i = 0; i < follow; ++i) {
        long long tag, dummy;
        c.get_signed(4, tag);
        for (long long k = 0; k < ntags; ++k) c.get_signed(4, dummy);
        for (auto& v : nodes) c.get_signed(4, v);
        add_element(tag, type, nodes);
      }
      done += follow;
    }
    return true;
  }

  /// The body of $Elements, format 4.1: "numEntityBlocks numElements
  /// minElementTag maxElementTag", then per block "entityDim entityTag
  /// elementType numElementsInBlock" and its records "tag nodes...".
  /// Refuses counts the bytes left cannot hold, an unknown element type,
  /// blocks holding more or fewer elements than the header says.
  bool read_elements_4() {
    std::vector<long long> nodes;
    long long blocks, total, mn, mx;
    if (!size_value(blocks, "the $Elements header") || !size_value(total, "the $Elements header") ||
        !size_value(mn, "the $Elements header") || !size_value(mx, "the $Elements header"))
      return false;
    const std::size_t sb = static_cast<std::size_t>(size_t_bytes);
    if (!check_binary_count(c, blocks, 12 + sb, "$Elements", "entity blocks", err) ||
        !check_binary_count(c, total, 2 * sb, "$Elements", "elements", err))
      return false;
    raw.reserve(static_cast<std::size_t>(total));
    long long seen = 0;
    for (long long b = 0; b < blocks; ++b) {
      const std::string what = "the $Elements block " + std::to_string(b + 1);
      const std::size_t hp = c.pos();
      long long dim, etag, type, n;
      if (!int_value(dim, what) || !int_value(etag, what) || !int_value(type, what) || !size_value(n, what))
        return false;
      int nn;
      if (!node_count_of(type, hp, nn)) return false;
      if (!check_binary_count(c, n, sb * (1 + static_cast<std::size_t>(nn)), what, "elements", err)) return false;
      if (n > total - seen)
        return (err = byte_error(hp, what + " holds " + std::to_string(n) + " elements: more than the " +
                                         std::to_string(total) + " of the $Elements header")),
               false;
      seen += n;
      nodes.resize(static_cast<std::size_t>(nn));
      for (long long i = 0; i < n; ++i) {
        long long tag;
        if (!size_value(tag, "an element tag of " + what)) return false;
        for (auto& v : nodes)
          if (!size_value(v, "a node tag of " + what)) return false;
        const std::size_t before = raw.size();
        add_element(tag, type, nodes);
        if (raw.size() > before && dim == 2) raw.back().surface = etag;
      }
    }
    if (seen != total)
      return (err = byte_error(c.pos(), "the $Elements header declares " + std::to_string(total) +
                                            " elements but its " + std::to_string(blocks) + " blocks hold " +
                                            std::to_string(seen))),
             false;
    return true;
  }

  /// The body of $Entities, format 4.1: the numbers of points, curves,
  /// surfaces and volumes (size_t), then each entity: its tag (int), its
  /// coordinates (a point: 3 doubles) or bounding box (6), its physical tags
  /// (a size_t count, then ints) and, but for a point, its bounding
  /// entities (the same); those of a volume go into `volume_surfaces`.
  /// Refuses counts the bytes left cannot hold.
  bool read_entities_4() {
    long long count[4];
    for (long long& n : count)
      if (!size_value(n, "the $Entities header")) return false;
    const std::size_t sb = static_cast<std::size_t>(size_t_bytes);
    static const char* const noun[4] = {"points", "curves", "surfaces", "volumes"};
    for (int k = 0; k < 4; ++k) {
      const std::size_t coordinates = k == 0 ? 24 : 48;
      if (!check_binary_count(c, count[k], 4 + coordinates + (k == 0 ? 1 : 2) * sb, "$Entities", noun[k], err))
        return false;
      const std::string what = std::string("the ") + noun[k] + " of $Entities";
      for (long long i = 0; i < count[k]; ++i) {
        long long tag, n, t;
        if (!int_value(tag, what)) return false;
        if (!c.skip(coordinates)) return (err = binary_truncated(c, what)), false;
        for (int list = 0; list < (k == 0 ? 1 : 2); ++list) {  // the physical tags, then the bounding entities
          if (!size_value(n, what)) return false;
          if (!check_binary_count(c, n, 4, what, "tags", err)) return false;
          for (long long j = 0; j < n; ++j) {
            if (!int_value(t, what)) return false;
            if (k == 3 && list == 1) volume_surfaces.insert(t < 0 ? -t : t);
          }
        }
      }
    }
    return true;
  }

  /// Any other section ($PhysicalNames, $NodeData, ...), whose
  /// header line `sec` (at byte `spos`) has been read: skipped up to its
  /// "$End<name>" line, which must exist.
  bool skip_section(std::string_view sec, std::size_t spos, const std::string& name) {
    const std::string end = "$End" + name;
    std::size_t p = c.pos();
    for (;;) {
      p = text.find(end, p);
      if (p == std::string::npos)
        return (err = byte_error(spos, "the section " + quoted(sec) + " has no " + end + " line (truncated?)")),
               false;
      const std::size_t e = p + end.size();
      const bool line_start = p > 0 && text[p - 1] == '\n';
      const bool line_end = e == text.size() || text[e] == '\n' || text[e] == '\r';
      if (line_start && line_end) break;
      p = e;
    }
    c.seek(p);
    c.line();
    return true;
  }
};

/// Reads a binary Gmsh file: $MeshFormat, then the sections ($Nodes and
/// $Elements read, the others skipped).
inline Result<Polygon_soup> read_msh_binary(const std::string& text) {
  Msh_binary_reader r(text);
  if (!r.read_format()) return r.err;
  Byte_cursor& c = r.c;
  for (;;) {
    c.skip_space();
    if (c.left() == 0) break;
    const std::size_t spos = c.pos();
    std::string_view sec = c.line();
    if (sec.empty() || sec[0] != '$')
      return byte_error(spos, "expected a section such as $Nodes, found " + quoted(sec));
    const std::string name(sec.substr(1));
    if (name == "Nodes") {
      if (!(r.major == 2 ? r.read_nodes_2() : r.read_nodes_4()) || !r.expect_end("Nodes")) return r.err;
      r.have_nodes = true;
    } else if (name == "Elements") {
      if (!(r.major == 2 ? r.read_elements_2() : r.read_elements_4()) || !r.expect_end("Elements")) return r.err;
      r.have_elements = true;
    } else if (name == "Entities" && r.major == 4) {
      if (!r.read_entities_4() || !r.expect_end("Entities")) return r.err;
    } else if (!r.skip_section(sec, spos, name)) {
      return r.err;
    }
  }
  return msh_resolve_faces(r.soup, r.raw, r.node_index, r.have_nodes, r.have_elements, r.volume_surfaces);
}

// ------------------------------------------------------------------ MEDIT, binary

inline Result<Polygon_soup> read_meshb(const std::string& text) {
  Byte_cursor c(text);
  Polygon_soup soup;
  Error err;
  {
    std::size_t i = 0;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (text.size() - i >= 20 && iequals(std::string_view(text).substr(i, 20), "MeshVersionFormatted"))
      return Error(Error_kind::unsupported_format,
                   "this is an ASCII MEDIT file (MeshVersionFormatted): name it .mesh, not .meshb");
  }
  if (text.size() < 8)
    return byte_error(0, "the file has " + std::to_string(text.size()) +
                             " bytes: too short for a binary MEDIT header (8 bytes; truncated?)");
  std::uint64_t code = 0;
  c.get_unsigned(4, code);
  if (code == 0x01000000u) {
    c.big_endian = true;  // the other byte order
  } else if (code != 1) {
    return byte_error(0, "expected the binary MEDIT code 1 (or 16777216 for the other byte order), found " +
                             std::to_string(code) + ": not a .meshb file");
  }
  long long version = 0;
  c.get_signed(4, version);
  if (version < 1 || version > 4)
    return Error(Error_kind::unsupported_format,
                 "byte 4: binary MEDIT version " + std::to_string(version) + " is not supported (only 1 to 4)" +
                     (c.big_endian ? " (the byte order is big-endian per the code at byte 0)" : ""));
  const int real_size = version == 1 ? 4 : 8;
  const int int_size = version == 4 ? 8 : 4;
  const int pos_size = version >= 3 ? 8 : 4;
  long long dim = 3;
  bool have_vertices = false, have_end = false;
  while (!have_end) {
    const std::size_t kpos = c.pos();
    if (c.left() == 0) return byte_error(kpos, "the file ends without the End keyword (truncated?)");
    long long kw;
    if (!c.get_signed(4, kw)) return binary_truncated(c, "a keyword code");
    if (kw == 54) {  // End, and its next-keyword position (0)
      std::uint64_t zero;
      if (!c.get_unsigned(pos_size, zero)) return binary_truncated(c, "the End keyword");
      have_end = true;
      break;
    }
    const std::string kname = "keyword " + std::to_string(kw) + " at byte " + std::to_string(kpos);
    std::uint64_t next = 0;
    if (!c.get_unsigned(pos_size, next)) return binary_truncated(c, "the next-keyword position of " + kname);
    const std::size_t data_pos = c.pos();
    bool read = true;
    if (kw == 3) {  // Dimension
      long long d;
      // an integer; 8 bytes in some version 4 files: its size is the gap to the next keyword
      const int n = (next == data_pos + 8) ? 8 : 4;
      if (!c.get_signed(n, d)) return binary_truncated(c, "Dimension");
      if (d != 2 && d != 3) return byte_error(data_pos, "dimension " + std::to_string(d) + " is not supported");
      dim = d;
    } else if (kw == 4) {  // Vertices
      long long n;
      if (!c.get_signed(int_size, n)) return binary_truncated(c, "the number of Vertices");
      const std::size_t rec = static_cast<std::size_t>(dim * real_size + int_size);
      if (!check_binary_count(c, n, rec, "Vertices", "vertices", err)) return err;
      soup.points.reserve(soup.points.size() + static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        Point_3d p{{0, 0, 0}};
        long long ref;
        for (long long k = 0; k < dim; ++k) c.get_real(real_size, p[static_cast<std::size_t>(k)]);
        c.get_signed(int_size, ref);
        soup.points.push_back(p);
      }
      have_vertices = true;
    } else if (kw == 6 || kw == 7) {  // Triangles, Quadrilaterals
      const std::size_t m = kw == 6 ? 3 : 4;
      const std::string what = kw == 6 ? "triangle " : "quadrilateral ";
      const std::string key = kw == 6 ? "Triangles" : "Quadrilaterals";
      long long n;
      if (!c.get_signed(int_size, n)) return binary_truncated(c, "the number of " + key);
      if (!check_binary_count(c, n, (m + 1) * static_cast<std::size_t>(int_size), key, "elements", err)) return err;
      soup.faces.reserve(soup.faces.size() + static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        std::vector<long long> f(m);
        const std::size_t fp = c.pos();
        for (std::size_t j = 0; j < m; ++j) {
          long long v;
          c.get_signed(int_size, v);
          if (v < 1)
            return Error(Error_kind::index_out_of_range,
                         "byte " + std::to_string(fp) + ": vertex " + std::to_string(j + 1) + " of " + what +
                             std::to_string(i + 1) + " is " + std::to_string(v) + " (MEDIT indices start at 1)");
          f[j] = v - 1;
        }
        long long ref;
        c.get_signed(int_size, ref);
        soup.faces.push_back(std::move(f));
      }
    } else {
      read = false;  // any other keyword: skipped to the next one
    }
    if (next == 0) {
      if (!read)
        return byte_error(kpos, kname + " cannot be skipped: its next-keyword position is 0");
      continue;  // the next keyword follows the data
    }
    if (next > text.size())
      return byte_error(kpos, "the next-keyword position " + std::to_string(next) + " of " + kname +
                                  " lies beyond the end of the " + std::to_string(text.size()) +
                                  "-byte file (truncated?)");
    if (next < c.pos())
      return byte_error(kpos, "the next-keyword position " + std::to_string(next) + " of " + kname +
                                  " lies before the end of its data (byte " + std::to_string(c.pos()) + ")");
    c.seek(static_cast<std::size_t>(next));
  }
  if (!have_vertices) return Error(Error_kind::unreadable_file, "no Vertices keyword");
  err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

// ------------------------------------------------------------------ VTK XML

/// line number (from 1) of byte offset `pos` of `text`
inline std::size_t line_of(const std::string& text, std::size_t pos) {
  pos = (std::min)(pos, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

/// An element of an XML document: its attributes, the ranges of its own
/// text (between its children) and its children.
struct Xml_element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<std::pair<std::size_t, std::size_t>> text;  ///< [begin, end) byte ranges of the direct text
  std::vector<Xml_element> children;
  std::size_t pos = 0;  ///< byte offset of its '<'

  const std::string* attribute(std::string_view n) const {
    for (const auto& a : attributes)
      if (a.first == n) return &a.second;
    return nullptr;
  }
  const Xml_element* child(std::string_view n) const {
    for (const auto& e : children)
      if (e.name == n) return &e;
    return nullptr;
  }
};

/// A small XML parser, enough for VTK XML files: elements, attributes,
/// text, comments, processing instructions, CDATA. It stops at the start tag
/// of `<AppendedData>`, whose content is binary.
class Xml_parser {
 public:
  explicit Xml_parser(const std::string& t) : t_(t) {}

  Error error;
  bool appended = false;            ///< an <AppendedData> start tag was met
  Xml_element appended_element;     ///< its attributes
  std::size_t appended_start = 0;   ///< the byte after its '_'

  bool parse(Xml_element& root) {
    if (t_.compare(0, 3, "\xEF\xBB\xBF") == 0) p_ = 3;  // UTF-8 byte order mark
    for (;;) {
      skip_space();
      if (p_ >= t_.size()) return fail(p_, "no XML element found");
      if (t_.compare(p_, 4, "<!--") == 0) {
        if (!skip_past("-->", "a comment")) return false;
      } else if (t_.compare(p_, 2, "<?") == 0) {
        if (!skip_past("?>", "a processing instruction")) return false;
      } else if (t_.compare(p_, 2, "<!") == 0) {
        if (!skip_past(">", "a declaration")) return false;
      } else if (t_[p_] == '<') {
        return parse_element(root, 0);
      } else {
        return fail(p_, "expected an XML element, found " + quoted(std::string_view(t_).substr(p_, 20)));
      }
    }
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void skip_space() {
    while (p_ < t_.size() && is_space(t_[p_])) ++p_;
  }
  bool fail(std::size_t pos, const std::string& m) {
    error = Error(Error_kind::unreadable_file, "line " + std::to_string(line_of(t_, pos)) + ": " + m);
    return false;
  }
  bool skip_past(const char* end, const char* what) {
    std::size_t e = t_.find(end, p_ + 1);
    if (e == std::string::npos) return fail(p_, std::string("the file ends inside ") + what + " (truncated?)");
    p_ = e + std::strlen(end);
    return true;
  }
  static std::string decode_entities(std::string_view v) {
    std::string r;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] == '&') {
        static const std::pair<const char*, char> ents[] = {
            {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}};
        bool done = false;
        for (const auto& e : ents)
          if (v.compare(i, std::strlen(e.first), e.first) == 0) {
            r += e.second;
            i += std::strlen(e.first) - 1;
            done = true;
            break;
          }
        if (done) continue;
      }
      r += v[i];
    }
    return r;
  }
  // the start tag at p_ ('<'): name and attributes; `empty` for "/>"
  bool parse_start_tag(Xml_element& e, bool& empty) {
    e.pos = p_;
    ++p_;
    std::size_t b = p_;
    while (p_ < t_.size() && !is_space(t_[p_]) && t_[p_] != '/' && t_[p_] != '>') ++p_;
    e.name = t_.substr(b, p_ - b);
    if (p_ >= t_.size()) return fail(e.pos, "the file ends inside an XML tag (truncated?)");
    if (e.name.empty()) return fail(e.pos, "an XML tag without a name");
    for (;;) {
      skip_space();
      if (p_ >= t_.size()) return fail(e.pos, "the file ends inside the tag <" + e.name + "> (truncated?)");
      if (t_[p_] == '>') {
        ++p_;
        empty = false;
        return true;
      }
      if (t_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        empty = true;
        return true;
      }
      std::size_t nb = p_;
      while (p_ < t_.size() && !is_space(t_[p_]) && t_[p_] != '=' && t_[p_] != '>' && t_[p_] != '/') ++p_;
      std::string an = t_.substr(nb, p_ - nb);
      skip_space();
      if (p_ >= t_.size()) return fail(e.pos, "the file ends inside the tag <" + e.name + "> (truncated?)");
      if (an.empty() || t_[p_] != '=')
        return fail(nb, "malformed attribute " + quoted(an) + " in the tag <" + e.name + ">");
      ++p_;
      skip_space();
      if (p_ >= t_.size()) return fail(e.pos, "the file ends inside the tag <" + e.name + "> (truncated?)");
      if (t_[p_] != '"' && t_[p_] != '\'')
        return fail(nb, "the value of attribute " + quoted(an) + " of <" + e.name + "> is not quoted");
      const char q = t_[p_++];
      std::size_t ve = t_.find(q, p_);
      if (ve == std::string::npos)
        return fail(nb, "the file ends inside attribute " + quoted(an) + " of <" + e.name + "> (truncated?)");
      e.attributes.emplace_back(an, decode_entities(std::string_view(t_).substr(p_, ve - p_)));
      p_ = ve + 1;
    }
  }
  bool parse_element(Xml_element& e, int depth) {
    bool empty = false;
    if (!parse_start_tag(e, empty)) return false;
    if (empty) return true;
    for (;;) {
      std::size_t lt = t_.find('<', p_);
      if (lt == std::string::npos)
        return fail(e.pos, "the file ends inside <" + e.name + "> (no </" + e.name + ">; truncated?)");
      if (lt > p_) e.text.emplace_back(p_, lt);
      p_ = lt;
      if (t_.compare(p_, 2, "</") == 0) {
        std::size_t b = p_ + 2, gt = t_.find('>', b);
        if (gt == std::string::npos) return fail(p_, "the file ends inside the end tag of <" + e.name + ">");
        std::string n = t_.substr(b, gt - b);
        while (!n.empty() && is_space(n.back())) n.pop_back();
        if (n != e.name)
          return fail(p_, "</" + n + "> closes <" + e.name + "> of line " + std::to_string(line_of(t_, e.pos)));
        p_ = gt + 1;
        return true;
      }
      if (t_.compare(p_, 4, "<!--") == 0) {
        if (!skip_past("-->", "a comment")) return false;
      } else if (t_.compare(p_, 9, "<![CDATA[") == 0) {
        std::size_t ce = t_.find("]]>", p_ + 9);
        if (ce == std::string::npos) return fail(p_, "the file ends inside a CDATA section (truncated?)");
        e.text.emplace_back(p_ + 9, ce);
        p_ = ce + 3;
      } else if (t_.compare(p_, 2, "<?") == 0) {
        if (!skip_past("?>", "a processing instruction")) return false;
      } else {
        if (depth >= 64) return fail(p_, "XML elements nested more than 64 deep");
        Xml_element ch;
        if (t_.compare(p_, 13, "<AppendedData") == 0 && (p_ + 13 < t_.size()) &&
            (is_space(t_[p_ + 13]) || t_[p_ + 13] == '>')) {
          bool emp = false;
          if (!parse_start_tag(appended_element, emp)) return false;
          appended = true;
          if (!emp) {
            skip_space();
            if (p_ >= t_.size() || t_[p_] != '_')
              return fail(p_, "the content of <AppendedData> does not start with '_'");
            appended_start = p_ + 1;
          } else {
            appended_start = t_.size();
          }
          return true;  // the rest is binary: parsing stops here
        }
        if (!parse_element(ch, depth + 1)) return false;
        e.children.push_back(std::move(ch));
        if (appended) return true;
      }
    }
  }

  const std::string& t_;
  std::size_t p_ = 0;
};

/// Bytes from raw binary or base64 text, read in pieces: the array headers
/// first, then the data they announce. Base64 may be split into several
/// padded streams (VTK encodes the header of compressed data apart) and may
/// contain whitespace.
class Xml_data_source {
 public:
  Xml_data_source(const std::string& t, std::size_t b, std::size_t e, bool base64)
      : t_(t), p_(b), e_((std::min)(e, t.size())), base64_(base64) {}

  /// at most this many bytes can still be read
  std::size_t max_left() const {
    const std::size_t r = p_ < e_ ? e_ - p_ : 0;
    return (base64_ ? r / 4 * 3 + 3 : r) + (pending_.size() - used_);
  }
  /// byte offset of the next byte (of the next base64 character)
  std::size_t pos() const { return p_; }

  /// appends `n` bytes to `out`; false (and `err`) when the data ends or is not valid base64
  bool read(std::size_t n, std::string& out, Error& err) {
    if (!base64_) {
      if (n > (p_ < e_ ? e_ - p_ : 0))
        return (err = byte_error(p_, "the data ends after " + std::to_string(e_ - (std::min)(p_, e_)) +
                                         " of the " + std::to_string(n) + " bytes expected (truncated?)")),
               false;
      out.append(t_, p_, n);
      p_ += n;
      return true;
    }
    while (n > 0) {
      if (used_ == pending_.size()) {
        pending_.clear();
        used_ = 0;
        if (!quantum(err)) return false;
        if (pending_.empty())
          return (err = byte_error(p_, "the base64 data ends " + std::to_string(n) +
                                           " bytes before the end of the array (truncated?)")),
                 false;
      }
      std::size_t k = (std::min)(n, pending_.size() - used_);
      out.append(pending_, used_, k);
      used_ += k;
      n -= k;
    }
    return true;
  }

 private:
  static int value(char ch) {
    if (ch >= 'A' && ch <= 'Z') return ch - 'A';
    if (ch >= 'a' && ch <= 'z') return ch - 'a' + 26;
    if (ch >= '0' && ch <= '9') return ch - '0' + 52;
    if (ch == '+') return 62;
    if (ch == '/') return 63;
    return -1;
  }
  // decodes the next 4 characters (whitespace skipped) into pending_ (empty at the end)
  bool quantum(Error& err) {
    int v[4];
    int n = 0, pad = 0;
    std::size_t first = p_;
    while (n < 4 && p_ < e_) {
      char ch = t_[p_];
      if (ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t') {
        ++p_;
        continue;
      }
      if (n == 0) first = p_;
      if (ch == '=') {
        if (n < 2) return (err = byte_error(p_, "misplaced '=' in base64 data")), false;
        ++pad;
        v[n++] = 0;
      } else {
        int x = value(ch);
        if (x < 0)
          return (err = byte_error(p_, "invalid character " + quoted(std::string_view(&t_[p_], 1)) +
                                           " in base64 data")),
                 false;
        if (pad > 0) return (err = byte_error(p_, "base64 data after '=' inside a group of 4")), false;
        v[n++] = x;
      }
      ++p_;
    }
    if (n == 0) return true;
    if (n == 1) return (err = byte_error(first, "incomplete base64 group (1 character) at the end of the data")), false;
    for (int k = n; k < 4; ++k) {  // an unpadded final group
      v[k] = 0;
      ++pad;
    }
    const std::uint32_t w = (std::uint32_t(v[0]) << 18) | (std::uint32_t(v[1]) << 12) | (std::uint32_t(v[2]) << 6) |
                            std::uint32_t(v[3]);
    pending_ += static_cast<char>((w >> 16) & 0xFF);
    if (pad < 2) pending_ += static_cast<char>((w >> 8) & 0xFF);
    if (pad < 1) pending_ += static_cast<char>(w & 0xFF);
    return true;
  }

  const std::string& t_;
  std::size_t p_, e_;
  bool base64_;
  std::string pending_;
  std::size_t used_ = 0;
};

/// `s` without leading and trailing blanks
inline std::string_view trimmed(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// the number type of a VTK XML DataArray type name
inline Number_type xml_vtk_type(std::string_view n) {
  if (n == "Float32") return {4, true, true, "Float32"};
  if (n == "Float64") return {8, true, true, "Float64"};
  if (n == "Int8") return {1, false, true, "Int8"};
  if (n == "UInt8") return {1, false, false, "UInt8"};
  if (n == "Int16") return {2, false, true, "Int16"};
  if (n == "UInt16") return {2, false, false, "UInt16"};
  if (n == "Int32") return {4, false, true, "Int32"};
  if (n == "UInt32") return {4, false, false, "UInt32"};
  if (n == "Int64") return {8, false, true, "Int64"};
  if (n == "UInt64") return {8, false, false, "UInt64"};
  return {};
}

/// What a VTK XML file's root says about its binary data.
struct Xml_vtk_context {
  const std::string* text = nullptr;
  bool big_endian = false;
  int header_size = 4;                 ///< UInt32 or UInt64 headers
  bool zlib = false;                   ///< vtkZLibDataCompressor
  bool have_appended = false;
  bool appended_base64 = false;
  std::size_t appended_start = 0;      ///< byte after the '_'
};

/// Decodes the payload of a binary (or appended) DataArray: header, then
/// the data, uncompressed with zlib if needed; `expected` bytes (or any
/// number when `expected` is npos, then a multiple of `item`).
inline bool read_xml_payload(const Xml_vtk_context& x, Xml_data_source& src, std::size_t expected, std::size_t item,
                             const std::string& what, std::string& out, Error& err) {
  // a read from `src`; its error ("byte P: ...") gets the array's name
  auto rd = [&](std::size_t n, std::string& o) {
    if (src.read(n, o, err)) return true;
    const std::size_t k = err.message.find(": ");
    if (k != std::string::npos) err.message.insert(k + 2, what + ": ");
    return false;
  };
  auto header_value = [&](std::uint64_t& v) {
    std::string h;
    if (!rd(static_cast<std::size_t>(x.header_size), h)) return false;
    Byte_cursor b(h);
    b.big_endian = x.big_endian;
    b.get_unsigned(x.header_size, v);
    return true;
  };
  const std::size_t hp = src.pos();
  auto fail = [&](const std::string& m) {
    err = byte_error(hp, what + ": " + m);
    return false;
  };
  auto check_total = [&](std::uint64_t total) {
    if (expected != std::string::npos && total != expected)
      return fail("holds " + std::to_string(total) + " bytes of data, expected " + std::to_string(expected) +
                  " (the counts of its piece)");
    if (expected == std::string::npos && total % item != 0)
      return fail("holds " + std::to_string(total) + " bytes of data, not a multiple of " + std::to_string(item));
    return true;
  };
  if (!x.zlib) {
    std::uint64_t n;
    if (!header_value(n)) return false;
    if (n > src.max_left())
      return fail("declares " + std::to_string(n) + " bytes of data but at most " + std::to_string(src.max_left()) +
                  " are left (a wrong header, or truncated?)");
    if (!check_total(n)) return false;
    out.clear();
    out.reserve(static_cast<std::size_t>(n));
    return rd(static_cast<std::size_t>(n), out);
  }
#if !defined(CGAL_WHISKER_WEAVING_HAS_ZLIB)
  err = Error(Error_kind::unsupported_format,
              "byte " + std::to_string(hp) + ": " + what +
                  " is zlib-compressed (vtkZLibDataCompressor), but this program was built without zlib "
                  "(CGAL_WHISKER_WEAVING_HAS_ZLIB): write the file uncompressed");
  return false;
#else
  // vtkZLibDataCompressor: [#blocks][block size][last block size][#blocks compressed sizes], then the blocks
  std::uint64_t nb, bs, last;
  if (!header_value(nb)) return false;
  if (nb > src.max_left() / static_cast<std::size_t>(x.header_size))
    return fail("the compression header declares " + std::to_string(nb) + " blocks but at most " +
                std::to_string(src.max_left()) + " bytes are left (a wrong header, or truncated?)");
  if (!header_value(bs) || !header_value(last)) return false;
  std::vector<std::uint64_t> cs(static_cast<std::size_t>(nb));
  std::uint64_t csum = 0;
  for (auto& s : cs) {
    if (!header_value(s)) return false;
    csum += s;
    if (s > src.max_left() || csum > src.max_left())
      return fail("the compression header declares " + std::to_string(csum) + "+ compressed bytes but at most " +
                  std::to_string(src.max_left()) + " are left (a wrong header, or truncated?)");
  }
  // sizes of the uncompressed blocks: all `bs`, the last one `last` when not 0
  const std::uint64_t last_size = nb == 0 ? 0 : (last == 0 ? bs : last);
  if (nb > 0 && last_size > bs) return fail("the last block size " + std::to_string(last) + " exceeds the block size " +
                                            std::to_string(bs));
  const std::uint64_t limit = (std::numeric_limits<std::uint64_t>::max)() / 2;
  if (nb > 1 && bs > limit / (nb - 1)) return fail("the compression header declares an impossible size");
  const std::uint64_t total = nb == 0 ? 0 : (nb - 1) * bs + last_size;
  if (!check_total(total)) return false;
  // zlib expands by at most about 1032:1; a header claiming more is corrupted (and would allocate from it)
  if (total > 1040 * csum + 1024)
    return fail("the compression header declares " + std::to_string(total) + " uncompressed bytes from " +
                std::to_string(csum) + " compressed: more than zlib can produce (a corrupted header?)");
  out.clear();
  out.resize(static_cast<std::size_t>(total));
  std::string block;
  std::size_t at = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    block.clear();
    const std::size_t bp = src.pos();
    if (!rd(static_cast<std::size_t>(cs[i]), block)) return false;
    const std::uint64_t want = i + 1 == cs.size() ? last_size : bs;
    uLongf got = static_cast<uLongf>(want);
    const int r = want == 0 ? Z_OK
                            : ::uncompress(reinterpret_cast<Bytef*>(&out[at]), &got,
                                           reinterpret_cast<const Bytef*>(block.data()), static_cast<uLong>(block.size()));
    if (r != Z_OK || (want != 0 && got != want)) {
      const char* why = r == Z_DATA_ERROR ? "corrupted data (Z_DATA_ERROR)"
                        : r == Z_BUF_ERROR ? "incomplete data or a wrong block size (Z_BUF_ERROR)"
                        : r == Z_MEM_ERROR ? "out of memory (Z_MEM_ERROR)"
                        : r == Z_OK       ? "a wrong block size in the header"
                                          : "zlib error";
      err = byte_error(bp, what + ": block " + std::to_string(i + 1) + " of " + std::to_string(cs.size()) +
                               " does not decompress: " + why);
      return false;
    }
    at += static_cast<std::size_t>(want);
  }
  return true;
#endif
}

/// Reads the values of DataArray `a` as doubles (`integers` false) or
/// integers: `count` of them, or any number when `count` is npos.
template <class T>
bool read_xml_data_array(const Xml_vtk_context& x, const Xml_element& a, const std::string& name,
                         std::size_t count, bool integers, std::vector<T>& out, Error& err) {
  const std::string& text = *x.text;
  const std::string what = "DataArray " + quoted(name) + " (line " + std::to_string(line_of(text, a.pos)) + ")";
  const std::string* ty = a.attribute("type");
  Number_type t = xml_vtk_type(ty == nullptr ? std::string_view() : std::string_view(*ty));
  if (t.size == 0)
    return (err = Error(Error_kind::unsupported_format,
                        what + " has type " + (ty == nullptr ? std::string("(none)") : quoted(*ty)) +
                            " (supported: Int8 to Int64, UInt8 to UInt64, Float32, Float64)")),
           false;
  if (integers && t.real)
    return (err = Error(Error_kind::unreadable_file, what + " has type " + *ty + ": an integer type is expected")), false;
  const std::string* fmt = a.attribute("format");
  const std::string f = fmt == nullptr ? std::string("ascii") : *fmt;
  out.clear();
  if (f == "ascii") {
    std::size_t total = 0;
    for (const auto& r : a.text) total += r.second - r.first;
    out.reserve(capped_reservation(count == std::string::npos ? -1 : static_cast<long long>(count), total, 2));
    for (const auto& r : a.text) {
      std::string_view s(text.data() + r.first, r.second - r.first);
      std::size_t i = 0;
      while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        std::size_t b = i;
        while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        if (b == i) break;
        std::string_view tok = s.substr(b, i - b);
        if (count != std::string::npos && out.size() >= count)
          return (err = Error(Error_kind::unreadable_file,
                              "line " + std::to_string(line_of(text, r.first + b)) + ": " + what +
                                  " holds more than the " + std::to_string(count) + " values expected")),
                 false;
        if (integers) {
          long long v;
          if (!parse_integer(tok, v))
            return (err = Error(Error_kind::unreadable_file, "line " + std::to_string(line_of(text, r.first + b)) +
                                                                 ": " + what + ": expected an integer, found " +
                                                                 quoted(tok))),
                   false;
          out.push_back(static_cast<T>(v));
        } else {
          double v;
          if (!parse_double(tok, v))
            return (err = Error(Error_kind::unreadable_file, "line " + std::to_string(line_of(text, r.first + b)) +
                                                                 ": " + what + ": expected a number, found " +
                                                                 quoted(tok))),
                   false;
          out.push_back(static_cast<T>(v));
        }
      }
    }
    if (count != std::string::npos && out.size() != count)
      return (err = Error(Error_kind::unreadable_file, what + " holds " + std::to_string(out.size()) +
                                                           " values, expected " + std::to_string(count) +
                                                           " (the counts of its piece; truncated?)")),
             false;
    return true;
  }
  std::string bytes;
  const std::size_t item = static_cast<std::size_t>(t.size);
  if (count != std::string::npos && count > (std::numeric_limits<std::size_t>::max)() / 16)
    return (err = Error(Error_kind::unreadable_file, what + ": " + std::to_string(count) + " values is too many")),
           false;
  const std::size_t expected = count == std::string::npos ? std::string::npos : count * item;
  if (f == "binary") {
    std::string b64;
    for (const auto& r : a.text) b64.append(text, r.first, r.second - r.first);
    // positions in messages are those of the concatenated text: give the element's line instead
    Xml_data_source src(b64, 0, b64.size(), true);
    if (!read_xml_payload(x, src, expected, item, what, bytes, err)) {
      // "byte P: ..." counts in the array's base64 text alone: give its line instead
      const std::size_t k = err.message.find(": ");
      if (err.message.compare(0, 5, "byte ") == 0 && k != std::string::npos)
        err = Error(err.kind, err.message.substr(k + 2) + " (at character " + err.message.substr(5, k - 5) +
                                  " of its inline base64 data)");
      return false;
    }
  } else if (f == "appended") {
    if (!x.have_appended)
      return (err = Error(Error_kind::unreadable_file, what + " is appended, but the file has no <AppendedData>")),
             false;
    const std::string* off = a.attribute("offset");
    long long o = -1;
    if (off == nullptr || !parse_integer(trimmed(*off), o) || o < 0)
      return (err = Error(Error_kind::unreadable_file,
                          what + " has no valid offset into the appended data (" +
                              (off == nullptr ? std::string("none") : quoted(*off)) + ")")),
             false;
    if (static_cast<unsigned long long>(o) > text.size() - x.appended_start)
      return (err = Error(Error_kind::unreadable_file,
                          what + ": its offset " + std::to_string(o) + " lies beyond the end of the file (" +
                              std::to_string(text.size() - x.appended_start) +
                              " bytes of appended data; truncated?)")),
             false;
    Xml_data_source src(text, x.appended_start + static_cast<std::size_t>(o), text.size(), x.appended_base64);
    if (!read_xml_payload(x, src, expected, item, what + " (appended data offset " + std::to_string(o) + ")", bytes,
                          err))
      return false;
  } else {
    return (err = Error(Error_kind::unsupported_format,
                        what + " has format " + quoted(f) + " (supported: ascii, binary, appended)")),
           false;
  }
  Byte_cursor b(bytes);
  b.big_endian = x.big_endian;
  const std::size_t n = bytes.size() / item;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (integers) {
      long long v;
      bool big = false;
      if (!b.get_integer(t, v, big))
        return (err = Error(Error_kind::unreadable_file,
                            what + ": value " + std::to_string(i) + " is beyond 2^63 - 1")),
               false;
      out.push_back(static_cast<T>(v));
    } else {
      double v;
      b.get_number(t, v);
      out.push_back(static_cast<T>(v));
    }
  }
  return true;
}

/// "line N: " for a message about element `e` of `text`
inline std::string xml_at(const std::string& text, const Xml_element& e) {
  return "line " + std::to_string(line_of(text, e.pos)) + ": ";
}

/// The root of a VTK XML file: <VTKFile type="UnstructuredGrid"> or
/// "PolyData" (into `ty`), its byte_order, header_type and compressor (into
/// `x`), and the <AppendedData> the parser met (its encoding into `x`; the
/// file must end with </VTKFile> after it). Refuses other file types,
/// attribute values and encodings as unsupported.
inline Status read_vtk_xml_root(const Xml_parser& parser, const Xml_element& root, const std::string& text,
                                Xml_vtk_context& x, std::string& ty) {
  auto at = [&](const Xml_element& e) { return xml_at(text, e); };
  if (root.name != "VTKFile")
    return Error(Error_kind::unreadable_file, at(root) + "expected the root element <VTKFile>, found <" + root.name + ">");
  const std::string* type = root.attribute("type");
  ty = type == nullptr ? std::string() : *type;
  if (ty != "UnstructuredGrid" && ty != "PolyData")
    return Error(Error_kind::unsupported_format,
                 at(root) + "VTK XML file type " + quoted(ty) + " is not supported (only UnstructuredGrid (.vtu) and "
                            "PolyData (.vtp); for a parallel file, read its pieces)");
  x.text = &text;
  if (const std::string* bo = root.attribute("byte_order")) {
    if (*bo == "BigEndian") x.big_endian = true;
    else if (*bo != "LittleEndian")
      return Error(Error_kind::unsupported_format, at(root) + "byte_order " + quoted(*bo) +
                                                       " is not supported (LittleEndian or BigEndian)");
  }
  if (const std::string* ht = root.attribute("header_type")) {
    if (*ht == "UInt64") x.header_size = 8;
    else if (*ht != "UInt32")
      return Error(Error_kind::unsupported_format, at(root) + "header_type " + quoted(*ht) +
                                                       " is not supported (UInt32 or UInt64)");
  }
  if (const std::string* cp = root.attribute("compressor")) {
    if (*cp == "vtkZLibDataCompressor") x.zlib = true;
    else if (!cp->empty())
      return Error(Error_kind::unsupported_format, at(root) + "compressor " + quoted(*cp) +
                                                       " is not supported (only vtkZLibDataCompressor)");
  }
  if (parser.appended) {
    // the parser stops at <AppendedData>: a truncated file is told by its missing end
    std::string_view tail = trimmed(std::string_view(text).substr(parser.appended_start));
    if (tail.size() < 10 || tail.substr(tail.size() - 10) != "</VTKFile>")
      return Error(Error_kind::unreadable_file,
                   "the file does not end with </VTKFile> after its <AppendedData> (line " +
                       std::to_string(line_of(text, parser.appended_element.pos)) + "; truncated?)");
    x.have_appended = true;
    x.appended_start = parser.appended_start;
    const std::string* enc = parser.appended_element.attribute("encoding");
    const std::string e = enc == nullptr ? std::string("raw") : *enc;
    if (e == "base64") x.appended_base64 = true;
    else if (e != "raw")
      return Error(Error_kind::unsupported_format, at(parser.appended_element) + "<AppendedData> encoding " +
                                                       quoted(e) + " is not supported (raw or base64)");
  }
  return Status();
}

/// the count attribute `n` of `piece` (0 when absent); refuses one that is
/// not an integer 0..2^56
inline bool xml_piece_count(const std::string& text, const Xml_element& piece, const char* n, long long& v,
                            Error& err) {
  v = 0;
  const std::string* s = piece.attribute(n);
  if (s == nullptr) return true;
  if (!parse_integer(trimmed(*s), v) || v < 0 || v > (1LL << 56)) {
    err = Error(Error_kind::unreadable_file, xml_at(text, piece) + "<Piece> attribute " + n + " is " + quoted(*s) +
                                                 " (a count expected)");
    return false;
  }
  return true;
}

/// The `np` points of `piece` (named `pn` in messages) into `soup`: its
/// <Points> <DataArray> of NumberOfComponents="3", which must exist when
/// `np` > 0.
inline bool read_xml_piece_points(const Xml_vtk_context& x, const Xml_element& piece, const std::string& pn,
                                  long long np, Polygon_soup& soup, Error& err) {
  if (np == 0) return true;
  const std::string& text = *x.text;
  const Xml_element* pts = piece.child("Points");
  const Xml_element* arr = pts == nullptr ? nullptr : pts->child("DataArray");
  if (arr == nullptr)
    return (err = Error(Error_kind::unreadable_file, xml_at(text, piece) + pn + " has " + std::to_string(np) +
                                                         " points but no <Points> <DataArray>")),
           false;
  const std::string* nc = arr->attribute("NumberOfComponents");
  if (nc == nullptr || *nc != "3")
    return (err = Error(Error_kind::unreadable_file, xml_at(text, *arr) + "the points of " + pn +
                                                         " do not have NumberOfComponents=\"3\"")),
           false;
  std::vector<double> xyz;
  if (!read_xml_data_array(x, *arr, "Points", 3 * static_cast<std::size_t>(np), false, xyz, err)) return false;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) soup.points.push_back({{xyz[i], xyz[i + 1], xyz[i + 2]}});
  return true;
}

/// The `n` cells of the <Cells> / <Polys> / <Strips> element `section` of
/// `piece` (named `pn`), connectivity by offsets, into `cells` (their point
/// indices offset by `base`, the points of the pieces before), and their
/// types into `*types` when given. Refuses a missing section or DataArray,
/// offsets negative or out of order, a point index not in 0..np-1
/// (index_out_of_range).
inline bool read_xml_piece_cells(const Xml_vtk_context& x, const Xml_element& piece, const std::string& pn,
                                 const char* section, long long n, long long np, std::size_t base,
                                 std::vector<std::vector<long long>>& cells, std::vector<long long>* types,
                                 Error& err) {
  if (n == 0) return true;
  const std::string& text = *x.text;
  auto at = [&](const Xml_element& e) { return xml_at(text, e); };
  const Xml_element* sec = piece.child(section);
  if (sec == nullptr) {
    err = Error(Error_kind::unreadable_file, at(piece) + pn + " declares " + std::to_string(n) +
                                                 " cells but has no <" + section + ">");
    return false;
  }
  const Xml_element *conn = nullptr, *offs = nullptr, *tys = nullptr;
  for (const Xml_element& a : sec->children) {
    if (a.name != "DataArray") continue;
    const std::string* nm = a.attribute("Name");
    if (nm == nullptr) continue;
    if (*nm == "connectivity") conn = &a;
    else if (*nm == "offsets") offs = &a;
    else if (*nm == "types") tys = &a;
  }
  if (conn == nullptr || offs == nullptr || (types != nullptr && tys == nullptr)) {
    err = Error(Error_kind::unreadable_file,
                at(*sec) + "<" + section + "> of " + pn + " lacks the DataArray " +
                    (conn == nullptr ? "'connectivity'" : offs == nullptr ? "'offsets'" : "'types'"));
    return false;
  }
  std::vector<long long> off, con;
  if (!read_xml_data_array(x, *offs, "offsets", static_cast<std::size_t>(n), true, off, err)) return false;
  for (std::size_t i = 0; i < off.size(); ++i)
    if (off[i] < (i == 0 ? 0 : off[i - 1])) {
      err = Error(Error_kind::unreadable_file, at(*offs) + "offset " + std::to_string(i) + " of " + pn + " (" +
                                                   std::to_string(off[i]) + ") is negative or out of order");
      return false;
    }
  const long long size = off.empty() ? 0 : off.back();
  if (size > (1LL << 56)) {
    err = Error(Error_kind::unreadable_file, at(*offs) + "the last offset of " + pn + " (" +
                                                 std::to_string(size) + ") is too large");
    return false;
  }
  if (!read_xml_data_array(x, *conn, "connectivity", static_cast<std::size_t>(size), true, con, err)) return false;
  if (types != nullptr && !read_xml_data_array(x, *tys, "types", static_cast<std::size_t>(n), true, *types, err))
    return false;
  std::size_t b = 0;
  for (long long e : off) {
    std::vector<long long> cell;
    cell.reserve(static_cast<std::size_t>(e) - b);
    for (std::size_t k = b; k < static_cast<std::size_t>(e); ++k) {
      long long v = con[k];
      if (v < 0 || v >= np) {
        err = Error(Error_kind::index_out_of_range, at(*conn) + "cell " + std::to_string(cells.size()) + " of " +
                                                        pn + " refers to point " + std::to_string(v) + " but the "
                                                        "piece has " + std::to_string(np) + " points");
        return false;
      }
      cell.push_back(v + static_cast<long long>(base));
    }
    cells.push_back(std::move(cell));
    b = static_cast<std::size_t>(e);
  }
  return true;
}

/// One <Piece> (number `pieces`, from 1) into `soup`: its points, then the
/// cells of an UnstructuredGrid (`ugrid`; volume cells counted in
/// `solid_cells`) or the polygons and strips of a PolyData.
inline bool read_vtk_xml_piece(const Xml_vtk_context& x, const Xml_element& piece, std::size_t pieces, bool ugrid,
                               Polygon_soup& soup, std::size_t& solid_cells, Error& err) {
  const std::string& text = *x.text;
  const std::string pn = "piece " + std::to_string(pieces);
  long long np = 0;
  if (!xml_piece_count(text, piece, "NumberOfPoints", np, err)) return false;
  const std::size_t base = soup.points.size();
  // points: a 3-component array
  if (!read_xml_piece_points(x, piece, pn, np, soup, err)) return false;
  if (ugrid) {
    long long nc = 0;
    if (!xml_piece_count(text, piece, "NumberOfCells", nc, err)) return false;
    std::vector<std::vector<long long>> cells;
    std::vector<long long> types;
    if (!read_xml_piece_cells(x, piece, pn, "Cells", nc, np, base, cells, &types, err)) return false;
    for (std::size_t i = 0; i < cells.size(); ++i) add_vtk_cell(types[i], cells[i], soup, solid_cells);
  } else {
    long long npoly = 0, nstrip = 0;
    if (!xml_piece_count(text, piece, "NumberOfPolys", npoly, err) ||
        !xml_piece_count(text, piece, "NumberOfStrips", nstrip, err))
      return false;
    std::vector<std::vector<long long>> polys, strips;
    if (!read_xml_piece_cells(x, piece, pn, "Polys", npoly, np, base, polys, nullptr, err) ||
        !read_xml_piece_cells(x, piece, pn, "Strips", nstrip, np, base, strips, nullptr, err))
      return false;
    add_polydata_cells("polygons", polys, soup);
    add_polydata_cells("triangle_strips", strips, soup);
  }
  return true;
}

/// Reads a VTK XML file: the XML, its root (`read_vtk_xml_root()`), then
/// every <Piece> of its dataset element (`read_vtk_xml_piece()`).
inline Result<Polygon_soup> read_vtk_xml(const std::string& text, const std::string& format) {
  Xml_parser parser(text);
  Xml_element root;
  if (!parser.parse(root)) return parser.error;
  (void)format;  // the content tells the type: a .vtp file holding an UnstructuredGrid is read too
  Xml_vtk_context x;
  std::string ty;
  {
    Status st = read_vtk_xml_root(parser, root, text, x, ty);
    if (!st.ok()) return st;
  }
  const Xml_element* ds = root.child(ty);
  if (ds == nullptr)
    return Error(Error_kind::unreadable_file, xml_at(text, root) + "no <" + ty + "> element in <VTKFile>");
  const bool ugrid = ty == "UnstructuredGrid";
  Polygon_soup soup;
  Error err;
  std::size_t solid_cells = 0, pieces = 0;
  for (const Xml_element& piece : ds->children) {
    if (piece.name != "Piece") continue;
    ++pieces;
    if (!read_vtk_xml_piece(x, piece, pieces, ugrid, soup, solid_cells, err)) return err;
  }
  if (pieces == 0) return Error(Error_kind::unreadable_file, xml_at(text, *ds) + "no <Piece> in <" + ty + ">");
  if (soup.faces.empty() && solid_cells > 0)
    return Error(Error_kind::unreadable_file, "no surface cells, only " + std::to_string(solid_cells) +
                                                  " volume cells: give the boundary surface as quads");
  err = empty_soup_error(soup);
  if (!err.ok()) return err;
  return soup;
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
