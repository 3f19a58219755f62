// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_H
#define CGAL_WHISKER_WEAVING_H

/// \file Whisker_weaving.h
/// \ingroup PkgWhiskerWeavingRef
/// Umbrella header: includes every public header of the package that needs
/// no CGAL header (the whole pipeline, the generators and the readers and
/// writers of the index-based types).
///
/// Not included, because they need more than the standard library, Eigen and
/// LBFGS++:
///  - `CGAL/Whisker_weaving/Quad_surface_graph.h` (CGAL BGL: the bridge to
///    `CGAL::Surface_mesh`, `CGAL::Polyhedron_3`, ...);
///  - `CGAL/Whisker_weaving/Linear_cell_complex_builder.h` (include a CGAL
///    linear cell complex header first);
///  - `CGAL/Whisker_weaving/IO/write_exodus.h` (exodusII.h; it is included by
///    `IO/write_hex_mesh.h` when `CGAL_WHISKER_WEAVING_HAS_EXODUS` is defined,
///    which linking the CMake target `Whisker_weaving_exodus` does).

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/Weaving_policy.h>
#include <CGAL/Whisker_weaving/weave.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/defect_counts.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/untangle.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/optimize_quality.h>
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>

// Headers being written: included as soon as they exist.
#if defined(__has_include)
#  if __has_include(<CGAL/Whisker_weaving/pillow.h>)
#    include <CGAL/Whisker_weaving/pillow.h>
#  endif
#  if __has_include(<CGAL/Whisker_weaving/resolve_degeneracies.h>)
#    include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#  endif
#  if __has_include(<CGAL/Whisker_weaving/make_hex_mesh.h>)
#    include <CGAL/Whisker_weaving/make_hex_mesh.h>
#    include <CGAL/Whisker_weaving/handles.h>
#    include <CGAL/Whisker_weaving/solids.h>
#  endif
#endif

#endif  // CGAL_WHISKER_WEAVING_H
