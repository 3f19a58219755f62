// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
/// \file solids.h
/// Inputs of several closed components (paper §7, "non-ball geometry"):
/// `decompose_into_solids()` finds the closed components of a quad soup,
/// validates each, tells by containment and orientation which bound a
/// solid and which a cavity of one, and `make_hex_meshes()` meshes the
/// solids independently, on the threads, into one mesh with a `block` per
/// solid.
///
/// What is meshed today: a ball (a genus-0 shell) with `make_hex_mesh()`, a
/// solid with through-holes (a shell of genus g > 0, accepted when the
/// decomposition's `Validation_options` has `allow_handles`) with
/// `make_hex_mesh_of_handlebody()` (handles.h), a genus-0 shell with
/// genus-0 cavities by cuts into balls along annuli, one plane through each
/// cavity (internal/cavity_cut.h). A solid with a cavity and through-holes,
/// and an inclusion (a shell inside a solid and oriented like it: a region
/// of its own: `Error_kind::inclusion`, an assembly for assemblies.h) are
/// recognised and refused with a message naming them.

#ifndef CGAL_WHISKER_WEAVING_SOLIDS_H
#define CGAL_WHISKER_WEAVING_SOLIDS_H

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/handles.h>
#include <CGAL/Whisker_weaving/internal/cavity_cut.h>
#include <CGAL/Whisker_weaving/internal/handle_cuts.h>
#include <CGAL/Whisker_weaving/internal/union_find.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// One closed component of the input and its part in a solid.
struct Shell {
  /// the component, validated and oriented outward of the volume it encloses
  /// (for a cavity: the quads face away from the solid; see `role`)
  Quad_surface surface;
  /// what validation found and repaired
  Surface_report report;
  /// the input faces of this component, in order (quad i of `surface` is input face `faces[i]`)
  std::vector<std::size_t> faces;
  /// the signed volume the component encloses as given in the input
  /// (negative: its quads faced into the space it encloses)
  double input_volume = 0;
  /// number of other components it lies inside
  int depth = 0;
  /// the component it lies directly inside (-1: none)
  int parent = -1;
  /// the part a component plays
  enum Role {
    outer,  ///< the outer shell of a solid
    cavity  ///< a cavity of a solid
  };
  /// the outer shell of a solid, or a cavity of one
  Role role = outer;
  /// the solid it bounds (index into `Solid_decomposition::solids`)
  int solid = -1;
};

/// \ingroup PkgWhiskerWeavingRef
/// A solid: an outer shell and the cavities inside it.
struct Solid {
  int outer = -1;             ///< its outer shell (index into `Solid_decomposition::shells`)
  std::vector<int> cavities;  ///< its cavities (indices into `Solid_decomposition::shells`)
};

/// \ingroup PkgWhiskerWeavingRef
/// The closed components of an input and the solids they bound.
struct Solid_decomposition {
  std::vector<Shell> shells;  ///< the components, in the order of their first face in the input
  std::vector<Solid> solids;  ///< the solids, in the order of their outer shell
  std::vector<std::string> notes;  ///< what was repaired, in words
};

