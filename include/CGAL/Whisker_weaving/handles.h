// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_HANDLES_H
#define CGAL_WHISKER_WEAVING_HANDLES_H

/// \file handles.h
/// Hex meshes of solids with through-holes (handlebodies of genus g > 0,
/// paper section 7): the handles are cut along g quad discs until a ball is
/// left, the ball is meshed with the discs' two copies left as they are,
/// and the copies are glued back (internal/handle_cuts.h).

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/handle_cuts.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

namespace internal {

/// The error message of a try whose cutting loops were tried before
/// (`mesh_cut_solid()`); the retries skip it.
inline const std::string& repeated_cut_message() {
  static const std::string m = "the same cutting loops as an earlier try";
  return m;
}

/// The ball's mesh with each node glued to its twin (the discs become
/// interior faces, the loops' nodes boundary nodes again); `ball` is the
/// (possibly simplified) cut surface, `ball_map` its node map from the cut
/// surface as made, `mesh_of` the weave's surface node map (a surface node
/// the weave identified with another maps to that one's mesh node). Gives
/// the solid's surface (the ball's quads without the discs, each twin pair
/// one node again) and its node map into the glued mesh. Nodes left unused
/// stay in the mesh (as the weave leaves them): `drop_unused_nodes()` after.
inline Status glue_discs(Hex_mesh& mesh, const Cut_solid& cut, const std::vector<std::array<int, 4>>& disc_quads,
                         const Quad_surface& ball, const std::vector<int>& ball_map, const std::vector<int>& mesh_of, Quad_surface& solid_surface,
                         std::vector<int>& solid_map) {
  const std::size_t N = mesh.points.size(), B = ball.points.size();
  std::vector<int> up(N);
  for (std::size_t v = 0; v < N; ++v) up[v] = int(v);
  std::function<int(int)> find = [&](int x) {
    while (up[std::size_t(x)] != x) x = up[std::size_t(x)] = up[std::size_t(up[std::size_t(x)])];
    return x;
  };
  // per ball node: its twin's ball node (the copy kept), else itself
  std::vector<int> kept(B);
  for (std::size_t v = 0; v < B; ++v) kept[v] = int(v);
  std::vector<Point_3d> where(ball.points);
  std::vector<char> interior(B, 0);
  for (const auto& tw : cut.twins) {
    const int a = ball_map[std::size_t(tw.first)], b = ball_map[std::size_t(tw.second)];
    if (a < 0 && b < 0) continue;  // both merged away by a mirrored collapse
    if (a < 0 || b < 0) return Status(Error_kind::internal, "glue_discs: one copy of a disc node was removed");
    kept[std::size_t(b)] = a;
    where[std::size_t(a)] = cut.glued_point[std::size_t(tw.first)];
    interior[std::size_t(a)] = cut.disc_interior[std::size_t(tw.first)];
    const int ra = find(mesh_of[std::size_t(a)]), rb = find(mesh_of[std::size_t(b)]);
    if (ra != rb) up[std::size_t((std::max)(ra, rb))] = (std::min)(ra, rb);
  }
  for (auto& h : mesh.hexes)
    for (int& v : h) v = find(v);
  for (const auto& tw : cut.twins) {
    const int a = ball_map[std::size_t(tw.first)];
    if (a < 0) continue;
    const std::size_t m = std::size_t(find(mesh_of[std::size_t(a)]));
    mesh.points[m] = where[std::size_t(a)];
    if (mesh.on_surface.size() == N) mesh.on_surface[m] = interior[std::size_t(a)] ? 0 : 1;
  }
  // the solid's surface: the ball's quads but the discs'
  std::vector<std::array<int, 4>> frozen;
  for (auto q : disc_quads) {
    for (int& v : q) v = ball_map[std::size_t(v)];
    frozen.push_back(q);
  }
  std::sort(frozen.begin(), frozen.end());
  solid_surface = Quad_surface();
  solid_map.clear();
  std::vector<int> sid(B, -1);
  for (const auto& q : ball.quads) {
    if (std::binary_search(frozen.begin(), frozen.end(), q)) continue;
    std::array<int, 4> r;
    for (int i = 0; i < 4; ++i) {
      const int k = kept[std::size_t(q[i])];
      if (sid[std::size_t(k)] < 0) {
        sid[std::size_t(k)] = int(solid_surface.points.size());
        solid_surface.points.push_back(where[std::size_t(k)]);
        solid_map.push_back(find(mesh_of[std::size_t(k)]));
      }
      r[i] = sid[std::size_t(k)];
    }
    solid_surface.quads.push_back(r);
  }
  return Status();
}

/// A corner of a quad of `ball` (not one of `frozen_quads`: the cut
/// discs' or annuli's copies) whose angle is at least `limit_deg` degrees
/// (flat, or reflex: above 180 measured against the quad's normal). After
/// the loop simplification of a cut ball its surface nodes never move
/// again, and the hex on such a corner has a Jacobian of at most 0 there
/// (a flat corner: exactly 0): no untangling can make that mesh valid. The
/// message names the quad, its corner and the angle; empty when none.
inline std::string flat_surface_corner(const Quad_surface& ball, const std::vector<std::array<int, 4>>& frozen_quads,
                                       double limit_deg = 179.5) {
  std::vector<std::array<int, 4>> frozen = frozen_quads;
  std::sort(frozen.begin(), frozen.end());
  for (std::size_t q = 0; q < ball.quads.size(); ++q) {
    if (std::binary_search(frozen.begin(), frozen.end(), ball.quads[q])) continue;
    for (int c = 0; c < 4; ++c) {
      const double a = corner_angle(ball, ball.quads[q], c);
      if (a >= limit_deg)
        return "quad " + std::to_string(q) + " has a corner of " + std::to_string(int(std::lround(a))) +
               " degrees at node " + std::to_string(ball.quads[q][std::size_t(c)]) +
               " (no hex on it can be valid)";
    }
  }
  return std::string();
}

/// Removes the nodes no hex uses (renumbering the others in order).
inline void drop_unused_nodes(Hex_mesh& mesh) {
  const std::size_t N = mesh.points.size();
  std::vector<int> id(N, -1);
  for (const auto& h : mesh.hexes)
    for (int v : h) id[std::size_t(v)] = 0;
  std::vector<Point_3d> points;
  std::vector<char> on;
  for (std::size_t v = 0; v < N; ++v) {
    if (id[v] < 0) continue;
    id[v] = int(points.size());
    points.push_back(mesh.points[v]);
    if (mesh.on_surface.size() == N) on.push_back(mesh.on_surface[v]);
  }
  for (auto& h : mesh.hexes)
    for (int& v : h) v = id[std::size_t(v)];
  mesh.points.swap(points);
  mesh.on_surface.swap(on);
}

/// A ball woven and its paper section 5 degeneracies resolved, its
/// boundary left as it is (the frozen discs' copies here, the frozen annuli
/// of internal/cavity_cut.h): the mesh, the weave's report and
/// degeneracies, and the surface node map (surface node -> mesh node).
struct Woven_ball {
  Hex_mesh mesh;
  Weave_report weave;
  Degeneracy_report degeneracies;
  std::vector<int> mesh_of;
};

/// `weave()` on `ball`, then `resolve_degeneracies()` when the weave left
/// any; `what` names the ball in the messages ("the cut solid"). Fails
/// (`cannot_mesh`) when the weave does not complete or degeneracies are left.
template <class WeavingPolicy, class Visitor>
Result<Woven_ball> weave_and_resolve(const Quad_surface& ball, const std::string& what, const WeavingPolicy& policy,
                                     const Make_hex_mesh_options& options, Visitor& visitor) {
  Woven_ball b;
  Weave_result w = weave(ball, policy, options.weave, visitor);
  b.weave = w.report;
  b.degeneracies = w.degeneracies;
  if (!w.report.complete)
    return Error(Error_kind::cannot_mesh, "the weave of " + what + " did not complete: " + w.report.message);
  b.mesh = std::move(w.mesh);
  b.mesh_of = w.surface_node_map;
  if (w.degeneracies.total() > 0) {
    if (options.finish.progress)
      options.finish.progress("resolving " + std::to_string(w.degeneracies.total()) + " degeneracies of " + what + "\n");
    Resolve_options ro;
    ro.surface_node_map = &b.mesh_of;
    ro.max_pillows = options.finish.max_pillows;
    ro.progress = options.finish.progress;
    Result<Resolve_report> res = resolve_degeneracies(b.mesh, ball, ro);
    internal::tag_new_hexes(b.mesh, Hex_origin::resolution_pillow);
    if (!res) return Error(res.error().kind, "resolving the degeneracies of " + what + ": " + res.error().message);
    if (!res.value().valid)
      return Error(Error_kind::cannot_mesh, "the degeneracies of the weave of " + what + " were not all resolved" +
                                                (res.value().notes.empty() ? std::string() : ": " + res.value().notes.front()));
    b.mesh_of = res.value().surface_node_map;
  }
  return b;
}

/// `weave_and_resolve()` for a fixed `ball` whose loops cross themselves:
/// `paired_mesh_of_ball()` (the layer of paired elements, the weave of its
/// front, §5 on that weave); the ball's nodes are the mesh's first.
template <class WeavingPolicy, class Visitor>
Result<Woven_ball> paired_weave_and_resolve(const Quad_surface& ball, const std::string& what,
                                            const WeavingPolicy& policy, const Make_hex_mesh_options& options,
                                            Visitor& visitor, Paired_elements_report& paired) {
  Paired_ball pb;
  std::map<std::string, double> seconds;
  const Status st = paired_mesh_of_ball(ball, what, policy, options, visitor, [](bool) {}, pb, seconds);
  paired = pb.paired;
  if (!st.ok()) return st;
  Woven_ball b;
  b.weave = pb.weave;
  b.degeneracies = pb.degeneracies;
  b.mesh = std::move(pb.mesh);
  b.mesh_of.resize(ball.points.size());
  for (std::size_t v = 0; v < b.mesh_of.size(); ++v) b.mesh_of[v] = int(v);
  return b;
}

/// One try of `make_hex_mesh_of_handlebody()` on the unit-frame `surface`
/// (its loops already simplified): the cut without the loops `banned`,
/// the ball meshed with its discs frozen, the discs glued back, the finish.
/// `cheap` tells, on failure, whether it failed before the weave. On
/// success `surface` is the solid's mesh boundary and `loops` the cut's.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_cut_solid(Quad_surface& surface, std::size_t genus, const WeavingPolicy& policy,
                                            const Make_hex_mesh_options& options, Visitor& visitor,
                                            const std::vector<std::vector<int>>& banned,
                                            std::vector<std::vector<int>>& loops, bool& cheap,
                                            const std::vector<std::vector<int>>& banned_near = {},
                                            std::vector<std::vector<std::vector<int>>>* tried = nullptr) {
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  cheap = true;
  Make_hex_mesh_result r;
  Cut_solid cut;
  std::string why;
  if (!cut_handles(surface, genus, cut, why, banned, 0.15, banned_near)) return Error(Error_kind::cannot_mesh, why);
  loops = cut.loops;
  if (tried) {
    // the same set of loops as an earlier try fails as it did
    std::vector<std::vector<int>> key = loops;
    std::sort(key.begin(), key.end());
    if (std::find(tried->begin(), tried->end(), key) != tried->end())
      return Error(Error_kind::cannot_mesh, repeated_cut_message());
    tried->push_back(key);
  }
  Quad_surface ball = cut.surface;
  std::vector<int> ball_map(ball.points.size());
  for (std::size_t v = 0; v < ball_map.size(); ++v) ball_map[v] = int(v);
  std::vector<std::array<int, 4>> disc_quads = cut.frozen_quads;
  const Surface_stc stc = compute_surface_stc(ball);
  const bool paired = needs_paired_elements(ball, stc, options);
  if (!paired && (!stc.self_intersection_quads.empty() || ball.quads.size() % 2 != 0 || !doublet_nodes(ball).empty())) {
    if (options.fixed_surface)
      return Error(Error_kind::cannot_mesh, "cannot mesh the fixed surface: the loops of the cut solid "
                                            "self-intersect or it has a node in only two quads");
    // the rim corner rule first; when it leaves no collapse, again without
    // it from the cut ball as it was (the genus-5 flange4 needs that: the
    // finish then repairs its rim; the cavity pieces keep the rule, where a
    // second run made a worse mesh of a try that failed before)
    const Quad_surface cut_ball = ball;
    const std::vector<std::array<int, 4>> cut_disc_quads = disc_quads;
    Result<Simplify_report> s = simplify_loops_frozen(ball, options.simplify, cut.frozen, disc_quads, cut.twins, ball_map);
    if (!s && s.error().kind == Error_kind::cannot_mesh && options.simplify.frozen_rim_corners) {
      ball = cut_ball;
      disc_quads = cut_disc_quads;
      Simplify_options without = options.simplify;
      without.frozen_rim_corners = false;
      s = simplify_loops_frozen(ball, without, cut.frozen, disc_quads, cut.twins, ball_map);
    }
    if (!s) return s.error();
    r.simplify = s.value();
  }
  // a flat or reflex corner left by the simplification beside a disc: a
  // cheap failure (the next try cuts elsewhere) instead of a full one
  std::vector<std::array<int, 4>> discs_now = disc_quads;
  for (auto& q : discs_now)
    for (int& v : q) v = ball_map[std::size_t(v)];
  const std::string flat = flat_surface_corner(ball, discs_now);
  if (!flat.empty())
    return Error(Error_kind::cannot_mesh, "the loop simplification of the cut solid left a flat corner: " + flat);
  r.cuts = cut.cuts;
  for (std::size_t k = 0; k < r.cuts.size(); ++k)
    say("cut " + std::to_string(k + 1) + ": a loop of " + std::to_string(r.cuts[k].loop_edges) + " edges, a disc of " +
        std::to_string(r.cuts[k].disc_quads) + " quads\n");
  cheap = false;
  // paper section 5 on the ball: its boundary (the discs' copies included)
  // stays as it is, so the copies still match
  Result<Woven_ball> woven = paired ? paired_weave_and_resolve(ball, "the cut solid", policy, options, visitor, r.paired)
                                    : weave_and_resolve(ball, "the cut solid", policy, options, visitor);
  if (paired) r.route = Mesh_route::paired_elements;
  if (!woven) return woven.error();
  r.weave = woven.value().weave;
  r.degeneracies = woven.value().degeneracies;
  r.mesh = std::move(woven.value().mesh);
  const std::vector<int>& mesh_of = woven.value().mesh_of;
  Quad_surface solid_surface;
  std::vector<int> solid_map;
  const Status glued = glue_discs(r.mesh, cut, disc_quads, ball, ball_map, mesh_of, solid_surface, solid_map);
  if (!glued.ok()) return Error(glued.kind, glued.message);
  surface = solid_surface;
  // the finish as after a weave of a ball (its degeneracies decide the
  // automatic padding; resolving again finds none left)
  r.finish = finish_hex_mesh(r.mesh, surface, r.degeneracies, solid_map, options.finish);
  drop_unused_nodes(r.mesh);
  r.quality = compute_quality(r.mesh);
  r.validity = check_hex_mesh(r.mesh, &surface, false);
  return r;
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// `make_hex_mesh()` for a solid with `genus` through-holes (a handlebody:
/// one closed outward surface of genus `genus` > 0, as `validate_surface()`
/// with `Validation_options::allow_handles` gives it), paper section 7:
///  1. loop simplification on the solid's own surface (unless `fixed_surface`);
///  2. `genus` cutting loops (meridians: loops of surface edges bounding a
///     disc inside the solid, told apart by linking numbers) and a quad disc
///     on each (`result.cuts`); the solid cut along the discs is a ball;
///  3. the ball meshed with the discs' two copies frozen (loop
///     simplification collapses a disc quad only with its twin), the weave
///     and paper section 5 on it;
///  4. the copies glued back into interior faces, and `finish_hex_mesh()`
///     (padding, smoothing, untangling) on the whole solid, the discs' nodes
///     free.
/// When a try fails (loops that cannot be simplified away from the discs,
/// degeneracies left, or a mesh with inverted hexes), the cut is made again
/// away from the place of one of its loops (no loop through the quads
/// around its nodes; the loop nearest to the inverted hexes first, then
/// each other one, breadth first over the sets of places left out): up to
/// 4 x `genus` cheap tries (failing before the weave) and 3 full ones. When
/// none is valid and the surface was simplified in step 1, a second round
/// (2 x `genus` cheap tries, 1 full) cuts the surface as it was given. The
/// best mesh (fewest inverted hexes) is returned. `surface` comes back as
/// the mesh's boundary. Everything is computed in the surface's unit
/// frame, as in `make_hex_mesh()`.
///
/// Fails (`cannot_mesh`) when no set of cutting discs is found or no try
/// gives a mesh; with `fixed_surface`, unless the cut solid's loops are
/// simple.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> make_hex_mesh_of_handlebody(Quad_surface& surface, std::size_t genus,
                                                         const WeavingPolicy& policy,
                                                         const Make_hex_mesh_options& options, Visitor& visitor) {
  const std::vector<Point_3d> original = surface.points;
  const Coordinate_frame frame = unit_frame(surface);
  to_internal(surface, frame);
  auto fail = [&](const Error& e) {
    to_user(surface, nullptr, frame, original);
    return Error(e.kind, "make_hex_mesh_of_handlebody: " + e.message);
  };
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  // the loops of the solid's own surface made simple first (fewer
  // self-intersections are left for the cut solid, where the discs are frozen)
  const Quad_surface raw = surface;
  Simplify_report pre;
  if (!options.fixed_surface) {
    internal::Loop_simplifier simplifier(surface, options.simplify);
    simplifier.allow_handles();
    Result<Simplify_report> s = simplifier.run();
    if (!s) return fail(s.error());
    pre = s.value();
  }
  // Tries: each bans the places of some loops of earlier tries (no
  // candidate loop through a quad around their nodes), and the greedy cut
  // chooses a whole new set of loops around them. A try that fails before
  // the weave (the cut solid's loops cannot be simplified away from the
  // discs) or with a mesh that is not valid is followed by the tries
  // banning one more of its loops each (breadth first: few bans, sets
  // close to the shortest loops; the loop nearest to the inverted hexes
  // first). Up to 4 x `genus` cheap tries (failing before the weave) and 3
  // full ones. When none gives a valid mesh and the solid's surface was
  // simplified first, a second round (2 x `genus` cheap tries, 1 full)
  // cuts the surface as it was, its self-intersections left to the
  // simplification of the cut solid (the first simplification's pillows
  // and collapses can leave a surface that the ball's mesh cannot follow).
  std::unique_ptr<Make_hex_mesh_result> best;
  Quad_surface best_surface;
  bool best_pre = true;
  Error last;
  for (int round = 0; round < 2 && !(best && best->validity.valid); ++round) {
    if (round == 1 && !pre.modified) break;
    const Quad_surface& work = round == 0 ? surface : raw;
    const std::size_t max_cheap = round == 0 ? 4 * genus : 2 * genus, max_full = round == 0 ? 3 : 1;
    std::size_t cheap_tries = 0, full_tries = 0;
    std::deque<std::vector<std::vector<int>>> plans(1);
    std::vector<std::vector<std::vector<int>>> planned(1), tried;
    auto plan_with = [&](const std::vector<std::vector<int>>& plan, const std::vector<int>& loop) {
      std::vector<std::vector<int>> p = plan;
      p.push_back(loop);
      std::vector<std::vector<int>> key = p;
      std::sort(key.begin(), key.end());
      if (std::find(planned.begin(), planned.end(), key) != planned.end()) return;
      planned.push_back(key);
      plans.push_back(p);
    };
    if (round == 1) say("no valid mesh: cutting the solid's surface as it was, before its simplification\n");
    for (std::size_t attempt = 0; !plans.empty() && attempt < 8 * genus + 8; ++attempt) {
      const std::vector<std::vector<int>> plan = plans.front();
      plans.pop_front();
      Quad_surface s = work;
      std::vector<std::vector<int>> loops;
      bool cheap = true;
      Result<Make_hex_mesh_result> r =
          internal::mesh_cut_solid(s, genus, policy, options, visitor, {}, loops, cheap, plan, &tried);
      if (r && r.value().validity.valid) {
        best.reset(new Make_hex_mesh_result(std::move(r.value())));
        best_surface = std::move(s);
        best_pre = round == 0;
        break;
      }
      // the centre of the inverted hexes (before the mesh is kept as the best)
      const std::vector<int> bad = r ? inverted_hexes(r.value().mesh) : std::vector<int>();
      Point_3d bad_centre{{0, 0, 0}};
      for (int h : bad)
        for (int v : r.value().mesh.hexes[std::size_t(h)])
          bad_centre = internal::add(bad_centre, r.value().mesh.points[std::size_t(v)]);
      if (!bad.empty()) bad_centre = internal::scale(bad_centre, 1.0 / (8.0 * double(bad.size())));
      if (r && (!best || r.value().quality.inverted < best->quality.inverted)) {
        best.reset(new Make_hex_mesh_result(std::move(r.value())));
        best_surface = std::move(s);
        best_pre = round == 0;
      }
      if (!r && (!best || r.error().message != internal::repeated_cut_message())) last = r.error();
      if (loops.empty() || (!r && r.error().message == internal::repeated_cut_message())) continue;
      (cheap ? cheap_tries : full_tries) += 1;
      if (cheap_tries >= max_cheap || full_tries >= max_full) break;
      // the loop nearest to the inverted hexes first
      std::size_t k = loops.size();
      if (!bad.empty()) {
        double best_d = HUGE_VAL;
        for (std::size_t i = 0; i < loops.size(); ++i)
          for (int v : loops[i]) {
            const double dd = internal::norm(internal::sub(work.points[std::size_t(v)], bad_centre));
            if (dd < best_d) {
              best_d = dd;
              k = i;
            }
          }
      }
      say(std::string(r ? "the mesh has inverted hexes" : "the cut solid could not be meshed (" + last.message + ")") +
          (k < loops.size() ? ": cutting again away from loop " + std::to_string(k + 1) + ", then each other loop"
                            : ": cutting again away from each loop in turn") + "\n");
      if (k < loops.size()) plan_with(plan, loops[k]);
      for (std::size_t i = 0; i < loops.size(); ++i)
        if (i != k) plan_with(plan, loops[i]);
    }
  }
  if (!best) return fail(last);
  Make_hex_mesh_result r = std::move(*best);
  surface = std::move(best_surface);
  const Simplify_report cut_simplify = r.simplify;
  r.simplify = pre;
  if (!best_pre) {
    // the second round: the solid's surface was not simplified first
    r.simplify = Simplify_report();
    r.simplify.quads_before = raw.quads.size();
    r.simplify.quads = raw.quads.size();
  }
  if (cut_simplify.modified) {
    r.simplify.modified = true;
    r.simplify.quads = cut_simplify.quads;
    r.simplify.collapsed += cut_simplify.collapsed;
    r.simplify.pillows += cut_simplify.pillows;
    r.simplify.pillowed_quads += cut_simplify.pillowed_quads;
    r.simplify.doublets += cut_simplify.doublets;
    r.simplify.self_intersection_quads_after = cut_simplify.self_intersection_quads_after;
    r.simplify.seconds += cut_simplify.seconds;
  }
  to_user(surface, &r.mesh, frame, original);
  return r;
}

/// \ingroup PkgWhiskerWeavingRef
/// `make_hex_mesh_of_handlebody()` with the default policy and no visitor.
inline Result<Make_hex_mesh_result> make_hex_mesh_of_handlebody(Quad_surface& surface, std::size_t genus,
                                                                const Make_hex_mesh_options& options = {}) {
  Weave_visitor_base v;
  return make_hex_mesh_of_handlebody(surface, genus, Default_weaving_policy(), options, v);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_HANDLES_H
