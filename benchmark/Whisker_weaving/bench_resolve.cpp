// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// bench_resolve [--out DIR] [FILE.off ...]
// Runs read + validate (+ simplify_loops when the surface has
// self-intersecting loops) + weave(Default_weaving_policy()) +
// resolve_degeneracies() on each surface (default: the corpus good/ and
// small/ surfaces of the test data) and prints a Markdown table: each
// degeneracy count before -> after, pillows inserted (boundary layers),
// hexes before -> after, check_hex_mesh(topology only) after, seconds of the
// resolution. With --out, writes DIR/NAME.vtk (the resolved mesh) and
// DIR/NAME.off (the surface it was woven from) to cross-check with hexcheck.py.
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/weave.h>

#include "bench_corpus.h"

#include <cstdio>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {

std::string ba(std::size_t a, std::size_t b) { return std::to_string(a) + " -> " + std::to_string(b); }

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else files.push_back(a);
  }
  if (files.empty()) files = ww_bench::corpus_surfaces();
  std::printf("| surface | through-cells | boundary dihedral | non-simplicial meets | non-distinct sup-cells | pillows (layers) | hexes | valid (topology) | seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  for (const std::string& path : files) {
    const std::string name = ww_bench::base_name(path);
    auto v = ww_bench::read_surface(path);
    if (!v) {
      std::printf("| %s | %s |\n", name.c_str(), v.error().message.c_str());
      ++failures;
      continue;
    }
    Quad_surface s = v.value();
    if (compute_surface_stc(s).number_of_self_intersections() > 0) {
      auto r = simplify_loops(s);
      if (!r) {
        std::printf("| %s | simplify_loops: %s |\n", name.c_str(), r.error().message.c_str());
        ++failures;
        continue;
      }
    }
    Weave_result w = weave(s, Default_weaving_policy());
    if (!w.report.complete) {
      std::printf("| %s | weave incomplete: %s |\n", name.c_str(), w.report.message.c_str());
      ++failures;
      continue;
    }
    auto map = surface_node_map(w.mesh, s, &w.neighbours);
    Resolve_options o;
    if (map) o.surface_node_map = &map.value();
    auto r = resolve_degeneracies(w.mesh, s, o);
    if (!r) {
      std::printf("| %s | resolve: %s |\n", name.c_str(), r.error().message.c_str());
      ++failures;
      continue;
    }
    const Resolve_report& p = r.value();
    std::printf("| %s | %s | %s | %s | %s | %zu (%zu) | %s | %s | %.3f |\n", name.c_str(),
                ba(p.found.through_cells, p.remaining.through_cells).c_str(),
                ba(p.found.boundary_dihedral, p.remaining.boundary_dihedral).c_str(),
                ba(p.found.non_simplicial_meets, p.remaining.non_simplicial_meets).c_str(),
                ba(p.found.non_distinct_sup_cells, p.remaining.non_distinct_sup_cells).c_str(), p.pillows,
                p.boundary_layers, ba(p.hexes_before, p.hexes_after).c_str(), p.valid ? "yes" : "no", p.seconds);
    std::fflush(stdout);
    if (!p.valid) ++failures;
    if (!out_dir.empty()) {
      if (!write_hex_mesh(out_dir + "/" + name + ".vtk", w.mesh).ok()) ++failures;
      if (!write_quad_surface(out_dir + "/" + name + ".off", s).ok()) ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
