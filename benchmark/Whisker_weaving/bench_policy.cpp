// The weave over the corpus with the default policy and with none (the pure
// algorithm): operations proposed/accepted/rejected by rule, rule relaxations,
// rule sets off at the end, degeneracies left for §5, max hexes per node.
//
// usage: bench_policy [SURFACE.off ...]   (default: the bundled corpus, good/ and small/)
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

#ifndef WW_SOURCE_DIR
#define WW_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) files.push_back(argv[i]);
  if (files.empty()) {
    const std::string d = std::string(WW_SOURCE_DIR) + "/test/Whisker_weaving/data/corpus/";
    for (const char* f : {"good/box_3x4x5", "good/box_10x10x10", "good/bent_pipe", "good/box_holes", "good/cylinder",
                          "good/l_bracket", "small/eppstein", "small/fig10", "small/geode_template",
                          "small/octagonal_spindle", "small/schneiders_pyramid", "small/tetra_dice"})
      files.push_back(d + f + ".off");
  }
  std::printf("| surface | policy | quads | proposed | accepted | rejected (by rule) | relaxations (all curves + stuck curves) | rules off at end | hexes | through | non-simpl. | non-distinct | bnd dihedral | total deg. | max hexes/node | s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : files) {
    auto soup = read_polygon_soup(path);
    if (!soup) { std::fprintf(stderr, "%s\n", soup.error().message.c_str()); return 1; }
    auto val = validate_surface(soup.value());
    if (!val) { std::fprintf(stderr, "%s\n", val.error().message.c_str()); return 1; }
    Quad_surface s = val.value().surface;
    if (compute_surface_stc(s).number_of_self_intersections() > 0) {
      auto r = simplify_loops(s);
      if (!r) { std::fprintf(stderr, "%s: %s\n", path.c_str(), r.error().message.c_str()); return 1; }
    }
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
      std::vector<int> per(r.mesh.points.size(), 0);
      for (auto& h : r.mesh.hexes)
        for (int c : h) per[c]++;
      int mx = per.empty() ? 0 : *std::max_element(per.begin(), per.end());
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
