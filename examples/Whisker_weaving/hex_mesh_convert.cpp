// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// hex_mesh_convert IN OUT [--quality-json FILE] [--with-sj]
//
// Reads an all-hex mesh (.vtk legacy ASCII or MEDIT .mesh), writes it in the
// format given by OUT's extension (.vtk .vtu .mesh .msh .exo .e), and prints
// its scaled Jacobian statistics (Verdict's definition). With --quality-json
// the per-hex scaled Jacobians and the statistics are also written as JSON.
// With --with-sj the scaled Jacobian is written as cell data (.vtk, .vtu, .msh, Exodus).
// The blocks of the input (a .vtk cell data array `block`, or MEDIT
// hexahedron references >= 1) are kept: they are written as the output
// format carries them (cell data `block`, MEDIT references, Gmsh physical
// groups, Exodus element blocks), and their sizes are printed.
// Exit status: 0 success, 1 unreadable input, 2 write failure, 64 bad usage.

#include <CGAL/Whisker_weaving/IO/read_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>

namespace WW = CGAL::Whisker_weaving;

static int usage() {
  std::cerr << "usage: hex_mesh_convert IN.(vtk|mesh) OUT.(vtk|vtu|mesh|msh|exo|e) "
               "[--quality-json FILE] [--with-sj]\n";
  return 64;
}

int main(int argc, char** argv) {
  std::string in, out, json;
  WW::Write_options options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quality-json") {
      if (++i >= argc) return usage();
      json = argv[i];
    } else if (a == "--with-sj") {
      options.scaled_jacobian = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage();
    } else if (in.empty()) {
      in = a;
    } else if (out.empty()) {
      out = a;
    } else {
      return usage();
    }
  }
  if (in.empty() || out.empty()) return usage();

  auto mesh = WW::read_hex_mesh(in);
  if (!mesh) {
    std::cerr << "hex_mesh_convert: " << WW::to_string(mesh.error().kind) << ": " << mesh.error().message << "\n";
    return 1;
  }
  const WW::Hex_mesh& m = mesh.value();
  const WW::Quality_report q = WW::compute_quality(m);
  const WW::Validity_report v = WW::check_hex_mesh(m, nullptr, true);

  std::cout.precision(std::numeric_limits<double>::max_digits10);
  std::cout << m.number_of_nodes() << " nodes, " << m.number_of_hexes() << " hexes\n"
            << "scaled Jacobian: min " << q.sj_min << ", mean " << q.sj_mean << ", inverted " << q.inverted
            << ", < 0.2: " << q.below_0_2 << ", < 0.5: " << q.below_0_5 << "\n"
            << "topology: " << (v.valid ? "valid" : "INVALID") << " (Euler characteristic "
            << v.euler_characteristic << ", " << v.boundary_quads << " boundary quads)\n";
  for (const auto& p : v.problems) std::cout << "  " << p << "\n";
  if (!m.block.empty()) {
    std::map<int, std::size_t> sizes;
    for (int b : m.block) ++sizes[b];
    std::cout << sizes.size() << " blocks:";
    for (const auto& s : sizes) std::cout << " " << s.first << " (" << s.second << " hexes)";
    std::cout << "\n";
  }

  const WW::Status st = WW::write_hex_mesh(out, m, options);
  if (!st.ok()) {
    std::cerr << "hex_mesh_convert: " << WW::to_string(st.kind) << ": " << st.message << "\n";
    return 2;
  }
  if (!json.empty()) {
    WW::Status js = WW::internal::write_text_file_atomically(json, [&](std::ostream& o) {
      o << "{\n \"nodes\": " << m.number_of_nodes() << ",\n \"hexes\": " << m.number_of_hexes()
        << ",\n \"sj_min\": " << q.sj_min << ",\n \"sj_mean\": " << q.sj_mean << ",\n \"inverted\": " << q.inverted
        << ",\n \"below_0_2\": " << q.below_0_2 << ",\n \"below_0_5\": " << q.below_0_5
        << ",\n \"topology_valid\": " << (v.valid ? "true" : "false")
        << ",\n \"euler_characteristic\": " << v.euler_characteristic << ",\n \"sj_histogram\": [";
      for (std::size_t i = 0; i < q.sj_histogram.size(); ++i) o << (i ? ", " : "") << q.sj_histogram[i];
      o << "],\n \"sj\": [";
      for (std::size_t i = 0; i < q.sj.size(); ++i) o << (i ? ",\n  " : "\n  ") << q.sj[i];
      o << "\n ]\n}\n";
    });
    if (!js.ok()) {
      std::cerr << "hex_mesh_convert: " << js.message << "\n";
      return 2;
    }
  }
  std::cout << "wrote " << out << "\n";
  return 0;
}
