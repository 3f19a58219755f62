// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_DEFECT_COUNTS_H
#define CGAL_WHISKER_WEAVING_DEFECT_COUNTS_H

/// \file defect_counts.h
/// The one vocabulary of what can be wrong with a hex complex: every kind of
/// defect the package counts, named and documented once in `Defect_counts`.
/// The reports that count defects use it:
///  - `Degeneracy_report` (= `Defect_counts`): what `weave()` leaves, the four
///    degeneracies of paper §5 (`Weave_result::degeneracies`);
///  - `Resolve_report::found` and `Resolve_report::remaining`: the §5
///    detectors before and after `resolve_degeneracies()`;
///  - `Validity_report` (derived from `Defect_counts`): the verdict of
///    `check_hex_mesh()`, one count per kind of problem it reports;
///  - the topology kernel's counts kept current under local changes
///    (`internal::Hex_complex::defect_counts()`, and
///    `internal::Topology_defects`, which adds the Euler characteristic).
///
/// Each producer counts the kinds it checks and leaves the others 0; where
/// two producers count one kind differently, the member's comment says so.
/// One degeneracy found by a detector (which hexes, which nodes) is a
/// `Degeneracy_detail` (resolve_degeneracies.h), not a count.

#include <cstddef>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// The degeneracies of paper §5: the first four kinds of `Defect_counts`.
enum class Degeneracy_kind {
  through_cell,          ///< several surface nodes are one mesh node (`Defect_counts::through_cells`)
  boundary_dihedral,     ///< a hex with two edge-adjacent boundary faces at a nearly flat angle (`Defect_counts::boundary_dihedral`)
  non_simplicial_meet,   ///< two hexes meeting in something else than a common vertex, edge or face (`Defect_counts::non_simplicial_meets`)
  non_distinct_sup_cell  ///< a hex with fewer than 8 distinct nodes (`Defect_counts::non_distinct_sup_cells`)
};

/// \ingroup PkgWhiskerWeavingRef
/// Short stable name of a degeneracy kind.
inline const char* to_string(Degeneracy_kind k) {
  switch (k) {
    case Degeneracy_kind::through_cell: return "through_cell";
    case Degeneracy_kind::boundary_dihedral: return "boundary_dihedral";
    case Degeneracy_kind::non_simplicial_meet: return "non_simplicial_meet";
    case Degeneracy_kind::non_distinct_sup_cell: return "non_distinct_sup_cell";
  }
  return "unknown";
}

/// \ingroup PkgWhiskerWeavingRef
/// Counts of the defects of a hex complex, one member per kind (see the file
/// comment for who counts what). A producer leaves 0 the kinds it does not
/// check. In parentheses: the kind of problem of `check_hex_mesh()` the
/// member counts (`Validity_report` fills it from those problems).
struct Defect_counts {
  // ---- the degeneracies of paper §5 (`Degeneracy_kind`); the first four
  // members, in this order, as in the former `Degeneracy_report`

  /// through-cells: extra surface nodes identified with another surface node
  /// (a mesh node standing for k surface nodes counts k - 1; a detail's
  /// `Degeneracy_detail::weight`). Counted by `weave()` and
  /// `find_through_cells()`; not by `check_hex_mesh()` (there a through-cell
  /// shows as a boundary that does not conform to the surface)
  std::size_t through_cells = 0;
  /// non-simplicial meets: pairs of hexes whose common nodes are not a
  /// common vertex, edge or face of both.
  /// `find_non_simplicial_meets()`, `internal::Topology_defects`: every such
  /// pair, and a pair whose common face more than two hexes have.
  /// `check_hex_mesh()` ("hexes_meet_not_in_a_common_vertex_edge_or_face"):
  /// every such pair, but a pair on a common face of more than two hexes
  /// only in `faces_in_more_than_two_hexes`.
  /// `weave()` counts them from its gluing instead of the node sets: pairs of
  /// hexes glued along two or more faces, faces glued surface to surface, and
  /// one more per extra glued pair on a face (node set) of more than two hexes
  std::size_t non_simplicial_meets = 0;
  /// non-distinct sup-cells: hexes with fewer than 8 distinct nodes
  /// ("hex_with_repeated_node"); the same count for every producer
  std::size_t non_distinct_sup_cells = 0;
  /// boundary dihedral: pairs of edge-adjacent boundary faces of one hex at a
  /// nearly flat dihedral angle (more than `Resolve_options::max_dihedral_deg`,
  /// 150 degrees in `weave()`, which takes the faces glued to surface quads).
  /// Not a problem for `check_hex_mesh()`
  std::size_t boundary_dihedral = 0;

