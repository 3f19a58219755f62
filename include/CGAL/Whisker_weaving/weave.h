// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_WEAVE_H
#define CGAL_WHISKER_WEAVING_WEAVE_H

/// \file weave.h
/// The curve-contraction weave (paper §4): from a closed quad surface with
/// simple loops to a hex complex whose boundary is that surface.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/Weaving_policy.h>
#include <CGAL/Whisker_weaving/defect_counts.h>
#include <CGAL/Whisker_weaving/internal/Weaver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <climits>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Options of `weave()`.
struct Weave_options {
  /// stop (incomplete) when this many hexes have been created
  std::size_t max_hexes = 50000000;
  /// switch rule sets off when the weave gets stuck (paper §4.2)
  bool restarts = true;
  /// when switching rules off, restart from an empty weave as the paper does
  /// (true, the default), or keep the hexes woven so far and finish the front
  /// with the relaxed rules (false: fewer degeneracies on some parts, but
  /// high-valence nodes and faces in three hexes that pillowing cannot fix)
  bool restart_from_scratch = true;
  /// when the weave gets stuck, first restart (from an empty weave) with the
  /// rules relaxed for the curves that got stuck only: geometry rules off,
  /// then connectivity rules off but the node-valence cap on, then all off,
  /// one step per restart; the global schedule follows when that does not
  /// help. Off by default: it leaves fewer degeneracies, but the final meshes
  /// of the corpus came out worse (see benchmark/policy.md)
  bool relax_stuck_curves_only = false;
};

/// \ingroup PkgWhiskerWeavingRef
/// Statistics of a weave.
struct Weave_report {
  bool complete = false;              ///< every curve shrunk, the front is empty
  std::size_t curves = 0;             ///< loops of the input surface
  std::size_t curves_shrunk = 0;      ///< curves shrunk in the last attempt
  std::size_t front_faces_left = 0;   ///< faces still on the advancing front at the end of the last attempt
  // The counters below are summed over all attempts (restarts included);
  // operations of cells that were rolled back are counted too.
  std::size_t proposed = 0;           ///< operations proposed to the policy
  std::size_t accepted = 0;           ///< operations the policy accepted
  std::size_t rejected = 0;           ///< operations the policy rejected
  std::size_t kicked_back_cells = 0;  ///< cells rolled back because one of their operations failed
  std::size_t crosses = 0;            ///< crosses performed
  std::size_t blind_chords = 0;       ///< blind chords performed
  std::size_t joins = 0;              ///< joins performed
  std::size_t auto_joins = 0;         ///< auto-joins performed
  int restarts = 0;                   ///< times the rules were relaxed for all curves after the weave got stuck (0 to 2)
  int curve_relaxations = 0;          ///< restarts with the rules relaxed for the stuck curves only (`Weave_options::relax_stuck_curves_only`)
  Rule_state rules_at_end;            ///< which rule sets were still on when it finished
  /// number of rejections for each reason given by the policy (`Decision::reason`)
  std::map<std::string, std::size_t> rejected_by_reason;
  double seconds = 0;                 ///< wall-clock time of `weave()`
  std::string message;                ///< why it is incomplete, when it is
};

/// \ingroup PkgWhiskerWeavingRef
/// The result of `weave()`: the hex complex as a mesh (node identifications
/// applied), its degeneracies and the statistics.
struct Weave_result {
  Hex_mesh mesh;                   ///< the hex mesh (partial when `report.complete` is false)
  Weave_report report;             ///< statistics of the weave
  /// the degeneracies of paper §5 found in `mesh` (the four §5 counts of
  /// `Defect_counts`; how `weave()` counts them is said there)
  Degeneracy_report degeneracies;
  /// for each hex, its 6 face neighbours in `hex_faces()` order: a hex index,
  /// or `-1 - q` for input surface quad q (`INT_MIN` if unglued: incomplete weave)
  std::vector<std::array<int, 6>> neighbours;
  /// for each input surface node, its mesh node (equal to itself unless it was
  /// identified with another surface node: a through-cell)
  std::vector<int> surface_node_map;
};

