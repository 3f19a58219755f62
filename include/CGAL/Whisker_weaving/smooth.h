// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_SMOOTH_H
#define CGAL_WHISKER_WEAVING_SMOOTH_H

/// \file smooth.h
/// Smoothing of the interior nodes of a hex mesh with the surface fixed:
/// constrained Laplacian sweeps, then a local condition-number optimisation.
/// No move ever increases the number of inverted hexes around the node, so a
/// valid mesh stays valid.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/internal/hex_geometry.h>
#include <CGAL/Whisker_weaving/internal/progress.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Parameters of `smooth()`.
struct Smooth_options {
  /// unguarded Jacobi sweeps run first: every free node moves, all at once,
  /// to the average of its edge neighbours (a harmonic placement in the
  /// limit). They ignore the quality and may invert hexes: meant for a
  /// placement far from smooth, such as the weave's on a large part, where
  /// the guarded sweeps below are refused most of their moves. 0: none
  int plain_sweeps = 0;
  /// maximal number of Laplacian sweeps
  int iterations = 50;
  /// fraction of the way to the average of the edge neighbours moved per sweep
  double relaxation = 0.5;
  /// stop the sweeps once no node moved more than `tolerance` times the
  /// average edge length
  double tolerance = 1e-3;
  /// "smart" moves: also reject a move that lowers the minimum scaled
  /// Jacobian of the hexes around the node (so the global minimum never
  /// decreases); when false only moves that increase the number of inverted
  /// hexes around the node are rejected
  bool smart = true;
  /// on a mesh without inverted hex (at the call), also reject a move that
  /// lowers the sum of the scaled Jacobians of the hexes around the node, so
  /// that the mean scaled Jacobian never decreases either (used with `smart`)
  bool keep_mean = true;
  /// worker threads for the Laplacian sweeps and the local optimisation
  /// (<= 0: all hardware threads); the result does not depend on it
  int threads = 0;
  /// run the local condition-number optimisation after the sweeps
  bool optimize = true;
  /// sweeps of the local optimisation
  int optimize_passes = 2;
  /// the local optimisation only visits the nodes of hexes whose scaled
  /// Jacobian is below this value
  double optimize_threshold = 0.6;
  /// receives progress lines while the call runs (empty: silent): after a
  /// sweep, its number and the largest move; after a pass of the local
  /// optimisation, the nodes it moved. At most one line per
  /// `progress_interval_seconds`, none in the first interval
  std::function<void(const std::string&)> progress;
  /// see `progress`
  double progress_interval_seconds = 1.0;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `smooth()` did (scaled Jacobian: Verdict's definition; inverted:
/// scaled Jacobian not positive).
struct Smooth_report : Quality_change {
  /// unguarded sweeps done (`Smooth_options::plain_sweeps`)
  int plain_sweeps = 0;
  /// Laplacian sweeps done
  int iterations = 0;
  /// accepted Laplacian moves
  std::size_t moves_accepted = 0;
  /// rejected (would have inverted a hex) Laplacian moves
  std::size_t moves_rejected = 0;
  /// accepted moves of the local optimisation
  std::size_t optimize_moves = 0;
  /// nodes allowed to move: nodes of a hex that are not surface nodes
  std::size_t free_nodes = 0;
  /// wall-clock time of the call
  double seconds = 0;
  /// human readable summary (e.g. why nothing was done)
  std::string message;
};

namespace internal {
namespace hex_geometry {

/// Sum over the corners of the hexes around v of the condition number
/// |J| |J^-1| / 3 of the corner frame; +infinity if a corner is not positive.
inline double node_condition_energy(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v) {
  double s = 0;
  Vec3 q[8];
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    for (int c = 0; c < 8; ++c) {
      const double kappa = corner_condition_of(q, c);
      if (!std::isfinite(kappa)) return std::numeric_limits<double>::infinity();
      s += kappa;
    }
  }
  return s;
}

/// What the set-up stage of `smooth()` (`smooth_set_up()`) computes once:
/// the per-hex scaled Jacobians, the node -> hex and node -> edge neighbour
/// adjacencies, the nodes allowed to move and the length scale of the mesh.
struct Smooth_set_up {
  /// scaled Jacobian per hex: filled by the set-up, kept up to date by every
  /// move of the later stages
  std::vector<double> sj;
  Node_hex_adjacency adj;               ///< node -> incident hexes
  std::vector<std::size_t> free_nodes;  ///< non-surface nodes of a hex, in index order
  std::vector<std::size_t> eoff;        ///< edge neighbours of v: enb[eoff[v]..eoff[v+1])
  std::vector<int> enb;                 ///< see `eoff`
  double L = 0;                         ///< average edge length
};

/// Set-up stage of `smooth()`: measures the quality before the call (into
/// `rep`, the "after" fields too, for an early exit) and fills `s`. Returns
/// false, with `rep.free_nodes` = 0, when no node may move: the edge
/// neighbours and the edge length are then not computed.
inline bool smooth_set_up(const Hex_mesh& mesh, int T, Smooth_report& rep, Smooth_set_up& s) {
  {
    const Sj_stats st = sj_stats(mesh, T, &s.sj);
    rep.sj_min_before = st.min;
    rep.sj_mean_before = st.mean;
    rep.inverted_before = st.inverted;
  }
  rep.sj_min_after = rep.sj_min_before;
  rep.sj_mean_after = rep.sj_mean_before;
  rep.inverted_after = rep.inverted_before;

  const std::size_t N = mesh.points.size();
  s.adj = make_node_hex_adjacency(mesh);
  for (std::size_t i = 0; i < N; ++i)
    if (!mesh.is_surface_node(i) && s.adj.begin(i) != s.adj.end(i)) s.free_nodes.push_back(i);
  rep.free_nodes = s.free_nodes.size();
  if (s.free_nodes.empty()) return false;
  make_edge_neighbours(mesh, s.eoff, s.enb);
  s.L = average_edge_length(mesh);
  return true;
}

/// The stages of `smooth()` after its set-up, in the order the call runs
/// them: `plain_sweeps()`, `prepare_guarded_moves()`, `guarded_sweeps()`,
/// `local_optimisation()` (with `Smooth_options::optimize`) and
/// `report_after()`. They share the set-up, the acceptance rule of a move
/// and the bookkeeping that skips the nodes whose move is known to be refused.
struct Smoother : Smooth_set_up {
  Hex_mesh& mesh;
  const Smooth_options& opt;
  Smooth_report& rep;
  const int T;  ///< worker threads
  /// the progress lines of the call, from the end of the set-up on
  Progress_lines progress;
  /// the `keep_mean` acceptance rule is on: `Smooth_options::smart` and
  /// `keep_mean`, and no hex inverted at the call nor after the plain sweeps
  /// (set by `prepare_guarded_moves()`)
  bool keep_mean = false;
  /// the free nodes in classes whose nodes share no hex (set by `prepare_guarded_moves()`)
  std::vector<std::vector<std::size_t>> colours;
  /// a class of nodes runs on the threads from this size on
  std::size_t parallel_from = 0;
  // A node's move is decided from the positions of the nodes of its hexes
  // alone (and the cached scaled Jacobians of those hexes, which change only
  // with them): a node refused at some step is refused again until a node of
  // one of its hexes moves. Such nodes are skipped, with the same outcome (on
  // a smooth mesh most nodes are refused in every sweep). One step per visit
  // of a colour class; 0: never.
  std::size_t step_now = 0;
  std::vector<std::size_t> moved_at, refused_at;
  std::vector<char> refused_counted;  ///< the refusal was a rejected move (not a move too short to try)

  /// `set_up` as filled by `smooth_set_up()` (which returned true)
  Smoother(Smooth_set_up&& set_up, Hex_mesh& m, const Smooth_options& o, Smooth_report& r, int threads)
      : Smooth_set_up(std::move(set_up)),
        mesh(m),
        opt(o),
        rep(r),
        T(threads),
        progress(o.progress, o.progress_interval_seconds) {}

  /// the average of the edge neighbours of v (which has some)
  Vec3 edge_average(std::size_t v) const {
    Vec3 avg{{0, 0, 0}};
    for (std::size_t j = eoff[v]; j < eoff[v + 1]; ++j) avg = add(avg, mesh.points[static_cast<std::size_t>(enb[j])]);
    return scale(avg, 1.0 / static_cast<double>(eoff[v + 1] - eoff[v]));
  }

  /// Stage 1 (`Smooth_options::plain_sweeps`): unguarded Jacobi sweeps,
  /// every free node moved at once to the average of its edge neighbours
  /// (positions computed from the previous sweep's, on the threads, then
  /// written). They may invert hexes: the guarded stages work from there.
  void plain_sweeps() {
    if (opt.plain_sweeps <= 0) return;
    std::vector<Point_3d> next(free_nodes.size());
    for (int it = 0; it < opt.plain_sweeps; ++it) {
      parallel_chunks(free_nodes.size(), T, [&](std::size_t b, std::size_t e, int) {
        for (std::size_t k = b; k < e; ++k) {
          const std::size_t v = free_nodes[k];
          next[k] = eoff[v] == eoff[v + 1] ? mesh.points[v] : edge_average(v);
        }
      });
      for (std::size_t k = 0; k < free_nodes.size(); ++k) mesh.points[free_nodes[k]] = next[k];
      if (progress.due())
        progress.say("  smoothing: plain sweep %d of %d, %.0f s\n", it + 1, opt.plain_sweeps, progress.elapsed());
    }
    rep.plain_sweeps = opt.plain_sweeps;
  }

  /// Stage 2, between the plain and the guarded moves: the scaled Jacobian
  /// cache again when the plain sweeps moved the nodes, the `keep_mean`
  /// rule, the colour classes and the skipping bookkeeping.
  void prepare_guarded_moves() {
    const std::size_t N = mesh.points.size();
    // the cache again when the plain sweeps moved the nodes
    if (opt.plain_sweeps > 0) sj_stats(mesh, T, &sj);
    // no hex inverted at the call, nor after the plain sweeps
    keep_mean = opt.smart && opt.keep_mean && rep.inverted_before == 0 &&
                std::none_of(sj.begin(), sj.end(), [](double x) { return !(x > 0); });
    // colour the free nodes so that two nodes of a colour share no hex: the
    // nodes of one colour can then move concurrently, race-free
    std::vector<int> colour_scratch(N, -1);
    colours = independent_node_classes(mesh, adj, free_nodes, colour_scratch);
    parallel_from = node_items_per_thread * static_cast<std::size_t>(T);
    moved_at.assign(N, 0);
    refused_at.assign(N, 0);
    refused_counted.assign(N, 0);
  }

  /// (number of inverted incident hexes, min incident scaled Jacobian) from the cache
  std::pair<int, double> cached_quality(std::size_t v) const {
    std::pair<int, double> q{0, 2.0};
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j) {
      double x = sj[static_cast<std::size_t>(adj.hexes[j])];
      if (!(x > 0)) ++q.first;
      q.second = (std::min)(q.second, x);
    }
    return q;
  }
  /// sum of the incident scaled Jacobians of v, from the cache
  double cached_sum(std::size_t v) const {
    double s = 0;
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j) s += sj[static_cast<std::size_t>(adj.hexes[j])];
    return s;
  }
  /// refreshes the cached scaled Jacobians of the hexes around v (after v moved)
  void update_flags(std::size_t v) {
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j) {
      std::size_t h = static_cast<std::size_t>(adj.hexes[j]);
      sj[h] = hex_scaled_jacobian(mesh, h);
    }
  }
  /// `update_flags()` from the scaled Jacobians `at[j - adj.begin(v)]` of
  /// the hexes around v that `acceptable()` measured at v's position
  void update_flags(std::size_t v, const std::vector<double>& at) {
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j)
      sj[static_cast<std::size_t>(adj.hexes[j])] = at[j - adj.begin(v)];
  }
  /// Acceptance rule of a move of v, given the quality before the move
  /// (and, with keep_mean, the sum of the incident scaled Jacobians before).
  /// With `smart`, a refused move stops at the first hex that decides it
  /// (the count of inverted hexes only grows and the minimum only falls,
  /// hex by hex); an accepted one leaves the scaled Jacobians of the hexes
  /// around v in `at` (in adjacency order, for `update_flags()`) and sets
  /// `measured`. The answer is that of measuring every hex.
  bool acceptable(std::size_t v, std::pair<int, double> before, double sum_before, std::vector<double>& at,
                  bool& measured) const {
    measured = false;
    if (!opt.smart) return node_invalid_count(mesh, adj, v) <= before.first;
    const std::size_t b = adj.begin(v), e = adj.end(v);
    at.resize(e - b);
    int bad = 0;
    double mn = 2.0, sum = 0;
    Vec3 q[8];
    for (std::size_t k = b; k < e; ++k) {
      gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
      const double x = hex_scaled_jacobian(q);
      at[k - b] = x;
      if (!(x > 0)) ++bad;
      mn = (std::min)(mn, x);
      if (keep_mean) {  // bad == 0 && mn >= before.second && sum >= sum_before
        if (bad > 0 || !(mn >= before.second)) return false;
        sum += x;
      } else if (bad > before.first || (bad == before.first && !(mn >= before.second))) {
        return false;  // not (bad < before.first || (bad == before.first && mn >= before.second))
      }
    }
    measured = true;
    if (keep_mean) return sum >= sum_before;
    return bad < before.first || mn >= before.second;  // bad <= before.first here
  }
  /// no node of a hex of v moved after `step`
  bool unchanged_since(std::size_t v, std::size_t step) const {
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j)
      for (int u : mesh.hexes[static_cast<std::size_t>(adj.hexes[j])])
        if (moved_at[static_cast<std::size_t>(u)] > step) return false;
    return true;
  }

  /// The guarded move of node v of the colour class visited at `step`
  /// (thread t): towards the average of its edge neighbours by
  /// `relaxation`, tried at full, half and a quarter length, accepted by
  /// `acceptable()`. Counts it in tmax / tacc / trej and records the
  /// outcome for the skipping.
  void guarded_move(std::size_t v, std::size_t step, std::size_t t, std::vector<double>& tmax,
                    std::vector<std::size_t>& tacc, std::vector<std::size_t>& trej) {
    if (eoff[v] == eoff[v + 1]) return;
    if (refused_at[v] && unchanged_since(v, refused_at[v])) {
      if (refused_counted[v]) ++trej[t];
      return;
    }
    const Vec3 avg = edge_average(v);
    const Vec3 p0 = mesh.points[v];
    const Vec3 d = scale(sub(avg, p0), opt.relaxation);
    const double len = std::sqrt(norm2(d));
    if (len <= 1e-14 * (L > 0 ? L : 1.0)) {
      refused_at[v] = step;
      refused_counted[v] = 0;
      return;
    }
    const std::pair<int, double> q0 = cached_quality(v);
    const double s0 = keep_mean ? cached_sum(v) : 0.0;
    bool ok = false;
    double f = 1.0;
    thread_local std::vector<double> at;  // the incident scaled Jacobians measured by acceptable()
    for (int tr = 0; tr < 3 && !ok; ++tr, f *= 0.5) {
      mesh.points[v] = add(p0, scale(d, f));
      bool measured = false;
      if (acceptable(v, q0, s0, at, measured)) {
        ok = true;
        if (measured)
          update_flags(v, at);
        else
          update_flags(v);
        tmax[t] = (std::max)(tmax[t], f * len);
      }
    }
    if (ok) {
      ++tacc[t];
      moved_at[v] = step;
      refused_at[v] = 0;
    } else {
      mesh.points[v] = p0;
      ++trej[t];
      refused_at[v] = step;
      refused_counted[v] = 1;
    }
  }

  /// Stage 3: Gauss-Seidel Laplacian sweeps, colour class by colour class
  /// (the nodes of a class in parallel, `guarded_move()` each), until no
  /// node moved more than `tolerance` edge lengths or `iterations` sweeps.
  /// The per-thread counts are summed in thread order after each class.
  void guarded_sweeps() {
    for (int it = 0; it < opt.iterations; ++it) {
      double maxmove = 0;
      for (const auto& cls : colours) {
        const std::size_t step = ++step_now;
        std::vector<double> tmax(static_cast<std::size_t>(T), 0.0);
        std::vector<std::size_t> tacc(static_cast<std::size_t>(T), 0), trej(static_cast<std::size_t>(T), 0);
        parallel_chunks(cls.size(), T, [&](std::size_t b, std::size_t e, int t) {
          for (std::size_t idx = b; idx < e; ++idx)
            guarded_move(cls[idx], step, static_cast<std::size_t>(t), tmax, tacc, trej);
        }, parallel_from);
        for (int t = 0; t < T; ++t) {
          maxmove = (std::max)(maxmove, tmax[static_cast<std::size_t>(t)]);
          rep.moves_accepted += tacc[static_cast<std::size_t>(t)];
          rep.moves_rejected += trej[static_cast<std::size_t>(t)];
        }
      }
      ++rep.iterations;
      if (progress.due())
        progress.say("  smoothing: sweep %d of at most %d, largest move %.2g edge lengths, %.0f s\n", it + 1,
                     opt.iterations, L > 0 ? maxmove / L : 0.0, progress.elapsed());
      if (maxmove <= opt.tolerance * L) break;
    }
  }

  /// The local optimisation of one node: up to 4 steps down the gradient of
  /// the condition numbers around it, each accepted by the rule of the sweeps;
  /// returns the accepted steps
  std::size_t optimize_node(std::size_t v) {
    const std::pair<int, double> q0 = cached_quality(v);
    if (q0.first > 0) return 0;  // condition numbers are meaningless there
    const double s0 = keep_mean ? cached_sum(v) : 0.0;
    double E0 = node_condition_energy(mesh, adj, v);
    if (!std::isfinite(E0)) return 0;
    const Vec3 p0 = mesh.points[v];
    double h = 0;
    for (std::size_t k = eoff[v]; k < eoff[v + 1]; ++k)
      h += std::sqrt(norm2(sub(mesh.points[static_cast<std::size_t>(enb[k])], p0)));
    h /= static_cast<double>((std::max)(std::size_t(1), eoff[v + 1] - eoff[v]));
    std::size_t moved = 0;
    // the incident scaled Jacobians at the last accepted position (when
    // acceptable() measured them) and those of the current trial
    thread_local std::vector<double> accepted_at, trial_at;
    bool accepted_measured = false;
    for (int step = 0; step < 4; ++step) {
      const Vec3 pc = mesh.points[v];
      Vec3 g{{0, 0, 0}};
      const double fd = 1e-6 * h;
      bool finite = true;
      for (int a = 0; a < 3; ++a) {
        mesh.points[v][a] = pc[a] + fd;
        double ep = node_condition_energy(mesh, adj, v);
        mesh.points[v][a] = pc[a] - fd;
        double em = node_condition_energy(mesh, adj, v);
        mesh.points[v][a] = pc[a];
        if (!std::isfinite(ep) || !std::isfinite(em)) finite = false;
        g[a] = (ep - em) / (2 * fd);
      }
      const double gn = std::sqrt(norm2(g));
      if (!finite || !(gn > 0)) break;
      bool ok = false;
      double s = 0.2 * h;
      for (int t = 0; t < 8 && !ok; ++t, s *= 0.5) {
        mesh.points[v] = sub(pc, scale(g, s / gn));
        double E1 = node_condition_energy(mesh, adj, v);
        bool measured = false;
        if (E1 < E0 && acceptable(v, q0, s0, trial_at, measured)) {
          ok = true;
          E0 = E1;
          accepted_at.swap(trial_at);
          accepted_measured = measured;
        }
      }
      if (!ok) {
        mesh.points[v] = pc;
        break;
      }
      ++moved;
    }
    // v is back at p0 (the cache holds its hexes there) or at the last
    // accepted position
    if (moved > 0) {
      if (accepted_measured)
        update_flags(v, accepted_at);
      else
        update_flags(v);
    }
    return moved;
  }

  /// Stage 4 (`Smooth_options::optimize`): up to `optimize_passes` passes of
  /// `optimize_node()` over the nodes of the hexes below
  /// `optimize_threshold`, until a pass moves nothing. Node by node as in
  /// the sweeps, the nodes of a colour class in parallel (they share no
  /// hex: each reads and writes only its own neighbourhood)
  void local_optimisation() {
    const std::size_t N = mesh.points.size();
    std::vector<char> mark(N, 0);
    std::vector<std::size_t> tmoved(static_cast<std::size_t>(T), 0);
    std::vector<std::size_t> opt_refused_at(N, 0);  // as refused_at, for the local optimisation
    for (int pass = 0; pass < opt.optimize_passes; ++pass) {
      std::fill(mark.begin(), mark.end(), 0);
      for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
        if (sj[h] < opt.optimize_threshold)
          for (int v : mesh.hexes[h]) mark[static_cast<std::size_t>(v)] = 1;
      std::fill(tmoved.begin(), tmoved.end(), 0);
      std::vector<std::size_t> todo;
      for (const auto& cls : colours) {
        todo.clear();
        for (std::size_t v : cls)
          if (mark[v]) todo.push_back(v);
        const std::size_t step = ++step_now;
        parallel_chunks(todo.size(), T, [&](std::size_t b, std::size_t e, int t) {
          for (std::size_t idx = b; idx < e; ++idx) {
            const std::size_t v = todo[idx];
            if (opt_refused_at[v] && unchanged_since(v, opt_refused_at[v])) continue;  // no step again
            const std::size_t steps = optimize_node(v);
            tmoved[static_cast<std::size_t>(t)] += steps;
            if (steps) {
              moved_at[v] = step;
              opt_refused_at[v] = 0;
            } else {
              opt_refused_at[v] = step;
            }
          }
        }, parallel_from);
      }
      std::size_t moved = 0;
      for (std::size_t m : tmoved) moved += m;
      rep.optimize_moves += moved;
      if (progress.due())
        progress.say("  smoothing: local optimisation pass %d of %d, %zu moves, %.0f s\n", pass + 1,
                     opt.optimize_passes, moved, progress.elapsed());
      if (moved == 0) break;
    }
  }

  /// Stage 5: the quality after the call, into `rep`, from the cache (up
  /// to date: every move above refreshed the hexes of its node); returns the
  /// report's message
  const char* report_after() {
    const Sj_stats after = sj_stats_of(sj);
    rep.sj_min_after = after.min;
    rep.sj_mean_after = after.mean;
    rep.inverted_after = after.inverted;
    return rep.inverted_after == 0 ? "no inverted hex" : "some hexes are still inverted";
  }
};

}  // namespace hex_geometry
}  // namespace internal
/// \ingroup PkgWhiskerWeavingRef
/// Smooths the interior nodes of `mesh` (`on_surface[i] == 0`); surface
/// nodes never move.
///
/// With `plain_sweeps`, unguarded Jacobi sweeps come first (they may invert
/// hexes; the guarded sweeps and `untangle()` then work from there).
///
/// Gauss-Seidel Laplacian sweeps (nodes visited colour by colour, the nodes
/// of one colour sharing no hex, in parallel) move each free node towards the average of
/// its edge neighbours by `relaxation`; a move (tried at full, half and a
/// quarter length) is accepted only if it does not increase the number of
/// inverted hexes incident to the node — hence a valid mesh is never made
/// invalid — and, with `smart` (the default), if it does not lower the
/// minimum scaled Jacobian of the incident hexes either (unless it reduces
/// the number of inverted ones), so the global minimum never decreases; and,
/// with `keep_mean` on a mesh that has no inverted hex at the call, if it
/// does not lower the sum of the incident scaled Jacobians, so the mean
/// never decreases either.
/// Then, if `optimize`, the nodes of the hexes with a scaled Jacobian below
/// `optimize_threshold` (and no inverted incident hex) descend the sum of
/// the condition numbers of the corners around them, with the same
/// acceptance rule, also colour by colour in parallel. The result does not
/// depend on the number of threads.
inline Smooth_report smooth(Hex_mesh& mesh, const Smooth_options& opt = {}) {
  namespace HG = internal::hex_geometry;
  HG::Timed_report<Smooth_report> call;
  Smooth_report& rep = call.rep;
  const int T = HG::thread_count(opt.threads);
  if (!HG::indices_valid(mesh)) return call.finish(HG::message_bad_indices);
  HG::Smooth_set_up set_up;
  if (!HG::smooth_set_up(mesh, T, rep, set_up)) return call.finish(HG::message_no_free_node);
  HG::Smoother smoother(std::move(set_up), mesh, opt, rep, T);
  smoother.plain_sweeps();
  smoother.prepare_guarded_moves();
  smoother.guarded_sweeps();
  if (opt.optimize) smoother.local_optimisation();
  return call.finish(smoother.report_after());
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
