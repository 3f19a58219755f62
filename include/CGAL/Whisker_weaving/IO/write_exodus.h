// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_WRITE_EXODUS_H
#define CGAL_WHISKER_WEAVING_IO_WRITE_EXODUS_H

/// \file IO/write_exodus.h
/// Writing a `Hex_mesh` as Exodus II (needs exodusII.h and its library: link
/// the target `Whisker_weaving_exodus`, which also defines
/// `CGAL_WHISKER_WEAVING_HAS_EXODUS`). `write_hex_mesh()` includes this file
/// when that macro is defined.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>  // internal::check_hex_blocks, hexes_by_block
#include <CGAL/Whisker_weaving/IO/write_surface.h>

#include <exodusII.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Writes `mesh` as an Exodus II file into the temporary of `tmp` (not
/// committed): 3D coordinates (double), element blocks of type `HEX8` (node
/// order = VTK hexahedron order), no node or side sets.
///
/// Without blocks (`mesh.block` empty) there is one element block of id 1,
/// unnamed, the hexes in mesh order (the file is the same as before blocks
/// existed). With blocks, there is one element block per block id `b`, in
/// increasing order of `b`, of id `b` and named `"block_b"`. Exodus numbers
/// the elements block after block, so element `e` of the file (1-based) is
/// not hex `e - 1` of the mesh: the elements are grouped by block, in mesh
/// order within a block, and the element number map (`elem_num_map`,
/// `ex_put_id_map(EX_ELEM_MAP)`) gives for each element of the file its hex's
/// mesh index + 1.
/// \return `Error_kind::write_failed` (naming the final path and the failing
/// call) on failure, or when `mesh.block` is neither empty nor one block id
/// (>= 1) per hex.
inline Status write_exodus(Staged_file& tmp, const Hex_mesh& mesh) {
  if (!tmp.ok()) return tmp.status();
  const std::string& path = tmp.final_path();
  {
    Status st = internal::check_hex_blocks(mesh, path);
    if (!st.ok()) return st;
  }
  // the element blocks: ids and hexes (one block of id 1 holding all hexes without blocks)
  const bool blocks = internal::has_hex_blocks(mesh);
  std::vector<int> ids = blocks ? internal::hex_block_ids(mesh) : std::vector<int>();
  std::vector<std::vector<std::size_t>> groups;
  if (blocks) {
    groups = internal::hexes_by_block(mesh, ids);
  } else if (!mesh.hexes.empty()) {
    ids.push_back(1);
    groups.emplace_back(mesh.hexes.size());
    for (std::size_t i = 0; i < mesh.hexes.size(); ++i) groups[0][i] = i;
  }
  int cpu_ws = static_cast<int>(sizeof(double));
  int io_ws = static_cast<int>(sizeof(double));
  const int exoid = ex_create(tmp.path().c_str(), EX_CLOBBER, &cpu_ws, &io_ws);
  if (exoid < 0)
    return Status(Error_kind::write_failed,
                  "cannot create the Exodus II file '" + path + "' (temporary '" + tmp.path() + "')");
  auto fail = [&](const char* what) {
    ex_close(exoid);
    return Status(Error_kind::write_failed,
                  std::string("error writing the Exodus II file '") + path + "': " + what + " failed");
  };
  const std::size_t n = mesh.points.size(), h = mesh.hexes.size();
  if (ex_put_init(exoid, "hex mesh written by Whisker weaving", 3, static_cast<int64_t>(n),
                  static_cast<int64_t>(h), static_cast<int64_t>(ids.size()), 0, 0) < 0)
    return fail("ex_put_init");
  if (n) {
    std::vector<double> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = mesh.points[i][0];
      y[i] = mesh.points[i][1];
      z[i] = mesh.points[i][2];
    }
    if (ex_put_coord(exoid, x.data(), y.data(), z.data()) < 0) return fail("ex_put_coord");
    char nx[] = "x", ny[] = "y", nz[] = "z";
    char* names[3] = {nx, ny, nz};
    if (ex_put_coord_names(exoid, names) < 0) return fail("ex_put_coord_names");
  }
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::vector<std::size_t>& g = groups[k];
    if (ex_put_block(exoid, EX_ELEM_BLOCK, ids[k], "HEX8", static_cast<int64_t>(g.size()), 8, 0, 0, 0) < 0)
      return fail("ex_put_block");
    std::vector<int> conn;
    conn.reserve(8 * g.size());
    for (std::size_t c : g)
      for (int v : mesh.hexes[c]) conn.push_back(v + 1);
    if (ex_put_conn(exoid, EX_ELEM_BLOCK, ids[k], conn.data(), nullptr, nullptr) < 0)
      return fail("ex_put_conn");
  }
  if (blocks) {
    std::vector<std::string> names;
    for (int id : ids) names.push_back("block_" + std::to_string(id));
    std::vector<char*> np;
    for (auto& s : names) np.push_back(&s[0]);
    if (ex_put_names(exoid, EX_ELEM_BLOCK, np.data()) < 0) return fail("ex_put_names");
    std::vector<int> map;  // file element -> mesh index + 1
    map.reserve(h);
    for (const auto& g : groups)
      for (std::size_t c : g) map.push_back(static_cast<int>(c + 1));
    if (ex_put_id_map(exoid, EX_ELEM_MAP, map.data()) < 0) return fail("ex_put_id_map");
  }
  if (ex_close(exoid) < 0)
    return Status(Error_kind::write_failed, "error closing the Exodus II file '" + path + "'");
  return Status();
}

/// \ingroup PkgWhiskerWeavingRef
/// Writes `mesh` as an Exodus II file (see `write_exodus(Staged_file&, mesh)`)
/// to a temporary in the folder of `path` (`Staged_file`), then renamed: one
/// element block of id 1 without blocks, one per block id with them.
/// \return `Error_kind::write_failed` (naming `path` and the failing call) on
/// failure, or for a `mesh.block` that is neither empty nor one id >= 1 per hex.
inline Status write_exodus(const std::string& path, const Hex_mesh& mesh) {
  Staged_file tmp(path);
  Status st = write_exodus(tmp, mesh);
  return st.ok() ? tmp.commit() : st;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
