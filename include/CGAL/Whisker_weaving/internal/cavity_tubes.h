// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_TUBES_H
#define CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_TUBES_H

// EXPERIMENTAL, NOT USED BY THE PIPELINE: solids with cavities, drilled
// into a ball by tubes. It does not give valid meshes yet (see below and
// test_cavity_tubes.cpp); `make_hex_meshes()` still refuses solids with
// cavities.
//
// Each cavity is joined to the rest of the solid's boundary by a tube, a
// column of hexes of one quad's cross-section drilled through the material
// from a quad of the cavity's wall to a quad of the outer shell (or of a
// cavity already joined). The solid without its tubes is a ball: its
// boundary is the shells without the tubes' end quads, joined by the tubes'
// side walls (4 quads around per layer). That ball is meshed with the side
// walls frozen (loop simplification, the weave and paper section 5 leave
// them as they are), the columns are added on the walls' nodes, and the
// whole solid is finished (padding, smoothing, untangling) with the tubes'
// inner nodes free.
//
// Why a tube and not a cut surface: a cut of a solid with a cavity along a
// surface joining two shells must be an annulus (a disc has one boundary
// loop, on one shell), and cutting along an annulus gives two balls whose
// common interface must be kept identical on both sides. A tube is the
// smallest such second ball: its mesh is one column of hexes known
// beforehand, so only one ball is woven and nothing has to be mirrored.
//
// What was measured (24 Dec 2026): the drilling is right (a closed,
// consistently oriented genus-0 surface of the expected volume), but the
// weave of the drilled ball is not: on a 6x6x6 box with a 2x2x2 cavity
// (structured, every loop simple) the first curve it shrinks is a ring of
// a tube's wall, closed by hexes inside the tube (the wrong side: the
// dihedral-angle rules do not tell a reflex fold from a convex one), and
// the mesh keeps inverted hexes; on the hollow sphere about 1100 of 6300
// hexes stay inverted. A rule rejecting hexes on reflex folds removes the
// hexes in the tube but not the inverted ones. Next: the annulus cut into
// two balls sharing their interface (the assemblies' core), whose sheets
// follow the shell.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/handles.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/internal/handle_cuts.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

