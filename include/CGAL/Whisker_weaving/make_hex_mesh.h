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

/// \ingroup PkgWhiskerWeavingRef
/// Options of `finish_hex_mesh()`.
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
  /// `goal_sj_min`), mean). Costs a second attempt on such parts (l_bracket:
  /// 0.246 / 0.681 with 2 layers, 0.247 / 0.705 with 3;
  /// benchmark/Whisker_weaving/quality.md)
  bool retry_below_goals = true;
  /// see `retry_below_goals`
  double goal_sj_min = 0.2;
  /// see `retry_below_goals`
  double goal_sj_mean = 0.7;
  /// at most this many pillows in the §5 resolution (bounds its one-by-one pass)
  std::size_t max_pillows = 200;
  /// interior edges shared by more hexes than this are split before smoothing
  std::size_t max_edge_valence = 10;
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
  /// padding layers inserted (in the last attempt)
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
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Turns the hex complex `mesh` woven inside `surface` (`weave()`'s mesh,
/// its `degeneracies` and `surface_node_map`) into a hex mesh whose boundary
/// is `surface`, with its interior nodes placed so that, when possible, no
/// hex is inverted. Boundary nodes never move. In order:
///  1. `resolve_degeneracies()` (paper §5) when the weave left degeneracies;
///  2. padding (`boundary_layer()`, `Finish_options::padding` layers);
///  3. interior edges shared by more than 10 hexes are split
///     (`split_high_valence_edges()`), then `smooth()` (by default twice
///     from the weave's placement, with and without unguarded sweeps first,
///     when the guarded one leaves hexes inverted: see
///     `Finish_options::plain_sweeps`) and `untangle()`;
///  4. while hexes stay inverted: more edge splits near them (valence 10,
///     8, 6), a harder untangling pass (only around them, `untangle_near()`,
///     when they are at most 50), then up to two pillows around the
///     inverted hexes and their face neighbours (`pillow_inverted_hexes()`),
///     each untangled around the new sheet first; after such a local repair,
///     `optimize_quality()` on the whole mesh;
///  5. a guarded smoothing that never lowers the minimum (polish);
///  6. with automatic padding, if hexes are still inverted, steps 2-5 again
///     from the resolved mesh with one more layer, then with one layer fewer
///     than the automatic count; when none leaves every hex valid, the
///     attempt with the fewest inverted hexes is kept (a note says so).
///
/// \pre `mesh` is a complete weave of `surface` (`Weave_report::complete`);
/// `degeneracies` and `surface_node_map` are the weave's.
///
/// The result may still be invalid (a degeneracy §5 could not remove, a hex
/// left inverted): check it with `check_hex_mesh(mesh, &surface)`.
inline Finish_report finish_hex_mesh(Hex_mesh& mesh, const Quad_surface& surface, const Degeneracy_report& degeneracies,
                                     const std::vector<int>& surface_node_map, const Finish_options& options = {}) {
  using internal::mhm_now;
  Finish_report rep;
  auto say = [&](const char* fmt, auto... xs) {
    if (!options.progress) return;
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, xs...);
    options.progress(buf);
  };
  double t = mhm_now();
  // `mesh.origin`: what it does not cover is the weave's; each stage below
  // tags the hexes it appends (every stage appends, none reorders)
  internal::tag_new_hexes(mesh, Hex_origin::weave);
  // ---------------------------------------------------------------- resolve (paper section 5)
  if (degeneracies.total() > 0) {
    say("resolving %zu degeneracies\n", degeneracies.total());
    Resolve_options ro;
    ro.surface_node_map = &surface_node_map;
    ro.max_pillows = options.max_pillows;
    ro.progress = options.progress;
    Result<Resolve_report> res = resolve_degeneracies(mesh, surface, ro);
    internal::tag_new_hexes(mesh, Hex_origin::resolution_pillow);
    if (res) {
      rep.resolve = res.value();
      rep.resolved = true;
    } else {
      rep.notes.push_back("resolving degeneracies failed: " + res.error().message);
    }
    rep.seconds["resolve"] = mhm_now() - t;
  }
  say("  %zu hexes\n", mesh.hexes.size());

  // ---------------------------------------------------------------- padding
  // Sheets parallel to the surface (the boundary layer of pillow.h, once per
  // layer): the hexes on the surface then no longer touch the high-valence
  // nodes of the weave, and the smoother has room between the two
  // (benchmark/quality.md). Auto pads only a complex that needed §5
  // resolution: a weave without degeneracies (a box) is already regular,
  // and a layer would only add hexes of sj <= 0.58 at its 90-degree corners.
  // Two layers by default: the second raises the mean scaled Jacobian of
  // every non-box corpus part (bent_pipe 0.678 -> 0.711, cylinder 0.707 ->
  // 0.738) and the minimum of some (cylinder 0.232 -> 0.251); a third adds
  // more hexes for less (bent_pipe and l_bracket minima go down). When
  // hexes are still inverted at the end and the padding was chosen
  // automatically, the whole stage is done again from the resolved mesh
  // with one more layer (held-out parts: a blind pocket left 2 hexes
  // inverted with one layer and none with two).
  // Still inverted after that, one layer fewer than the automatic count is
  // tried last (small random surfaces: one of 300 was valid with one layer,
  // not with two or three).
  const int auto_layers = degeneracies.total() > 0 ? std::max(0, options.auto_padding_layers) : 0;
  std::vector<int> schedule;
  if (options.padding >= 0) {
    schedule = {options.padding};
  } else {
    schedule = {auto_layers, auto_layers + 1};
    if (auto_layers > 0) schedule.push_back(auto_layers - 1);
  }
  const bool goal_retry = options.padding < 0 && auto_layers > 0 && options.retry_below_goals;
  int attempts = int(schedule.size());
  const Hex_mesh resolved_mesh = attempts > 1 || goal_retry ? mesh : Hex_mesh();
  // the first attempt's valid mesh, while the one with a layer more runs
  // (`retry_below_goals`)
  struct Below_goals {
    Hex_mesh mesh;
    Finish_report rep;
    std::pair<double, double> key;  // goal_key of mesh
  };
  std::unique_ptr<Below_goals> below_goals;
  auto goal_key = [&](const Quality_report& q) {
    return std::make_pair((std::min)(q.sj_min, options.goal_sj_min), q.sj_mean);
  };
  // when no attempt succeeds, the one that left the fewest hexes inverted is
  // returned (not merely the last one tried; the first of equals)
  struct Attempt {
    int index;
    Hex_mesh mesh;
    int padding_layers;
    std::size_t padding_hexes, edge_splits, inverted_pillowed, inverted;
    int plain_sweeps;
    std::size_t inverted_after_guarded, inverted_after_plain;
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
    {
      t = mhm_now();
      const std::size_t before = mesh.hexes.size();
      int layers = 0;
      for (; layers < wanted; ++layers) {
        const Status st = boundary_layer(mesh);
        internal::tag_new_hexes(mesh, Hex_origin::padding);
        if (!st.ok()) {
          rep.notes.push_back("padding layer " + std::to_string(layers + 1) + " failed: " + st.message);
          break;
        }
      }
      rep.padding_layers = layers;
      rep.padding_hexes = mesh.hexes.size() - before;
      if (layers) {
        say("padding: %d layer%s, %zu hexes\n", layers, layers > 1 ? "s" : "", mesh.hexes.size());
        rep.seconds["padding"] += mhm_now() - t;
      }
    }

    // ---------------------------------------------------------------- place & improve
    t = mhm_now();
    rep.topology_valid = check_hex_mesh(mesh, &surface, true).valid;
    double split_seconds = 0;
    if (rep.topology_valid) {
      // Interior edges shared by more than 10 hexes (the weave makes some
      // where many sheets meet) are split first: their hexes would share the
      // edge's 360 degrees in thin wedges (box_holes: sj min 0.14 -> 0.20).
      {
        Edge_split_options eo;
        eo.max_valence = options.max_edge_valence;
        eo.max_splits = 200;
        eo.progress = options.progress;
        const Edge_split_report es = split_high_valence_edges(mesh, eo);
        internal::tag_new_hexes(mesh, Hex_origin::edge_split);
        rep.edge_splits += es.splits;
        if (es.splits) say("split %zu interior edges of valence up to %zu\n", es.splits, es.max_valence_before);
        split_seconds += mhm_now() - t;
        t = mhm_now();
      }
      say("smoothing and untangling\n");
      // the smoothing before each untangling, with the progress lines
      Smooth_options plain;
      plain.progress = options.progress;
      plain.threads = options.threads;
      {
        // The first one starts from the weave's placement, which on a large
        // part leaves nodes many edge lengths from their neighbours and a
        // third of the hexes inverted or more (a 48k-quad sphere: 168k of
        // 738k hexes still inverted after the guarded sweeps, and untangle()
        // made no headway on them). Unguarded sweeps first bring the nodes
        // near a harmonic placement (24.6k-quad sphere: 42,577 inverted hexes
        // after the guarded sweeps alone, 636 with 200 unguarded ones first);
        // on small parts either placement may be the less tangled one, so
        // the automatic mode smooths both ways and keeps the better.
        rep.plain_sweeps = 0;
        rep.inverted_after_guarded = rep.inverted_after_plain = 0;
        Smooth_options first = plain;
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
            say("first smoothing: %zu hexes inverted without unguarded sweeps, %zu with %d: keeping %s\n",
                guarded, swept, options.auto_plain_sweeps, swept < guarded ? "the sweeps" : "the guarded smoothing");
          }
        }
      }
      rep.seconds["smooth"] += mhm_now() - t;
      t = mhm_now();
      // a harder untangling pass: tighter L-BFGS convergence and more
      // worst-element passes
      Untangle_options hard;
      hard.lbfgs_delta = 1e-6;
      hard.max_lbfgs_iterations = 300;
      hard.max_outer_iterations = 60;
      hard.worst_passes = 30;
      hard.worst_threshold = 0.5;
      hard.progress = options.progress;
      hard.threads = options.threads;
      // the default untangling, with the progress lines
      Untangle_options usual;
      usual.progress = options.progress;
      usual.threads = options.threads;
      // true while the last repair was a local one (the global quality
      // optimisation of untangle() has then not run on the result)
      bool fixed_locally = false;
      constexpr std::size_t few_inverted = 50;
      constexpr int local_rings = 3;
      // The harder pass when hexes are still inverted (not when only the
      // minimum is low: on a valid mesh it re-runs the untangling energy and
      // moves away from the quality optimum). For a few hexes, only around
      // them (`untangle_near()`, 3 node rings): the global pass costs the
      // whole mesh and, on the parts measured, never repaired what the local
      // one left (benchmark/untangle.md); what stays inverted goes to the
      // edge splits and pillows below.
      auto untangle_hard_if_needed = [&](Untangle_report ur) {
        if (ur.inverted_after > 0 && ur.inverted_after <= few_inverted) {
          untangle_near(mesh, inverted_hexes(mesh), local_rings, hard);
          ur.inverted_after = inverted_hexes(mesh).size();
          fixed_locally = ur.inverted_after == 0;
          return ur;
        }
        if (ur.inverted_after > 0) {
          ur = untangle(mesh, hard);
          fixed_locally = false;
        }
        return ur;
      };
      Untangle_report ur = untangle(mesh, usual);
      // Hexes still inverted on an interior edge shared by many hexes: no
      // motion of the nodes may find a position for them (the hexes share the
      // edge's 360 degrees). Split such edges (a pillow through each) and
      // untangle again; the harder untangling pass comes after, for what is
      // left (it takes long on a mesh that cannot be untangled).
      const bool splittable = ur.inverted_after > 0 && max_interior_edge_valence(mesh, inverted_hexes(mesh)) >
                                                           Edge_split_options().max_valence;
      if (!splittable) ur = untangle_hard_if_needed(ur);
      rep.seconds["untangle"] += mhm_now() - t;
      t = mhm_now();
      for (int round = 0; round < 3 && ur.inverted_after > 0; ++round) {
        Edge_split_options eo;
        // edges above valence 10 first; lower the bar when that was not enough
        eo.max_valence = std::max<std::size_t>(eo.max_valence - std::size_t(2 * round), 6);
        eo.near_hexes = inverted_hexes(mesh);
        eo.progress = options.progress;
        Edge_split_report es = split_high_valence_edges(mesh, eo);
        internal::tag_new_hexes(mesh, Hex_origin::edge_split);
        if (es.splits == 0) {
          // every split was refused (it would have broken the mesh): the
          // harder pass, skipped above in the hope of a split, runs now
          if (round == 0 && splittable) ur = untangle_hard_if_needed(ur);
          break;
        }
        rep.edge_splits += es.splits;
        say("  %zu inverted hexes: split %zu interior edges of valence up to %zu, untangling again\n",
            eo.near_hexes.size(), es.splits, es.max_valence_before);
        smooth(mesh, plain);
        ur = untangle_hard_if_needed(untangle(mesh, usual));
      }
      split_seconds += mhm_now() - t;  // the second round's untangling included
      if (split_seconds > 0 && rep.edge_splits) rep.seconds["edge_split"] += split_seconds;
      // Hexes inverted still: a configuration no node motion repairs (a
      // held-out part kept one corner at -1e-7 with all its nodes free).
      // A pillow around them and their face neighbours gives their nodes
      // copies; then untangle again.
      t = mhm_now();
      for (int round = 0; round < 2 && ur.inverted_after > 0; ++round) {
        const Hex_mesh before = mesh;
        const std::size_t hexes_before = mesh.hexes.size();
        const std::size_t n = pillow_inverted_hexes(mesh);
        internal::tag_new_hexes(mesh, Hex_origin::inverted_pillow);
        if (n == 0 || !check_hex_mesh(mesh, &surface, true).valid) {
          if (n > 0)
            rep.notes.push_back("the pillow around " + std::to_string(ur.inverted_after) +
                                " inverted hexes and their face neighbours (" + std::to_string(n) +
                                " hexes) made the topology invalid; undone");
          mesh = before;
          break;
        }
        rep.inverted_pillowed += n;
        say("  %zu inverted hexes: pillowed them with their face neighbours (%zu hexes), untangling again\n",
            ur.inverted_after, n);
        // the rest of the mesh is untangled already: first around the new sheet only
        std::vector<int> sheet;
        for (std::size_t h = hexes_before; h < mesh.hexes.size(); ++h) sheet.push_back(static_cast<int>(h));
        untangle_near(mesh, sheet, local_rings, usual);
        std::size_t left = inverted_hexes(mesh).size();
        if (left > 0) {
          untangle_near(mesh, sheet, local_rings, hard);
          left = inverted_hexes(mesh).size();
        }
        if (left == 0) {
          ur.inverted_after = 0;
          fixed_locally = true;
        } else {
          ur = untangle_hard_if_needed(untangle(mesh, usual));
        }
      }
      if (rep.inverted_pillowed) rep.seconds["inverted_pillows"] += mhm_now() - t;
      // after a local repair, the global quality optimisation that untangle()
      // runs on a mesh it leaves valid
      if (fixed_locally && inverted_hexes(mesh).empty()) {
        t = mhm_now();
        Quality_optimize_options qo;
        qo.progress = options.progress;
        qo.threads = options.threads;
        optimize_quality(mesh, qo);
        rep.seconds["untangle"] += mhm_now() - t;
      }
      // polish: guarded smoothing (never inverts a hex, never lowers the minimum)
      t = mhm_now();
      Smooth_options polish;
      polish.iterations = 200;
      polish.optimize_passes = 6;
      polish.optimize_threshold = 0.9;
      polish.progress = options.progress;
      polish.threads = options.threads;
      say("polishing\n");
      smooth(mesh, polish);
      rep.seconds["polish"] += mhm_now() - t;
    }
    if (!rep.topology_valid) break;
    const std::size_t left = inverted_hexes(mesh).size();
    if (left == 0 && goal_retry) {
      const Quality_report q = compute_quality(mesh);
      if (attempt == 0 && (q.sj_min < options.goal_sj_min || q.sj_mean <= options.goal_sj_mean)) {
        say("  scaled Jacobian min %.3f, mean %.3f with %d padding layer%s, below the goals (%.2f, %.2f): again "
            "from the resolved mesh with %d, keeping the better\n",
            q.sj_min, q.sj_mean, wanted, wanted == 1 ? "" : "s", options.goal_sj_min, options.goal_sj_mean,
            wanted + 1);
        below_goals.reset(new Below_goals{mesh, rep, goal_key(q)});
        schedule = {wanted, wanted + 1};
        attempts = 2;
        continue;
      }
    }
    if (left == 0 || attempts == 1) break;
    if (!best || left < best->inverted)
      best.reset(new Attempt{attempt, mesh, rep.padding_layers, rep.padding_hexes, rep.edge_splits,
                             rep.inverted_pillowed, left, rep.plain_sweeps, rep.inverted_after_guarded,
                             rep.inverted_after_plain});
    if (attempt + 1 >= attempts) break;
    say("  %zu hexes still inverted with %d padding layer%s: again from the resolved mesh with %d\n", left, wanted,
        wanted == 1 ? "" : "s", schedule[std::size_t(attempt) + 1]);
  }
  if (below_goals) {
    // the attempt with one layer more ran: keep it only when valid and better
    const bool valid_now = rep.topology_valid && inverted_hexes(mesh).empty();
    if (!valid_now || !(goal_key(compute_quality(mesh)) > below_goals->key)) {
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
    return rep;
  }
  if (best && best->index != last_attempt &&
      (!rep.topology_valid || inverted_hexes(mesh).size() >= best->inverted)) {
    mesh = std::move(best->mesh);
    rep.topology_valid = true;
    rep.padding_layers = best->padding_layers;
    rep.padding_hexes = best->padding_hexes;
    rep.edge_splits = best->edge_splits;
    rep.inverted_pillowed = best->inverted_pillowed;
    rep.plain_sweeps = best->plain_sweeps;
    rep.inverted_after_guarded = best->inverted_after_guarded;
    rep.inverted_after_plain = best->inverted_after_plain;
    rep.notes.push_back("no padding count left every hex valid; kept the mesh with " +
                        std::to_string(best->padding_layers) + " layer(s), which has the fewest inverted hexes (" +
                        std::to_string(best->inverted) + ")");
  }
  return rep;
}