  // ---- the other topological defects (checks of `check_hex_mesh()`)

  /// hexes with the node set of an earlier hex (one less than the hexes per
  /// such set) ("duplicate_hexes")
  std::size_t duplicate_hexes = 0;
  /// faces (node sets) had by more than two hexes ("face_in_more_than_two_hexes")
  std::size_t faces_in_more_than_two_hexes = 0;
  /// edges whose hexes are not one cycle (interior edge) or one path
  /// (boundary edge) ("edge_ring_not_a_cycle_or_path")
  std::size_t edge_rings_not_a_cycle_or_path = 0;
  /// edges of the boundary quads not in exactly two of them
  /// ("boundary_edge_not_in_two_boundary_quads")
  std::size_t boundary_edges_not_in_two_boundary_quads = 0;

  // ---- conformity to the surface ("boundary_does_not_conform_to_surface")

  /// surface quads not on the boundary of the mesh. `check_hex_mesh()`
  /// matches the quads by node coordinates; `internal::Hex_complex` by node
  /// index (surface node i is mesh node i), which differs when two nodes
  /// share a position or the surface is numbered otherwise
  std::size_t surface_quads_missing_from_boundary = 0;
  /// boundary quads (faces of one hex) that are not surface quads; matched
  /// as `surface_quads_missing_from_boundary`
  std::size_t boundary_quads_not_in_surface = 0;

  // ---- geometry (counted by `check_hex_mesh()` also when `topology_only`,
  // where they are not problems)

  /// hexes with a corner Jacobian <= 0 or a scaled Jacobian <= 0 ("inverted_hex")
  std::size_t inverted_hexes = 0;
  /// interior faces seen with the same orientation by their two hexes (one
  /// of them is flipped or they overlap) ("inconsistently_oriented_face")
  std::size_t inconsistently_oriented_faces = 0;

  /// the count of the §5 degeneracy `k`
  std::size_t number_of(Degeneracy_kind k) const {
    switch (k) {
      case Degeneracy_kind::through_cell: return through_cells;
      case Degeneracy_kind::boundary_dihedral: return boundary_dihedral;
      case Degeneracy_kind::non_simplicial_meet: return non_simplicial_meets;
      case Degeneracy_kind::non_distinct_sup_cell: return non_distinct_sup_cells;
    }
    return 0;
  }
  /// the sum of the four §5 degeneracy counts
  std::size_t degeneracies() const {
    return through_cells + non_simplicial_meets + non_distinct_sup_cells + boundary_dihedral;
  }
  /// the sum of all counts (for `weave()`, which counts the §5 degeneracies
  /// only, `degeneracies()`)
  std::size_t total() const {
    return degeneracies() + duplicate_hexes + faces_in_more_than_two_hexes + edge_rings_not_a_cycle_or_path +
           boundary_edges_not_in_two_boundary_quads + surface_quads_missing_from_boundary +
           boundary_quads_not_in_surface + inverted_hexes + inconsistently_oriented_faces;
  }
};

/// \ingroup PkgWhiskerWeavingRef
/// The degeneracies of paper §5 found in a hex complex by `weave()`
/// (`Weave_result::degeneracies`): the four §5 counts of `Defect_counts`
/// (the others are 0, so `total()` is their sum).
using Degeneracy_report = Defect_counts;

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_DEFECT_COUNTS_H