namespace internal {

/// The closed components of `s` (quads sharing a node are in the same
/// component), numbered in the order of their first quad: component of each quad.
inline std::vector<int> quad_components(const Quad_surface& s, std::size_t& count) {
  std::vector<int> up(s.points.size());
  std::iota(up.begin(), up.end(), 0);
  auto find = [&](int x) {
    while (up[std::size_t(x)] != x) x = up[std::size_t(x)] = up[std::size_t(up[std::size_t(x)])];
    return x;
  };
  for (const auto& q : s.quads)
    for (int i = 1; i < 4; ++i) {
      const int a = find(q[0]), b = find(q[i]);
      if (a != b) up[std::size_t((std::max)(a, b))] = (std::min)(a, b);
    }
  std::vector<int> id(s.points.size(), -1), out;
  count = 0;
  for (const auto& q : s.quads) {
    const int r = find(q[0]);
    if (id[std::size_t(r)] < 0) id[std::size_t(r)] = int(count++);
    out.push_back(id[std::size_t(r)]);
  }
  return out;
}

/// Six times the signed volume each component of `s` encloses (positive
/// when its quads face away from the volume), quads split along q0-q2.
inline std::vector<double> component_volumes6(const Quad_surface& s, const std::vector<int>& comp, std::size_t count) {
  std::vector<double> v(count, 0.0);
  for (std::size_t k = 0; k < s.quads.size(); ++k) {
    const auto& q = s.quads[k];
    const Point_3d &a = s.points[std::size_t(q[0])], &b = s.points[std::size_t(q[1])], &c = s.points[std::size_t(q[2])],
                   &d = s.points[std::size_t(q[3])];
    v[std::size_t(comp[k])] += dot(a, cross(b, c)) + dot(a, cross(c, d));
  }
  return v;
}

/// One tube: the end quads (numbering of the solid's surface) and the rings
/// of 4 nodes from the `to` end to the cavity's end (numbering of the
/// drilled surface; the end rings are the end quads' corners).
struct Tube {
  std::size_t cavity = 0, to = 0;
  std::array<int, 4> cavity_quad{{-1, -1, -1, -1}}, to_quad{{-1, -1, -1, -1}};
  std::vector<std::array<int, 4>> rings;
  double length = 0;
};

/// The solid's surface drilled by its tubes: a closed genus-0 surface (the
/// shells without the tubes' end quads, then the tubes' side walls).
struct Drilled_solid {
  Quad_surface surface;
  std::vector<char> frozen;                      // the side walls' nodes
  std::vector<std::array<int, 4>> frozen_quads;  // the side walls' quads
  std::vector<char> interior;                    // the tubes' inner rings (interior once filled)
  std::vector<Tube> tubes;
};

/// The end quads of a tube from `cavity` to a shell already joined, the
/// best of the candidates not `banned`: the quad centres c_i (on the
/// cavity) and c_o, whose normals point along the axis c_o - c_i on both
/// ends (cosines above 0.8), the shortest axis over the cosines' product;
/// the axis and the four corner lines inside the material (winding number
/// of the solid's surface above 0.6 at 7 points each) and at least 1.5
/// edge lengths from the axes of the tubes already made. False when none.
inline bool choose_tube(const Quad_surface& s, const std::vector<int>& comp, std::size_t cavity,
                        const std::vector<char>& joined, const std::vector<char>& banned, const std::vector<Tube>& made,
                        Tube& out) {
  const std::size_t Q = s.quads.size();
  std::vector<Point_3d> centre(Q), normal(Q);
  std::vector<double> edge(Q);
  for (std::size_t k = 0; k < Q; ++k) {
    const auto& q = s.quads[k];
    Point_3d c{{0, 0, 0}};
    double e = 0;
    for (int i = 0; i < 4; ++i) {
      c = add(c, s.points[std::size_t(q[i])]);
      e += norm(sub(s.points[std::size_t(q[(i + 1) % 4])], s.points[std::size_t(q[i])]));
    }
    centre[k] = scale(c, 0.25);
    edge[k] = e / 4;
    const Point_3d n = quad_normal(s, q);
    const double l = norm(n);
    normal[k] = l > 0 ? scale(n, 1 / l) : n;
  }
  // a quad is a possible end unless banned or touching a tube's end
  std::vector<char> used(s.points.size(), 0);
  for (const Tube& t : made)
    for (int v : t.cavity_quad) used[std::size_t(v)] = 1;
  for (const Tube& t : made)
    for (int v : t.to_quad) used[std::size_t(v)] = 1;
  auto free_quad = [&](std::size_t k) {
    if (banned[k]) return false;
    for (int v : s.quads[k])
      if (used[std::size_t(v)]) return false;
    return true;
  };
  struct Candidate {
    double score;
    std::size_t ci, co;
  };
  std::vector<Candidate> cand;
  for (std::size_t ci = 0; ci < Q; ++ci) {
    if (std::size_t(comp[ci]) != cavity || !free_quad(ci)) continue;
    for (std::size_t co = 0; co < Q; ++co) {
      if (!joined[std::size_t(comp[co])] || !free_quad(co)) continue;
      const Point_3d d = sub(centre[co], centre[ci]);
      const double L = norm(d);
      if (!(L > 0)) continue;
      const double cos_i = -dot(normal[ci], d) / L, cos_o = dot(normal[co], d) / L;
      if (cos_i < 0.8 || cos_o < 0.8) continue;
      cand.push_back({L / (cos_i * cos_o), ci, co});
    }
  }
  std::stable_sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  const std::size_t checks = (std::min)(cand.size(), std::size_t(200));
  for (std::size_t k = 0; k < checks; ++k) {
    const Candidate& c = cand[k];
    const auto &qi = s.quads[c.ci], &qo = s.quads[c.co];
    // corner a_k of the outer end goes to b_(shift - k) of the cavity's end
    // (the two quads face opposite ways along the axis): the least twist
    int shift = 0;
    double best = HUGE_VAL;
    for (int sh = 0; sh < 4; ++sh) {
      double e = 0;
      for (int i = 0; i < 4; ++i) {
        const Point_3d a = sub(s.points[std::size_t(qo[i])], centre[c.co]);
        const Point_3d b = sub(s.points[std::size_t(qi[(sh - i + 4) % 4])], centre[c.ci]);
        e += norm2(sub(a, b));
      }
      if (e < best) {
        best = e;
        shift = sh;
      }
    }
    std::array<std::pair<Point_3d, Point_3d>, 5> lines;
    lines[0] = {centre[c.co], centre[c.ci]};
    for (int i = 0; i < 4; ++i)
      lines[std::size_t(i) + 1] = {s.points[std::size_t(qo[i])], s.points[std::size_t(qi[(shift - i + 4) % 4])]};
    bool inside = true;
    for (const auto& ln : lines)
      for (int j = 1; j <= 7 && inside; ++j) {
        const Point_3d p = add(ln.first, scale(sub(ln.second, ln.first), j / 8.0));
        inside = winding_number(s, p) > 0.6;
      }
    if (!inside) continue;
    const double h = (edge[c.ci] + edge[c.co]) / 2;
    bool apart = true;
    for (const Tube& t : made) {
      Point_3d tc{{0, 0, 0}}, ti{{0, 0, 0}};
      for (int v = 0; v < 4; ++v) {
        tc = add(tc, s.points[std::size_t(t.to_quad[std::size_t(v)])]);
        ti = add(ti, s.points[std::size_t(t.cavity_quad[std::size_t(v)])]);
      }
      tc = scale(tc, 0.25);
      ti = scale(ti, 0.25);
      for (int i = 0; i <= 8 && apart; ++i)
        for (int j = 0; j <= 8 && apart; ++j) {
          const Point_3d p = add(centre[c.co], scale(sub(centre[c.ci], centre[c.co]), i / 8.0));
          const Point_3d q = add(tc, scale(sub(ti, tc), j / 8.0));
          apart = norm(sub(p, q)) > 1.5 * h;
        }
    }
    if (!apart) continue;
    out = Tube();
    out.cavity = cavity;
    out.to = std::size_t(comp[c.co]);
    out.to_quad = qo;
    for (int i = 0; i < 4; ++i) out.cavity_quad[std::size_t(i)] = qi[std::size_t((shift - i + 4) % 4)];
    out.length = norm(sub(centre[c.co], centre[c.ci]));
    // one layer per edge length, at least one
    const long layers = (std::max)(1L, std::lround(out.length / h));
    out.rings.assign(std::size_t(layers) + 1, std::array<int, 4>{{-1, -1, -1, -1}});
    return true;
  }
  return false;
}

/// Joins every cavity of the solid `s` (components of `comp` with a
/// negative volume; exactly one, `outer`, positive) by a tube to the outer
/// shell or a cavity joined before it (the shortest tube first), and drills
/// them: the result is a closed genus-0 surface. False (with `message`)
/// when a cavity has no tube.
inline bool drill_cavities(const Quad_surface& s, const std::vector<int>& comp, std::size_t count, std::size_t outer,
                           const std::vector<char>& banned, Drilled_solid& out, std::string& message) {
  std::vector<char> joined(count, 0);
  joined[outer] = 1;
  out = Drilled_solid();
  for (std::size_t step = 1; step < count; ++step) {
    // the shortest tube of any cavity not yet joined
    Tube best;
    bool found = false;
    for (std::size_t c = 0; c < count; ++c) {
      if (joined[c]) continue;
      Tube t;
      if (!choose_tube(s, comp, c, joined, banned, out.tubes, t)) continue;
      if (!found || t.length < best.length) {
        best = t;
        found = true;
      }
    }
    if (!found) {
      for (std::size_t c = 0; c < count; ++c)
        if (!joined[c]) {
          message = "no tube through the material joins cavity (component " + std::to_string(c + 1) +
                    ") to the outer shell or another cavity";
          break;
        }
      return false;
    }
    joined[best.cavity] = 1;
    out.tubes.push_back(best);
  }
  // the drilled surface: the shells without the end quads, then the walls
  Quad_surface& d = out.surface;
  d.points = s.points;
  std::vector<std::array<int, 4>> ends;
  for (const Tube& t : out.tubes) {
    std::array<int, 4> a = t.to_quad, b;
    // the cavity's end quad as the surface has it: b_(shift - i) order reversed back
    for (int i = 0; i < 4; ++i) b[std::size_t(i)] = t.cavity_quad[std::size_t((4 - i) % 4)];
    ends.push_back(a);
    ends.push_back(b);
  }
  for (const auto& q : s.quads) {
    bool end = false;
    for (const auto& e : ends) {
      // same quad up to rotation
      for (int r = 0; r < 4 && !end; ++r)
        end = q[0] == e[std::size_t(r)] && q[1] == e[std::size_t((r + 1) % 4)] && q[2] == e[std::size_t((r + 2) % 4)] &&
              q[3] == e[std::size_t((r + 3) % 4)];
    }
    if (!end) d.quads.push_back(q);
  }
  out.frozen.assign(d.points.size(), 0);
  out.interior.assign(d.points.size(), 0);
  for (Tube& t : out.tubes) {
    const std::size_t n = t.rings.size() - 1;
    t.rings.front() = t.to_quad;
    t.rings.back() = t.cavity_quad;
    for (std::size_t j = 1; j < n; ++j)
      for (int i = 0; i < 4; ++i) {
        const Point_3d& a = s.points[std::size_t(t.to_quad[std::size_t(i)])];
        const Point_3d& b = s.points[std::size_t(t.cavity_quad[std::size_t(i)])];
        t.rings[j][std::size_t(i)] = int(d.points.size());
        d.points.push_back(add(a, scale(sub(b, a), double(j) / double(n))));
        out.frozen.push_back(1);
        out.interior.push_back(1);
      }
    for (const auto& ring : t.rings)
      for (int v : ring) out.frozen[std::size_t(v)] = 1;
    // each wall quad has the end quad's edge (a_i, a_i+1) in that direction
    // at the outer end, and the cavity's end quad's edge at the other
    for (std::size_t j = 0; j < n; ++j)
      for (int i = 0; i < 4; ++i) {
        const int i1 = (i + 1) % 4;
        const std::array<int, 4> q{{t.rings[j][std::size_t(i)], t.rings[j][std::size_t(i1)],
                                    t.rings[j + 1][std::size_t(i1)], t.rings[j + 1][std::size_t(i)]}};
        d.quads.push_back(q);
        out.frozen_quads.push_back(q);
      }
  }
  return true;
}

/// One try of `mesh_solid_with_cavities()` on the unit-frame
/// surface `s`: drilled without the end quads `banned`, the ball meshed with
/// the tubes' walls frozen, the columns added, the finish. On success
/// `surface` is the solid's mesh boundary.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_drilled_solid(Quad_surface& surface, const std::vector<int>& comp, std::size_t count,
                                                std::size_t outer, const WeavingPolicy& policy,
                                                const Make_hex_mesh_options& options, Visitor& visitor,
                                                const std::vector<char>& banned, std::vector<Tube>& tubes) {
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  Make_hex_mesh_result r;
  Drilled_solid drilled;
  std::string why;
  if (!drill_cavities(surface, comp, count, outer, banned, drilled, why)) return Error(Error_kind::cannot_mesh, why);
  tubes = drilled.tubes;
  for (std::size_t k = 0; k < tubes.size(); ++k) {
    const Tube& t = tubes[k];
    say("tube " + std::to_string(k + 1) + ": component " + std::to_string(t.cavity + 1) + " to component " +
        std::to_string(t.to + 1) + ", " + std::to_string(t.rings.size() - 1) + " hexes\n");
  }
  Quad_surface ball = drilled.surface;
  std::vector<int> ball_map(ball.points.size());
  std::iota(ball_map.begin(), ball_map.end(), 0);
  std::vector<std::array<int, 4>> walls = drilled.frozen_quads;
  const Surface_stc stc = compute_surface_stc(ball);
  if (!stc.self_intersection_quads.empty() || ball.quads.size() % 2 != 0 || !doublet_nodes(ball).empty()) {
    if (options.fixed_surface)
      return Error(Error_kind::cannot_mesh, "cannot mesh the fixed surface: the loops of the drilled solid "
                                            "self-intersect, its quad count is odd or it has a node in only two quads");
    Result<Simplify_report> s = simplify_loops_frozen(ball, options.simplify, drilled.frozen, walls, {}, ball_map);
    if (!s) return s.error();
    r.simplify = s.value();
  }
  Weave_result w = weave(ball, policy, options.weave, visitor);
  r.weave = w.report;
  r.degeneracies = w.degeneracies;
  if (!w.report.complete) return Error(Error_kind::cannot_mesh, "the weave did not complete: " + w.report.message);
  r.mesh = std::move(w.mesh);
  std::vector<int> mesh_of = w.surface_node_map;
  if (w.degeneracies.total() > 0) {
    say("resolving " + std::to_string(w.degeneracies.total()) + " degeneracies of the drilled solid\n");
    Resolve_options ro;
    ro.surface_node_map = &mesh_of;
    ro.max_pillows = options.finish.max_pillows;
    ro.progress = options.finish.progress;
    Result<Resolve_report> res = resolve_degeneracies(r.mesh, ball, ro);
    if (!res) return Error(res.error().kind, "resolving the degeneracies of the drilled solid: " + res.error().message);
    if (!res.value().valid)
      return Error(Error_kind::cannot_mesh, "the degeneracies of the drilled solid's weave were not all resolved" +
                                                (res.value().notes.empty() ? std::string() : ": " + res.value().notes.front()));
    mesh_of = res.value().surface_node_map;
  }
  // the columns, on the walls' nodes as the ball's mesh has them
  auto node = [&](int v) { return ball_map[std::size_t(v)] < 0 ? -1 : mesh_of[std::size_t(ball_map[std::size_t(v)])]; };
  const std::size_t N = r.mesh.points.size();
  for (const Tube& t : tubes)
    for (std::size_t j = 0; j + 1 < t.rings.size(); ++j) {
      std::array<int, 8> h;
      for (int i = 0; i < 4; ++i) {
        h[std::size_t(i)] = node(t.rings[j][std::size_t(i)]);
        h[std::size_t(i) + 4] = node(t.rings[j + 1][std::size_t(i)]);
      }
      for (int v : h)
        if (v < 0) return Error(Error_kind::internal, "mesh_drilled_solid: a node of a tube's wall was removed");
      std::array<Point_3d, 8> p;
      for (int i = 0; i < 8; ++i) p[std::size_t(i)] = r.mesh.points[std::size_t(h[std::size_t(i)])];
      if (is_inverted(p)) {
        std::swap_ranges(h.begin(), h.begin() + 4, h.begin() + 4);
      }
      r.mesh.hexes.push_back(h);
      if (!r.mesh.block.empty()) r.mesh.block.push_back(r.mesh.block.back());
      for (std::size_t jj : {j, j + 1})
        if (jj > 0 && jj + 1 < t.rings.size() && r.mesh.on_surface.size() == N)
          for (int v : t.rings[jj]) r.mesh.on_surface[std::size_t(node(v))] = 0;
    }
  // the solid's surface: the ball's quads but the walls, and the tubes' end quads
  std::vector<std::array<int, 4>> wall_now;
  for (auto q : walls) {
    for (int& v : q) v = ball_map[std::size_t(v)];
    wall_now.push_back(q);
  }
  std::sort(wall_now.begin(), wall_now.end());
  std::vector<std::array<int, 4>> quads;
  for (const auto& q : ball.quads)
    if (!std::binary_search(wall_now.begin(), wall_now.end(), q)) quads.push_back(q);
  for (const Tube& t : tubes) {
    std::array<int, 4> a = t.to_quad, b;
    for (int i = 0; i < 4; ++i) b[std::size_t(i)] = t.cavity_quad[std::size_t((4 - i) % 4)];
    for (int& v : a) v = ball_map[std::size_t(v)];
    for (int& v : b) v = ball_map[std::size_t(v)];
    quads.push_back(a);
    quads.push_back(b);
  }
  Quad_surface solid_surface;
  std::vector<int> solid_map, sid(ball.points.size(), -1);
  for (const auto& q : quads) {
    std::array<int, 4> out;
    for (int i = 0; i < 4; ++i) {
      const int v = q[std::size_t(i)];
      if (sid[std::size_t(v)] < 0) {
        sid[std::size_t(v)] = int(solid_surface.points.size());
        solid_surface.points.push_back(ball.points[std::size_t(v)]);
        solid_map.push_back(mesh_of[std::size_t(v)]);
      }
      out[std::size_t(i)] = sid[std::size_t(v)];
    }
    solid_surface.quads.push_back(out);
  }
  surface = solid_surface;
  r.finish = finish_hex_mesh(r.mesh, surface, w.degeneracies, solid_map, options.finish);
  drop_unused_nodes(r.mesh);
  r.quality = compute_quality(r.mesh);
  r.validity = check_hex_mesh(r.mesh, &surface, false);
  return r;
}

