// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_WRITE_HEX_MESH_H
#define CGAL_WHISKER_WEAVING_IO_WRITE_HEX_MESH_H

/// \file IO/write_hex_mesh.h
/// Writing a `Hex_mesh` as legacy VTK, VTU, MEDIT, Gmsh 4.1 or Exodus II,
/// with its blocks (`Hex_mesh::block`) in each format's own way, and cell
/// data (scaled Jacobian, condition number, block, origin; `Write_options`)
/// in every format that carries them.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Options of `write_hex_mesh()`: which node and cell data go into the file.
///
/// The cell data ("fields", one value per hex) are written in every format
/// that can carry them, always in this order: `scaled_jacobian`,
/// `condition`, `block`, `origin`:
///  - `.vtk`: in one `CELL_DATA` section; `scaled_jacobian` as `SCALARS
///    scaled_jacobian double 1` (the active scalars), the others as the
///    arrays of one `FIELD FieldData <k>` (`condition` double, `block` int,
///    `origin` unsigned_char);
///  - `.vtu`: `<DataArray>`s of one `<CellData>` (`scaled_jacobian` Float64,
///    the active scalars; `condition` Float64; `block` Int32; `origin` UInt8);
///  - `.msh`: one `$ElementData` section per field, its string tag the
///    field's name, time 0, time step 0, 1 component, one line
///    `<element tag> <value>` per hex in the order of `$Elements`;
///  - `.exo`, `.e`: `scaled_jacobian`, `condition` and `origin` as element
///    variables of every element block at one time step (time 0); the
///    blocks are the element blocks themselves (see `write_exodus()`);
///  - `.mesh` (MEDIT) carries no cell data: only `block`, as the references.
///
/// Real values are written with `max_digits10` significant digits (they read
/// back exactly), integers as integers; the same mesh and options give the
/// same bytes.
///
/// The library's defaults write what the mesh holds (`block`, `origin`,
/// `on_surface`) and no quality field, so that files are what they were
/// before the quality fields existed; the `whisker_weave` program turns
/// `scaled_jacobian` and `condition` on.
struct Write_options {
  /// write the node flags `Hex_mesh::on_surface` (when not empty): as the
  /// point data "on_surface" (Int32 0/1) in .vtk and .vtu, as the vertex
  /// reference (0/1) in .mesh; other formats ignore it
  bool on_surface = true;
  /// write the scaled Jacobian of every hex (`scaled_jacobian()`, Verdict's
  /// definition and special values, as VTK's `vtkMeshQuality`
  /// `HexScaledJacobian` and ParaView give it) as the cell data
  /// "scaled_jacobian" (.vtk, .vtu, .msh, .exo/.e; not .mesh)
  bool scaled_jacobian = false;
  /// write the condition number of every hex as the cell data "condition"
  /// (.vtk, .vtu, .msh, .exo/.e; not .mesh): `hex_condition()` (1 for a
  /// cube, larger the worse), with Verdict's special values, so that it
  /// equals VTK's `vtkMeshQuality` `HexCondition` and ParaView's "Condition":
  /// a hex with a corner Jacobian `<= 1e-30` (inverted or degenerate) gets
  /// `1e30 / 3` (Verdict's `VERDICT_DBL_MAX / 3`, written
  /// `3.3333333333333332e+29`) and larger values are clamped to `1e30`,
  /// so the files never hold an infinity
  bool condition = false;
  /// write `Hex_mesh::origin` (when not empty) as the cell data "origin"
  /// (.vtk, .vtu, .msh, .exo/.e; not .mesh): the `Hex_origin` value 1..6 of
  /// every hex (`hex_origin_name()`)
  bool origin = true;
};

