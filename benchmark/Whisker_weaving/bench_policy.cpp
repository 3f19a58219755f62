// The weave over the corpus with the default policy and with none (the pure
// algorithm): operations proposed/accepted/rejected by rule, rule relaxations,
// rule sets off at the end, degeneracies left for §5, max hexes per node.
//
// usage: bench_policy [SURFACE.off ...]   (default: the bundled corpus, good/ and small/)
//        bench_policy --scan               (the four large parts: which settings of the optional
//                                           rules leave fewer degeneracies than none with no
//                                           higher maximum valence)
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/weave.h>

#include "bench_corpus.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;


namespace {
// read + validate, then loop simplification when the loops self-intersect
Quad_surface load(const std::string& path) {
  auto v = ww_bench::read_surface(path);
  if (!v) { std::fprintf(stderr, "%s\n", v.error().message.c_str()); std::exit(1); }
  Quad_surface s = v.value();
  if (compute_surface_stc(s).number_of_self_intersections() > 0) {
    auto r = simplify_loops(s);
    if (!r) { std::fprintf(stderr, "%s: %s\n", path.c_str(), r.error().message.c_str()); std::exit(1); }
  }
  return s;
}

int max_hexes_per_node(const Hex_mesh& m) {
  std::vector<int> per(m.points.size(), 0);
  for (auto& h : m.hexes)
    for (int c : h) per[c]++;
  return per.empty() ? 0 : *std::max_element(per.begin(), per.end());
}

// Every combination of max_faces_shared, the node-valence cap, the
// per-curve relaxation and the high-valence rule on the four large parts:
// per part, degeneracies / none's and max valence / none's, '*' when both
// criteria of the issue hold (fewer degeneracies, no higher valence).
int scan() {
  const std::string d = ww_bench::corpus_dir() + "good/";
  const std::vector<std::string> names = {"bent_pipe", "box_holes", "cylinder", "l_bracket"};
  std::vector<Quad_surface> parts;
  std::vector<std::size_t> none_deg;
  std::vector<int> none_max;
  for (const auto& n : names) {
    parts.push_back(load(d + n + ".off"));
    Weave_result r = weave(parts.back(), Null_weaving_policy());
    none_deg.push_back(r.degeneracies.total());
    none_max.push_back(max_hexes_per_node(r.mesh));
  }
  std::printf("| max_faces_shared | max_hexes_per_node | relax stuck curves only | high_valence | parts meeting both |");
  for (const auto& n : names) std::printf(" %s deg. / none | %s max valence / none |", n.c_str(), n.c_str());
  std::printf("\n|---|---|---|---|---|");
  for (std::size_t i = 0; i < names.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  for (int mfs : {1, 2})
    for (int cap : {0, 14, 16, 18, 20, 22, 24})
      for (int per_curve : {0, 1})
        for (int hv : {0, 12, 16, 20}) {
          Default_weaving_policy p;
          p.max_faces_shared = mfs;
          p.max_hexes_per_node = cap;
          p.high_valence = hv;
          Weave_options o;
          o.relax_stuck_curves_only = per_curve != 0;
          std::string cells;
          int met = 0;
          for (std::size_t i = 0; i < parts.size(); ++i) {
            Weave_result r = weave(parts[i], p, o);
            const std::size_t deg = r.degeneracies.total();
            const int mx = max_hexes_per_node(r.mesh);
            const bool ok = r.report.complete && deg < none_deg[i] && mx <= none_max[i];
            met += ok ? 1 : 0;
            char buf[96];
            std::snprintf(buf, sizeof buf, " %zu / %zu%s | %d / %d |", deg, none_deg[i], ok ? " *" : "", mx, none_max[i]);
            cells += buf;
          }
          std::printf("| %d | %d | %s | %d | %d |%s\n", mfs, cap, per_curve ? "yes" : "no", hv, met, cells.c_str());
        }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--scan") return scan();
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) files.push_back(argv[i]);
  if (files.empty()) {
    const std::string d = ww_bench::corpus_dir();
    for (const char* f : {"good/box_3x4x5", "good/box_10x10x10", "good/bent_pipe", "good/box_holes", "good/cylinder",
                          "good/l_bracket", "small/eppstein", "small/fig10", "small/geode_template",
                          "small/octagonal_spindle", "small/schneiders_pyramid", "small/tetra_dice"})
      files.push_back(d + f + ".off");
  }
  std::printf("| surface | policy | quads | proposed | accepted | rejected (by rule) | relaxations (all curves + stuck curves) | rules off at end | hexes | through | non-simpl. | non-distinct | bnd dihedral | total deg. | max hexes/node | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : files) {
    const Quad_surface s = load(path);
    std::string name = path.substr(path.find_last_of('/') + 1);
    // 0 default, 1 none, 2 default with max_faces_shared = 2, 3 default with the
    // per-curve relaxation and a node-valence cap of 20
    const char* names[] = {"default", "none", "default, max_faces_shared=2",
                           "default, relax stuck curves only, max 20 hexes/node"};
    for (int pol = 0; pol < 4; ++pol) {
      Default_weaving_policy lax;
      lax.max_faces_shared = 2;
      Default_weaving_policy capped;
      capped.max_hexes_per_node = 20;
      Weave_options per_curve;
      per_curve.relax_stuck_curves_only = true;
      Weave_result r = pol == 1   ? weave(s, Null_weaving_policy())
                       : pol == 2 ? weave(s, lax)
                       : pol == 3 ? weave(s, capped, per_curve)
                                  : weave(s, Default_weaving_policy());
      const Weave_report& R = r.report;
      std::string reasons;
      for (auto& kv : R.rejected_by_reason)
        reasons += (reasons.empty() ? "" : "; ") + kv.first + " " + std::to_string(kv.second);
      std::string off;
      if (!R.rules_at_end.geometry) off += "geometry ";
      if (!R.rules_at_end.connectivity) off += "connectivity";
      if (pol == 1) off = "(all: none)";
      const int mx = max_hexes_per_node(r.mesh);
      const Degeneracy_report& D = r.degeneracies;
      std::printf("| %s | %s | %zu | %zu | %zu | %zu%s%s%s | %d + %d | %s | %zu%s | %zu | %zu | %zu | %zu | %zu | %d | %.3f |\n",
                  name.c_str(), names[pol], s.quads.size(), R.proposed, R.accepted, R.rejected,
                  reasons.empty() ? "" : " (", reasons.c_str(), reasons.empty() ? "" : ")", R.restarts, R.curve_relaxations,
                  off.empty() ? "-" : off.c_str(), r.mesh.hexes.size(), R.complete ? "" : " incomplete",
                  D.through_cells, D.non_simplicial_meets, D.non_distinct_sup_cells, D.boundary_dihedral,
                  D.total(), mx, R.seconds);
    }
  }
}