namespace internal {

inline std::string shell_name(std::size_t k, const Shell& s) {
  return "component " + std::to_string(k + 1) + " (" + std::to_string(s.faces.size()) +
         " quads, input faces from " + std::to_string(s.faces.front()) + ")";
}

/// The boundary of solid `s` as one surface: its outer shell facing away
/// from the solid, then its cavities' walls, each facing into its cavity
/// (away from the solid: a negative enclosed volume).
inline Quad_surface solid_surface(const Solid_decomposition& d, const Solid& s) {
  Quad_surface out = d.shells[std::size_t(s.outer)].surface;
  for (int c : s.cavities) {
    const Quad_surface& w = d.shells[std::size_t(c)].surface;
    std::size_t one = 1;
    const bool faces_out = component_volumes6(w, std::vector<int>(w.quads.size(), 0), one)[0] > 0;
    const int off = int(out.points.size());
    out.points.insert(out.points.end(), w.points.begin(), w.points.end());
    for (auto q : w.quads) {
      for (int& v : q) v += off;
      if (faces_out) std::swap(q[1], q[3]);
      out.quads.push_back(q);
    }
  }
  return out;
}

/// The first stage of `decompose_into_solids()` when the soup has several
/// components: splits `soup` by shared vertices (every check before the one
/// of the components passed on the whole soup: indices, coordinates, quads,
/// manifoldness) into its components, in the order of their first face,
/// and validates each (`validate_surface()`, its error prefixed with the
/// component's name) into a shell of `d`.
inline Status validate_components(const Polygon_soup& soup, const Validation_options& options,
                                  Solid_decomposition& d) {
  const std::size_t nv = soup.points.size();
  Union_find up(nv);
  for (const auto& f : soup.faces)
    for (std::size_t i = 1; i < f.size(); ++i) up.unite(std::size_t(f[0]), std::size_t(f[i]));
  std::vector<int> comp_of_root(nv, -1);
  std::vector<std::vector<std::size_t>> comp_faces;
  for (std::size_t fi = 0; fi < soup.faces.size(); ++fi) {
    const std::size_t r = up.find(std::size_t(soup.faces[fi][0]));
    if (comp_of_root[r] < 0) {
      comp_of_root[r] = int(comp_faces.size());
      comp_faces.emplace_back();
    }
    comp_faces[std::size_t(comp_of_root[r])].push_back(fi);
  }
  for (std::size_t k = 0; k < comp_faces.size(); ++k) {
    Polygon_soup sub;
    std::vector<long long> local(nv, -1);
    for (std::size_t fi : comp_faces[k]) {
      std::vector<long long> f;
      for (long long v : soup.faces[fi]) {
        if (local[std::size_t(v)] < 0) {
          local[std::size_t(v)] = static_cast<long long>(sub.points.size());
          sub.points.push_back(soup.points[std::size_t(v)]);
        }
        f.push_back(local[std::size_t(v)]);
      }
      sub.faces.push_back(std::move(f));
    }
    Shell s;
    s.faces = comp_faces[k];
    Result<Validated_surface> v = validate_surface(sub, options);
    if (!v) {
      return Error(v.error().kind, shell_name(k, s) + ": " + v.error().message);
    }
    s.surface = v.value().surface;
    s.report = v.value().report;
    s.input_volume = s.report.enclosed_volume * (s.report.was_inward ? -1 : 1);
    d.shells.push_back(std::move(s));
  }
  return Status();
}

/// Containment: `inside[a][b]` when shell a lies inside shell b, by the
/// winding number around b of up to 16 sampled nodes of a (those outside
/// b's bounding box are outside). Refused (`Error_kind::crossing_shells`)
/// when some sampled nodes are inside and some outside (the shells cross),
/// when all are on b, or when two shells each lie inside the other.
inline Status find_containment(const Solid_decomposition& d, std::vector<std::vector<char>>& inside) {
  const std::size_t n = d.shells.size();
  std::vector<std::array<double, 6>> box(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& b = box[k];
    b = {{HUGE_VAL, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL}};
    for (const Point_3d& p : d.shells[k].surface.points)
      for (int a = 0; a < 3; ++a) {
        b[std::size_t(a)] = (std::min)(b[std::size_t(a)], p[a]);
        b[std::size_t(a) + 3] = (std::max)(b[std::size_t(a) + 3], p[a]);
      }
  }
  inside.assign(n, std::vector<char>(n, 0));
  for (std::size_t a = 0; a < n; ++a) {
    const Quad_surface& sa = d.shells[a].surface;
    const std::size_t np = sa.points.size(), samples = (std::min)(np, std::size_t(16));
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      int in = 0, out = 0;
      for (std::size_t i = 0; i < samples; ++i) {
        const Point_3d& p = sa.points[i * np / samples];
        bool in_box = true;
        for (int c = 0; c < 3; ++c)
          in_box = in_box && p[c] >= box[b][std::size_t(c)] && p[c] <= box[b][std::size_t(c) + 3];
        const double w = in_box ? winding_number(d.shells[b].surface, p) : 0.0;
        if (std::abs(w - 1) < 0.25) ++in;
        else if (std::abs(w) < 0.25) ++out;
        // about 1/2: the node is on the other surface; decided by the others
      }
      if (in > 0 && out > 0)
        return Error(Error_kind::crossing_shells,
                     shell_name(a, d.shells[a]) + " and " + shell_name(b, d.shells[b]) +
                         " cross each other (" + std::to_string(in) + " of the sampled nodes of the first are inside "
                         "the second, " + std::to_string(out) + " outside): together they bound no solid");
      if (in == 0 && out == 0)
        return Error(Error_kind::crossing_shells, shell_name(a, d.shells[a]) + " lies on " +
                                                      shell_name(b, d.shells[b]) +
                                                      " (every sampled node of the first is on the second)");
      inside[a][b] = in > 0;
    }
  }
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (inside[a][b] && inside[b][a])
        return Error(Error_kind::crossing_shells, shell_name(a, d.shells[a]) + " and " +
                                                      shell_name(b, d.shells[b]) +
                                                      " each lie inside the other: they cross or coincide");
  return Status();
}