namespace internal {

/// the distinct values of `m.block` in increasing order (empty when `m.block` is)
inline std::vector<int> hex_block_ids(const Hex_mesh& m) {
  std::vector<int> ids(m.block);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

/// for each id of `ids` (`hex_block_ids(m)`), the hexes of that block in mesh order
inline std::vector<std::vector<std::size_t>> hexes_by_block(const Hex_mesh& m, const std::vector<int>& ids) {
  std::vector<std::vector<std::size_t>> groups(ids.size());
  for (std::size_t h = 0; h < m.block.size(); ++h) {
    const std::size_t k =
        static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), m.block[h]) - ids.begin());
    groups[k].push_back(h);
  }
  return groups;
}

/// `Error_kind::write_failed` naming `path` when `m.block` is neither empty
/// nor one block id >= 1 per hex; ok otherwise
inline Status check_hex_blocks(const Hex_mesh& m, const std::string& path) {
  if (m.block.empty()) return Status();
  if (m.block.size() != m.hexes.size())
    return Status(Error_kind::write_failed,
                  "cannot write '" + path + "': Hex_mesh::block has " + std::to_string(m.block.size()) +
                      " entries for " + std::to_string(m.hexes.size()) +
                      " hexes (it must be empty or hold one block id per hex)");
  for (std::size_t h = 0; h < m.block.size(); ++h)
    if (m.block[h] < 1)
      return Status(Error_kind::write_failed, "cannot write '" + path + "': hex " + std::to_string(h) +
                                                  " has block " + std::to_string(m.block[h]) +
                                                  " (block ids are 1, 2, ...)");
  return Status();
}

/// true when the (checked) `m.block` is to be written
inline bool has_hex_blocks(const Hex_mesh& m) { return !m.block.empty() && m.block.size() == m.hexes.size(); }

/// `Error_kind::write_failed` naming `path` when `m.origin` is to be written
/// (`o.origin`) and is neither empty nor one `Hex_origin` value (1..6) per
/// hex; ok otherwise
inline Status check_hex_origins(const Hex_mesh& m, const Write_options& o, const std::string& path) {
  if (!o.origin || m.origin.empty()) return Status();
  if (m.origin.size() != m.hexes.size())
    return Status(Error_kind::write_failed,
                  "cannot write '" + path + "': Hex_mesh::origin has " + std::to_string(m.origin.size()) +
                      " entries for " + std::to_string(m.hexes.size()) +
                      " hexes (it must be empty or hold one Hex_origin per hex)");
  for (std::size_t h = 0; h < m.origin.size(); ++h)
    if (m.origin[h] < 1 || m.origin[h] > 6)
      return Status(Error_kind::write_failed, "cannot write '" + path + "': hex " + std::to_string(h) +
                                                  " has origin " + std::to_string(int(m.origin[h])) +
                                                  " (Hex_origin values are 1 to 6)");
  return Status();
}

/// Verdict's `hex_condition` of hex `h` (VTK's `vtkMeshQuality`
/// `HexCondition`): `hex_condition()` clamped to 1e30, and `1e30 / 3` when a
/// corner Jacobian is `<= 1e-30` (Verdict's `VERDICT_DBL_MIN`; the corner's
/// condition is then `VERDICT_DBL_MAX` before the division by 3). Never
/// infinite or NaN.
inline double verdict_hex_condition(const Hex_mesh& m, std::size_t h) {
  const std::array<Point_3d, 8> p = hex_points(m, h);
  for (double j : corner_jacobians(p))
    if (!(j > 1e-30)) return 1e30 / 3.0;
  const double c = hex_condition(p);
  return c < 1e30 ? c : 1e30;
}

/// one cell data array ("field") of a hex mesh, as the writers give it
struct Hex_cell_field {
  enum Type { real, int32, uint8 };
  std::string name;
  Type type = real;
  std::vector<double> reals;    ///< the values when `type == real`
  std::vector<long long> ints;  ///< the values otherwise
  std::size_t size() const { return type == real ? reals.size() : ints.size(); }
  /// writes value `i` (reals with the stream's precision, integers as integers)
  void write_value(std::ostream& out, std::size_t i) const {
    if (type == real)
      out << reals[i];
    else
      out << ints[i];
  }
};