/// EXPERIMENTAL (does not give valid meshes yet): `make_hex_mesh()` for a
/// solid with cavities: `surface` has several
/// closed genus-0 components, one (the outer shell) facing away from the
/// solid with a positive enclosed volume, the others (the cavities' walls,
/// inside it) facing into their cavities, away from the solid (a negative
/// enclosed volume), as `decompose_into_solids()` gives a solid's shells.
///  1. each cavity is joined by a tube (a column of hexes of one quad's
///     cross-section, one layer per edge length) to the outer shell or to a
///     cavity joined before, through the material;
///  2. the solid without the tubes is a ball: it is meshed (loop
///     simplification, the weave, paper section 5) with the tubes' side
///     walls frozen;
///  3. the columns are added on the walls' nodes and `finish_hex_mesh()`
///     (padding, smoothing, untangling) runs on the whole solid.
/// When a try fails or gives inverted hexes, the tubes are drilled again
/// elsewhere (their end quads left out), up to 3 tries; the best mesh
/// (fewest inverted hexes) is returned. `surface` comes back as the mesh's
/// boundary (its components in the same order). Everything is computed in
/// the surface's unit frame, as in `make_hex_mesh()`.
///
/// Fails (`cannot_mesh`) when the components are not one outer shell and
/// cavities, a cavity has no tube through the material, or no try gives a
/// mesh; with `fixed_surface`, unless the drilled solid's loops are simple.
template <class WeavingPolicy, class Visitor>
Result<Make_hex_mesh_result> mesh_solid_with_cavities(Quad_surface& surface, const WeavingPolicy& policy,
                                                                  const Make_hex_mesh_options& options,
                                                                  Visitor& visitor) {
  const std::vector<Point_3d> original = surface.points;
  const Coordinate_frame frame = unit_frame(surface);
  to_internal(surface, frame);
  auto fail = [&](const Error& e) {
    to_user(surface, nullptr, frame, original);
    return Error(e.kind, "mesh_solid_with_cavities: " + e.message);
  };
  auto say = [&](const std::string& line) {
    if (options.finish.progress) options.finish.progress(line);
  };
  std::size_t count = 0;
  const std::vector<int> comp = internal::quad_components(surface, count);
  const std::vector<double> vol = internal::component_volumes6(surface, comp, count);
  std::size_t outer = count, positive = 0;
  for (std::size_t c = 0; c < count; ++c)
    if (vol[c] > 0) {
      outer = c;
      ++positive;
    }
  if (count < 2 || positive != 1)
    return fail(Error(Error_kind::cannot_mesh, "the surface must have one outer shell (positive enclosed volume) and "
                                               "cavities (negative): it has " +
                                                   std::to_string(count) + " components, " + std::to_string(positive) +
                                                   " of them positive"));
  std::vector<char> banned(surface.quads.size(), 0);
  std::unique_ptr<Make_hex_mesh_result> best;
  Quad_surface best_surface;
  Error last;
  for (int attempt = 0; attempt < 3; ++attempt) {
    Quad_surface s = surface;
    std::vector<internal::Tube> tubes;
    Result<Make_hex_mesh_result> r =
        internal::mesh_drilled_solid(s, comp, count, outer, policy, options, visitor, banned, tubes);
    if (r && r.value().validity.valid) {
      best.reset(new Make_hex_mesh_result(std::move(r.value())));
      best_surface = std::move(s);
      break;
    }
    if (r && (!best || r.value().quality.inverted < best->quality.inverted)) {
      best.reset(new Make_hex_mesh_result(std::move(r.value())));
      best_surface = std::move(s);
    }
    if (!r) last = r.error();
    if (tubes.empty()) break;  // no tube: another try finds none either
    // the next try drills elsewhere: these end quads are left out
    for (const internal::Tube& t : tubes)
      for (std::size_t k = 0; k < surface.quads.size(); ++k)
        for (int v : surface.quads[k])
          for (const auto& e : {t.to_quad, t.cavity_quad})
            for (int u : e)
              if (u == v) banned[k] = 1;
    say(std::string(r ? "the mesh has inverted hexes" : "the drilled solid could not be meshed (" + last.message + ")") +
        ": drilling the tubes again elsewhere\n");
  }
  if (!best) return fail(last);
  Make_hex_mesh_result r = std::move(*best);
  surface = std::move(best_surface);
  to_user(surface, &r.mesh, frame, original);
  return r;
}

}  // namespace internal

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_CAVITY_TUBES_H