/// \ingroup PkgWhiskerWeavingRef
/// Options of `make_hex_mesh()`.
struct Make_hex_mesh_options {
  /// never modify the surface: fail (`Error_kind::cannot_mesh`) when its
  /// loops self-intersect, its quad count is odd, or a node is in only two quads
  bool fixed_surface = false;
  /// options of the weave
  Weave_options weave;
  /// options of loop simplification
  Simplify_options simplify;
  /// options of the stages after the weave (padding, progress, ...)
  Finish_options finish;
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
/// The result of `make_hex_mesh()`.
struct Make_hex_mesh_result {
  Hex_mesh mesh;                 ///< the hex mesh; its boundary is the surface as modified by the call
  Simplify_report simplify;      ///< loop simplification (`modified == false` when it was not needed)
  Weave_report weave;            ///< the weave
  Degeneracy_report degeneracies;  ///< what the weave left for paper §5
  Finish_report finish;          ///< resolution, padding, improvement
  Quality_report quality;        ///< scaled Jacobians of `mesh`
  Validity_report validity;      ///< `check_hex_mesh(mesh, &surface)`: `validity.valid` says whether the mesh is usable
  /// the discs along which a solid with through-holes was cut
  /// (`make_hex_mesh_of_handlebody()`), or the annulus of a solid with a
  /// cavity; empty for a ball
  std::vector<Cut_disc> cuts;
};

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
  const Surface_stc stc = compute_surface_stc(surface);
  const std::vector<int> doublets = doublet_nodes(surface);
  const bool odd = surface.quads.size() % 2 != 0;
  if (!stc.self_intersection_quads.empty() || odd || !doublets.empty()) {
    if (options.fixed_surface) {
      std::string why = odd ? "the quad count is odd (" + std::to_string(surface.quads.size()) + ")"
                      : !doublets.empty()
                          ? std::to_string(doublets.size()) + " node(s) are in only two quads (first: node " +
                                std::to_string(doublets.front()) + ")"
                          : std::to_string(stc.self_intersection_quads.size()) +
                                " quads are self-intersections of their loops (weaving from self-intersecting "
                                "loops, paper section 7, is not implemented)";
      give_back(nullptr);
      return Error(Error_kind::cannot_mesh, "make_hex_mesh: cannot mesh the fixed surface: " + why);
    }
    Result<Simplify_report> s = simplify_loops(surface, options.simplify);
    if (!s) {
      give_back(nullptr);
      return s.error();
    }
    r.simplify = s.value();
  }
  Weave_result w = weave(surface, policy, options.weave, visitor);
  r.weave = w.report;
  r.degeneracies = w.degeneracies;
  if (!w.report.complete) {
    give_back(nullptr);
    return Error(Error_kind::cannot_mesh, "make_hex_mesh: the weave did not complete: " + w.report.message);
  }
  r.mesh = std::move(w.mesh);
  r.finish = finish_hex_mesh(r.mesh, surface, w.degeneracies, w.surface_node_map, options.finish);
  r.quality = compute_quality(r.mesh);
  r.validity = check_hex_mesh(r.mesh, &surface, false);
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