/// the cell data of `m` that `o` asks for and `m` holds, in the writers'
/// order: scaled_jacobian, condition, block, origin (nothing for an empty
/// mesh); `m.block` and `m.origin` must have been checked
inline std::vector<Hex_cell_field> hex_cell_fields(const Hex_mesh& m, const Write_options& o) {
  std::vector<Hex_cell_field> fields;
  const std::size_t n = m.hexes.size();
  if (n == 0) return fields;
  if (o.scaled_jacobian) {
    fields.emplace_back();
    fields.back().name = "scaled_jacobian";
    fields.back().reals.resize(n);
    for (std::size_t h = 0; h < n; ++h) fields.back().reals[h] = scaled_jacobian(m, h);
  }
  if (o.condition) {
    fields.emplace_back();
    fields.back().name = "condition";
    fields.back().reals.resize(n);
    for (std::size_t h = 0; h < n; ++h) fields.back().reals[h] = verdict_hex_condition(m, h);
  }
  if (has_hex_blocks(m)) {
    fields.emplace_back();
    fields.back().name = "block";
    fields.back().type = Hex_cell_field::int32;
    fields.back().ints.assign(m.block.begin(), m.block.end());
  }
  if (o.origin && m.origin.size() == n) {
    fields.emplace_back();
    fields.back().name = "origin";
    fields.back().type = Hex_cell_field::uint8;
    fields.back().ints.assign(m.origin.begin(), m.origin.end());
  }
  return fields;
}

inline void write_hex_legacy_vtk(std::ostream& out, const Hex_mesh& m, const Write_options& o) {
  out << "# vtk DataFile Version 3.0\nhex mesh written by Whisker weaving\nASCII\n"
      << "DATASET UNSTRUCTURED_GRID\nPOINTS " << m.points.size() << " double\n";
  for (const auto& p : m.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  out << "CELLS " << m.hexes.size() << ' ' << 9 * m.hexes.size() << '\n';
  for (const auto& h : m.hexes) {
    out << '8';
    for (int v : h) out << ' ' << v;
    out << '\n';
  }
  out << "CELL_TYPES " << m.hexes.size() << '\n';
  for (std::size_t i = 0; i < m.hexes.size(); ++i) out << "12\n";
  const std::vector<Hex_cell_field> fields = hex_cell_fields(m, o);
  if (!fields.empty()) out << "CELL_DATA " << m.hexes.size() << '\n';
  std::size_t first = 0;  // the first field of the FIELD section
  if (!fields.empty() && fields[0].name == "scaled_jacobian") {  // the active scalars
    out << "SCALARS scaled_jacobian double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < fields[0].size(); ++i) out << fields[0].reals[i] << '\n';
    first = 1;
  }
  if (first < fields.size()) {  // field arrays: every reader reads them, whatever the active scalars
    out << "FIELD FieldData " << fields.size() - first << '\n';
    for (std::size_t k = first; k < fields.size(); ++k) {
      const Hex_cell_field& f = fields[k];
      out << f.name << " 1 " << f.size() << ' '
          << (f.type == Hex_cell_field::real ? "double" : f.type == Hex_cell_field::int32 ? "int" : "unsigned_char")
          << '\n';
      for (std::size_t i = 0; i < f.size(); ++i) {
        f.write_value(out, i);
        out << '\n';
      }
    }
  }
  if (o.on_surface && m.on_surface.size() == m.points.size() && !m.points.empty()) {
    out << "POINT_DATA " << m.points.size() << "\nSCALARS on_surface int 1\nLOOKUP_TABLE default\n";
    for (char c : m.on_surface) out << (c ? 1 : 0) << '\n';
  }
}

inline void write_hex_vtu(std::ostream& out, const Hex_mesh& m, const Write_options& o) {
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << m.points.size() << "\" NumberOfCells=\""
      << m.hexes.size() << "\">\n";
  if (o.on_surface && m.on_surface.size() == m.points.size() && !m.points.empty()) {
    out << "<PointData Scalars=\"on_surface\">\n"
        << "<DataArray type=\"Int32\" Name=\"on_surface\" format=\"ascii\">\n";
    for (char c : m.on_surface) out << (c ? 1 : 0) << '\n';
    out << "</DataArray>\n</PointData>\n";
  }
  const std::vector<Hex_cell_field> fields = hex_cell_fields(m, o);
  if (!fields.empty())
    out << (fields[0].name == "scaled_jacobian" ? "<CellData Scalars=\"scaled_jacobian\">\n" : "<CellData>\n");
  for (const Hex_cell_field& f : fields) {
    out << "<DataArray type=\""
        << (f.type == Hex_cell_field::real ? "Float64" : f.type == Hex_cell_field::int32 ? "Int32" : "UInt8")
        << "\" Name=\"" << f.name << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < f.size(); ++i) {
      f.write_value(out, i);
      out << '\n';
    }
    out << "</DataArray>\n";
  }
  if (!fields.empty()) out << "</CellData>\n";
  out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : m.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  out << "</DataArray>\n</Points>\n<Cells>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& h : m.hexes) {
    for (int i = 0; i < 8; ++i) out << (i ? " " : "") << h[i];
    out << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < m.hexes.size(); ++i) out << 8 * (i + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < m.hexes.size(); ++i) out << "12\n";
  out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

