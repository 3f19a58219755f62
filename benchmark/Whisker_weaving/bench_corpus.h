// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// What the corpus benchmarks share: where the bundled corpus is, its good/
// and small/ surfaces, file base names, and reading a surface as the program
// does (read, validate; loop simplification is left to the caller).
#ifndef WW_BENCH_CORPUS_H
#define WW_BENCH_CORPUS_H

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <string>
#include <vector>

#ifndef WW_SOURCE_DIR
#define WW_SOURCE_DIR "."
#endif

namespace ww_bench {

/// the bundled corpus folder, with a trailing '/'
inline std::string corpus_dir() { return std::string(WW_SOURCE_DIR) + "/test/Whisker_weaving/data/corpus/"; }

/// every surface of good/ and small/ (paths), in the order of the tables
inline std::vector<std::string> corpus_surfaces() {
  std::vector<std::string> files;
  for (const char* f : {"good/bent_pipe", "good/box_10x10x10", "good/box_1x1x1", "good/box_2x2x2",
                        "good/box_2x2x2_one_flipped", "good/box_3x4x5", "good/box_6x2x3", "good/box_holes",
                        "good/cylinder", "good/l_bracket", "small/eppstein", "small/fig10", "small/geode_template",
                        "small/octagonal_spindle", "small/schneiders_pyramid", "small/tetra_dice"})
    files.push_back(corpus_dir() + f + ".off");
  return files;
}

/// "dir/name.off" -> "name"
inline std::string base_name(const std::string& p) {
  const std::string b = p.substr(p.find_last_of('/') + 1);
  return b.substr(0, b.find_last_of('.'));
}

/// reads and validates a surface (orientation repaired, as the program does);
/// an error names the defect
inline CGAL::Whisker_weaving::Result<CGAL::Whisker_weaving::Quad_surface> read_surface(const std::string& path) {
  auto soup = CGAL::Whisker_weaving::read_polygon_soup(path);
  if (!soup) return soup.error();
  auto val = CGAL::Whisker_weaving::validate_surface(soup.value());
  if (!val) return val.error();
  return val.value().surface;
}

}  // namespace ww_bench

#endif
