// whisker_weave: closed quad surface in, all-hex mesh whose boundary is that surface out.
//
// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/pillow.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/untangle.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <sys/resource.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace WW = CGAL::Whisker_weaving;

namespace {

const char* usage_text =
    "usage: whisker_weave INPUT [options]\n"
    "\n"
    "Meshes the volume inside a closed quadrilateral surface with hexahedra whose\n"
    "boundary is that surface (Folwell & Mitchell, Reliable Whisker Weaving).\n"
    "\n"
    "INPUT formats: .off .obj .vtk (legacy ASCII polydata or unstructured quads)\n"
    "               .msh (Gmsh 2.2 / 4.1 ASCII) .mesh (MEDIT)\n"
    "\n"
    "options:\n"
    "  -o, --output FILE      hex mesh to write; format by extension: .vtk .vtu .mesh\n"
    "                         .msh (Gmsh 4.1) .exo/.e (Exodus II). Default: INPUT's\n"
    "                         stem + .vtk in the current folder\n"
    "  --report FILE.json     write a JSON report of every stage\n"
    "  --surface-out FILE     write the boundary surface the mesh conforms to\n"
    "                         (.off .obj .vtk): the input itself when unmodified\n"
    "  --fixed-surface        never modify the input surface; exit 3 with the\n"
    "                         reason when that makes meshing impossible\n"
    "  --policy default|none  local rules of the weave (none: the pure algorithm)\n"
    "  --padding N|auto       sheets of hexes added parallel to the surface after\n"
    "                         the weave, before smoothing: more hexes, better ones\n"
    "                         near the boundary. auto (default): 2 when the weave\n"
    "                         left degeneracies to resolve, else 0 (a box stays\n"
    "                         the structured grid), and once more with one more\n"
    "                         layer, then with one fewer, if hexes are still\n"
    "                         inverted at the end; if the mesh is valid but its\n"
    "                         scaled Jacobian min < 0.2 or mean <= 0.7, once more\n"
    "                         with one more layer, keeping the better mesh\n"
    "  --plain-sweeps N|auto  unguarded Laplacian sweeps (0-10000) before the first\n"
    "                         smoothing, when the weave's placement leaves hexes\n"
    "                         inverted (a 48k-quad sphere needs them to untangle).\n"
    "                         auto (default): when the guarded smoothing alone\n"
    "                         leaves hexes inverted, smooth again with 200 sweeps\n"
    "                         first and keep the placement with fewer inverted\n"
    "                         hexes; 0: never\n"
    "  --write-invalid        debugging: write the mesh even when it is not a valid\n"
    "                         hex mesh yet (the exit status is still 3)\n"
    "  --quiet                no progress output\n"
    "  --progress             progress output on stderr even when it is not a\n"
    "                         terminal (logs of long runs)\n"
    "  -h, --help             this help\n"
    "\n"
    "exit status: 0 a valid mesh was written; 1 the input was rejected (the message\n"
    "names the defect); 2 usage error; 3 valid input that cannot be meshed in the\n"
    "requested mode; 4 internal error. No partial or invalid output file is left.\n";

// ------------------------------------------------------------------ tiny JSON
struct Json {
  std::ostringstream out;
  bool first = true;
  int depth = 0;
  void key(const std::string& k) {
    if (!first) out << ",";
    out << "\n" << std::string(2 * depth, ' ') << "\"" << k << "\": ";
    first = false;
  }
  static std::string esc(const std::string& s) {
    std::string r;
    for (char c : s) {
      if (c == '"' || c == '\\') { r += '\\'; r += c; }
      else if (c == '\n') r += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20) r += ' ';
      else r += c;
    }
    return r;
  }
  void open(const std::string& k) { key(k); out << "{"; ++depth; first = true; }
  void close() { --depth; out << "\n" << std::string(2 * depth, ' ') << "}"; first = false; }
  void num(const std::string& k, double v) {
    key(k);
    if (std::isfinite(v)) { out.precision(10); out << v; } else out << "null";
  }
  void integer(const std::string& k, long long v) { key(k); out << v; }
  void boolean(const std::string& k, bool v) { key(k); out << (v ? "true" : "false"); }
  void str(const std::string& k, const std::string& v) { key(k); out << "\"" << esc(v) << "\""; }
  template <class V>
  void array(const std::string& k, const V& v) {
    key(k);
    out << "[";
    for (std::size_t i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
    out << "]";
  }
};

struct Options {
  std::string input, output, report, surface_out;
  bool fixed_surface = false, quiet = false, write_invalid = false;
  bool force_progress = false;  // --progress: also when stderr is not a terminal
  std::string policy = "default";
  int padding = -1;  // auto
  int plain_sweeps = -1;  // auto
};

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

long peak_memory_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return long(ru.ru_maxrss / 1024);
}