inline void write_hex_medit(std::ostream& out, const Hex_mesh& m, const Write_options& o) {
  const bool flags = o.on_surface && m.on_surface.size() == m.points.size();
  out << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << m.points.size() << '\n';
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const auto& p = m.points[i];
    out << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << (flags && m.on_surface[i] ? 1 : 0) << '\n';
  }
  const bool blocks = has_hex_blocks(m);
  out << "Hexahedra\n" << m.hexes.size() << '\n';
  for (std::size_t i = 0; i < m.hexes.size(); ++i) {
    for (int v : m.hexes[i]) out << v + 1 << ' ';
    out << (blocks ? m.block[i] : 0) << '\n';  // the reference: the block, 0 without blocks
  }
  out << "End\n";
}

/// the Gmsh 4.1 `$ElementData` sections of `fields` (one per field, string
/// tag its name, time 0, time step 0, one component), the rows in the order
/// `order` of the mesh indices of the elements in `$Elements` (element tag =
/// mesh index + 1)
inline void write_gmsh41_element_data(std::ostream& out, const std::vector<Hex_cell_field>& fields,
                                      const std::vector<std::size_t>& order) {
  for (const Hex_cell_field& f : fields) {
    out << "$ElementData\n1\n\"" << f.name << "\"\n1\n0\n3\n0\n1\n" << order.size() << '\n';
    for (std::size_t c : order) {
      out << c + 1 << ' ';
      f.write_value(out, c);
      out << '\n';
    }
    out << "$EndElementData\n";
  }
}