namespace internal {

template <class W>
void extract_mesh(W& w, const Quad_surface& S, Weave_result& r) {
  const std::size_t ns = S.points.size();
  std::vector<int> map(w.pos.size(), -1);
  Hex_mesh& m = r.mesh;
  m.points.clear();
  m.hexes.clear();
  m.on_surface.clear();
  m.points.reserve(w.pos.size());
  m.on_surface.reserve(w.pos.size());
  // surface nodes keep their indices when they are their own root
  for (std::size_t i = 0; i < ns; ++i) {
    m.points.push_back(S.points[i]);
    m.on_surface.push_back(1);
    if (w.find(int(i)) == int(i)) map[i] = int(i);
  }
  for (std::size_t i = 0; i < ns; ++i) {
    int rt = w.find(int(i));
    if (map[rt] < 0) map[rt] = int(i);  // never happens: roots of surface classes are surface nodes
    map[i] = map[rt];
  }
  // the engine's arrays move into the result (the weaver is not used afterwards)
  m.hexes = std::move(w.hn);
  w.hn.clear();
  m.origin.assign(m.hexes.size(), static_cast<std::uint8_t>(Hex_origin::weave));
  for (std::size_t h = 0; h < m.hexes.size(); ++h)
    for (int k = 0; k < 8; ++k) {
      int rt = w.find(m.hexes[h][k]);
      if (map[rt] < 0) {
        map[rt] = int(m.points.size());
        m.points.push_back(w.pos[rt]);
        m.on_surface.push_back(w.surf[rt] ? 1 : 0);
      }
      m.hexes[h][k] = map[rt];
    }
  r.surface_node_map.assign(map.begin(), map.begin() + long(ns));
  r.neighbours = std::move(w.hnb);
  w.hnb.clear();
  // the positions are copied and the map is applied: free them before the
  // degeneracy count allocates (lowers the peak memory)
  const std::size_t nodes = w.pos.size();
  std::vector<int>().swap(map);
  std::vector<Point_3d>().swap(w.pos);
  // degeneracies
  Degeneracy_report& d = r.degeneracies;
  {
    std::vector<int> cnt(nodes, 0);
    for (std::size_t i = 0; i < ns; ++i) cnt[w.find(int(i))]++;
    for (std::size_t i = 0; i < cnt.size(); ++i)
      if (cnt[i] > 1) d.through_cells += std::size_t(cnt[i] - 1);
  }
  const auto& F = hex_faces();
  for (std::size_t h = 0; h < m.hexes.size(); ++h) {
    std::array<int, 8> c = m.hexes[h];
    std::sort(c.begin(), c.end());
    if (std::unique(c.begin(), c.end()) != c.end()) ++d.non_distinct_sup_cells;
    const auto& nb = r.neighbours[h];
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        if (nb[a] >= 0 && nb[a] == nb[b] && std::size_t(nb[a]) > h) ++d.non_simplicial_meets;
    // nearly flat pairs of adjacent surface faces
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b) {
        if (nb[a] >= 0 || nb[b] >= 0 || nb[a] == INT_MIN || nb[b] == INT_MIN) continue;
        if (a / 2 == b / 2) continue;  // opposite faces
        auto normal = [&](int f) {
          const auto& c = m.hexes[h];
          return unit_or_zero(diagonal_normal(m.points[c[F[f][0]]], m.points[c[F[f][1]]], m.points[c[F[f][2]]],
                                              m.points[c[F[f][3]]]));
        };
        auto na = normal(a), nbn = normal(b);
        double dot = na[0] * nbn[0] + na[1] * nbn[1] + na[2] * nbn[2];
        if (dot > std::cos(30.0 * 3.14159265358979323846 / 180.0)) ++d.boundary_dihedral;
      }
  }
  d.non_simplicial_meets += w.surface_surface_glues;
  // Faces (as node sets) of more than two hexes: node identifications after
  // both pairs were glued made two glued faces the same quad. The hex
  // neighbour slots cannot show this (both pairs are consistent glues), so the
  // node sets are compared. One entry per glued pair or surface face; each
  // repeated node set adds one meet. Equal node sets have the same smallest
  // node, so the entries are bucketed by it (one counting sort, exact) and
  // only the entries of one bucket, a handful, are compared with each other.
  {
    auto glued_once = [&](std::size_t h, int k) {
      int nb = r.neighbours[h][k];
      return !(nb >= 0 && std::size_t(nb) < h);  // a pair is entered from its first hex only
    };
    auto key = [&](int code) {  // code = hex * 6 + face
      const auto& c = m.hexes[std::size_t(code / 6)];
      const auto& Fk = F[code % 6];
      std::array<int, 4> f{{c[Fk[0]], c[Fk[1]], c[Fk[2]], c[Fk[3]]}};
      std::sort(f.begin(), f.end());
      return f;
    };
    auto smallest = [&](std::size_t h, int k) {
      const auto& c = m.hexes[h];
      return std::min(std::min(c[F[k][0]], c[F[k][1]]), std::min(c[F[k][2]], c[F[k][3]]));
    };
    // end[v + 1] counts the entries whose smallest node is v; after the prefix
    // sum end[v] is where v's bucket starts in `entry`, after the placement
    // where it ends
    std::vector<int> end(m.points.size() + 1, 0);
    for (std::size_t h = 0; h < m.hexes.size(); ++h)
      for (int k = 0; k < 6; ++k)
        if (glued_once(h, k)) ++end[std::size_t(smallest(h, k)) + 1];
    std::partial_sum(end.begin(), end.end(), end.begin());
    std::vector<int> entry(std::size_t(end.back()));
    for (std::size_t h = 0; h < m.hexes.size(); ++h)
      for (int k = 0; k < 6; ++k)
        if (glued_once(h, k)) entry[std::size_t(end[std::size_t(smallest(h, k))]++)] = int(h) * 6 + k;
    std::vector<std::array<int, 4>> bucket;
    for (std::size_t v = 0, b = 0; v + 1 < end.size(); b = std::size_t(end[v]), ++v) {
      const std::size_t e = std::size_t(end[v]);
      if (e - b < 2) continue;
      bucket.clear();
      for (std::size_t i = b; i < e; ++i) bucket.push_back(key(entry[i]));
      std::sort(bucket.begin(), bucket.end());
      for (std::size_t i = 1; i < bucket.size(); ++i)
        if (bucket[i] == bucket[i - 1]) ++d.non_simplicial_meets;  // another glued pair on the same quad
    }
  }
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Weaves a hex complex inside a closed, outward-oriented quad surface whose
/// loops are simple (run `simplify_loops()` first otherwise).
///
/// Curves (the surface loops, then their images on the advancing front) are
/// shrunk one by one in increasing weight order (w = points on the curve +
/// points on its smaller side, measured on the surface); each is shrunk to the
/// side with fewer points, measured when its turn comes, by collapsing the
/// cells along it, smallest first with a one-cell back-up (paper §4.1). Each
/// operation is proposed to `policy` (a model of `WeavingPolicy`: see
/// `Default_weaving_policy`, `Null_weaving_policy`); a rejected operation
/// rolls its whole cell back and the curve moves on. When a curve cannot be
/// shrunk the weave restarts from the surface with geometry rules off, then
/// with connectivity rules off.
///
/// The result may hold the degeneracies of paper §5; they are counted in
/// `Weave_result::degeneracies`. Every created node gets a position by
/// parallelogram completion, exact on regular regions.
///
/// \tparam WeavingPolicy a model of `WeavingPolicy`: a copyable class with
///   `Decision accept(const Operation_profile&) const` (required) and
///   `int high_valence_threshold() const` (optional: absent is 0, rule off)
/// \tparam Visitor a model of `WeaveVisitor`: any class; each of its members
///   `on_started()`, `on_operation_accepted()`, `on_operation_rejected()`,
///   `on_kicked_back()`, `on_restart()`, `on_curve_done()`, `on_finished()`
///   is optional and called only when present (derive from
///   `Weave_visitor_base` if convenient). A wrong type, or a member of one of
///   these names that cannot be called as documented, stops the compilation
///   with a `static_assert` naming it.
template <class WeavingPolicy, class Visitor>
Weave_result weave(const Quad_surface& surface, const WeavingPolicy& policy,
                   const Weave_options& options, Visitor& visitor) {
  static_assert(internal::check_weaving_policy<WeavingPolicy>(), "see the assertions above");
  static_assert(internal::check_weave_visitor<Visitor>(), "see the assertions above");
  auto t0 = std::chrono::steady_clock::now();
  internal::Visitor_calls<Visitor> notify{visitor};  // calls the members the visitor has
  Weave_result result;
  Weave_report& rep = result.report;
  internal::Weaver<WeavingPolicy, Visitor> w(policy, visitor);  // w.max_hexes: set_level()
  const bool pure = std::is_same<WeavingPolicy, Null_weaving_policy>::value;
  const int levels = (options.restarts && !pure) ? 3 : 1;
  // Hex budget of one attempt, from the volume of a cube with this many
  // surface quads, (q/6)^1.5. The pure algorithm cannot stall and gets a wide
  // safety net (16x); an attempt with rules on that has made 2x that many
  // hexes without closing the front is not converging and counts as stuck
  // (a sphere of 24k quads: its geometry-off attempt grew to millions of
  // hexes, 290 s and 9.6 GB, before the pure weave made 195k in 0.4 s).
  const double q6 = double(surface.quads.size()) / 6.0;
  const double cube = q6 * std::sqrt(q6 + 1.0);
  const std::size_t pure_budget = std::min(options.max_hexes, std::size_t(16.0 * cube) + 4096);
  const std::size_t ruled_budget = std::min(options.max_hexes, std::size_t(2.0 * cube) + 4096);
  std::size_t budget = pure_budget;
  auto level_rules = [&](int level) {
    return pure ? Rule_state{false, false, false} : Rule_state{level == 0, level <= 1, level <= 1};
  };
  auto set_level = [&](int level) {
    w.rules = level_rules(level);
    const Rule_state r = w.rules;
    budget = (r.geometry || r.connectivity || r.node_valence) ? ruled_budget : pure_budget;
    w.max_hexes = budget;  // also inside a curve: a stuck curve can grow the front without end
  };
  int level = 0;
  bool fresh = true;
  // per-curve relaxation: 0 all rules, 1 geometry off, 2 connectivity off but
  // the node-valence cap, 3 all off (bounded by the global level)
  std::vector<int> relax;
  const int max_curve_relaxations = 3 * int(surface.quads.size()) + 3;
  for (;;) {
    if (fresh) {
      set_level(level);
      std::string why;
      if (!w.init(surface, why)) {
        rep.message = "the surface is not a closed oriented 2-manifold: " + why;
        break;
      }
      if (level == 0) notify.started(surface.quads.size(), w.number_of_loops);
      rep.curves = w.number_of_loops;
    }
    std::vector<std::size_t> wt = w.curve_weights();
    std::vector<int> order(w.number_of_loops);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return wt[a] < wt[b]; });
    std::vector<char> done(w.number_of_loops, 0);
    bool stuck = false;
    std::size_t shrunk = 0;
    // Curves are taken in weight order; a curve that gets stuck (every cell
    // along it refused by the rules) is put aside and retried once the others
    // have changed the front. When a round of retries does not make the front
    // smaller, the weave is stuck with the rules in force.
    std::vector<int> pending(order.begin(), order.end());
    std::size_t best_faces = w.alive_faces + 1;
    while (!pending.empty() && !stuck) {
      std::vector<int> again;
      for (int l : pending) {
        int s = w.sfind(l);
        if (done[s]) { done[l] = 1; ++shrunk; continue; }
        if (!relax.empty()) {
          const int r = std::max(relax[std::size_t(l)], relax[std::size_t(s)]);
          const Rule_state g = level_rules(level);
          w.rules = Rule_state{g.geometry && r == 0, g.connectivity && r <= 1, g.node_valence && r <= 2};
        }
        auto res = w.shrink(s);
        if (res == decltype(res)::stuck) {
          again.push_back(l);
          continue;
        }
        done[s] = 1;
        done[l] = 1;
        ++shrunk;
        notify.curve_done(l, shrunk, w.number_of_loops, w.hn.size());
        if (w.hn.size() >= budget) break;
      }
#ifdef CGAL_WHISKER_WEAVING_TRACE
      std::fprintf(stderr, "level %d round: %zu pending -> %zu stuck, hexes %zu faces %zu\n", level,
                   pending.size(), again.size(), w.hn.size(), w.alive_faces);
#endif
      if (w.hn.size() >= budget) {
        stuck = true;
        rep.message = "the weave made " + std::to_string(w.hn.size()) + " hexes without closing the front";
      } else if (!again.empty() && w.alive_faces >= best_faces) {
        stuck = true;
        rep.message = std::to_string(again.size()) + " curves could not be shrunk (curve " +
                      std::to_string(again.front()) + " first) with the rules in force";
      }
      best_faces = std::min(best_faces, w.alive_faces);
      pending.swap(again);
    }
    rep.curves_shrunk = shrunk;
    rep.front_faces_left = w.alive_faces;
    rep.rules_at_end = level_rules(level);
    if (!stuck && w.alive_faces == 0) {
      rep.complete = true;
      rep.message.clear();
      break;
    }
    if (!stuck) rep.message = std::to_string(w.alive_faces) + " front faces left after all curves";
    if (options.relax_stuck_curves_only && !pure && stuck && level == 0 && !pending.empty() &&
        rep.curve_relaxations < max_curve_relaxations) {
      // relax the rules one step for the curves that got stuck, and weave again
      relax.resize(w.number_of_loops, 0);
      bool stepped = false;
      for (int l : pending)
        if (relax[std::size_t(l)] < 3) {
          ++relax[std::size_t(l)];
          stepped = true;
        }
      if (stepped) {
        ++rep.curve_relaxations;
        notify.restart(level, level_rules(level));
        fresh = true;
        continue;
      }
    }
    relax.clear();  // the global schedule takes over
    if (level + 1 >= levels) break;
    ++level;
    ++rep.restarts;
    // the paper restarts from an empty weave; relaxing in place keeps the
    // hexes woven under stricter rules and only finishes the rest
    fresh = options.restart_from_scratch || w.hn.size() >= budget;
    if (!fresh) set_level(level);
    notify.restart(level, level_rules(level));
  }
  rep.proposed = w.counters.proposed;
  rep.accepted = w.counters.accepted;
  rep.rejected = w.counters.rejected;
  rep.kicked_back_cells = w.counters.kicked_back_cells;
  rep.crosses = w.counters.crosses;
  rep.blind_chords = w.counters.blind_chords;
  rep.joins = w.counters.joins;
  rep.auto_joins = w.counters.auto_joins;
  rep.rejected_by_reason = w.counters.rejected_by_reason;
  const bool has_mesh = !w.fv.empty() || !w.hn.empty();
  w.release_front();  // the extraction needs only nodes and hexes: lowers the peak memory
  if (has_mesh) internal::extract_mesh(w, surface, result);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  notify.finished(rep.complete, result.mesh.hexes.size());
  return result;
}

/// \ingroup PkgWhiskerWeavingRef
/// `weave()` with default options and no visitor.
template <class WeavingPolicy>
Weave_result weave(const Quad_surface& surface, const WeavingPolicy& policy,
                   const Weave_options& options = Weave_options()) {
  Weave_visitor_base v;
  return weave(surface, policy, options, v);
}

/// \ingroup PkgWhiskerWeavingRef
/// `weave()` with the default policy.
inline Weave_result weave(const Quad_surface& surface) {
  return weave(surface, Default_weaving_policy());
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
