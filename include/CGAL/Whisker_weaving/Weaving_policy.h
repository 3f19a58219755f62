// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_WEAVING_POLICY_H
#define CGAL_WHISKER_WEAVING_WEAVING_POLICY_H

/// \file Weaving_policy.h
/// The local rules of paper §4.2 as a policy object, the operation profile it
/// is asked about, and the visitor that sees every stage of the weave.

#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <string>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// The weaving operations (DESIGN §3).
enum class Operation_kind {
  join,        ///< glue two front faces sharing two edges at a valence-2 vertex
  cross,       ///< one hex on three front faces around a valence-3 vertex
  blind_chord, ///< one hex on two front faces sharing an edge
  auto_join    ///< glue of two faces that became the same quad (cascade of a join)
};

/// \ingroup PkgWhiskerWeavingRef
/// Short stable name of an operation kind (`"join"`, `"cross"`, `"blind_chord"`,
/// `"auto_join"`; `"?"` for an out-of-range value).
inline const char* to_string(Operation_kind k) {
  switch (k) {
    case Operation_kind::join: return "join";
    case Operation_kind::cross: return "cross";
    case Operation_kind::blind_chord: return "blind_chord";
    case Operation_kind::auto_join: return "auto_join";
  }
  return "?";
}

/// \ingroup PkgWhiskerWeavingRef
/// Which rule sets are active (the engine's restart schedule switches them off).
struct Rule_state {
  bool geometry = true;      ///< boundary dihedral-angle rules
  bool connectivity = true;  ///< no hex glued to itself, no two hexes sharing faces, ...
  /// the cap on hexes per node (`Default_weaving_policy::max_hexes_per_node`);
  /// the per-curve relaxation (`Weave_options::relax_stuck_curves_only`)
  /// keeps it on while it turns the other connectivity rules off
  bool node_valence = true;
};

/// \ingroup PkgWhiskerWeavingRef
/// What the engine tells a policy about an operation it is about to perform.
struct Operation_profile {
  Operation_kind kind = Operation_kind::cross;  ///< the operation about to be performed
  Rule_state rules;  ///< the rule sets in force (the policy should only apply those that are on)
  /// number of front faces the operation consumes (2 for join, blind chord; 3 for cross)
  int faces = 0;
  /// how many of them are input-surface quads
  int surface_faces = 0;
  /// the hex behind each consumed face, -1 for a surface quad
  std::array<int, 3> owner_hex = {{-1, -1, -1}};
  /// outward (away from the unmeshed region) unit normals of the consumed faces
  std::array<Point_3d, 3> normal = {};
  /// two consumed faces belong to the same hex (the new hex, or the glued pair, would touch one hex twice)
  bool same_hex = false;
  /// for a join: how many faces the two hexes behind the glued faces already
  /// share (the join adds one more: two hexes sharing two faces is a
  /// non-simplicial meet)
  int faces_already_shared = 0;
  /// a join would identify two distinct input-surface nodes (a through-cell in the making)
  bool merges_surface_nodes = false;
  /// the largest angle (degrees) between the normals of two edge-adjacent consumed
  /// surface faces: 90 on a box edge, 0 for coplanar faces (a flat, useless hex)
  /// -1 when fewer than two consumed faces are surface quads
  double max_normal_angle_deg = -1;
  /// the smallest such angle
  double min_normal_angle_deg = -1;
  /// number of front faces plus hexes at the vertex of the cell (high-valence rule)
  int vertex_load = 0;
  /// hexes at the busiest node of the operation once it is done (a cross or
  /// blind chord adds one hex at each node of its faces; a join sums the
  /// hexes of the nodes it identifies)
  int node_hexes_after = 0;
};

/// \ingroup PkgWhiskerWeavingRef
/// The answer of a policy.
struct Decision {
  bool accepted = true;  ///< true when the operation may be performed
  /// why it was rejected (empty when accepted); rejections are counted per
  /// reason in `Weave_report::rejected_by_reason`, so use a string literal
  const char* reason = "";
  /// an accepting decision
  static Decision accept() { return Decision{true, ""}; }
  /// a rejecting decision with the reason `why` (not copied: it must outlive the weave)
  static Decision reject(const char* why) { return Decision{false, why}; }
};

/// \ingroup PkgWhiskerWeavingRef
/// The pure algorithm: every operation is accepted (`--policy none`). A model
/// of `WeavingPolicy`; when the policy type is exactly this one, `weave()`
/// also switches every rule set off and makes a single attempt.
struct Null_weaving_policy {
  /// accepts every operation
  Decision accept(const Operation_profile&) const { return Decision::accept(); }
  /// 0: the high-valence rule is off (the optional member of `WeavingPolicy`;
  /// a policy without it behaves the same)
  int high_valence_threshold() const { return 0; }
};