/// Gmsh 4.1 of a mesh with blocks: per block id `b` (increasing), a volume
/// entity of tag `b` in the physical group `b` named "block_b" and an element
/// block on it (its hexes in mesh order, element tag = mesh index + 1); each
/// node is classified on the entity of the smallest block using it; then
/// the `$ElementData` of `fields`.
inline void write_hex_gmsh41_blocks(std::ostream& out, const Hex_mesh& m, const std::vector<Hex_cell_field>& fields) {
  const std::vector<int> ids = hex_block_ids(m);
  const std::vector<std::vector<std::size_t>> groups = hexes_by_block(m, ids);
  const std::size_t n = m.points.size(), h = m.hexes.size(), nb = ids.size();
  std::vector<std::size_t> owner(n, nb);
  for (std::size_t k = 0; k < nb; ++k)
    for (std::size_t c : groups[k])
      for (int v : m.hexes[c])
        if (owner[static_cast<std::size_t>(v)] == nb) owner[static_cast<std::size_t>(v)] = k;
  std::vector<std::vector<std::size_t>> nodes(nb);
  for (std::size_t i = 0; i < n; ++i) nodes[owner[i] == nb ? 0 : owner[i]].push_back(i);
  std::size_t node_blocks = 0;
  for (const auto& g : nodes) node_blocks += g.empty() ? 0 : 1;

  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  out << "$PhysicalNames\n" << nb << '\n';
  for (int id : ids) out << "3 " << id << " \"block_" << id << "\"\n";
  out << "$EndPhysicalNames\n";
  out << "$Entities\n0 0 0 " << nb << '\n';
  for (std::size_t k = 0; k < nb; ++k) {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    bool first = true;
    for (std::size_t c : groups[k])
      for (int v : m.hexes[c]) {
        const Point_3d& p = m.points[static_cast<std::size_t>(v)];
        for (int i = 0; i < 3; ++i) {
          lo[i] = first ? p[i] : (std::min)(lo[i], p[i]);
          hi[i] = first ? p[i] : (std::max)(hi[i], p[i]);
        }
        first = false;
      }
    out << ids[k] << ' ' << lo[0] << ' ' << lo[1] << ' ' << lo[2] << ' ' << hi[0] << ' ' << hi[1] << ' ' << hi[2]
        << " 1 " << ids[k] << " 0\n";
  }
  out << "$EndEntities\n";
  out << "$Nodes\n" << node_blocks << ' ' << n << ' ' << (n ? 1 : 0) << ' ' << n << '\n';
  for (std::size_t k = 0; k < nb; ++k) {
    if (nodes[k].empty()) continue;
    out << "3 " << ids[k] << " 0 " << nodes[k].size() << '\n';
    for (std::size_t i : nodes[k]) out << i + 1 << '\n';
    for (std::size_t i : nodes[k]) out << m.points[i][0] << ' ' << m.points[i][1] << ' ' << m.points[i][2] << '\n';
  }
  out << "$EndNodes\n";
  out << "$Elements\n" << nb << ' ' << h << " 1 " << h << '\n';
  for (std::size_t k = 0; k < nb; ++k) {
    out << "3 " << ids[k] << " 5 " << groups[k].size() << '\n';
    for (std::size_t c : groups[k]) {
      out << c + 1;
      for (int v : m.hexes[c]) out << ' ' << v + 1;
      out << '\n';
    }
  }
  out << "$EndElements\n";
  if (!fields.empty()) {
    std::vector<std::size_t> order;
    order.reserve(h);
    for (const auto& g : groups) order.insert(order.end(), g.begin(), g.end());
    write_gmsh41_element_data(out, fields, order);
  }
}

