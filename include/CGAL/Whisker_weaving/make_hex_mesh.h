// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_MAKE_HEX_MESH_H
#define CGAL_WHISKER_WEAVING_MAKE_HEX_MESH_H

/// \file make_hex_mesh.h
/// The whole pipeline in two calls: `finish_hex_mesh()` turns a woven hex
/// complex into a valid hex mesh (paper §5 resolution, padding, edge splits,
/// smoothing, untangling, pillows around what stays inverted, polish), and
/// `make_hex_mesh()` runs everything from a validated quad surface (loop
/// simplification, weave, then `finish_hex_mesh()`). The `whisker_weave`
/// program is these calls plus input, output and the JSON report.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/hex_complex.h>
#include <CGAL/Whisker_weaving/optimize_quality.h>
#include <CGAL/Whisker_weaving/paired_elements.h>
#include <CGAL/Whisker_weaving/pillow.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/untangle.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

namespace internal {
// The defaults of the stage options that differ from the stages' own
// (each was a literal inside finish_hex_mesh before it was split into stages)
inline Edge_split_options finish_default_first_splits() {
  Edge_split_options o;
  o.max_splits = 200;
  return o;
}
inline Untangle_options finish_default_hard_untangling() {
  Untangle_options o;  // tighter L-BFGS convergence and more worst-element passes
  o.lbfgs_delta = 1e-6;
  o.max_lbfgs_iterations = 300;
  o.max_outer_iterations = 60;
  o.worst_passes = 30;
  o.worst_threshold = 0.5;
  return o;
}
inline Smooth_options finish_default_polish() {
  Smooth_options o;
  o.iterations = 200;
  o.optimize_passes = 6;
  o.optimize_threshold = 0.9;
  return o;
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Options of `finish_hex_mesh()`. The options of each stage are nested
/// (`edge_splits`, `smoothing`, `untangling`, ...); their own `threads` and
/// `progress` are not used: every stage gets `Finish_options::threads` and
/// `Finish_options::progress`.
struct Finish_options {
  /// layers of hexes added parallel to the surface before smoothing (0-10),
  /// or -1 (auto): `auto_padding_layers` when the weave left degeneracies,
  /// else 0 (a regular weave, e.g. a box, stays the structured grid); with
  /// auto, when hexes are still inverted at the end, padding and improvement
  /// are redone from the resolved mesh with one more layer, then (if still
  /// inverted) with one layer fewer than `auto_padding_layers`
  int padding = -1;
  /// the layers of automatic padding after a weave that left degeneracies
  /// (benchmark/quality.md: 2 raises the mean scaled Jacobian of every
  /// non-box corpus part by 0.02-0.07 over 1, for about 25 % more hexes)
  int auto_padding_layers = 2;
  /// with auto padding: when the first attempt gives a valid mesh whose
  /// scaled Jacobians miss `goal_sj_min` or `goal_sj_mean`, padding and
  /// improvement are redone from the resolved mesh with one layer more, and
  /// the better of the two valid meshes is kept, ranked by (min(minimum,
  /// `goal_sj_min`), mean) in lexicographic order. Costs a second attempt on such parts (l_bracket:
  /// 0.246 / 0.681 with 2 layers, 0.247 / 0.705 with 3;
  /// benchmark/Whisker_weaving/quality.md)
  bool retry_below_goals = true;
  /// with auto padding after a weave that left degeneracies: first
  /// attempts with fewer layers than `auto_padding_layers`, 0, 1, ..., each
  /// from the resolved mesh; the first valid mesh that meets `goal_sj_min`
  /// and `goal_sj_mean` is returned as it is (the fewest hexes: bent_pipe,
  /// box_holes and cylinder meet the goals with 1 layer, a quarter fewer
  /// hexes than with 2; some held-out parts with none, a third to a half
  /// fewer). Otherwise the padded attempts described at `padding` and
  /// `retry_below_goals` follow from the resolved mesh, as without this
  /// option (the same mesh), and the best valid mesh of the fewer layers is
  /// kept only when it ranks better than their result
  /// (`goal_min_tolerance`). Off by default: on the parts that miss the
  /// goals with fewer layers the attempts cost time for nothing (CLI
  /// `--padding fewest`; benchmark/Whisker_weaving/padding.md)
  bool unpadded_first = false;
  /// see `retry_below_goals`
  double goal_sj_min = 0.2;
  /// see `unpadded_first`: of two meshes whose minima (each capped at
  /// `goal_sj_min`) are within this of each other, the one with the higher
  /// mean is better (a cone's unpadded mesh, min 0.057 / mean 0.580, is not
  /// better than its padded one, 0.056 / 0.725). The padded attempts among
  /// themselves are ranked in lexicographic order (`retry_below_goals`)
  double goal_min_tolerance = 0.005;
  /// see `retry_below_goals`
  double goal_sj_mean = 0.7;
  /// at most this many pillows in the §5 resolution (bounds its one-by-one pass)
  std::size_t max_pillows = 200;
  /// the edge splits before the first smoothing: interior edges shared by
  /// more than `max_valence` (10) hexes, at most `max_splits` (200) of them
  Edge_split_options edge_splits = internal::finish_default_first_splits();
  /// the edge splits around the hexes still inverted after the untangling:
  /// up to `repair_split_rounds` rounds, round r splitting the edges near
  /// them above `max_valence` - r x `repair_split_valence_step` hexes (not
  /// below `repair_split_min_valence`), each followed by a smoothing and an
  /// untangling. The first round is skipped (the hard untangling runs
  /// instead) when no inverted hex is on an edge above `max_valence`
  Edge_split_options repair_splits;
  /// see `repair_splits`
  int repair_split_rounds = 3;
  /// see `repair_splits`
  std::size_t repair_split_valence_step = 2;
  /// see `repair_splits`
  std::size_t repair_split_min_valence = 6;
  /// unguarded Jacobi sweeps (`Smooth_options::plain_sweeps`) of the first
  /// smoothing, which starts from the weave's placement. -1 (auto, the
  /// default): when the guarded smoothing alone leaves hexes inverted, the
  /// smoothing is done again from the weave's placement with
  /// `auto_plain_sweeps` unguarded sweeps first, and the placement with fewer
  /// inverted hexes is untangled (the guarded one on a tie); 0: never;
  /// N > 0: always N sweeps first (when hexes are inverted after the weave's
  /// placement). On a 48k-quad sphere the guarded smoothing alone left 23 %
  /// of the hexes inverted and untangle() made no headway on them; with 200
  /// sweeps first it converges (benchmark/Whisker_weaving/untangle.md)
  int plain_sweeps = -1;
  /// the sweeps of the automatic choice (`plain_sweeps` = -1)
  int auto_plain_sweeps = 200;
  /// the smoothing before each untangling (the first one with
  /// `plain_sweeps`, and the one after each round of `repair_splits`)
  Smooth_options smoothing;
  /// the untangling after each smoothing, and around the sheet of each
  /// pillow of `inverted_pillow_rounds` first
  Untangle_options untangling;
  /// the harder untangling when hexes stay inverted after `untangling` (not
  /// when only the minimum is low: on a valid mesh it re-runs the untangling
  /// energy and moves away from the quality optimum); only within
  /// `local_untangling_rings` node rings of them when they are at most
  /// `local_untangling_max_inverted` (`untangle_near()`)
  Untangle_options hard_untangling = internal::finish_default_hard_untangling();
  /// see `hard_untangling`: the global pass costs the whole mesh and, on the
  /// parts measured, never repaired what the local one left
  /// (benchmark/untangle.md)
  std::size_t local_untangling_max_inverted = 50;
  /// see `hard_untangling`; also the rings untangled around a new pillow
  int local_untangling_rings = 3;
  /// pillows around the hexes still inverted after the repair splits
  /// (`pillow_inverted_hexes()`), at most this many rounds (a wall one quad
  /// thick, thin_angle: 45, 22, 19, 16, 3, 1, 0 inverted over 7 rounds)
  int inverted_pillow_rounds = 8;
  /// the rounds stop after this many in a row that did not lower the number
  /// of inverted hexes below the fewest so far, and the state with the fewest
  /// is kept (random surface 53: 1, then 2, then 0; cup: more after each)
  int inverted_pillow_patience = 2;
  /// the quality optimisation of the whole mesh after a local repair left it
  /// valid (`untangle()` runs its own on a mesh it leaves valid)
  Quality_optimize_options quality;
  /// the last stage: a guarded smoothing that never inverts a hex and never
  /// lowers the minimum
  Smooth_options polish = internal::finish_default_polish();
  /// worker threads of the smoothing, the untangling and the quality
  /// optimisation (<= 0: all hardware threads). The mesh does not depend
  /// on it: the same input gives the same mesh, bit for bit, with any number
  /// of threads (tested with 1, 2, 3 and 8)
  int threads = 0;
  /// receives one line per stage (progress); empty: silent
  std::function<void(const std::string&)> progress;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `finish_hex_mesh()` did.
struct Finish_report {
  /// the §5 resolution ran and returned a report (`resolve`)
  bool resolved = false;
  /// the report of `resolve_degeneracies()` (when `resolved`)
  Resolve_report resolve;
  /// padding layers of the mesh returned (0 when `unpadded_first` kept the unpadded one)
  int padding_layers = 0;
  /// hexes those layers added
  std::size_t padding_hexes = 0;
  /// interior edges split (`split_high_valence_edges()`)
  std::size_t edge_splits = 0;
  /// unguarded sweeps of the first smoothing whose placement was kept (0:
  /// the guarded smoothing alone; of the attempt returned, as the padding)
  int plain_sweeps = 0;
  /// with `Finish_options::plain_sweeps` = -1: hexes left inverted by the
  /// first smoothing without unguarded sweeps (0 when there was no
  /// comparison: an explicit setting, or the guarded smoothing left none)
  std::size_t inverted_after_guarded = 0;
  /// the same with `Finish_options::auto_plain_sweeps` unguarded sweeps first
  std::size_t inverted_after_plain = 0;
  /// hexes in the sets pillowed around inverted hexes (`pillow_inverted_hexes()`)
  std::size_t inverted_pillowed = 0;
  /// the topology after padding was valid, so smoothing and untangling ran
  bool topology_valid = false;
  /// wall-clock seconds per stage: resolve, padding, edge_split, smooth,
  /// untangle, inverted_pillows, polish (stages that did nothing are absent)
  std::map<std::string, double> seconds;
  /// what went wrong on the way without stopping it, in words
  std::vector<std::string> notes;
};

namespace internal {
inline double mhm_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// printf-style progress lines of the finish stages (nothing when `out` is empty)
struct Finish_say {
  const std::function<void(const std::string&)>& out;
  template <class... T>
  void operator()(const char* fmt, T... xs) const {
    if (!out) return;
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, xs...);
    out(buf);
  }
};

/// The nested stage options of `Finish_options` as the stages run them:
/// with its threads and progress
struct Finish_stages {
  Edge_split_options first_splits, repair_splits;
  Smooth_options smoothing, polish;
  Untangle_options usual, hard;
  Quality_optimize_options quality;
  explicit Finish_stages(const Finish_options& o)
      : first_splits(o.edge_splits), repair_splits(o.repair_splits), smoothing(o.smoothing), polish(o.polish),
        usual(o.untangling), hard(o.hard_untangling), quality(o.quality) {
    first_splits.progress = repair_splits.progress = o.progress;
    smoothing.progress = polish.progress = o.progress;
    usual.progress = hard.progress = o.progress;
    quality.progress = o.progress;
    smoothing.threads = polish.threads = o.threads;
    usual.threads = hard.threads = o.threads;
    quality.threads = o.threads;
  }
};

/// Stage 1, paper §5: `resolve_degeneracies()` when the weave left degeneracies
inline void finish_resolve(Hex_mesh& mesh, const Quad_surface& surface, const Degeneracy_report& degeneracies,
                           const std::vector<int>& surface_node_map, const Finish_options& options,
                           Finish_report& rep) {
  const Finish_say say{options.progress};
  if (degeneracies.total() > 0) {
    const double t = mhm_now();
    say("resolving %zu degeneracies\n", degeneracies.total());
    Resolve_options ro;
    ro.surface_node_map = &surface_node_map;
    ro.max_pillows = options.max_pillows;
    ro.progress = options.progress;
    Result<Resolve_report> res = resolve_degeneracies(mesh, surface, ro);
    tag_new_hexes(mesh, Hex_origin::resolution_pillow);
    if (res) {
      rep.resolve = res.value();
      rep.resolved = true;
    } else {
      rep.notes.push_back("resolving degeneracies failed: " + res.error().message);
    }
    rep.seconds["resolve"] = mhm_now() - t;
  }
  say("  %zu hexes\n", mesh.hexes.size());
}

/// Stage 2: `wanted` padding layers (`boundary_layer()`)
inline void finish_pad(Hex_mesh& mesh, int wanted, const Finish_options& options, Finish_report& rep) {
  const double t = mhm_now();
  const std::size_t before = mesh.hexes.size();
  int layers = 0;
  for (; layers < wanted; ++layers) {
    const Status st = boundary_layer(mesh);
    tag_new_hexes(mesh, Hex_origin::padding);
    if (!st.ok()) {
      rep.notes.push_back("padding layer " + std::to_string(layers + 1) + " failed: " + st.message);
      break;
    }
  }
  rep.padding_layers = layers;
  rep.padding_hexes = mesh.hexes.size() - before;
  if (layers) {
    Finish_say{options.progress}("padding: %d layer%s, %zu hexes\n", layers, layers > 1 ? "s" : "",
                                 mesh.hexes.size());
    rep.seconds["padding"] += mhm_now() - t;
  }
}

/// Stage 3a: the first smoothing, from the weave's placement. On a large
/// part that placement leaves nodes many edge lengths from their neighbours
/// and a third of the hexes inverted or more (a 48k-quad sphere: 168k of
/// 738k hexes still inverted after the guarded sweeps, and untangle() made
/// no headway on them). Unguarded sweeps first bring the nodes near a
/// harmonic placement (24.6k-quad sphere: 42,577 inverted hexes after the
/// guarded sweeps alone, 636 with 200 unguarded ones first); on small parts
/// either placement may be the less tangled one, so the automatic mode
/// smooths both ways and keeps the better.
inline void finish_first_smoothing(Hex_mesh& mesh, const Finish_options& options, const Finish_stages& st,
                                   Finish_report& rep) {
  rep.plain_sweeps = 0;
  rep.inverted_after_guarded = rep.inverted_after_plain = 0;
  Smooth_options first = st.smoothing;
  if (options.plain_sweeps > 0) {
    if (!inverted_hexes(mesh).empty()) first.plain_sweeps = options.plain_sweeps;
    rep.plain_sweeps = smooth(mesh, first).plain_sweeps;
  } else if (options.plain_sweeps == 0 || options.auto_plain_sweeps <= 0) {
    smooth(mesh, first);
  } else {
    std::vector<Point_3d> placement = mesh.points;  // smooth() moves only points
    const std::size_t guarded = smooth(mesh, first).inverted_after;
    if (guarded > 0) {
      std::vector<Point_3d> guarded_points = std::move(mesh.points);
      mesh.points = std::move(placement);
      first.plain_sweeps = options.auto_plain_sweeps;
      const std::size_t swept = smooth(mesh, first).inverted_after;
      rep.inverted_after_guarded = guarded;
      rep.inverted_after_plain = swept;
      if (swept < guarded)
        rep.plain_sweeps = options.auto_plain_sweeps;
      else
        mesh.points = std::move(guarded_points);
      Finish_say{options.progress}(
          "first smoothing: %zu hexes inverted without unguarded sweeps, %zu with %d: keeping %s\n", guarded, swept,
          options.auto_plain_sweeps, swept < guarded ? "the sweeps" : "the guarded smoothing");
    }
  }
}

/// The untangling passes of stages 3b-3d, and whether the last repair was a
/// local one (then the global quality optimisation of untangle() has not run
/// on the result)
struct Finish_untangler {
  Hex_mesh& mesh;
  const Finish_options& options;
  const Finish_stages& st;
  bool fixed_locally = false;

  /// The harder pass when hexes are still inverted. For a few hexes, only
  /// around them (`untangle_near()`); what stays inverted goes to the edge
  /// splits and pillows.
  Untangle_report hard_if_needed(Untangle_report ur) {
    if (ur.inverted_after > 0 && ur.inverted_after <= options.local_untangling_max_inverted) {
      untangle_near(mesh, inverted_hexes(mesh), options.local_untangling_rings, st.hard);
      ur.inverted_after = inverted_hexes(mesh).size();
      fixed_locally = ur.inverted_after == 0;
      return ur;
    }
    if (ur.inverted_after > 0) {
      ur = untangle(mesh, st.hard);
      fixed_locally = false;
    }
    return ur;
  }
  /// the usual untangling, then the harder one when needed
  Untangle_report usual_then_hard() { return hard_if_needed(untangle(mesh, st.usual)); }
};

/// Stage 3c: hexes still inverted on an interior edge shared by many hexes:
/// no motion of the nodes may find a position for them (the hexes share the
/// edge's 360 degrees). Split such edges near them (a pillow through each)
/// and untangle again, lowering the valence bar each round. `hard_pending`:
/// the harder untangling was skipped in the hope of a split; it runs when
/// every split of the first round is refused.
inline Untangle_report finish_repair_splits(Finish_untangler& u, Untangle_report ur, bool hard_pending,
                                            Finish_report& rep) {
  Hex_mesh& mesh = u.mesh;
  const Finish_options& options = u.options;
  for (int round = 0; round < options.repair_split_rounds && ur.inverted_after > 0; ++round) {
    Edge_split_options eo = u.st.repair_splits;
    // edges above the first bar first; lower it when that was not enough
    const std::size_t lowered = std::size_t(round) * options.repair_split_valence_step;
    eo.max_valence = eo.max_valence > lowered ? eo.max_valence - lowered : 0;
    eo.max_valence = std::max(eo.max_valence, options.repair_split_min_valence);
    eo.near_hexes = inverted_hexes(mesh);
    Edge_split_report es = split_high_valence_edges(mesh, eo);
    tag_new_hexes(mesh, Hex_origin::edge_split);
    if (es.splits == 0) {
      // every split was refused (it would have broken the mesh)
      if (round == 0 && hard_pending) ur = u.hard_if_needed(ur);
      break;
    }
    rep.edge_splits += es.splits;
    Finish_say{options.progress}("  %zu inverted hexes: split %zu interior edges of valence up to %zu, untangling again\n",
                                 eo.near_hexes.size(), es.splits, es.max_valence_before);
    smooth(mesh, u.st.smoothing);
    ur = u.usual_then_hard();
  }
  return ur;
}

/// Stage 3d: hexes inverted still: a configuration no node motion repairs (a
/// held-out part kept one corner at -1e-7 with all its nodes free). A pillow
/// around them and their face neighbours gives their nodes copies; then
/// untangle again, first around the new sheet only (the rest of the mesh is
/// untangled already). A pillow that breaks the topology is undone.
inline Untangle_report finish_inverted_pillows(Finish_untangler& u, const Quad_surface& surface, Untangle_report ur,
                                               Finish_report& rep) {
  Hex_mesh& mesh = u.mesh;
  const Finish_options& options = u.options;
  // the state with the fewest inverted hexes so far (the input first), kept
  // when the rounds end above it
  struct Best {
    Hex_mesh mesh;
    Untangle_report ur;
    bool fixed_locally;
    std::size_t pillowed;
    int round;
  };
  std::unique_ptr<Best> best;
  int worse = 0;  // rounds in a row that did not lower the count
  for (int round = 0; round < options.inverted_pillow_rounds && ur.inverted_after > 0; ++round) {
    const std::size_t hexes_before = mesh.hexes.size();
    if (!best || ur.inverted_after < best->ur.inverted_after) {
      best.reset(new Best{mesh, ur, u.fixed_locally, rep.inverted_pillowed, round});
      worse = 0;
    }
    std::size_t n = 0;
    bool kept = false;
    std::string why;  // what the check found wrong after a refused pillow
    if (internal::pillow_check_nodes(mesh).ok()) {
      // the pillow through a complex, undone by its journal when refused
      internal::Hex_complex cx(mesh);
      const internal::Hex_complex::Mark mark = cx.checkpoint();
      n = pillow_inverted_hexes(cx);
      if (n > 0) {
        const Validity_report check = check_hex_mesh(mesh, &surface, true);
        kept = check.valid;
        if (!kept && !check.problems.empty()) why = " (" + check.problems.front() + ")";
      }
      if (kept) cx.commit();
      else cx.rollback(mark);
    }
    if (!kept) {
      if (n > 0)
        rep.notes.push_back("the pillow around " + std::to_string(ur.inverted_after) +
                            " inverted hexes and their face neighbours (" + std::to_string(n) +
                            " hexes) made the topology invalid" + why + "; undone");
      break;
    }
    tag_new_hexes(mesh, Hex_origin::inverted_pillow);  // after the complex: it does not journal `origin`
    rep.inverted_pillowed += n;
    Finish_say{options.progress}("  %zu inverted hexes: pillowed them with their face neighbours (%zu hexes), untangling again\n",
                                 ur.inverted_after, n);
    std::vector<int> sheet;
    for (std::size_t h = hexes_before; h < mesh.hexes.size(); ++h) sheet.push_back(static_cast<int>(h));
    untangle_near(mesh, sheet, options.local_untangling_rings, u.st.usual);
    std::size_t left = inverted_hexes(mesh).size();
    if (left > 0) {
      untangle_near(mesh, sheet, options.local_untangling_rings, u.st.hard);
      left = inverted_hexes(mesh).size();
    }
    if (left == 0) {
      ur.inverted_after = 0;
      u.fixed_locally = true;
    } else {
      ur = u.usual_then_hard();
    }
    if (ur.inverted_after >= best->ur.inverted_after && ++worse >= options.inverted_pillow_patience) break;
  }
  if (best && ur.inverted_after > best->ur.inverted_after) {
    rep.notes.push_back("the pillows around inverted hexes left " + std::to_string(ur.inverted_after) +
                        " inverted, more than the " + std::to_string(best->ur.inverted_after) + " after " +
                        std::to_string(best->round) + " round(s); kept that");
    mesh = std::move(best->mesh);
    ur = best->ur;
    u.fixed_locally = best->fixed_locally;
    rep.inverted_pillowed = best->pillowed;
  }
  return ur;
}

/// Stage 3: place and improve a mesh whose topology is valid: edge splits,
/// the first smoothing, the untangling with its repairs (harder passes,
/// edge splits near the inverted hexes, pillows around them), the quality
/// optimisation after a local repair, the polish
inline void finish_improve(Hex_mesh& mesh, const Quad_surface& surface, const Finish_options& options,
                           Finish_report& rep) {
  const Finish_say say{options.progress};
  const Finish_stages st(options);
  double t = mhm_now();
  double split_seconds = 0;
  // Interior edges shared by more than 10 hexes (the weave makes some where
  // many sheets meet) are split first: their hexes would share the edge's
  // 360 degrees in thin wedges (box_holes: sj min 0.14 -> 0.20).
  {
    const Edge_split_report es = split_high_valence_edges(mesh, st.first_splits);
    tag_new_hexes(mesh, Hex_origin::edge_split);
    rep.edge_splits += es.splits;
    if (es.splits) say("split %zu interior edges of valence up to %zu\n", es.splits, es.max_valence_before);
    split_seconds += mhm_now() - t;
    t = mhm_now();
  }
  say("smoothing and untangling\n");
  finish_first_smoothing(mesh, options, st, rep);
  rep.seconds["smooth"] += mhm_now() - t;
  t = mhm_now();
  Finish_untangler u{mesh, options, st};
  Untangle_report ur = untangle(mesh, st.usual);
  // the edge splits come before the harder untangling when an inverted hex
  // is on an edge they would split (it takes long on a mesh that cannot be
  // untangled)
  const bool splittable = ur.inverted_after > 0 &&
                          max_interior_edge_valence(mesh, inverted_hexes(mesh)) > st.repair_splits.max_valence;
  if (!splittable) ur = u.hard_if_needed(ur);
  rep.seconds["untangle"] += mhm_now() - t;
  t = mhm_now();
  ur = finish_repair_splits(u, ur, splittable, rep);
  split_seconds += mhm_now() - t;  // the rounds' untangling included
  if (split_seconds > 0 && rep.edge_splits) rep.seconds["edge_split"] += split_seconds;
  t = mhm_now();
  ur = finish_inverted_pillows(u, surface, ur, rep);
  if (rep.inverted_pillowed) rep.seconds["inverted_pillows"] += mhm_now() - t;
  if (u.fixed_locally && inverted_hexes(mesh).empty()) {
    t = mhm_now();
    optimize_quality(mesh, st.quality);
    rep.seconds["untangle"] += mhm_now() - t;
  }
  t = mhm_now();
  say("polishing\n");
  smooth(mesh, st.polish);
  rep.seconds["polish"] += mhm_now() - t;
}

/// One attempt of stages 2-3 with `layers` padding layers; returns the
/// number of hexes left inverted (the topology after padding was invalid
/// when `rep.topology_valid` is false: nothing was improved)
inline std::size_t finish_attempt(Hex_mesh& mesh, const Quad_surface& surface, int layers,
                                  const Finish_options& options, Finish_report& rep) {
  finish_pad(mesh, layers, options, rep);
  rep.topology_valid = check_hex_mesh(mesh, &surface, true).valid;
  if (!rep.topology_valid) return 0;
  finish_improve(mesh, surface, options, rep);
  return inverted_hexes(mesh).size();
}

/// The padding counts to try, in order (see `Finish_options::padding`)
inline std::vector<int> finish_padding_schedule(const Finish_options& options, int auto_layers) {
  if (options.padding >= 0) return {options.padding};
  std::vector<int> schedule = {auto_layers, auto_layers + 1};
  if (auto_layers > 0) schedule.push_back(auto_layers - 1);
  return schedule;
}
}  // namespace internal

namespace internal {
/// A valid mesh of `finish_hex_mesh()` below the quality goals, kept while
/// another padding count is tried
struct Finish_candidate {
  Hex_mesh mesh;
  Finish_report rep;
  std::pair<double, double> key;  ///< `finish_goal_key()` of mesh
};

/// (min(minimum, `goal_sj_min`), mean) of a mesh's quality
inline std::pair<double, double> finish_goal_key(const Quality_report& q, const Finish_options& options) {
  return std::make_pair((std::min)(q.sj_min, options.goal_sj_min), q.sj_mean);
}

/// key a ranks better than key b: a higher capped minimum, or one within
/// `tol` of b's and a higher mean (`tol` = 0: lexicographic order, the rank
/// of `Finish_options::retry_below_goals`; `goal_min_tolerance`: the rank
/// of `Finish_options::unpadded_first`)
inline bool finish_better(const std::pair<double, double>& a, const std::pair<double, double>& b, double tol) {
  return a.first > b.first + tol || (a.first >= b.first - tol && a.second > b.second);
}

/// The padded attempts of `finish_hex_mesh()` on the resolved `mesh`: the
/// padding (`Finish_options::padding`, or `auto_layers`), and with auto
/// padding one layer more when hexes stay inverted or the goals are missed,
/// then one fewer (see there)
inline void finish_padded(Hex_mesh& mesh, const Quad_surface& surface, int auto_layers, const Finish_options& options,
                          Finish_report& rep) {
  const Finish_say say{options.progress};
  std::vector<int> schedule = internal::finish_padding_schedule(options, auto_layers);
  const bool goal_retry = options.padding < 0 && auto_layers > 0 && options.retry_below_goals;
  int attempts = int(schedule.size());
  const Hex_mesh resolved_mesh = attempts > 1 || goal_retry ? mesh : Hex_mesh();
  // the first attempt's valid mesh, while the one with a layer more runs
  // (`retry_below_goals`)
  std::unique_ptr<Finish_candidate> below_goals;
  // when no attempt succeeds, the one that left the fewest hexes inverted is
  // returned (not merely the last one tried; the first of equals)
  struct Attempt {
    int index;
    Hex_mesh mesh;
    Finish_report rep;
    std::size_t inverted;
  };
  std::unique_ptr<Attempt> best;
  int last_attempt = 0;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const int wanted = schedule[std::size_t(attempt)];
    last_attempt = attempt;
    if (attempt > 0) {
      mesh = resolved_mesh;
      rep.edge_splits = 0;
      rep.inverted_pillowed = 0;
    }
    const std::size_t left = finish_attempt(mesh, surface, wanted, options, rep);
    if (!rep.topology_valid) break;
    if (left == 0 && goal_retry && attempt == 0) {
      const Quality_report q = compute_quality(mesh);
      if (q.sj_min < options.goal_sj_min || q.sj_mean <= options.goal_sj_mean) {
        say("  scaled Jacobian min %.3f, mean %.3f with %d padding layer%s, below the goals (%.2f, %.2f): again "
            "from the resolved mesh with %d, keeping the better\n",
            q.sj_min, q.sj_mean, wanted, wanted == 1 ? "" : "s", options.goal_sj_min, options.goal_sj_mean,
            wanted + 1);
        below_goals.reset(new Finish_candidate{mesh, rep, finish_goal_key(q, options)});
        schedule = {wanted, wanted + 1};
        attempts = 2;
        continue;
      }
    }
    if (left == 0 || attempts == 1) break;
    if (!best || left < best->inverted) best.reset(new Attempt{attempt, mesh, rep, left});
    if (attempt + 1 >= attempts) break;
    say("  %zu hexes still inverted with %d padding layer%s: again from the resolved mesh with %d\n", left, wanted,
        wanted == 1 ? "" : "s", schedule[std::size_t(attempt) + 1]);
  }
  if (below_goals) {
    // the attempt with one layer more ran: keep it only when valid and better
    const bool valid_now = rep.topology_valid && inverted_hexes(mesh).empty();
    if (!valid_now || !finish_better(finish_goal_key(compute_quality(mesh), options), below_goals->key, 0.0)) {
      const std::map<std::string, double> seconds = rep.seconds;
      const std::string why = valid_now ? "it was not better" : "it was not valid";
      mesh = std::move(below_goals->mesh);
      rep = std::move(below_goals->rep);
      rep.seconds = seconds;  // both attempts' time
      rep.notes.push_back("below the quality goals with " + std::to_string(rep.padding_layers) +
                          " padding layer(s); one more was tried and not kept (" + why + ")");
    } else {
      rep.notes.push_back("below the quality goals with " + std::to_string(schedule[0]) +
                          " padding layer(s); kept the mesh with " + std::to_string(rep.padding_layers) +
                          ", which is better");
    }
    return;
  }
  if (best && best->index != last_attempt &&
      (!rep.topology_valid || inverted_hexes(mesh).size() >= best->inverted)) {
    mesh = std::move(best->mesh);
    // the kept attempt's counts, with every attempt's seconds and notes
    Finish_report kept = std::move(best->rep);
    kept.seconds = std::move(rep.seconds);
    kept.notes = std::move(rep.notes);
    kept.topology_valid = true;
    rep = std::move(kept);
    rep.notes.push_back("no padding count left every hex valid; kept the mesh with " +
                        std::to_string(rep.padding_layers) + " layer(s), which has the fewest inverted hexes (" +
                        std::to_string(best->inverted) + ")");
  }
}
}  // namespace internal


/// \ingroup PkgWhiskerWeavingRef
/// Turns the hex complex `mesh` woven inside `surface` (`weave()`'s mesh,
/// its `degeneracies` and `surface_node_map`) into a hex mesh whose boundary
/// is `surface`, with its interior nodes placed so that, when possible, no
/// hex is inverted. Boundary nodes never move. In order:
///  1. `resolve_degeneracies()` (paper §5) when the weave left degeneracies;
///  2. padding (`boundary_layer()`, `Finish_options::padding` layers);
///  3. interior edges shared by more than 10 hexes are split
///     (`split_high_valence_edges()`, `Finish_options::edge_splits`), then
///     `smooth()` (by default twice from the weave's placement, with and
///     without unguarded sweeps first, when the guarded one leaves hexes
///     inverted: see `Finish_options::plain_sweeps`) and `untangle()`;
///  4. while hexes stay inverted: more edge splits near them (valence 10,
///     8, 6: `Finish_options::repair_splits`), a harder untangling pass
///     (only around them, `untangle_near()`, when they are at most 50:
///     `Finish_options::hard_untangling`), then up to two pillows around the
///     inverted hexes and their face neighbours (`pillow_inverted_hexes()`),
///     each untangled around the new sheet first; after such a local repair,
///     `optimize_quality()` on the whole mesh;
///  5. a guarded smoothing that never lowers the minimum (polish);
///  6. with automatic padding, if hexes are still inverted, steps 2-5 again
///     from the resolved mesh with one more layer, then with one layer fewer
///     than the automatic count; when none leaves every hex valid, the
///     attempt with the fewest inverted hexes is kept (a note says so);
///     a valid mesh below the quality goals is redone with one layer more
///     (`Finish_options::retry_below_goals`).
///
/// With `Finish_options::unpadded_first`, steps 2-5 run first without
/// padding, then with 1, ... layers, up to one fewer than the automatic
/// count; the first valid mesh that meets the goals is returned, and
/// otherwise step 6's attempts follow from the resolved mesh.
///
/// \pre `mesh` is a complete weave of `surface` (`Weave_report::complete`);
/// `degeneracies` and `surface_node_map` are the weave's.
///
/// The result may still be invalid (a degeneracy §5 could not remove, a hex
/// left inverted): check it with `check_hex_mesh(mesh, &surface)`.
inline Finish_report finish_hex_mesh(Hex_mesh& mesh, const Quad_surface& surface, const Degeneracy_report& degeneracies,
                                     const std::vector<int>& surface_node_map, const Finish_options& options = {}) {
  const internal::Finish_say say{options.progress};
  Finish_report rep;
  // `mesh.origin`: what it does not cover is the weave's; each stage tags
  // the hexes it appends (every stage appends, none reorders)
  internal::tag_new_hexes(mesh, Hex_origin::weave);
  internal::finish_resolve(mesh, surface, degeneracies, surface_node_map, options, rep);

  // Padding: sheets parallel to the surface (the boundary layer of pillow.h,
  // once per layer): the hexes on the surface then no longer touch the
  // high-valence nodes of the weave, and the smoother has room between the
  // two (benchmark/quality.md). Auto pads only a complex that needed §5
  // resolution: a weave without degeneracies (a box) is already regular,
  // and a layer would only add hexes of sj <= 0.58 at its 90-degree corners.
  // Two layers by default: the second raises the mean scaled Jacobian of
  // every non-box corpus part (bent_pipe 0.678 -> 0.711, cylinder 0.707 ->
  // 0.738) and the minimum of some (cylinder 0.232 -> 0.251); a third adds
  // more hexes for less (bent_pipe and l_bracket minima go down). When
  // hexes are still inverted at the end and the padding was chosen
  // automatically, stages 2-5 are done again from the resolved mesh with
  // one more layer (held-out parts: a blind pocket left 2 hexes inverted
  // with one layer and none with two). Still inverted after that, one layer
  // fewer than the automatic count is tried last (small random surfaces: one
  // of 300 was valid with one layer, not with two or three).
  const int auto_layers = degeneracies.total() > 0 ? std::max(0, options.auto_padding_layers) : 0;
  // Unpadded first (`unpadded_first`): some parts reach the goals without
  // padding, with a third to a half fewer hexes (held-out capsule: 2696
  // hexes, sj 0.250 / 0.743, against 4824 with two layers); the attempt
  // costs a third to a half of a padded one; a mesh below the goals stays a
  // candidate
  std::unique_ptr<internal::Finish_candidate> unpadded;
  if (options.padding < 0 && auto_layers > 0 && options.unpadded_first) {
    // 0, 1, ..., auto_layers - 1 layers, each from the resolved mesh; the
    // first that meets the goals is returned, the best valid one below them
    // is a candidate (bent_pipe, box_holes, cylinder meet them with 1 layer:
    // a quarter fewer hexes than with 2)
    const Hex_mesh resolved = mesh;
    const Finish_report resolved_rep = rep;
    std::map<std::string, double> seconds;
    std::vector<std::string> notes;
    // back to the resolved mesh, with every attempt's seconds and notes
    auto restore_resolved = [&] {
      mesh = resolved;
      rep = resolved_rep;
      rep.seconds = seconds;
      rep.notes = notes;
    };
    for (int layers = 0; layers < auto_layers; ++layers) {
      if (layers > 0) restore_resolved();
      const std::size_t left = internal::finish_attempt(mesh, surface, layers, options, rep);
      seconds = rep.seconds;
      notes = rep.notes;
      const std::string with = layers == 0 ? std::string("without padding")
                                           : "with " + std::to_string(layers) + " padding layer" + (layers > 1 ? "s" : "");
      if (rep.topology_valid && left == 0) {
        const Quality_report q = compute_quality(mesh);
        if (q.sj_min >= options.goal_sj_min && q.sj_mean > options.goal_sj_mean) {
          if (unpadded)
            rep.notes.push_back("below the quality goals with fewer padding layers; kept the mesh with " +
                                std::to_string(layers) + " layer(s), which meets them");
          return rep;
        }
        say("  scaled Jacobian min %.3f, mean %.3f %s, below the goals (%.2f, %.2f): again from the resolved "
            "mesh with %d padding layer%s, keeping the better\n",
            q.sj_min, q.sj_mean, with.c_str(), options.goal_sj_min, options.goal_sj_mean, layers + 1,
            layers + 1 == 1 ? "" : "s");
        const std::pair<double, double> key = internal::finish_goal_key(q, options);
        if (!unpadded || internal::finish_better(key, unpadded->key, options.goal_min_tolerance))
          unpadded.reset(new internal::Finish_candidate{mesh, rep, key});
      } else {
        say("  %s %s: again from the resolved mesh with %d padding layer%s\n",
            rep.topology_valid ? (std::to_string(left) + " hexes still inverted").c_str() : "an invalid topology",
            with.c_str(), layers + 1, layers + 1 == 1 ? "" : "s");
      }
    }
    restore_resolved();
  }
  internal::finish_padded(mesh, surface, auto_layers, options, rep);
  if (unpadded) {
    // the padded result replaces the unpadded one only when valid and better
    const bool valid = rep.topology_valid && inverted_hexes(mesh).empty();
    if (!valid || !internal::finish_better(internal::finish_goal_key(compute_quality(mesh), options), unpadded->key,
                                           options.goal_min_tolerance)) {
      const std::string why = valid ? "it was not better" : "it was not valid";
      const int layers = rep.padding_layers;
      const std::map<std::string, double> seconds = rep.seconds;  // every attempt's time
      std::vector<std::string> notes = rep.notes;
      mesh = std::move(unpadded->mesh);
      rep = std::move(unpadded->rep);
      rep.seconds = seconds;
      rep.notes = std::move(notes);
      rep.notes.push_back("below the quality goals with fewer than " + std::to_string(auto_layers) +
                          " padding layers; kept the best of those, with " + std::to_string(rep.padding_layers) +
                          " layer(s): the mesh with " + std::to_string(layers) + " padding layer(s) was not kept (" +
                          why + ")");
    } else {
      rep.notes.push_back("below the quality goals with fewer than " + std::to_string(auto_layers) +
                          " padding layers; kept the mesh with " + std::to_string(rep.padding_layers) +
                          " padding layer(s), which is better");
    }
  }
  return rep;
}

namespace internal {
/// Why a surface that needs loop simplification cannot be meshed as it is
/// (`Make_hex_mesh_options::fixed_surface`): an odd quad count
/// (`Error_kind::odd_quad_count`), nodes in only two quads, or quads that
/// are self-intersections of their loops (`Error_kind::cannot_mesh`).
/// `user_points`: the nodes in the caller's coordinates, for the message.
inline Error fixed_surface_obstacle(const Quad_surface& surface, const std::vector<Point_3d>& user_points,
                                    const Surface_stc& stc, const std::vector<int>& doublets,
                                    const std::string& pairs_note = std::string()) {
  const std::string prefix = "make_hex_mesh: cannot mesh the fixed surface: ";
  if (surface.quads.size() % 2 != 0)
    return Error(Error_kind::odd_quad_count, prefix + "the quad count is odd (" +
                                                 std::to_string(surface.quads.size()) +
                                                 "): no all-hex mesh has an odd number of boundary quads");
  if (!doublets.empty()) {
    const Point_3d& p = user_points[std::size_t(doublets.front())];
    return Error(Error_kind::cannot_mesh,
                 prefix + std::to_string(doublets.size()) + " node(s) are in only two quads (first: node " +
                     std::to_string(doublets.front()) + " at (" + std::to_string(p[0]) + ", " +
                     std::to_string(p[1]) + ", " + std::to_string(p[2]) +
                     ")); no hex mesh has such a boundary (the hexes on the two quads would share two edges)");
  }
  return Error(Error_kind::cannot_mesh, prefix + std::to_string(stc.self_intersection_quads.size()) +
                                            " quads are self-intersections of their loops, and weaving from "
                                            "self-intersecting loops is not implemented (section 7 of the paper)" +
                                            pairs_note);
}
}  // namespace internal

struct Make_hex_mesh_result;

/// \ingroup PkgWhiskerWeavingRef
/// The stages of `make_hex_mesh()`, in order (`Pipeline_event`)
enum class Pipeline_stage {
  surface,  ///< loop simplification (`simplify_loops()`)
  weave,    ///< the weave (`weave()`)
  finish    ///< resolution, padding, improvement (`finish_hex_mesh()`)
};

/// \ingroup PkgWhiskerWeavingRef
/// What `Make_hex_mesh_options::on_stage` receives: a stage begins
/// (`done` false) or ends (`done` true).
struct Pipeline_event {
  Pipeline_stage stage;  ///< the stage
  bool done;             ///< false: the stage begins; true: it ended
  /// the result so far: after the surface stage `simplify`, after the weave
  /// `weave`, `degeneracies` and `mesh` (the woven complex, also when the
  /// weave is incomplete), after the finish `finish` and `mesh`; `seconds`
  /// holds the time of the stages ended
  const Make_hex_mesh_result& result;
  /// the surface as the stage sees it, in the pipeline's unit frame
  /// (`unit_frame()`): after the surface stage, the modified surface
  const Quad_surface& surface;
};

/// \ingroup PkgWhiskerWeavingRef
/// Options of `make_hex_mesh()`.
struct Make_hex_mesh_options {
  /// never modify the surface: fail when its quad count is odd
  /// (`Error_kind::odd_quad_count`) or when a node is in only two quads
  /// (`Error_kind::cannot_mesh`); a surface whose loops self-intersect is
  /// meshed through the layer of paired elements (`fixed_surface_pairs`)
  bool fixed_surface = false;
  /// with `fixed_surface`, when loops self-intersect: put the layer of
  /// paired elements on the surface (paired_elements.h) and weave its
  /// front, whose loops are simple (`Mesh_route::paired_elements`); false:
  /// fail with `Error_kind::cannot_mesh` instead
  bool fixed_surface_pairs = true;
  /// the paired-element route is taken only for surfaces of at most this
  /// many quads (0: any): on real parts (about 1000 quads) it takes tens of
  /// minutes and does not give valid meshes yet (benchmark/Whisker_weaving/
  /// fixed_surface.md), so a larger surface is refused at once instead
  std::size_t paired_elements_max_quads = 256;
  /// options of the weave
  Weave_options weave;
  /// options of loop simplification
  Simplify_options simplify;
  /// options of the stages after the weave (padding, progress, ...)
  Finish_options finish;
  /// the stage visitor: called when a stage begins and when it ends (a
  /// stage with nothing to do is not begun: the surface stage begins only
  /// when the surface must be modified; it ends in every run that gets past
  /// the fixed-surface checks). A stage that fails has begun but does not
  /// end. The command-line program prints its progress lines and writes
  /// each section of its report here, so that the report of a run that
  /// fails later still has the stages that ended. Empty: not called.
  std::function<void(const Pipeline_event&)> on_stage;
};

/// \ingroup PkgWhiskerWeavingRef
/// One cut of a solid with through-holes (`make_hex_mesh_of_handlebody()`):
/// a loop of surface edges bounding a disc inside the solid, and the quad
/// disc on it, whose two copies are glued back into interior faces. For the
/// cut of a solid with a cavity into two balls, the annulus: its two loops
/// (on the outer shell and on the cavity's wall) together.
struct Cut_disc {
  std::size_t loop_edges = 0;     ///< edges of the loop (even; for an annulus: of both loops)
  std::size_t disc_quads = 0;     ///< quads of the disc (interior faces of the mesh)
  double loop_length = 0;         ///< length of the loop (unit frame: the surface's bounding box diagonal is 1)
  double disc_min_angle_deg = 0;  ///< smallest corner angle of the disc's quads as made
};

/// \ingroup PkgWhiskerWeavingRef
/// How `make_hex_mesh()` meshed a part (`Make_hex_mesh_result::route`).
enum class Mesh_route {
  weave,           ///< the weave of the surface (after loop simplification when the surface may change)
  paired_elements  ///< a fixed surface whose loops cross themselves: the paired-element layer, then the weave of its front
};

/// \ingroup PkgWhiskerWeavingRef
/// The name of a route as the report gives it ("weave", "paired_elements").
inline const char* to_string(Mesh_route r) { return r == Mesh_route::weave ? "weave" : "paired_elements"; }

/// \ingroup PkgWhiskerWeavingRef
/// The result of `make_hex_mesh()`.
struct Make_hex_mesh_result {
  Hex_mesh mesh;                 ///< the hex mesh; its boundary is the surface as modified by the call
  Simplify_report simplify;      ///< loop simplification (`modified == false` when it was not needed)
  Weave_report weave;            ///< the weave
  Degeneracy_report degeneracies;  ///< what the weave left for paper §5
  Finish_report finish;          ///< resolution, padding, improvement
  Quality_report quality;        ///< scaled Jacobians of `mesh`
  Validity_report validity;      ///< `check_hex_mesh(mesh, &surface)`: `validity.valid` says whether the mesh is usable
  /// wall-clock seconds per stage: simplify (when it ran), weave, and the
  /// stages of `finish_hex_mesh()` (`Finish_report::seconds`)
  std::map<std::string, double> seconds;
  /// the discs along which a solid with through-holes was cut
  /// (`make_hex_mesh_of_handlebody()`), or the annulus of a solid with a
  /// cavity; empty for a ball
  std::vector<Cut_disc> cuts;
  /// which route meshed the part; with `Mesh_route::paired_elements`,
  /// `weave` and `degeneracies` are those of the front's weave
  Mesh_route route = Mesh_route::weave;
  /// the layer of paired elements (`Mesh_route::paired_elements`; zero otherwise)
  Paired_elements_report paired;
};

namespace internal {
/// A fixed ball meshed through the layer of paired elements
/// (`paired_mesh_of_ball()`): `mesh` has the ball's nodes first, node for
/// node, and its boundary is the ball.
struct Paired_ball {
  Hex_mesh mesh;
  Weave_report weave;                ///< the weave of the layer's front
  Degeneracy_report degeneracies;    ///< what that weave left for §5
  Paired_elements_report paired;     ///< the layer
};

/// The layer of paired elements on the fixed `ball` (unit frame, loops
/// crossing themselves; paired_elements.h), the weave of its front with
/// `policy`, and §5 on that weave against the front (so that its boundary is
/// the front node for node), joined to the layer. `what` names the ball in
/// the messages. `on_weave(false)` / `on_weave(true)` are called before and
/// after the weave, with `out` holding the weave's mesh after it.
template <class WeavingPolicy, class Visitor, class On_weave>
Status paired_mesh_of_ball(const Quad_surface& ball, const std::string& what, const WeavingPolicy& policy,
                           const Make_hex_mesh_options& options, Visitor& visitor, const On_weave& on_weave,
                           Paired_ball& out, std::map<std::string, double>& seconds) {
  const std::string prefix = "cannot mesh the fixed surface of " + what + ": ";
  double t = mhm_now();
  Result<Paired_layer> built = paired_layer(ball);
  if (!built) return Error(built.error().kind, prefix + built.error().message);
  Paired_layer& layer = built.value();
  out.paired.pairs = layer.pairs;
  out.paired.construction_hexes = layer.mesh.hexes.size();
  out.paired.front_quads = layer.front.quads.size();
  const Surface_stc front_stc = compute_surface_stc(layer.front);
  out.paired.front_loops = front_stc.loops.size();
  if (!front_stc.self_intersection_quads.empty())  // the construction guarantees simple loops
    return Error(Error_kind::internal, prefix + "the front of the paired-element layer has " +
                                           std::to_string(front_stc.self_intersection_quads.size()) +
                                           " self-intersection quads");
  seconds["paired_layer"] += mhm_now() - t;

  t = mhm_now();
  on_weave(false);
  Weave_result w = weave(layer.front, policy, options.weave, visitor);
  out.weave = w.report;
  out.degeneracies = w.degeneracies;
  out.mesh = w.mesh;  // what the stage visitor sees: the front's weave
  seconds["weave"] += mhm_now() - t;
  on_weave(true);
  if (!w.report.complete)
    return Error(Error_kind::cannot_mesh,
                 prefix + "the weave of the paired-element layer's front did not complete: " + w.report.message);

  // §5 on the front's weave, against the front
  t = mhm_now();
  if (w.degeneracies.total() > 0) {
    Resolve_options ro;
    ro.surface_node_map = &w.surface_node_map;
    ro.max_pillows = options.finish.max_pillows;
    ro.progress = options.finish.progress;
    Result<Resolve_report> res = resolve_degeneracies(w.mesh, layer.front, ro);
    if (!res) return Error(Error_kind::cannot_mesh, prefix + "resolving the degeneracies of the front's weave: " +
                                                        res.error().message);
  }
  const Validity_report inner = check_hex_mesh(w.mesh, &layer.front, true);
  if (!inner.valid)
    return Error(Error_kind::cannot_mesh,
                 prefix + "the weave of the paired-element layer's front is not a valid hex mesh of it after "
                          "paper section 5 (" +
                     (inner.problems.empty() ? std::string("invalid") : inner.problems.front()) + ")");
  Result<std::vector<int>> fmap = surface_node_map(w.mesh, layer.front);
  if (!fmap) return Error(Error_kind::internal, prefix + fmap.error().message);
  out.paired.inner_hexes = w.mesh.hexes.size();
  seconds["resolve"] += mhm_now() - t;

  // the layer (its nodes, the ball's first) and the inner mesh
  Hex_mesh& M = layer.mesh;
  tag_new_hexes(M, Hex_origin::paired_layer);
  std::vector<int> to_mesh(w.mesh.points.size(), -1);
  for (std::size_t i = 0; i < layer.front.points.size(); ++i)
    to_mesh[std::size_t(fmap.value()[i])] = layer.front_to_mesh[i];
  for (std::size_t j = 0; j < to_mesh.size(); ++j)
    if (to_mesh[j] < 0) {
      to_mesh[j] = int(M.points.size());
      M.points.push_back(w.mesh.points[j]);
    }
  for (const auto& h : w.mesh.hexes) {
    std::array<int, 8> g;
    for (int k = 0; k < 8; ++k) g[std::size_t(k)] = to_mesh[std::size_t(h[std::size_t(k)])];
    M.hexes.push_back(g);
  }
  tag_new_hexes(M, Hex_origin::weave);
  M.on_surface.assign(M.points.size(), 0);
  for (std::size_t v = 0; v < ball.points.size(); ++v) M.on_surface[v] = 1;
  out.mesh = std::move(M);
  return Status();
}

/// true when a fixed `ball` (`stc` its loops) needs the paired elements:
/// its loops cross themselves, and nothing else stops it (an even count, no
/// node in two quads), and `options` allow them (`fixed_surface_pairs`, the
/// size limit `paired_elements_max_quads`)
inline bool needs_paired_elements(const Quad_surface& ball, const Surface_stc& stc,
                                  const Make_hex_mesh_options& options) {
  return options.fixed_surface && options.fixed_surface_pairs && !stc.self_intersection_quads.empty() &&
         ball.quads.size() % 2 == 0 && doublet_nodes(ball).empty() &&
         (options.paired_elements_max_quads == 0 || ball.quads.size() <= options.paired_elements_max_quads);
}

/// `make_hex_mesh()` on a fixed `surface` (unit frame) whose loops cross
/// themselves: `paired_mesh_of_ball()`, then `finish_hex_mesh()` of the
/// whole against `surface`. Fills `r` (mesh, weave, degeneracies, finish,
/// seconds, route, paired); calls `event` for the weave and the start of
/// the finish.
template <class WeavingPolicy, class Visitor, class Event>
Status mhm_paired_route(const Quad_surface& surface, const WeavingPolicy& policy,
                        const Make_hex_mesh_options& options, Visitor& visitor, Make_hex_mesh_result& r,
                        const Event& event) {
  r.route = Mesh_route::paired_elements;
  Paired_ball b;
  const Status st = paired_mesh_of_ball(
      surface, "the part", policy, options, visitor,
      [&](bool done) {
        if (done) {
          r.weave = b.weave;
          r.degeneracies = b.degeneracies;
          r.mesh = b.mesh;
          r.paired = b.paired;
        }
        event(Pipeline_stage::weave, done);
      },
      b, r.seconds);
  r.paired = b.paired;
  if (!st.ok()) return Error(st.kind, "make_hex_mesh: " + st.message);
  std::vector<int> identity(surface.points.size());
  for (std::size_t v = 0; v < identity.size(); ++v) identity[v] = int(v);
  event(Pipeline_stage::finish, false);
  r.mesh = std::move(b.mesh);
  // the front weave's degeneracies decide the automatic padding, as after
  // the weave of a ball (resolving again finds none left)
  r.finish = finish_hex_mesh(r.mesh, surface, b.degeneracies, identity, options.finish);
  for (const auto& kv : r.finish.seconds) r.seconds[kv.first] += kv.second;
  return Status();
}
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// The whole pipeline on a validated, outward-oriented closed genus-0 quad
/// surface (`validate_surface()`'s result): loop simplification when the
/// loops self-intersect, the quad count is odd or a node is in two quads
/// only (`surface` is modified in place: the mesh conforms to the modified
/// surface), the weave with `policy`, then `finish_hex_mesh()`, the quality
/// and a full validity check. Everything is computed in the surface's unit
/// frame (`unit_frame()`), so the mesh does not depend on the units or the
/// position of the part; the mesh and `surface` come back in the caller's
/// coordinates, the input's nodes bit for bit. The quality and validity are
/// those of the unit-frame mesh (scale free: no degenerate-size sentinel on
/// a part of 1e-15 units).
///
/// Returns an error when the surface cannot be meshed in the requested mode
/// (`fixed_surface`), when loop simplification fails, or when the weave does
/// not complete. A result is returned otherwise; look at
/// `result.validity.valid` before using the mesh (a degeneracy the §5
/// pillows cannot remove or a hex left inverted makes it invalid).
///
/// \tparam WeavingPolicy a model of `WeavingPolicy` (`Default_weaving_policy`, `Null_weaving_policy`, ...)
/// \tparam Visitor a model of `WeaveVisitor` (every member optional; `Weave_visitor_base` is one)
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> make_hex_mesh(Quad_surface& surface, const WeavingPolicy& policy,
                                           const Make_hex_mesh_options& options, Visitor& visitor) {
  Make_hex_mesh_result r;
  // The pipeline computes in the surface's unit frame (coordinate_frame.h):
  // the result does not depend on the units or the position of the part.
  // `surface` and the mesh are given back in the user's coordinates, the
  // input's nodes bit for bit; quality and validity are measured before.
  const std::vector<Point_3d> original = surface.points;
  const Coordinate_frame frame = unit_frame(surface);
  to_internal(surface, frame);
  auto give_back = [&](Hex_mesh* mesh) { to_user(surface, mesh, frame, original); };
  auto event = [&](Pipeline_stage stage, bool done) {
    if (options.on_stage) options.on_stage(Pipeline_event{stage, done, r, surface});
  };
  double t = internal::mhm_now();
  const Surface_stc stc = compute_surface_stc(surface);
  const std::vector<int> doublets = doublet_nodes(surface);
  const bool odd = surface.quads.size() % 2 != 0;
  // a fixed surface whose only obstacle is loops crossing themselves
  if (internal::needs_paired_elements(surface, stc, options)) {
    event(Pipeline_stage::surface, true);
    const Status st = internal::mhm_paired_route(surface, policy, options, visitor, r, event);
    if (!st.ok()) {
      give_back(nullptr);
      return st;
    }
    r.quality = compute_quality(r.mesh);
    r.validity = check_hex_mesh(r.mesh, &surface, false);
    event(Pipeline_stage::finish, true);
    give_back(&r.mesh);
    return r;
  }
  if (!stc.self_intersection_quads.empty() || odd || !doublets.empty()) {
    if (options.fixed_surface) {
      const std::string note =
          options.fixed_surface_pairs && options.paired_elements_max_quads > 0 &&
                  surface.quads.size() > options.paired_elements_max_quads
              ? "; the layer of paired elements, which meshes such surfaces with them kept, is tried only up to " +
                    std::to_string(options.paired_elements_max_quads) + " quads (this surface has " +
                    std::to_string(surface.quads.size()) + ")"
              : std::string();
      const Error e = internal::fixed_surface_obstacle(surface, original, stc, doublets, note);
      give_back(nullptr);
      return e;
    }
    event(Pipeline_stage::surface, false);
    Result<Simplify_report> s = simplify_loops(surface, options.simplify);
    if (!s) {
      give_back(nullptr);
      return s.error();
    }
    r.simplify = s.value();
    r.seconds["simplify"] = internal::mhm_now() - t;
  }
  event(Pipeline_stage::surface, true);
  t = internal::mhm_now();
  event(Pipeline_stage::weave, false);
  Weave_result w = weave(surface, policy, options.weave, visitor);
  r.weave = w.report;
  r.degeneracies = w.degeneracies;
  r.mesh = std::move(w.mesh);
  r.seconds["weave"] = internal::mhm_now() - t;
  event(Pipeline_stage::weave, true);
  if (!w.report.complete) {
    give_back(nullptr);
    return Error(Error_kind::cannot_mesh, "make_hex_mesh: the weave did not complete: " + w.report.message);
  }
  event(Pipeline_stage::finish, false);
  r.finish = finish_hex_mesh(r.mesh, surface, w.degeneracies, w.surface_node_map, options.finish);
  for (const auto& kv : r.finish.seconds) r.seconds[kv.first] += kv.second;
  r.quality = compute_quality(r.mesh);
  r.validity = check_hex_mesh(r.mesh, &surface, false);
  event(Pipeline_stage::finish, true);
  give_back(&r.mesh);
  return r;
}

/// \ingroup PkgWhiskerWeavingRef
/// `make_hex_mesh()` with the default policy, options and no visitor.
inline Result<Make_hex_mesh_result> make_hex_mesh(Quad_surface& surface,
                                                  const Make_hex_mesh_options& options = {}) {
  Weave_visitor_base v;
  return make_hex_mesh(surface, Default_weaving_policy(), options, v);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