/// \ingroup PkgWhiskerWeavingRef
/// The default local rules of paper §4.2.
///
/// Geometry rules (boundary only, switched off on the engine's first restart):
/// a hex formed on two or three surface quads needs the angle between their
/// outward normals in [`min_boundary_angle_deg`, `max_boundary_angle_deg`]:
/// coplanar surface quads (angle 0) would give a flat hex.
///
/// Connectivity rules (everywhere, switched off on the second restart): no
/// hex glued to itself, no two faces of one hex consumed by one new hex (two
/// hexes would share two faces), no join that makes two hexes share more than
/// `max_faces_shared` faces, no join of two surface quads, no join that
/// identifies two distinct surface nodes.
struct Default_weaving_policy {
  /// smallest angle (degrees) allowed between the outward normals of two
  /// edge-adjacent surface quads consumed by a cross or a blind chord
  double min_boundary_angle_deg = 40.0;
  /// largest such angle (degrees)
  double max_boundary_angle_deg = 150.0;
  /// most faces two hexes may share after a join (1: none beyond the glued
  /// one). With 2 (only three shared faces refused, as DESIGN §4 words it)
  /// the strict-rule weave completes more often with fewer degeneracies, but
  /// the final meshes of the corpus came out worse (see benchmark/policy.md).
  int max_faces_shared = 1;
  /// front faces + hexes at a node above which its cell is collapsed next,
  /// whatever its size (the high-valence rule; 0: off. Off by default: on the
  /// corpus a threshold of 12 raised the maximum node valence, see benchmark/)
  int high_valence = 0;
  /// most hexes at one node (0: no limit). Off by default: with the per-curve
  /// relaxation and 20 it leaves fewer degeneracies than `none` on 3 of the 4
  /// real parts with the same maximum valence, but worse final meshes (see
  /// benchmark/policy.md)
  int max_hexes_per_node = 0;

  /// applies the connectivity rules (when `p.rules.connectivity`) then the
  /// geometry rules (when `p.rules.geometry`, to crosses and blind chords on
  /// two or more surface quads) and rejects with the first rule broken
  Decision accept(const Operation_profile& p) const {
    if (p.rules.connectivity) {
      if (p.same_hex) return Decision::reject("two faces of one hex");
      if (p.faces_already_shared + 1 > max_faces_shared)
        return Decision::reject("two hexes would share two faces");
      if ((p.kind == Operation_kind::join || p.kind == Operation_kind::auto_join) &&
          p.surface_faces >= 2)
        return Decision::reject("join of two surface quads");
      if (p.merges_surface_nodes) return Decision::reject("identifies two surface nodes");
    }
    if (p.rules.node_valence && max_hexes_per_node > 0 && p.node_hexes_after > max_hexes_per_node)
      return Decision::reject("a node would be in too many hexes");
    if (p.rules.geometry && p.surface_faces >= 2 &&
        (p.kind == Operation_kind::cross || p.kind == Operation_kind::blind_chord)) {
      if (p.min_normal_angle_deg < min_boundary_angle_deg)
        return Decision::reject("boundary faces too flat for a hex");
      if (p.max_normal_angle_deg > max_boundary_angle_deg)
        return Decision::reject("boundary faces fold too sharply for a hex");
    }
    return Decision::accept();
  }
  /// the high-valence threshold, `high_valence`: the engine calls it for
  /// every cell it considers (the optional member of `WeavingPolicy`)
  int high_valence_threshold() const { return high_valence; }
};

/// \ingroup PkgWhiskerWeavingRef
/// Visitor of the weave with do-nothing defaults: derive and hide what you
/// need. Deriving is optional: every member of the concept `WeaveVisitor` is
/// optional, the engine calls only those a visitor has (an empty class is a
/// visitor too).
struct Weave_visitor_base {
  /// called once, before the first curve, with the number of surface quads and of curves (surface loops)
  void on_started(std::size_t /*surface_quads*/, std::size_t /*curves*/) {}
  /// called for each operation the policy accepted, before it is performed
  void on_operation_accepted(const Operation_profile&) {}
  /// called for each operation the policy rejected, with the policy's reason
  void on_operation_rejected(const Operation_profile&, const char* /*reason*/) {}
  /// called when a cell along `curve` (the representative surface loop of
  /// the curve being shrunk) is rolled back (one of its operations was
  /// rejected or could not be performed), with the number of hexes of that
  /// cell that were removed; once per `Weave_report::kicked_back_cells`
  void on_kicked_back(int /*curve*/, int /*operations_undone*/) {}
  /// called when the weave is stuck and restarts with fewer rules: `attempt`
  /// is 1 (geometry rules off) or 2 (connectivity rules off too), and the
  /// `Rule_state` gives the rules in force from now on; also, with `attempt`
  /// 0, before a restart that relaxes the stuck curves only
  /// (`Weave_options::relax_stuck_curves_only`)
  void on_restart(int /*attempt*/, const Rule_state&) {}
  /// called each time a curve has been shrunk, with the curve, the number of
  /// curves done so far in this attempt, the number of curves and the number of hexes so far
  void on_curve_done(int /*curve*/, std::size_t /*curves_done*/, std::size_t /*curves*/,
                     std::size_t /*hexes*/) {}
  /// called once at the end, with `Weave_report::complete` and the number of hexes of the mesh
  void on_finished(bool /*complete*/, std::size_t /*hexes*/) {}
};

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