struct Progress : WW::Weave_visitor_base {
  bool on = false;
  bool terminal = true;  // false: one line per update (a log), at most one a second
  double last = 0;
  void on_restart(int attempt, const WW::Rule_state& r) {
    if (on)
      std::fprintf(stderr, "%s  weave: restart %d (geometry rules %s, connectivity rules %s)\n", terminal ? "\r" : "", attempt,
                   r.geometry ? "on" : "off", r.connectivity ? "on" : "off");
  }
  void on_curve_done(int, std::size_t done, std::size_t total, std::size_t hexes) {
    if (!on) return;
    double t = now();
    if (t - last < (terminal ? 0.1 : 1.0) && done != total) return;
    last = t;
    std::fprintf(stderr, terminal ? "\r  weave: %zu/%zu curves shrunk, %zu hexes" : "  weave: %zu/%zu curves shrunk, %zu hexes\n",
                 done, total, hexes);
    if (terminal && done == total) std::fprintf(stderr, "\n");
  }
};

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Blocks of 1 MB and more (the per-node and per-hex arrays of smoothing,
  // untangling and L-BFGS) are mapped and given back to the system when
  // freed. glibc's default raises that threshold after the first such free,
  // and the later arrays then stay in the heap: the 24.6k-quad sphere peaked
  // at 539 MB that way, 421-469 MB with this (benchmark/Whisker_weaving/weave.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  Options opt;
  std::vector<std::string> args(argv + 1, argv + argc);
  auto usage_error = [&](const std::string& m) {
    std::fprintf(stderr, "whisker_weave: %s\n(run whisker_weave --help for the options)\n", m.c_str());
    return 2;
  };
  // true when v is "auto" (n = -1) or a whole number in [0, hi], stored in n
  auto whole_number_or_auto = [](const std::string& v, long hi, int& n) {
    if (v == "auto") {
      n = -1;
      return true;
    }
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || x < 0 || x > hi) return false;
    n = int(x);
    return true;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= args.size()) return false;
      dst = args[++i];
      return true;
    };
    if (a == "-h" || a == "--help") {
      std::fputs(usage_text, stdout);
      return 0;
    } else if (a == "-o" || a == "--output") {
      if (!value(opt.output)) return usage_error("option " + a + " needs a file name");
    } else if (a == "--report") {
      if (!value(opt.report)) return usage_error("option --report needs a file name");
    } else if (a == "--surface-out") {
      if (!value(opt.surface_out)) return usage_error("option --surface-out needs a file name");
    } else if (a == "--policy") {
      if (!value(opt.policy)) return usage_error("option --policy needs default or none");
      if (opt.policy != "default" && opt.policy != "none")
        return usage_error("unknown policy '" + opt.policy + "' (default or none)");
    } else if (a == "--padding") {
      std::string v;
      if (!value(v)) return usage_error("option --padding needs a number of layers or auto");
      if (!whole_number_or_auto(v, 10, opt.padding))
        return usage_error("option --padding needs auto or a number of layers from 0 to 10, not '" + v + "'");
    } else if (a == "--plain-sweeps") {
      std::string v;
      if (!value(v)) return usage_error("option --plain-sweeps needs a number of sweeps or auto");
      if (!whole_number_or_auto(v, 10000, opt.plain_sweeps))
        return usage_error("option --plain-sweeps needs auto or a number of sweeps from 0 to 10000, not '" + v + "'");
    } else if (a == "--fixed-surface") {
      opt.fixed_surface = true;
    } else if (a == "--quiet") {
      opt.quiet = true;
    } else if (a == "--progress") {
      opt.force_progress = true;
    } else if (a == "--write-invalid") {
      opt.write_invalid = true;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      return usage_error("unknown option " + a);
    } else if (opt.input.empty()) {
      opt.input = a;
    } else {
      return usage_error("more than one input file given ('" + opt.input + "' and '" + a + "')");
    }
  }
  if (opt.input.empty()) return usage_error("no input file given");
  if (opt.output.empty()) {
    std::string base = opt.input.substr(opt.input.find_last_of('/') + 1);
    std::size_t dot = base.find_last_of('.');
    opt.output = (dot == std::string::npos ? base : base.substr(0, dot)) + ".vtk";
  }
  {
    std::string ext = opt.output.substr(opt.output.find_last_of('.') + 1);
    if (opt.output.find('.') == std::string::npos ||
        (ext != "vtk" && ext != "vtu" && ext != "mesh" && ext != "msh" && ext != "exo" && ext != "e"))
      return usage_error("cannot tell the output format of '" + opt.output +
                         "' (use .vtk .vtu .mesh .msh .exo)");
  }
  const bool progress = !opt.quiet && (opt.force_progress || isatty(2));
  auto say = [&](const char* fmt, auto... xs) {
    if (progress) std::fprintf(stderr, fmt, xs...);
  };

  Json js;
  js.out << "{";
  js.depth = 1;
  std::map<std::string, double> seconds;
  const double t_start = now();
  int status = 0;
  std::string status_message;

  auto fail = [&](int code, const std::string& msg) {
    std::fprintf(stderr, "whisker_weave: %s\n", msg.c_str());
    status = code;
    status_message = msg;
    return code;
  };
  auto finish_report = [&]() {
    if (opt.report.empty() || status == 1 || status == 2) return;
    js.open("seconds");
    for (auto& kv : seconds) js.num(kv.first, kv.second);
    js.num("total", now() - t_start);
    js.close();
    js.integer("peak_memory_mb", peak_memory_mb());
    js.integer("exit_status", status);
    js.str("message", status_message);
    js.depth = 0;
    js.out << "\n}\n";
    std::string path = opt.report + ".tmp";
    std::ofstream f(path);
    f << js.out.str();
    f.close();
    if (!f || std::rename(path.c_str(), opt.report.c_str()) != 0) {
      std::remove(path.c_str());
      std::fprintf(stderr, "whisker_weave: cannot write the report %s\n", opt.report.c_str());
    }
  };

  try {
    // ---------------------------------------------------------------- read & validate
    double t = now();
    say("reading %s\n", opt.input.c_str());
    WW::Result<WW::Polygon_soup> soup = WW::read_polygon_soup(opt.input);
    if (!soup) return fail(1, "input rejected: " + soup.error().message);
    WW::Result<WW::Validated_surface> val = WW::validate_surface(soup.value());
    if (!val) return fail(1, "input rejected: " + val.error().message);
    WW::Quad_surface surface = val.value().surface;
    const WW::Surface_report& sr = val.value().report;
    WW::Surface_stc stc = WW::compute_surface_stc(surface);
    seconds["validate"] = now() - t;
    js.open("input");
    js.str("file", opt.input);
    js.integer("quads", long(sr.quads));
    js.integer("vertices", long(sr.vertices));
    js.integer("loops", long(stc.loops.size()));
    js.integer("self_intersection_quads", long(stc.self_intersection_quads.size()));
    js.integer("genus", sr.genus);
    js.boolean("even", sr.even);
    js.boolean("repaired_orientation", sr.repaired_orientation || sr.was_inward);
    js.integer("flipped_quads", long(sr.flipped_quads));
    js.boolean("was_inward", sr.was_inward);
    js.close();
    for (const auto& n : sr.notes)
      if (!opt.quiet) std::fprintf(stderr, "whisker_weave: note: %s\n", n.c_str());
    say("  %zu quads, %zu loops, %zu self-intersection quads\n", sr.quads, stc.loops.size(),
        stc.self_intersection_quads.size());

    // ---------------------------------------------------------------- surface
    t = now();
    js.open("surface");
    if (!sr.even && opt.fixed_surface) {
      js.boolean("modified", false);
      js.close();
      // an odd count has no conforming all-hex mesh: the input is rejected
      return fail(1, "input rejected: " + WW::check_even(sr).message +
                         " (--fixed-surface forbids making it even)");
    }
    bool modified = false;
    WW::Simplify_report simp{};
    const std::vector<int> doublets = WW::doublet_nodes(surface);
    if (!doublets.empty() && opt.fixed_surface) {
      js.boolean("modified", false);
      js.close();
      finish_report();
      const WW::Point_3d& p = surface.points[std::size_t(doublets.front())];
      return fail(3, "cannot mesh with --fixed-surface: " + std::to_string(doublets.size()) +
                         " node(s) are in only two quads (first: node " + std::to_string(doublets.front()) + " at (" +
                         std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) +
                         ")); no hex mesh has such a boundary (the hexes on the two quads would share two "
                         "edges); allow the surface to be modified (drop --fixed-surface)");
    }
    if (!stc.self_intersection_quads.empty() || !sr.even || !doublets.empty()) {
      if (opt.fixed_surface) {
        js.boolean("modified", false);
        js.close();
        finish_report();
        return fail(3, "cannot mesh with --fixed-surface: " +
                           std::to_string(stc.self_intersection_quads.size()) +
                           " quads are self-intersections of their loops, and weaving from "
                           "self-intersecting loops is not implemented (section 7 of the paper); allow the "
                           "surface to be modified (drop --fixed-surface)");
      }
      say("simplifying loops\n");
      WW::Result<WW::Simplify_report> r = WW::simplify_loops(surface);
      if (!r) {
        js.close();
        status = 3;
        finish_report();
        return fail(3, "loop simplification failed: " + r.error().message);
      }
      simp = r.value();
      modified = simp.modified;
      if (!sr.even)
        std::fprintf(stderr, "whisker_weave: note: the input has an odd number of quads (%zu); the "
                             "surface was modified to %zu quads\n", sr.quads, surface.quads.size());
    }
    js.boolean("modified", modified || sr.repaired_orientation || sr.was_inward);
    js.integer("quads", long(surface.quads.size()));
    js.integer("collapsed", simp.collapsed);
    js.integer("pillowed_quads", simp.pillowed_quads);
    js.integer("doublets", simp.doublets);
    // quad corners that are reflex (a hex on such a quad is inverted there
    // unless its interior edge leaves the quad's plane on the outer side)
    const std::vector<WW::Reflex_corner> reflex = WW::reflex_quad_corners(surface);
    js.integer("reflex_corners", long(reflex.size()));
    if (modified) {
      js.num("min_angle_before", simp.min_angle_before);
      js.num("min_angle_after", simp.min_angle_after);
      js.num("mean_min_angle_before", simp.mean_angle_before);
      js.num("mean_min_angle_after", simp.mean_angle_after);
    }
    js.close();
    seconds["simplify"] = now() - t;

    // ---------------------------------------------------------------- weave
    t = now();
    say("weaving\n");
    Progress prog;
    prog.on = progress;
    prog.terminal = isatty(2) != 0;
    WW::Weave_result wr = opt.policy == "none"
                              ? WW::weave(surface, WW::Null_weaving_policy(), WW::Weave_options(), prog)
                              : WW::weave(surface, WW::Default_weaving_policy(), WW::Weave_options(), prog);
    seconds["weave"] = now() - t;
    const WW::Weave_report& R = wr.report;
    js.open("weave");
    js.boolean("complete", R.complete);
    js.integer("proposed", long(R.proposed));
    js.integer("accepted", long(R.accepted));
    js.integer("rejected", long(R.rejected));
    js.integer("kicked_back_cells", long(R.kicked_back_cells));
    js.integer("restarts", R.restarts);
    js.integer("curve_relaxations", R.curve_relaxations);
    {
      std::vector<std::string> off;
      if (!R.rules_at_end.geometry) off.push_back("\"geometry\"");
      if (!R.rules_at_end.connectivity) off.push_back("\"connectivity\"");
      js.array("rules_off", off);
    }
    js.open("operations");
    js.integer("cross", long(R.crosses));
    js.integer("blind_chord", long(R.blind_chords));
    js.integer("join", long(R.joins));
    js.integer("auto_join", long(R.auto_joins));
    js.close();
    js.open("rejected_by_reason");
    for (auto& kv : R.rejected_by_reason) js.integer(kv.first, long(kv.second));
    js.close();
    js.integer("curves", long(R.curves));
    js.integer("curves_shrunk", long(R.curves_shrunk));
    js.close();
    const WW::Degeneracy_report& D = wr.degeneracies;
    WW::Hex_mesh& mesh = wr.mesh;
    // the weave's degeneracies and, when it ran, what the section 5 resolution left
    auto write_degeneracies = [&](const WW::Resolve_report* rr, std::size_t hexes_before_resolve) {
      js.open("degeneracies");
      js.integer("through_cells", long(D.through_cells));
      js.integer("non_simplicial_meets", long(D.non_simplicial_meets));
      js.integer("non_distinct_sup_cells", long(D.non_distinct_sup_cells));
      js.integer("boundary_dihedral", long(D.boundary_dihedral));
      js.integer("total", long(D.total()));
      js.integer("pillows_inserted", rr ? long(rr->pillows) : 0);
      js.integer("boundary_layers", rr ? long(rr->boundary_layers) : 0);
      js.integer("separated_faces", rr ? long(rr->separated_faces) : 0);
      js.integer("hexes_before_resolve", long(hexes_before_resolve));
      if (rr) {
        js.open("remaining");
        js.integer("through_cells", long(rr->through_cells.remaining));
        js.integer("non_simplicial_meets", long(rr->non_simplicial_meets.remaining));
        js.integer("non_distinct_sup_cells", long(rr->non_distinct_sup_cells.remaining));
        js.integer("boundary_dihedral", long(rr->boundary_dihedral.remaining));
        js.close();
      }
      js.close();
    };
    if (!R.complete) {
      write_degeneracies(nullptr, mesh.hexes.size());
      finish_report();
      return fail(3, "the weave did not complete: " + R.message);
    }
    // ---------------------------------------------------------------- resolve, pad, improve (make_hex_mesh.h)
    const std::size_t woven_hexes = mesh.hexes.size();
    WW::Finish_options fo;
    fo.padding = opt.padding;
    fo.plain_sweeps = opt.plain_sweeps;
    if (progress) fo.progress = [](const std::string& line) { std::fputs(line.c_str(), stderr); };
    const WW::Finish_report fr = WW::finish_hex_mesh(mesh, surface, D, wr.surface_node_map, fo);
    for (const auto& n : fr.notes) std::fprintf(stderr, "whisker_weave: note: %s\n", n.c_str());
    for (const auto& kv : fr.seconds) seconds[kv.first] += kv.second;
    const WW::Resolve_report& rr = fr.resolve;
    const bool resolved = fr.resolved;
    write_degeneracies(resolved ? &rr : nullptr, resolved ? rr.hexes_before : woven_hexes);
    const int padding_layers = fr.padding_layers;
    const std::size_t padding_hexes = fr.padding_hexes, edge_splits = fr.edge_splits,
                      inverted_pillows = fr.inverted_pillowed;
    js.open("padding");
    js.integer("layers", padding_layers);
    js.integer("hexes_added", long(padding_hexes));
    js.close();
    js.open("first_smoothing");
    js.integer("plain_sweeps", fr.plain_sweeps);
    js.integer("inverted_after_guarded", long(fr.inverted_after_guarded));
    js.integer("inverted_after_plain", long(fr.inverted_after_plain));
    js.close();
    WW::Quality_report q = WW::compute_quality(mesh);
    WW::Validity_report valid = WW::check_hex_mesh(mesh, &surface, false);
    std::vector<int> per_node(mesh.points.size(), 0);
    for (const auto& h : mesh.hexes)
      for (int c : h) per_node[c]++;
    js.open("mesh");
    js.integer("hexes", long(mesh.hexes.size()));
    js.integer("nodes", long(mesh.points.size()));
    js.integer("max_hexes_per_node", per_node.empty() ? 0 : *std::max_element(per_node.begin(), per_node.end()));
    js.boolean("valid", valid.valid);
    js.integer("euler_characteristic", valid.euler_characteristic);
    {
      std::vector<std::string> p;
      for (std::size_t i = 0; i < valid.problems.size() && i < 10; ++i) p.push_back("\"" + Json::esc(valid.problems[i]) + "\"");
      js.array("problems", p);
    }
    js.close();
    js.open("quality");
    js.num("sj_min", q.sj_min);
    js.num("sj_mean", q.sj_mean);
    js.integer("inverted", long(q.inverted));
    js.integer("below_0_2", long(q.below_0_2));
    js.integer("below_0_5", long(q.below_0_5));
    js.num("condition_max", q.condition_max);
    js.integer("edge_splits", long(edge_splits));
    js.integer("inverted_pillowed", long(inverted_pillows));
    js.array("sj_histogram_edges", q.histogram_edges);
    js.array("sj_histogram", q.sj_histogram);
    js.close();

    // ---------------------------------------------------------------- write
    auto write_all = [&]() -> bool {
      t = now();
      WW::Status st = WW::write_hex_mesh(opt.output, mesh);
      if (!st.ok()) {
        fail(4, "cannot write the mesh: " + st.message);
        return false;
      }
      if (!opt.surface_out.empty()) {
        WW::Status s2 = WW::write_quad_surface(opt.surface_out, surface);
        if (!s2.ok()) {
          std::remove(opt.output.c_str());
          fail(4, "cannot write the surface: " + s2.message);
          return false;
        }
      }
      seconds["write"] = now() - t;
      return true;
    };
    if (!valid.valid) {
      std::string why = valid.problems.empty() ? std::string("invalid mesh") : valid.problems.front();
      std::string msg = "no valid hex mesh: " + why;
      // inverted hexes on a surface quad with a reflex corner: name the quad
      if (!reflex.empty()) {
        std::map<std::array<int, 4>, std::size_t> quad_of;
        for (std::size_t i = 0; i < surface.quads.size(); ++i)
          quad_of[WW::internal::sorted_quad(surface.quads[i])] = i;
        // the first reflex corner of each quad (reflex_quad_corners() is in quad order)
        std::vector<const WW::Reflex_corner*> reflex_of(surface.quads.size(), nullptr);
        for (auto r = reflex.rbegin(); r != reflex.rend(); ++r) reflex_of[r->quad] = &*r;
        const std::vector<int> inverted = WW::inverted_hexes(mesh);
        std::size_t on_reflex = 0;
        const WW::Reflex_corner* rc = nullptr;
        for (int h : inverted) {
          const WW::Reflex_corner* hit = nullptr;
          for (int lf = 0; lf < 6 && !hit; ++lf) {
            auto it = quad_of.find(WW::internal::sorted_quad(WW::internal::hex_face_nodes(mesh.hexes[std::size_t(h)], lf)));
            if (it != quad_of.end()) hit = reflex_of[it->second];
          }
          if (!hit) continue;
          ++on_reflex;
          if (!rc) rc = hit;
        }
        if (rc) {
          const WW::Point_3d& p = surface.points[std::size_t(rc->node)];
          msg += "; " + std::to_string(on_reflex) + " of the " + std::to_string(inverted.size()) +
                 " inverted hexes are on surface quads with a reflex corner (first: quad " + std::to_string(rc->quad) +
                 ", corner at node " + std::to_string(rc->node) + " (" + std::to_string(p[0]) + ", " +
                 std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")): a hex on such a quad is inverted "
                 "there unless the volume leaves the quad's plane on its outer side; make that quad convex";
        }
      }
      if (D.total() > 0)
        msg += " (the weave left " + std::to_string(D.total()) + " degeneracies" +
               (resolved ? "; after resolving them (paper section 5) " + std::to_string(rr.non_simplicial_meets.remaining) +
                               " non-simplicial meets remain" : std::string()) + ")";
      if (opt.write_invalid && write_all())
        std::fprintf(stderr, "whisker_weave: --write-invalid: wrote the invalid mesh to %s\n", opt.output.c_str());
      status = 3;
      status_message = msg;
      finish_report();
      std::fprintf(stderr, "whisker_weave: %s\n", msg.c_str());
      return 3;
    }
    if (!write_all()) { finish_report(); return 4; }
    say("wrote %s: %zu hexes, scaled Jacobian min %.3f mean %.3f\n", opt.output.c_str(), mesh.hexes.size(),
        q.sj_min, q.sj_mean);
    status = 0;
    finish_report();
    return 0;
  } catch (const std::bad_alloc&) {
    status = 4;
    finish_report();
    return fail(4, "internal error: out of memory");
  } catch (const std::exception& e) {
    status = 4;
    finish_report();
    return fail(4, std::string("internal error: ") + e.what());
  }
}