/// Gmsh 4.1: one volume entity of tag 1 without blocks (else
/// `write_hex_gmsh41_blocks()`), then the `$ElementData` of the fields of `o`.
inline void write_hex_gmsh41(std::ostream& out, const Hex_mesh& m, const Write_options& o) {
  const std::vector<Hex_cell_field> fields = hex_cell_fields(m, o);
  if (has_hex_blocks(m)) return write_hex_gmsh41_blocks(out, m, fields);
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i < m.points.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = i ? std::min(lo[k], m.points[i][k]) : m.points[i][k];
      hi[k] = i ? std::max(hi[k], m.points[i][k]) : m.points[i][k];
    }
  const std::size_t n = m.points.size(), h = m.hexes.size();
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  // one volume entity (tag 1) holding all nodes and hexes
  out << "$Entities\n0 0 0 1\n1 " << lo[0] << ' ' << lo[1] << ' ' << lo[2] << ' ' << hi[0] << ' '
      << hi[1] << ' ' << hi[2] << " 0 0\n$EndEntities\n";
  out << "$Nodes\n" << (n ? 1 : 0) << ' ' << n << ' ' << (n ? 1 : 0) << ' ' << n << '\n';
  if (n) {
    out << "3 1 0 " << n << '\n';
    for (std::size_t i = 0; i < n; ++i) out << i + 1 << '\n';
    for (const auto& p : m.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  out << "$EndNodes\n";
  out << "$Elements\n" << (h ? 1 : 0) << ' ' << h << ' ' << (h ? 1 : 0) << ' ' << h << '\n';
  if (h) {
    out << "3 1 5 " << h << '\n';
    for (std::size_t i = 0; i < h; ++i) {
      out << i + 1;
      for (int v : m.hexes[i]) out << ' ' << v + 1;
      out << '\n';
    }
  }
  out << "$EndElements\n";
  if (!fields.empty()) {
    std::vector<std::size_t> order(h);
    for (std::size_t i = 0; i < h; ++i) order[i] = i;
    write_gmsh41_element_data(out, fields, order);
  }
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS) && CGAL_WHISKER_WEAVING_HAS_EXODUS
#include <CGAL/Whisker_weaving/IO/write_exodus.h>
namespace CGAL {
namespace Whisker_weaving {
// defined in IO/write_exodus.h (declared here too for when that file, which
// includes this one, was included first)
inline Status write_exodus(Staged_file& tmp, const Hex_mesh& mesh, const Write_options& options);
}  // namespace Whisker_weaving
}  // namespace CGAL
#endif

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// true when `write_hex_mesh()` can write the format of `path`'s extension
/// (`.exo` and `.e` only when the package was built with Exodus support)
inline bool can_write_hex_mesh(const std::string& path) {
  const std::string ext = internal::lower_extension(path);
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS) && CGAL_WHISKER_WEAVING_HAS_EXODUS
  if (ext == ".exo" || ext == ".e") return true;
#endif
  return ext == ".vtk" || ext == ".vtu" || ext == ".mesh" || ext == ".msh";
}

