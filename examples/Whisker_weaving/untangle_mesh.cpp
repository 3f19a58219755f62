// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// untangle_mesh [--smooth] [--split-edges] [--threads T] IN.vtk OUT.vtk
//
// Reads a hex mesh (legacy VTK or MEDIT), optionally smooths it, untangles
// it with its surface fixed and writes it. With --split-edges, when hexes
// stay inverted on interior edges shared by more than 10 hexes, those edges
// are split (split_high_valence_edges(): a pillow through each, which changes
// the connectivity but not the surface) and the mesh is untangled again. The surface nodes are the point
// data "on_surface" of the input when present, otherwise the nodes of the
// boundary faces of the hex mesh (faces used by a single hex).
// Exit status: 0 when no hex is inverted after, 1 when some still are,
// 2 on a usage/read/write error.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/untangle.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace WW = CGAL::Whisker_weaving;

// nodes of the faces used by exactly one hex
static void mark_boundary_nodes(WW::Hex_mesh& m) {
  std::map<std::array<int, 4>, int> count;
  for (const auto& h : m.hexes)
    for (const auto& f : WW::hex_faces()) {
      std::array<int, 4> k{{h[f[0]], h[f[1]], h[f[2]], h[f[3]]}};
      std::sort(k.begin(), k.end());
      ++count[k];
    }
  m.on_surface.assign(m.points.size(), 0);
  for (const auto& kv : count)
    if (kv.second == 1)
      for (int v : kv.first) m.on_surface[static_cast<std::size_t>(v)] = 1;
}

int main(int argc, char** argv) {
  bool do_smooth = false, split_edges = false;
  int threads = 0;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--smooth"))
      do_smooth = true;
    else if (!std::strcmp(argv[i], "--split-edges"))
      split_edges = true;
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      files.push_back(argv[i]);
  }
  if (files.size() != 2) {
    std::fprintf(stderr, "usage: %s [--smooth] [--split-edges] [--threads T] IN.vtk OUT.vtk\n", argv[0]);
    return 2;
  }
  WW::Result<WW::Hex_mesh> in = WW::read_hex_mesh(files[0]);
  if (!in) {
    std::fprintf(stderr, "error (%s): %s\n", WW::to_string(in.error().kind), in.error().message.c_str());
    return 2;
  }
  WW::Hex_mesh mesh = std::move(in.value());
  const bool flags_read = mesh.on_surface.size() == mesh.points.size();
  if (!flags_read) mark_boundary_nodes(mesh);
  std::size_t fixed = 0;
  for (char c : mesh.on_surface) fixed += c ? 1 : 0;
  std::printf("%zu nodes (%zu fixed, from %s), %zu hexes\n", mesh.points.size(), fixed,
              flags_read ? "on_surface" : "boundary faces", mesh.hexes.size());

  if (do_smooth) {
    WW::Smooth_report s = WW::smooth(mesh);
    std::printf("smooth:   SJ min %.4f -> %.4f, mean %.4f -> %.4f, inverted %zu -> %zu, %.3f s\n", s.sj_min_before,
                s.sj_min_after, s.sj_mean_before, s.sj_mean_after, s.inverted_before, s.inverted_after, s.seconds);
  }
  WW::Untangle_options opt;
  opt.threads = threads;
  WW::Untangle_report r = WW::untangle(mesh, opt);
  std::printf("untangle: SJ min %.4f -> %.4f, mean %.4f -> %.4f, inverted %zu -> %zu, %d L-BFGS iterations, %.3f s (%s)\n",
              r.sj_min_before, r.sj_min_after, r.sj_mean_before, r.sj_mean_after, r.inverted_before, r.inverted_after,
              r.iterations, r.seconds, r.message.c_str());
  if (split_edges && r.inverted_after > 0) {
    WW::Edge_split_options eo;
    eo.near_hexes = WW::inverted_hexes(mesh);
    const WW::Edge_split_report es = WW::split_high_valence_edges(mesh, eo);
    std::printf("split:    %zu interior edges of valence > %zu near the inverted hexes (largest %zu), %zu -> %zu hexes\n",
                es.splits, eo.max_valence, es.max_valence_before, es.hexes_before, es.hexes_after);
    if (es.splits > 0) {
      r = WW::untangle(mesh, opt);
      std::printf("untangle: SJ min %.4f -> %.4f, mean %.4f -> %.4f, inverted %zu -> %zu, %.3f s\n", r.sj_min_before,
                  r.sj_min_after, r.sj_mean_before, r.sj_mean_after, r.inverted_before, r.inverted_after, r.seconds);
    }
  }
  WW::Status st = WW::write_hex_mesh(files[1], mesh);
  if (!st.ok()) {
    std::fprintf(stderr, "error (%s): %s\n", WW::to_string(st.kind), st.message.c_str());
    return 2;
  }
  return r.inverted_after == 0 ? 0 : 1;
}
