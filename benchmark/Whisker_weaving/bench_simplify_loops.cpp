// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// bench_simplify_loops [--out DIR] [--pillow-penalty X] [--split-weight X]
//                      [--large-angle DEG] [--feature-angle DEG] [--smoothing N] [FILE.off ...]
// Runs simplify_loops() on each surface (default: the corpus good/ and small/
// surfaces and bad/odd_quad_count.off of the test data) and prints a table:
// self-intersection quads before/after, collapses, quads added by pillowing,
// min / mean-of-min corner angle before/after, seconds. With --out, writes
// each simplified surface as DIR/NAME.off (to cross-check with quadsurf.py).
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/surface_stc.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_corpus.h"

using namespace CGAL::Whisker_weaving;

int main(int argc, char** argv) {
  std::string out_dir;
  std::vector<std::string> files;
  Simplify_options opt;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--pillow-penalty" && i + 1 < argc) opt.pillow_penalty = std::atof(argv[++i]);
    else if (a == "--split-weight" && i + 1 < argc) opt.split_weight = std::atof(argv[++i]);
    else if (a == "--large-angle" && i + 1 < argc) opt.large_angle_deg = std::atof(argv[++i]);
    else if (a == "--feature-angle" && i + 1 < argc) opt.feature_angle_deg = std::atof(argv[++i]);
    else if (a == "--smoothing" && i + 1 < argc) opt.smoothing_iterations = std::atoi(argv[++i]);
    else files.push_back(a);
  }
  if (files.empty()) {
    files = ww_bench::corpus_surfaces();
    files.push_back(ww_bench::corpus_dir() + "bad/odd_quad_count.off");  // made even by simplification
  }
  std::printf("| surface | quads before | self-int before | collapses | pillowed quads | quads after | self-int after | min angle before | min angle after | mean min angle before | mean min angle after | seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int failures = 0;
  for (const std::string& path : files) {
    auto v = ww_bench::read_surface(path);
    if (!v) {
      std::printf("| %s | %s |\n", ww_bench::base_name(path).c_str(), v.error().message.c_str());
      ++failures;
      continue;
    }
    Quad_surface s = v.value();
    Result<Simplify_report> r = simplify_loops(s, opt);
    if (!r) {
      std::printf("| %s | %zu | error: %s |\n", ww_bench::base_name(path).c_str(), s.quads.size(), r.error().message.c_str());
      ++failures;
      continue;
    }
    const Simplify_report& rep = r.value();
    const std::size_t check = compute_surface_stc(s).number_of_self_intersections();
    std::printf("| %s | %zu | %d | %d | %d | %zu | %zu | %.1f | %.1f | %.1f | %.1f | %.3f |\n", ww_bench::base_name(path).c_str(),
                rep.quads_before, rep.self_intersection_quads_before, rep.collapsed, rep.pillowed_quads, rep.quads,
                check, rep.min_angle_before, rep.min_angle_after, rep.mean_angle_before, rep.mean_angle_after,
                rep.seconds);
    if (check != 0) ++failures;
    if (!out_dir.empty() && !write_quad_surface(out_dir + "/" + ww_bench::base_name(path) + ".off", s).ok()) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