namespace internal {
inline Status hex_mesh_format_error(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".exo" || ext == ".e")
    return Status(Error_kind::unsupported_format,
                  "cannot write '" + path +
                      "': Exodus II support was not built (needs libexodusii-dev and the "
                      "Whisker_weaving_exodus target)");
  return Status(Error_kind::unsupported_format,
                "cannot write '" + path + "': unknown hex mesh extension '" + ext +
                    "' (supported: .vtk, .vtu, .mesh, .msh, .exo, .e)");
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Writes `mesh` into the temporary of `file`, the format chosen by the
/// extension of `file.final_path()` as in `write_hex_mesh(path, mesh,
/// options)`; `file.commit()` then puts it in place (so that several files
/// can be committed together, or none).
inline Status write_hex_mesh(Staged_file& file, const Hex_mesh& mesh,
                             const Write_options& options = Write_options()) {
  const std::string ext = internal::lower_extension(file.final_path());
  if (can_write_hex_mesh(file.final_path())) {
    Status st = internal::check_hex_blocks(mesh, file.final_path());
    if (!st.ok()) return st;
    if (ext != ".mesh") st = internal::check_hex_origins(mesh, options, file.final_path());  // MEDIT has none
    if (!st.ok()) return st;
  }
  if (ext == ".vtk")
    return internal::write_text_file(
        file, [&](std::ostream& out) { internal::write_hex_legacy_vtk(out, mesh, options); });
  if (ext == ".vtu")
    return internal::write_text_file(
        file, [&](std::ostream& out) { internal::write_hex_vtu(out, mesh, options); });
  if (ext == ".mesh")
    return internal::write_text_file(
        file, [&](std::ostream& out) { internal::write_hex_medit(out, mesh, options); });
  if (ext == ".msh")
    return internal::write_text_file(file, [&](std::ostream& out) { internal::write_hex_gmsh41(out, mesh, options); });
#if defined(CGAL_WHISKER_WEAVING_HAS_EXODUS) && CGAL_WHISKER_WEAVING_HAS_EXODUS
  if (ext == ".exo" || ext == ".e") return write_exodus(file, mesh, options);
#endif
  return internal::hex_mesh_format_error(file.final_path());
}

/// \ingroup PkgWhiskerWeavingRef
/// Writes `mesh` to `path`, the format chosen by the extension (case insensitive):
///  - `.vtk`: legacy VTK ASCII `UNSTRUCTURED_GRID`, cells of type 12 (`VTK_HEXAHEDRON`);
///  - `.vtu`: VTK XML unstructured grid, ASCII;
///  - `.mesh`: MEDIT (`MeshVersionFormatted 2`), `Hexahedra`, 1-based;
///  - `.msh`: Gmsh 4.1 ASCII, one volume entity, elements of type 5;
///  - `.exo`, `.e`: Exodus II, one element block of id 1 and type `HEX8`,
///    a side set and a node set "boundary" (see `write_exodus()`);
///    only when the package was built with Exodus support
///    (`CGAL_WHISKER_WEAVING_HAS_EXODUS`, target `Whisker_weaving_exodus`).
///
/// When `mesh.block` is not empty, the block of every hex is written too:
///  - `.vtk`: the cell data array `block` (`CELL_DATA` section, written as
///    an `int` array of its `FIELD FieldData <k>`, after `condition` and
///    before `origin` when those are written, and after the `SCALARS
///    scaled_jacobian` of the same section when that is written);
///  - `.vtu`: `<DataArray type="Int32" Name="block">` in `<CellData>` (after
///    `scaled_jacobian`, which stays the active scalars when written);
///  - `.mesh`: the reference of each hexahedron (the 9th number of its line) is
///    its block (without blocks it stays 0, as always);
///  - `.msh`: one volume entity per block id `b`, of tag `b`, in the physical
///    group of tag `b` named `"block_b"` (`$PhysicalNames`), with an element
///    block holding that block's hexes in mesh order; element tags stay the
///    mesh index + 1, and each node is classified on the entity of the
///    smallest block that uses it; and the `$ElementData` "block";
///  - `.exo`, `.e`: one element block per block id (see `write_exodus()`).
///
/// The other cell data (`scaled_jacobian`, `condition`, `origin`), as
/// `options` asks for them, are described at `Write_options`.
///
/// Without blocks, origins and quality fields (`mesh.block` and
/// `mesh.origin` empty, `options.scaled_jacobian` and `options.condition`
/// false) the .vtk, .vtu, .mesh and .msh files are byte for byte what they
/// were before blocks existed: no cell data, references 0, one Gmsh entity of
/// tag 1 without physical group; and the Exodus file has one element block of
/// id 1.
///
/// All these formats use the VTK hexahedron node order of `Hex_mesh`.
/// Coordinates are written with `max_digits10` significant digits, so they
/// read back exactly. The file is written to a temporary in the same folder
/// (`Staged_file`) and renamed to `path` only when complete; on failure the
/// temporary is removed and `path` is untouched.
/// \return `Error_kind::unsupported_format` for an unknown extension (or
/// Exodus without Exodus support), `Error_kind::write_failed` when the file
/// cannot be written, when `mesh.block` is neither empty nor one block id
/// (>= 1) per hex, or when `mesh.origin` is to be written (`options.origin`)
/// and is neither empty nor one value 1..5 per hex (not for `.mesh`, which
/// has no origins); the messages name `path`.
inline Status write_hex_mesh(const std::string& path, const Hex_mesh& mesh,
                             const Write_options& options = Write_options()) {
  if (!can_write_hex_mesh(path)) return internal::hex_mesh_format_error(path);
  Staged_file file(path);
  Status st = write_hex_mesh(file, mesh, options);
  return st.ok() ? file.commit() : st;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
