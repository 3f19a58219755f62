// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// bench_untangle [--threads T] [--max-hexes N] [--amplitude A] [--seed S]
//
// Structured block meshes (box, cylinder sector, spherical-shell sector,
// twisted box) with the interior nodes scrambled; for each: untangle the
// scrambled mesh directly, and smooth then untangle. Prints a Markdown table.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/untangle.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace WW = CGAL::Whisker_weaving;

namespace {

using Map = std::function<WW::Point_3d(double, double, double)>;


struct Shape {
  std::string name;
  Map f;
};

std::vector<Shape> shapes() {
  const double pi = 3.14159265358979323846;
  return {
      {"box", [](double u, double v, double w) { return WW::Point_3d{{u, v, w}}; }},
      {"cylinder sector",
       [pi](double u, double v, double w) {
         double r = 1 + u, t = v * pi / 2;
         return WW::Point_3d{{r * std::cos(t), r * std::sin(t), 2 * w}};
       }},
      {"spherical shell sector",
       [pi](double u, double v, double w) {
         double r = 1 + u, th = pi / 4 + v * pi / 2, ph = w * pi / 2;
         return WW::Point_3d{{r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)}};
       }},
      {"twisted box",
       [pi](double u, double v, double w) {
         double a = w * pi / 3, x = u - 0.5, y = v - 0.5;
         return WW::Point_3d{{x * std::cos(a) - y * std::sin(a), x * std::sin(a) + y * std::cos(a), w}};
       }},
  };
}

std::size_t count_below(const WW::Hex_mesh& m, double t) {
  std::size_t k = 0;
  for (std::size_t h = 0; h < m.hexes.size(); ++h)
    if (WW::internal::hex_geometry::hex_scaled_jacobian(m, h) < t) ++k;
  return k;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  std::size_t max_hexes = 100000;
  double amp = 0.5;
  unsigned seed = 1;
  bool hq = false, smooth_pipeline = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--hq")) {
      hq = true;  // tighter L-BFGS convergence
      continue;
    }
    if (!std::strcmp(argv[i], "--no-smooth")) {
      smooth_pipeline = false;
      continue;
    }
    if (i + 1 >= argc) break;
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--max-hexes")) max_hexes = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--amplitude")) amp = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = unsigned(std::atoi(argv[i + 1]));
    ++i;
  }
  const int sizes[][3] = {{10, 10, 10}, {20, 20, 20}, {30, 30, 30}, {47, 46, 46}};
  std::printf("threads %d, interior nodes scrambled by up to %.2f x the local edge length (seed %u)%s\n\n",
              threads, amp, seed, hq ? ", --hq (lbfgs_delta 1e-6, max_lbfgs_iterations 300)" : "");
  std::printf(
      "| shape | hexes | pipeline | SJ min before | SJ mean before | inverted before | SJ min after | SJ mean "
      "after | inverted after | < 0.2 | < 0.5 | smooth s | untangle s | of which quality stage s | L-BFGS its / evals | "
      "hexes/s (untangle) | hexes/s (untangling alone) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& s : shapes())
    for (const auto& sz : sizes) {
      std::size_t nh = std::size_t(sz[0]) * sz[1] * sz[2];
      if (nh > max_hexes) continue;
      WW::Hex_mesh base = WW::make_block_mesh(sz[0], sz[1], sz[2], s.f);
      WW::scramble_interior_nodes(base, amp, seed);
      for (int pipeline = 0; pipeline < (smooth_pipeline ? 2 : 1); ++pipeline) {
        WW::Hex_mesh m = base;
        double ts = 0;
        if (pipeline == 1) {
          WW::Smooth_report sr = WW::smooth(m);
          ts = sr.seconds;
        }
        WW::Untangle_options uo;
        uo.threads = threads;
        if (hq) {
          uo.lbfgs_delta = 1e-6;
          uo.max_lbfgs_iterations = 300;
        }
        WW::Hex_mesh before = base;
        WW::Untangle_report r = WW::untangle(m, uo);
        // "before" columns always describe the scrambled input
        WW::Untangle_report r0 = WW::untangle(before, [] {
          WW::Untangle_options o;
          o.max_outer_iterations = 0;
          o.worst_passes = 0;
          return o;
        }());
        // "untangling alone": the call without its optimize_quality() stage
        const double untangling = r.seconds - r.seconds_quality;
        std::printf("| %s | %zu | %s | %.3f | %.3f | %zu | %.3f | %.3f | %zu | %zu | %zu | %.2f | %.2f | %.2f | %d / %zu | %.0f | %.0f |\n",
                    s.name.c_str(), nh, pipeline ? "smooth+untangle" : "untangle", r0.sj_min_before,
                    r0.sj_mean_before, r0.inverted_before, r.sj_min_after, r.sj_mean_after, r.inverted_after,
                    count_below(m, 0.2), count_below(m, 0.5), ts, r.seconds, r.seconds_quality, r.iterations,
                    r.evaluations, double(nh) / r.seconds, double(nh) / untangling);
        std::fflush(stdout);
      }
    }
  return 0;
}