/// Each shell's parent, the smallest (by enclosed volume) of the shells it
/// lies inside (`inside[a][b]`: a inside b), and its depth, their number.
inline void set_parents_and_depths(const std::vector<std::vector<char>>& inside, Solid_decomposition& d) {
  // parent: the smallest container; depth: the number of containers
  const std::size_t n = d.shells.size();
  for (std::size_t a = 0; a < n; ++a) {
    double best = HUGE_VAL;
    for (std::size_t b = 0; b < n; ++b)
      if (inside[a][b]) {
        ++d.shells[a].depth;
        const double v = std::abs(d.shells[b].input_volume);
        if (v < best) {
          best = v;
          d.shells[a].parent = int(b);
        }
      }
  }
}

/// Roles and solids: a shell at even depth (inside an even number of
/// others) is the outer shell of a solid (noted when it was given inward),
/// one at odd depth a cavity of its parent's solid, which must face into
/// the space it encloses (else it bounds an inclusion: refused,
/// `Error_kind::inclusion`). Then the solids, in the order of their outer
/// shells, and their cavities.
inline Status assign_roles_and_solids(Solid_decomposition& d) {
  const std::size_t n = d.shells.size();
  // ---- roles, by depth: even = outer shell, odd = cavity of its parent
  for (std::size_t a = 0; a < n; ++a) {
    Shell& s = d.shells[a];
    if (s.depth % 2 == 0) {
      s.role = Shell::outer;
      if (s.input_volume < 0)
        d.notes.push_back(shell_name(a, s) + " bounds a solid and was given inward; it was turned outward");
    } else {
      s.role = Shell::cavity;
      if (s.input_volume > 0) {
        const std::size_t p = std::size_t(s.parent);
        return Error(Error_kind::inclusion,
                     shell_name(a, s) + " lies inside " + shell_name(p, d.shells[p]) +
                         " and is oriented like it: it bounds an inclusion (a region of its own inside that solid: "
                         "the input is an assembly, decompose_assembly()); if it bounds a cavity, orient its quads "
                         "towards the space it encloses (away from the solid)");
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a)
    if (d.shells[a].role == Shell::outer) {
      d.shells[a].solid = int(d.solids.size());
      d.solids.push_back(Solid{int(a), {}});
    }
  for (std::size_t a = 0; a < n; ++a)
    if (d.shells[a].role == Shell::cavity) {
      const int s = d.shells[std::size_t(d.shells[a].parent)].solid;
      d.shells[a].solid = s;
      d.solids[std::size_t(s)].cavities.push_back(int(a));
    }
  return Status();
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Splits `soup` into its closed components, validates each
/// (`validate_surface()`: the whole soup first, so that every defect is
/// named with the input's face and vertex indices), and decides which bound
/// a solid and which a cavity:
/// - a component inside no other, or inside a cavity, is the outer shell of
///   a solid (turned outward if it was given inward, with a note);
/// - a component directly inside a solid's outer shell is a cavity of that
///   solid when its quads face into the space it encloses (away from the
///   solid); one oriented like its container bounds an inclusion (a region
///   of its own inside the solid, the assemblies' case): refused
///   (`Error_kind::inclusion`: `is_assembly_input()`), never flipped into a cavity;
/// - components that cross each other (some of the sampled nodes of one
///   inside the other, some outside) bound no solid: `Error_kind::crossing_shells`.
///
/// Containment is decided by the winding number of sampled nodes of one
/// component around the other (up to 16 nodes each; a crossing between
/// them is not searched for).
inline Result<Solid_decomposition> decompose_into_solids(const Polygon_soup& soup,
                                                         const Validation_options& options = {}) {
  using namespace internal;
  Solid_decomposition d;
  Result<Validated_surface> whole = validate_surface(soup, options);
  if (whole) {
    Shell s;
    s.surface = whole.value().surface;
    s.report = whole.value().report;
    s.faces.resize(soup.faces.size());
    std::iota(s.faces.begin(), s.faces.end(), std::size_t(0));
    s.input_volume = s.report.enclosed_volume * (s.report.was_inward ? -1 : 1);
    s.solid = 0;
    d.shells.push_back(std::move(s));
    d.solids.push_back(Solid{0, {}});
    return d;
  }
  if (whole.error().kind != Error_kind::several_components) return whole.error();
  // ---- the components, each validated on its own
  if (Status st = validate_components(soup, options, d); !st.ok()) return st;
  // ---- containment: inside[a][b] when component a lies inside component b
  std::vector<std::vector<char>> inside;
  if (Status st = find_containment(d, inside); !st.ok()) return st;
  set_parents_and_depths(inside, d);
  // ---- roles, by depth: even = outer shell, odd = cavity of its parent
  if (Status st = assign_roles_and_solids(d); !st.ok()) return st;
  return d;
}

/// \ingroup PkgWhiskerWeavingRef
/// What `make_hex_meshes()` gives: one mesh of all the solids, a block per
/// solid, and each solid's own result.
struct Make_hex_meshes_result {
  /// all the solids' meshes, nodes and hexes in solid order; `mesh.block[h]`
  /// is 1 + the solid of hex h
  Hex_mesh mesh;
  /// the surfaces the mesh conforms to (each solid's, possibly modified by
  /// loop simplification), nodes and quads in solid order
  Quad_surface surface;
  /// each solid's result (its `mesh` is moved into `mesh` and left empty)
  std::vector<Make_hex_mesh_result> solids;
  /// the first node of each solid in `mesh`
  std::vector<std::size_t> first_node;
  /// the first hex of each solid in `mesh`
  std::vector<std::size_t> first_hex;
  /// the scaled Jacobians of all the solids' hexes, in `mesh` order (each
  /// solid's measured in its unit frame, as `make_hex_mesh()` does)
  Quality_report quality;
  /// true when every solid's mesh is valid
  bool valid = false;
};

/// \ingroup PkgWhiskerWeavingRef
/// Meshes every solid of `d` with `make_hex_mesh()` (a ball),
/// `make_hex_mesh_of_handlebody()` (an outer shell of genus > 0) or cuts
/// into balls along annuli (cavities, internal/cavity_cut.h), `policy` and `options`
/// (`options.finish.threads` threads in all: the solids run side by side,
/// each on its share of the threads; the mesh does not depend on the
/// number). Refused (`Error_kind::cannot_mesh`, naming the solid) when a
/// solid has a cavity and through-holes. When a solid's `make_hex_mesh()` fails, that error
/// is returned, prefixed with the solid. `options.finish.progress` lines are
/// prefixed with "[solid k] " when there are several solids.
///
/// \tparam WeavingPolicy a model of `WeavingPolicy`, copied for each solid
template <class WeavingPolicy>
Result<Make_hex_meshes_result> make_hex_meshes(Solid_decomposition& d, const WeavingPolicy& policy,
                                               const Make_hex_mesh_options& options) {
  const std::size_t n = d.solids.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Solid& s = d.solids[k];
    if (s.cavities.empty()) continue;
    // a solid with cavities is cut into balls (internal/cavity_cut.h)
    for (int c : s.cavities)
      if (d.shells[std::size_t(s.outer)].report.genus > 0 || d.shells[std::size_t(c)].report.genus > 0) {
        const std::size_t o = std::size_t(s.outer), a = std::size_t(c);
        return Error(Error_kind::cannot_mesh,
                     "solid " + std::to_string(k + 1) + " (outer shell: " + internal::shell_name(o, d.shells[o]) +
                         ") has a cavity (" + internal::shell_name(a, d.shells[a]) +
                         ") and through-holes; a solid with both is not supported yet");
      }
  }
  const int T = internal::hex_geometry::thread_count(options.finish.threads);
  const int workers = int((std::min)(std::size_t(T), (std::max)(n, std::size_t(1))));
  const int per_solid = (std::max)(1, T / (std::max)(workers, 1));
  std::vector<Quad_surface> surfaces(n);
  std::vector<Result<Make_hex_mesh_result>> results(n, Result<Make_hex_mesh_result>(Error()));
  std::mutex say_mutex;
  std::atomic<std::size_t> next{0};
  auto work = [&]() {
    for (std::size_t k = next++; k < n; k = next++) {
      surfaces[k] = internal::solid_surface(d, d.solids[k]);
      Make_hex_mesh_options o = options;
      o.finish.threads = per_solid;
      if (options.finish.progress && n > 1)
        o.finish.progress = [&, k](const std::string& line) {
          std::lock_guard<std::mutex> lock(say_mutex);
          options.finish.progress("[solid " + std::to_string(k + 1) + "] " + line);
        };
      Weave_visitor_base vis;
      const WeavingPolicy own = policy;
      // a solid with through-holes is cut into a ball first (handles.h)
      const int genus = d.shells[std::size_t(d.solids[k].outer)].report.genus;
      // and a solid with cavities is cut into balls (internal/cavity_cut.h)
      results[k] = !d.solids[k].cavities.empty() ? internal::mesh_solid_with_cavities(surfaces[k], own, o, vis)
                   : genus > 0                   ? make_hex_mesh_of_handlebody(surfaces[k], std::size_t(genus), own, o, vis)
                                                 : make_hex_mesh(surfaces[k], own, o, vis);
    }
  };
  if (workers <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  Make_hex_meshes_result r;
  r.valid = true;
  Quality_report& Q = r.quality;
  double sum = 0;
  std::size_t in_range = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!results[k])
      return Error(results[k].error().kind, "solid " + std::to_string(k + 1) + ": " + results[k].error().message);
    Make_hex_mesh_result& m = results[k].value();
    const int off = int(r.mesh.points.size()), soff = int(r.surface.points.size());
    r.first_node.push_back(r.mesh.points.size());
    r.first_hex.push_back(r.mesh.hexes.size());
    r.mesh.points.insert(r.mesh.points.end(), m.mesh.points.begin(), m.mesh.points.end());
    if (m.mesh.on_surface.size() == m.mesh.points.size())
      r.mesh.on_surface.insert(r.mesh.on_surface.end(), m.mesh.on_surface.begin(), m.mesh.on_surface.end());
    else
      r.mesh.on_surface.resize(r.mesh.points.size(), 0);
    for (auto h : m.mesh.hexes) {
      for (int& v : h) v += off;
      r.mesh.hexes.push_back(h);
      r.mesh.block.push_back(int(k) + 1);
    }
    // the origins, when every solid's are known
    if (m.mesh.origin.size() == m.mesh.hexes.size() && r.mesh.origin.size() + m.mesh.hexes.size() == r.mesh.hexes.size())
      r.mesh.origin.insert(r.mesh.origin.end(), m.mesh.origin.begin(), m.mesh.origin.end());
    r.surface.points.insert(r.surface.points.end(), surfaces[k].points.begin(), surfaces[k].points.end());
    for (auto q : surfaces[k].quads) {
      for (int& v : q) v += soff;
      r.surface.quads.push_back(q);
    }
    r.valid = r.valid && m.validity.valid;
    // the quality of all hexes from each solid's report
    const Quality_report& q = m.quality;
    if (Q.histogram_edges.empty()) {
      Q.histogram_edges = q.histogram_edges;
      Q.sj_histogram.assign(q.sj_histogram.size(), 0);
      Q.sj_min = q.sj_min;
    }
    Q.hexes += q.hexes;
    Q.sj_min = (std::min)(Q.sj_min, q.sj_min);
    Q.inverted += q.inverted;
    Q.below_0_2 += q.below_0_2;
    Q.below_0_5 += q.below_0_5;
    Q.condition_max = (std::max)(Q.condition_max, q.condition_max);
    for (std::size_t i = 0; i < q.sj_histogram.size() && i < Q.sj_histogram.size(); ++i)
      Q.sj_histogram[i] += q.sj_histogram[i];
    for (double x : q.sj) {
      Q.sj.push_back(x);
      if (x >= -1 && x <= 1) {
        sum += x;
        ++in_range;
      }
    }
    m.mesh = Hex_mesh();
    r.solids.push_back(std::move(m));
  }
  Q.sj_mean = in_range ? sum / static_cast<double>(in_range) : 0.0;
  if (r.mesh.origin.size() != r.mesh.hexes.size()) r.mesh.origin.clear();
  return r;
}

/// \ingroup PkgWhiskerWeavingRef
/// `make_hex_meshes()` with the default policy.
inline Result<Make_hex_meshes_result> make_hex_meshes(Solid_decomposition& d, const Make_hex_mesh_options& options = {}) {
  return make_hex_meshes(d, Default_weaving_policy(), options);
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
