// whisker_weave: closed quad surface in, all-hex mesh whose boundary is that surface out.
//
// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later

#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/assemblies.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/pillow.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/resolve_degeneracies.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/solids.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/split_high_valence_edges.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/untangle.h>
#include <CGAL/Whisker_weaving/validate_surface.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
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
    "Several bodies give one mesh with a block per body. An assembly (regions\n"
    "sharing interface quads: edges of three or more quads, or a part inside\n"
    "another) gives one mesh with a block per region, the interface nodes shared:\n"
    "the regions' loops are first made simple together, each interface changed\n"
    "alike for its two regions (--fixed-surface keeps the complex as given).\n"
    "\n"
    "INPUT formats: .off .obj .vtk (legacy polydata or unstructured quads, ASCII\n"
    "               or binary) .vtu .vtp (VTK XML: ascii, binary, appended, zlib)\n"
    "               .msh (Gmsh 2.2 / 4.1, ASCII or binary) .mesh .meshb (MEDIT)\n"
    "\n"
    "options:\n"
    "  -o, --output FILE      hex mesh to write; format by extension: .vtk .vtu .mesh\n"
    "                         .msh (Gmsh 4.1) .exo/.e (Exodus II). Default: INPUT's\n"
    "                         stem + .vtk in the current folder\n"
    "  --report FILE.json     write a JSON report of every stage\n"
    "  --surface-out FILE     write the boundary surface the mesh conforms to\n"
    "                         (.off .obj .vtk): the input itself when unmodified\n"
    "  --fixed-surface        never modify the input surface: loops that cross\n"
    "                         themselves are meshed through a layer of paired\n"
    "                         elements (the report's route); exit 3 with the\n"
    "                         reason when meshing is impossible (a node in two\n"
    "                         quads), exit 1 for an odd quad count\n"
    "  --paired-max-quads N   with --fixed-surface: the paired-element layer is\n"
    "                         tried on surfaces of at most N quads (default 256;\n"
    "                         0: any size; larger ones take tens of minutes and\n"
    "                         are not yet meshed validly)\n"
    "  --policy default|none  local rules of the weave (none: the pure algorithm)\n"
    "  --padding N|auto|fewest\n"
    "                         sheets of hexes added parallel to the surface after\n"
    "                         the weave, before smoothing: more hexes, better ones\n"
    "                         near the boundary. auto (default): 2 when the weave\n"
    "                         left degeneracies to resolve, else 0 (a box stays\n"
    "                         the structured grid), and once more with one more\n"
    "                         layer, then with one fewer, if hexes are still\n"
    "                         inverted at the end; if the mesh is valid but its\n"
    "                         scaled Jacobian min < 0.2 or mean <= 0.7, once more\n"
    "                         with one more layer, keeping the better mesh.\n"
    "                         fewest: first no padding, then 1 layer, the first\n"
    "                         kept when valid with min >= 0.2 and mean > 0.7 (a\n"
    "                         quarter to a half fewer hexes); else as auto,\n"
    "                         keeping the better mesh\n"
    "  --plain-sweeps N|auto  unguarded Laplacian sweeps (0-10000) before the first\n"
    "                         smoothing, when the weave's placement leaves hexes\n"
    "                         inverted (a 48k-quad sphere needs them to untangle).\n"
    "                         auto (default): when the guarded smoothing alone\n"
    "                         leaves hexes inverted, smooth again with 200 sweeps\n"
    "                         first and keep the placement with fewer inverted\n"
    "                         hexes; 0: never\n"
    "  --write-invalid        debugging: write the mesh even when it is not a valid\n"
    "                         hex mesh yet (the exit status is still 3)\n"
    "  --threads N            worker threads of the smoothing, untangling and quality\n"
    "                         optimisation (1-1024; default: all hardware threads);\n"
    "                         the mesh is the same with any number\n"
    "  --quiet                no progress output\n"
    "  --progress             progress output on stderr even when it is not a\n"
    "                         terminal (logs of long runs)\n"
    "  -h, --help             this help\n"
    "\n"
    "exit status: 0 a valid mesh was written; 1 the input was rejected (the message\n"
    "names the defect); 2 usage error; 3 valid input that cannot be meshed in the\n"
    "requested mode; 4 internal error. No partial or invalid output file is left:\n"
    "the outputs are written to temporaries and renamed together at the end, and\n"
    "a file of those names is replaced only then. The output folders, names and\n"
    "extensions are checked before meshing (exit 2); the outputs must not be the\n"
    "input or each other. SIGINT, SIGTERM, SIGHUP and SIGQUIT remove the\n"
    "temporaries written so far.\n";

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
  int padding = -1;  // auto (-2: fewest)
  int plain_sweeps = -1;  // auto
  int threads = 0;  // 0: all hardware threads
  long paired_max_quads = -1;  // --paired-max-quads (-1: the library's default)
};

/// The library's options from the command line's (the fixed surface is the
/// caller's to set)
WW::Make_hex_mesh_options mesh_options(const Options& opt, bool progress) {
  WW::Make_hex_mesh_options mo;
  if (opt.paired_max_quads >= 0) mo.paired_elements_max_quads = std::size_t(opt.paired_max_quads);
  mo.finish.padding = (std::max)(opt.padding, -1);
  mo.finish.unpadded_first = opt.padding == -2;
  mo.finish.plain_sweeps = opt.plain_sweeps;
  mo.finish.threads = opt.threads;
  if (progress) mo.finish.progress = [](const std::string& line) { std::fputs(line.c_str(), stderr); };
  return mo;
}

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

// ------------------------------------------------------------------ interruption
// The writers' temporaries (WW::Staged_file) are announced through
// WW::set_temporary_file_hook() and kept here in a fixed table of C strings,
// so that the handler of SIGINT, SIGTERM, SIGHUP and SIGQUIT can unlink them
// (unlink() is async-signal-safe) and then re-raise the signal with its
// default action: the program ends with the signal's status and no
// `.ww-tmp-*` file is left. Only the main thread writes files; a name longer
// than max_temporary_path, or beyond max_temporaries, would not be tracked.
constexpr int max_temporaries = 8;             // at most 3 exist at once (mesh, surface, report)
constexpr std::size_t max_temporary_path = 4096;
char temporary_names[max_temporaries][max_temporary_path];
volatile std::sig_atomic_t temporary_used[max_temporaries];
const int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

void track_temporary(const char* path, bool created) {
  if (created) {
    const std::size_t n = std::strlen(path);
    if (n >= max_temporary_path) return;
    for (int i = 0; i < max_temporaries; ++i)
      if (!temporary_used[i]) {
        std::memcpy(temporary_names[i], path, n + 1);
        std::atomic_signal_fence(std::memory_order_seq_cst);  // the name before the flag
        temporary_used[i] = 1;
        return;
      }
  } else {
    for (int i = 0; i < max_temporaries; ++i)
      if (temporary_used[i] && std::strcmp(temporary_names[i], path) == 0) {
        temporary_used[i] = 0;
        return;
      }
  }
}

void remove_temporaries_and_reraise(int sig) {
  for (int i = 0; i < max_temporaries; ++i)
    if (temporary_used[i]) unlink(temporary_names[i]);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, sig);
  sigprocmask(SIG_UNBLOCK, &s, nullptr);
  raise(sig);
}

void install_cleanup_handlers() {
  WW::set_temporary_file_hook(track_temporary);
  struct sigaction sa {};
  sa.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int sig : cleanup_signals) sigaddset(&sa.sa_mask, sig);
  for (int sig : cleanup_signals) {
    struct sigaction old {};
    // a signal ignored by the caller (nohup: SIGHUP) stays ignored
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &sa, nullptr);
  }
}

// blocks the cleanup signals while the outputs are renamed in place (all of
// them are committed, then a pending signal ends the program)
struct Cleanup_signals_blocked {
  sigset_t old;
  Cleanup_signals_blocked() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : cleanup_signals) sigaddset(&s, sig);
    sigprocmask(SIG_BLOCK, &s, &old);
  }
  ~Cleanup_signals_blocked() { sigprocmask(SIG_SETMASK, &old, nullptr); }
};

// ------------------------------------------------------------------ file checks
// "a/b.vtk" -> "a", "b.vtk" -> ".", "/b.vtk" -> "/"
std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? std::string("/") : path.substr(0, slash);
}

std::string name_of(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// absolute, with ".", ".." and repeated slashes resolved lexically
std::string normalised(const std::string& path) {
  std::string abs = path;
  if (abs.empty() || abs[0] != '/') {
    char cwd[PATH_MAX];
    if (getcwd(cwd, sizeof cwd)) abs = std::string(cwd) + "/" + path;
  }
  std::vector<std::string> parts;
  std::size_t b = 0;
  while (b <= abs.size()) {
    std::size_t e = abs.find('/', b);
    if (e == std::string::npos) e = abs.size();
    const std::string p = abs.substr(b, e - b);
    if (p == "..") {
      if (!parts.empty()) parts.pop_back();
    } else if (!p.empty() && p != ".") {
      parts.push_back(p);
    }
    b = e + 1;
  }
  std::string r;
  for (const auto& p : parts) r += "/" + p;
  return r.empty() ? "/" : r;
}

// which file a path names: the device and inode when it exists, and the
// resolved folder (realpath) + name
struct File_identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string path;
};

File_identity identify(const std::string& path) {
  File_identity id;
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  char folder[PATH_MAX];
  if (realpath(folder_of(path).c_str(), folder))
    id.path = normalised(std::string(folder) + "/" + name_of(path));
  else
    id.path = normalised(path);
  return id;
}

bool same_file(const File_identity& a, const File_identity& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.path == b.path;
}

// why `path` (the value of `option`) cannot be written, or "" when it can:
// its folder must exist and be writable, its name fit the file system, and
// an existing file of that name be a regular file (it is replaced at the end)
std::string output_problem(const std::string& option, const std::string& path) {
  const std::string folder = folder_of(path), name = name_of(path);
  const std::string what = option + " '" + path + "'";
  if (name.empty() || name == "." || name == "..") return what + " names a folder, not a file";
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0) {
    const int e = errno;
    return "the folder '" + folder + "' of " + what +
           (e == ENOENT ? std::string(" does not exist") : std::string(" cannot be used: ") + std::strerror(e));
  }
  if (!S_ISDIR(st.st_mode)) return "'" + folder + "', the folder of " + what + ", is not a directory";
  if (access(folder.c_str(), W_OK | X_OK) != 0)
    return "the folder '" + folder + "' of " + what + " is not writable (" + std::strerror(errno) + ")";
  long name_max = pathconf(folder.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = NAME_MAX;
  if (long(name.size()) > name_max)
    return "the file name of " + option + " is too long (" + std::to_string(name.size()) + " bytes; at most " +
           std::to_string(name_max) + ")";
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    return what + " exists and is " + WW::internal::file_kind(st.st_mode) + ", not a regular file";
  return "";
}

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
  install_cleanup_handlers();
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
      return !dst.empty();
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
      if (!value(v)) return usage_error("option --padding needs a number of layers, auto or fewest");
      if (v == "fewest")
        opt.padding = -2;
      else if (!whole_number_or_auto(v, 10, opt.padding))
        return usage_error("option --padding needs auto, fewest or a number of layers from 0 to 10, not '" + v +
                           "'");
    } else if (a == "--plain-sweeps") {
      std::string v;
      if (!value(v)) return usage_error("option --plain-sweeps needs a number of sweeps or auto");
      if (!whole_number_or_auto(v, 10000, opt.plain_sweeps))
        return usage_error("option --plain-sweeps needs auto or a number of sweeps from 0 to 10000, not '" + v + "'");
    } else if (a == "--threads") {
      std::string v;
      if (!value(v)) return usage_error("option --threads needs a number of threads");
      char* end = nullptr;
      const long x = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || x < 1 || x > 1024)
        return usage_error("option --threads needs a number of threads from 1 to 1024, not '" + v + "'");
      opt.threads = int(x);
    } else if (a == "--fixed-surface") {
      opt.fixed_surface = true;
    } else if (a == "--paired-max-quads") {
      std::string v;
      if (!value(v)) return usage_error("option --paired-max-quads needs a number of quads");
      char* end = nullptr;
      const long x = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || x < 0 || x > 100000000)
        return usage_error("option --paired-max-quads needs a number of quads from 0 to 100000000, not '" + v + "'");
      opt.paired_max_quads = long(x);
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
  const bool output_given = !opt.output.empty();
  if (opt.output.empty()) {
    std::string base = opt.input.substr(opt.input.find_last_of('/') + 1);
    std::size_t dot = base.find_last_of('.');
    opt.output = (dot == std::string::npos ? base : base.substr(0, dot)) + ".vtk";
  }
  // ---------------------------------------------------------------- outputs, checked before meshing
  {
    const std::string ext = WW::internal::lower_extension(opt.output);
    if (ext == ".exo" || ext == ".e") {
      if (!WW::can_write_hex_mesh(opt.output))
        return usage_error("cannot write '" + opt.output +
                           "': this whisker_weave was built without Exodus II support (use .vtk .vtu .mesh .msh)");
    } else if (!WW::can_write_hex_mesh(opt.output)) {
      return usage_error("cannot tell the output format of '" + opt.output + "' (use .vtk .vtu .mesh .msh .exo)");
    }
    if (!opt.surface_out.empty() && !WW::can_write_quad_surface(opt.surface_out))
      return usage_error("cannot tell the surface format of --surface-out '" + opt.surface_out + "' (use .off .obj .vtk)");
    struct Named {
      std::string option, path;
      File_identity id;
    };
    std::vector<Named> files{{"the input", opt.input, identify(opt.input)}};
    for (const auto& o : {std::make_pair(std::string("-o"), opt.output),
                          std::make_pair(std::string("--surface-out"), opt.surface_out),
                          std::make_pair(std::string("--report"), opt.report)}) {
      if (o.second.empty()) continue;
      const std::string why = output_problem(o.first, o.second);
      if (!why.empty()) return usage_error(why);
      files.push_back({o.first, o.second, identify(o.second)});
    }
    for (std::size_t j = 1; j < files.size(); ++j)
      for (std::size_t k = 0; k < j; ++k)
        if (same_file(files[j].id, files[k].id)) {
          if (k == 0)
            return usage_error(files[j].option + " '" + files[j].path + "' is the input file '" + opt.input +
                               "': it would be replaced" +
                               (files[j].option == "-o" && !output_given ? " (the default output; give -o)" : ""));
          return usage_error(files[j].option + " '" + files[j].path + "' and " + files[k].option + " '" +
                             files[k].path + "' are the same file: one would overwrite the other");
        }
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
  // the report's text with the current status (js itself is not changed)
  auto report_text = [&]() {
    Json j;
    j.out << js.out.str();
    j.first = js.first;
    j.depth = js.depth;
    j.open("seconds");
    for (auto& kv : seconds) j.num(kv.first, kv.second);
    j.num("total", now() - t_start);
    j.close();
    j.integer("peak_memory_mb", peak_memory_mb());
    j.integer("exit_status", status);
    j.str("message", status_message);
    j.out << "\n}\n";
    return j.out.str();
  };
  bool report_done = false;  // written (with the outputs) or given up
  // the report alone (exit 3 or 4: it says why there is no mesh)
  auto finish_report = [&]() {
    if (opt.report.empty() || status == 1 || status == 2 || report_done) return;
    report_done = true;
    const WW::Status st =
        WW::internal::write_text_file_atomically(opt.report, [&](std::ostream& o) { o << report_text(); });
    if (!st.ok()) std::fprintf(stderr, "whisker_weave: cannot write the report: %s\n", st.message.c_str());
  };
  // fail() and then the report, which says the exit status and why
  auto fail_reported = [&](int code, const std::string& msg) {
    fail(code, msg);
    finish_report();
    return code;
  };

  try {
    // ---------------------------------------------------------------- writing
    // The mesh, the surface and the report (with the exit status
    // `final_status`) are all written to temporaries (WW::Staged_file) first,
    // then renamed in place together: when one of them cannot be written,
    // none is put in place, the temporaries are removed and files of those
    // names are untouched.
    auto write_outputs = [&](const WW::Hex_mesh& mesh, const WW::Quad_surface& surface, int final_status,
                             const std::string& final_message) -> bool {
      const double t = now();
      std::vector<std::unique_ptr<WW::Staged_file>> files;  // destroyed: removes what is not committed
      auto staged = [&](const std::string& path) -> WW::Staged_file& {
        files.push_back(std::make_unique<WW::Staged_file>(path));
        return *files.back();
      };
      // the quality of every hex goes into the file as cell data (.vtk .vtu
      // .msh, Exodus element variables), beside the blocks and origins
      WW::Write_options write_options;
      write_options.scaled_jacobian = true;
      write_options.condition = true;
      WW::Status st = WW::write_hex_mesh(staged(opt.output), mesh, write_options);
      if (!st.ok()) {
        fail(4, "cannot write the mesh: " + st.message);
        return false;
      }
      if (!opt.surface_out.empty()) {
        st = WW::write_quad_surface(staged(opt.surface_out), surface);
        if (!st.ok()) {
          fail(4, "cannot write the surface: " + st.message);
          return false;
        }
      }
      seconds["write"] = now() - t;
      if (!opt.report.empty()) {
        const int s0 = status;
        const std::string m0 = status_message;
        status = final_status;
        status_message = final_message;
        st = WW::internal::write_text_file(staged(opt.report), [&](std::ostream& o) { o << report_text(); });
        status = s0;
        status_message = m0;
        if (!st.ok()) {
          report_done = true;  // not again alone
          fail(4, "cannot write the report: " + st.message);
          return false;
        }
      }
      Cleanup_signals_blocked blocked;  // all renames, then a pending signal
      for (auto& f : files) {
        st = f->commit();
        if (!st.ok()) {
          fail(4, "cannot write the outputs: " + st.message);
          return false;
        }
      }
      report_done = true;
      return true;
    };

    // the report's "quality" section; `more` adds keys before the histogram
    auto write_quality = [&](const WW::Quality_report& q, const std::function<void()>& more) {
      js.open("quality");
      js.num("sj_min", q.sj_min);
      js.num("sj_mean", q.sj_mean);
      js.integer("inverted", long(q.inverted));
      js.integer("below_0_2", long(q.below_0_2));
      js.integer("below_0_5", long(q.below_0_5));
      js.num("condition_max", q.condition_max);
      more();
      js.array("sj_histogram_edges", q.histogram_edges);
      js.array("sj_histogram", q.sj_histogram);
      js.close();
    };

    // the end of a run of several blocks (solids or regions): the report's
    // "mesh" and "quality" sections, then the outputs, or exit 3 when invalid
    auto write_blocks = [&](const WW::Hex_mesh& mesh, const WW::Quad_surface& surface, std::size_t blocks,
                            const char* what, bool valid, long euler, const WW::Quality_report& q,
                            const std::string& first_problem) -> int {
      js.open("mesh");
      js.integer("hexes", long(mesh.hexes.size()));
      js.integer("nodes", long(mesh.points.size()));
      js.integer("blocks", long(blocks));
      js.boolean("valid", valid);
      js.integer("euler_characteristic", euler);
      js.close();
      write_quality(q, [] {});
      if (!valid) {
        const std::string msg = "no valid hex mesh: " + first_problem;
        if (opt.write_invalid && write_outputs(mesh, surface, 3, msg))
          std::fprintf(stderr, "whisker_weave: --write-invalid: wrote the invalid mesh to %s\n", opt.output.c_str());
        return fail_reported(3, msg);
      }
      if (!write_outputs(mesh, surface, 0, "")) {
        finish_report();
        return 4;
      }
      say("wrote %s: %zu %s, %zu hexes, scaled Jacobian min %.3f mean %.3f\n", opt.output.c_str(), blocks, what,
          mesh.hexes.size(), q.sj_min, q.sj_mean);
      status = 0;
      finish_report();
      return 0;
    };

    // ---------------------------------------------------------------- an assembly (assemblies.h)
    // Regions sharing interface quads: every region is meshed with its
    // surface kept as given, so that the two regions of an interface match
    // node for node; one mesh, a block per region.
    auto mesh_assembly = [&](const WW::Polygon_soup& input, double t) -> int {
      WW::Result<WW::Assembly> decomposed = WW::decompose_assembly(input);
      if (!decomposed) return fail(1, "input rejected: " + decomposed.error().message);
      const WW::Assembly& A = decomposed.value();
      seconds["validate"] = now() - t;
      js.open("input");
      js.str("file", opt.input);
      js.integer("quads", long(A.complex.quads.size()));
      js.integer("vertices", long(A.complex.points.size()));
      js.integer("regions", long(A.regions.size()));
      js.integer("interfaces", long(A.interfaces.size()));
      js.integer("non_manifold_edges", long(A.non_manifold_edges));
      js.integer("empty_cavities", long(A.empty_cavities));
      js.close();
      say("  %zu quads: %zu regions, %zu interfaces, %zu edges of three or more quads\n", A.complex.quads.size(),
          A.regions.size(), A.interfaces.size(), A.non_manifold_edges);
      t = now();
      say("meshing %zu regions\n", A.regions.size());
      WW::Make_hex_mesh_options mo = mesh_options(opt, progress);
      mo.fixed_surface = opt.fixed_surface;  // otherwise the regions' loops are made simple together first
      WW::Result<WW::Assembly_mesh_result> mr = opt.policy == "none"
                                                    ? WW::make_hex_mesh_of_assembly(A, WW::Null_weaving_policy(), mo)
                                                    : WW::make_hex_mesh_of_assembly(A, WW::Default_weaving_policy(), mo);
      seconds["regions"] = now() - t;
      if (!mr) return fail_reported(3, "cannot mesh: " + mr.error().message);
      const WW::Assembly_mesh_result& m = mr.value();
      const WW::Simplify_report& simp = m.simplify;
      js.open("surface");
      js.boolean("modified", simp.modified);
      js.integer("quads", long(m.assembly.complex.quads.size()));
      js.integer("self_intersection_quads_before", simp.self_intersection_quads_before);
      js.integer("collapsed", simp.collapsed);
      js.integer("pillowed_quads", simp.pillowed_quads);
      js.integer("doublets", simp.doublets);
      js.close();
      if (simp.modified && !opt.quiet)
        std::fprintf(stderr,
                     "whisker_weave: note: the regions' loops were made simple together (%d self-intersection "
                     "quads, %d collapsed, %d quads pillowed): %zu -> %zu quads, each interface changed alike for "
                     "its two regions (--fixed-surface keeps the complex as given)\n",
                     simp.self_intersection_quads_before, simp.collapsed, simp.pillowed_quads,
                     A.complex.quads.size(), m.assembly.complex.quads.size());
      std::vector<std::string> per_region, per_interface;
      std::string first_problem;
      for (std::size_t k = 0; k < m.regions.size(); ++k) {
        const WW::Make_hex_mesh_result& r = m.regions[k];
        const std::size_t hexes = (k + 1 < m.first_hex.size() ? m.first_hex[k + 1] : m.mesh.hexes.size()) - m.first_hex[k];
        if (!r.validity.valid && first_problem.empty())
          first_problem = "region " + std::to_string(k + 1) + ": " +
                          (r.validity.problems.empty() ? std::string("invalid mesh") : r.validity.problems.front());
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "{\"block\": %zu, \"quads\": %zu, \"cavities\": %zu, \"volume\": %.10g, \"hexes\": %zu, "
                      "\"valid\": %s, \"sj_min\": %.10g, \"sj_mean\": %.10g, \"inverted\": %zu}",
                      k + 1, m.assembly.regions[k].surface.quads.size(), m.assembly.regions[k].cavity_quads.size(),
                      m.assembly.regions[k].volume,
                      hexes, r.validity.valid ? "true" : "false", r.quality.sj_min, r.quality.sj_mean,
                      r.quality.inverted);
        per_region.push_back(buf);
        for (const auto& n : r.finish.notes)
          if (!opt.quiet) std::fprintf(stderr, "whisker_weave: note: region %zu: %s\n", k + 1, n.c_str());
      }
      for (const WW::Assembly_interface& i : m.assembly.interfaces)
        per_interface.push_back("{\"regions\": [" + std::to_string(i.a + 1) + ", " + std::to_string(i.b + 1) +
                                "], \"quads\": " + std::to_string(i.faces.size()) + "}");
      js.array("regions", per_region);
      js.array("interfaces", per_interface);
      if (first_problem.empty() && !m.validity.valid)
        first_problem = m.validity.problems.empty() ? std::string("invalid mesh") : m.validity.problems.front();
      return write_blocks(m.mesh, m.assembly.complex, m.regions.size(), "regions", m.valid,
                          m.validity.euler_characteristic, m.quality, first_problem);
    };

    // ---------------------------------------------------------------- read & validate
    double t = now();
    say("reading %s\n", opt.input.c_str());
    WW::Result<WW::Polygon_soup> soup = WW::read_polygon_soup(opt.input);
    if (!soup) return fail(1, "input rejected: " + soup.error().message);
    // the closed components, validated, and the solids they bound (solids.h)
    // a shell of genus g > 0 (g through-holes) is accepted: cut into a ball (handles.h)
    WW::Validation_options validation;
    validation.allow_handles = true;
    WW::Result<WW::Solid_decomposition> dec = WW::decompose_into_solids(soup.value(), validation);
    // an assembly: quads where three or more meet (regions sharing
    // interfaces), or a part inside a solid oriented like it (an inclusion)
    if (!dec && WW::is_assembly_input(dec.error())) return mesh_assembly(soup.value(), t);
    if (!dec) {
      if (dec.error().kind == WW::Error_kind::cannot_mesh) return fail_reported(3, "cannot mesh: " + dec.error().message);
      return fail(1, "input rejected: " + dec.error().message);
    }
    if (dec.value().shells.size() > 1 || dec.value().shells.front().report.genus > 0) {
      // ---------------------------------------------------------------- several components, or handles
      WW::Solid_decomposition& d = dec.value();
      seconds["validate"] = now() - t;
      std::size_t quads = 0, vertices = 0, cavities = 0;
      std::vector<long long> genus, quads_of;
      for (const WW::Shell& sh : d.shells) {
        quads += sh.report.quads;
        vertices += sh.report.vertices;
        cavities += sh.role == WW::Shell::cavity ? 1 : 0;
        genus.push_back(sh.report.genus);
        quads_of.push_back(static_cast<long long>(sh.report.quads));
      }
      js.open("input");
      js.str("file", opt.input);
      js.integer("quads", long(quads));
      js.integer("vertices", long(vertices));
      js.integer("components", long(d.shells.size()));
      js.array("component_quads", quads_of);
      js.array("genus", genus);
      js.integer("solids", long(d.solids.size()));
      js.integer("cavities", long(cavities));
      js.close();
      for (const WW::Shell& sh : d.shells)
        for (const auto& n : sh.report.notes)
          if (!opt.quiet) std::fprintf(stderr, "whisker_weave: note: %s\n", n.c_str());
      for (const auto& n : d.notes)
        if (!opt.quiet) std::fprintf(stderr, "whisker_weave: note: %s\n", n.c_str());
      say("  %zu components: %zu solids, %zu cavities\n", d.shells.size(), d.solids.size(), cavities);
      // an odd count has no conforming all-hex mesh: rejected, as for one body
      if (opt.fixed_surface)
        for (std::size_t k = 0; k < d.shells.size(); ++k)
          if (!d.shells[k].report.even)
            return fail(1, "input rejected: component " + std::to_string(k + 1) + ": " +
                               WW::check_even(d.shells[k].report).message + " (--fixed-surface forbids making it even)");
      t = now();
      say("meshing %zu solids\n", d.solids.size());
      WW::Make_hex_mesh_options mo = mesh_options(opt, progress);
      mo.fixed_surface = opt.fixed_surface;
      WW::Result<WW::Make_hex_meshes_result> mr = opt.policy == "none"
                                                      ? WW::make_hex_meshes(d, WW::Null_weaving_policy(), mo)
                                                      : WW::make_hex_meshes(d, WW::Default_weaving_policy(), mo);
      seconds["solids"] = now() - t;
      if (!mr) return fail_reported(3, "cannot mesh: " + mr.error().message);
      WW::Make_hex_meshes_result& m = mr.value();
      std::vector<std::string> per_solid;
      std::string first_problem;
      long euler = 0;
      for (std::size_t k = 0; k < m.solids.size(); ++k) {
        const WW::Make_hex_mesh_result& r = m.solids[k];
        const std::size_t hexes = (k + 1 < m.first_hex.size() ? m.first_hex[k + 1] : m.mesh.hexes.size()) - m.first_hex[k];
        euler += r.validity.euler_characteristic;
        if (!r.validity.valid && first_problem.empty())
          first_problem = "solid " + std::to_string(k + 1) + ": " +
                          (r.validity.problems.empty() ? std::string("invalid mesh") : r.validity.problems.front());
        std::string cuts;
        for (const WW::Cut_disc& c : r.cuts) {
          char cb[160];
          std::snprintf(cb, sizeof cb, "%s{\"loop_edges\": %zu, \"disc_quads\": %zu}", cuts.empty() ? "" : ", ",
                        c.loop_edges, c.disc_quads);
          cuts += cb;
        }
        char buf[1024];
        std::snprintf(buf, sizeof buf,
                      "{\"block\": %zu, \"quads\": %zu, \"genus\": %d, \"cavities\": %zu, \"cuts\": [%s], "
                      "\"surface_modified\": %s, "
                      "\"hexes\": %zu, \"valid\": %s, "
                      "\"padding_layers\": %d, \"sj_min\": %.10g, \"sj_mean\": %.10g, \"inverted\": %zu, "
                      "\"condition_max\": %.10g}",
                      k + 1, d.shells[std::size_t(d.solids[k].outer)].surface.quads.size(),
                      d.shells[std::size_t(d.solids[k].outer)].report.genus, d.solids[k].cavities.size(), cuts.c_str(),
                      r.simplify.modified ? "true" : "false", hexes, r.validity.valid ? "true" : "false",
                      r.finish.padding_layers, r.quality.sj_min, r.quality.sj_mean, r.quality.inverted,
                      r.quality.condition_max);
        per_solid.push_back(buf);
        for (const auto& n : r.finish.notes)
          if (!opt.quiet) std::fprintf(stderr, "whisker_weave: note: solid %zu: %s\n", k + 1, n.c_str());
      }
      js.array("solids", per_solid);
      return write_blocks(m.mesh, m.surface, m.solids.size(), "solids", m.valid, euler, m.quality, first_problem);
    }
    const WW::Shell& shell = dec.value().shells.front();
    WW::Quad_surface surface = shell.surface;
    const WW::Surface_report& sr = shell.report;
    const WW::Surface_stc stc = WW::compute_surface_stc(surface);  // for the report (combinatorial)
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
    if (!sr.even && opt.fixed_surface) {
      js.open("surface");
      js.boolean("modified", false);
      js.close();
      // an odd count has no conforming all-hex mesh: the input is rejected
      return fail(1, "input rejected: " + WW::check_even(sr).message +
                         " (--fixed-surface forbids making it even)");
    }

    // ---------------------------------------------------------------- the pipeline (make_hex_mesh.h)
    // Its stage visitor prints the progress lines and writes each section of
    // the report when its stage ends, so that a run that fails later still
    // reports the stages before.
    WW::Make_hex_mesh_options mo = mesh_options(opt, progress);
    mo.fixed_surface = opt.fixed_surface;
    bool surface_begun = false, surface_done = false, weave_done = false;
    std::size_t woven_hexes = 0;
    WW::Weave_report R;
    WW::Degeneracy_report D;
    // quad corners that are reflex (a hex on such a quad is inverted there
    // unless its interior edge leaves the quad's plane on the outer side)
    std::vector<WW::Reflex_corner> reflex;
    mo.on_stage = [&](const WW::Pipeline_event& e) {
      if (e.stage == WW::Pipeline_stage::surface && !e.done) {
        surface_begun = true;
        say("simplifying loops\n");
      } else if (e.stage == WW::Pipeline_stage::surface) {
        surface_done = true;
        const WW::Simplify_report& simp = e.result.simplify;  // all zero when it did not run
        js.open("surface");
        js.boolean("modified", simp.modified || sr.repaired_orientation || sr.was_inward);
        js.integer("quads", long(e.surface.quads.size()));
        js.integer("collapsed", simp.collapsed);
        js.integer("pillowed_quads", simp.pillowed_quads);
        js.integer("doublets", simp.doublets);
        reflex = WW::reflex_quad_corners(e.surface);
        js.integer("reflex_corners", long(reflex.size()));
        if (simp.modified) {
          js.num("min_angle_before", simp.min_angle_before);
          js.num("min_angle_after", simp.min_angle_after);
          js.num("mean_min_angle_before", simp.mean_angle_before);
          js.num("mean_min_angle_after", simp.mean_angle_after);
        }
        js.close();
        if (surface_begun && !sr.even)
          std::fprintf(stderr, "whisker_weave: note: the input has an odd number of quads (%zu); the "
                               "surface was modified to %zu quads\n", sr.quads, e.surface.quads.size());
      } else if (e.stage == WW::Pipeline_stage::weave && !e.done) {
        say("weaving\n");
      } else if (e.stage == WW::Pipeline_stage::weave) {
        weave_done = true;
        R = e.result.weave;
        D = e.result.degeneracies;
        woven_hexes = e.result.mesh.hexes.size();
        js.open("weave");
        js.boolean("complete", R.complete);
        js.integer("proposed", long(R.proposed));
        js.integer("accepted", long(R.accepted));
        js.integer("rejected", long(R.rejected));
        js.integer("kicked_back_cells", long(R.kicked_back_cells));
        js.integer("restarts", R.restarts);
        js.integer("curve_relaxations", R.curve_relaxations);
        std::vector<std::string> off;
        if (!R.rules_at_end.geometry) off.push_back("\"geometry\"");
        if (!R.rules_at_end.connectivity) off.push_back("\"connectivity\"");
        js.array("rules_off", off);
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
      }
    };
    Progress prog;
    prog.on = progress;
    prog.terminal = isatty(2) != 0;
    WW::Result<WW::Make_hex_mesh_result> mr =
        opt.policy == "none" ? WW::make_hex_mesh(surface, WW::Null_weaving_policy(), mo, prog)
                             : WW::make_hex_mesh(surface, WW::Default_weaving_policy(), mo, prog);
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
        js.integer("through_cells", long(rr->remaining.through_cells));
        js.integer("non_simplicial_meets", long(rr->remaining.non_simplicial_meets));
        js.integer("non_distinct_sup_cells", long(rr->remaining.non_distinct_sup_cells));
        js.integer("boundary_dihedral", long(rr->remaining.boundary_dihedral));
        js.close();
      }
      js.close();
    };
    if (!mr) {
      const WW::Error& e = mr.error();
      if (!surface_done) {
        // refused before any change (fixed surface), or loop simplification failed
        js.open("surface");
        if (!surface_begun) js.boolean("modified", false);
        js.close();
        if (surface_begun) return fail_reported(3, "loop simplification failed: " + e.message);
        const std::string prefix = "make_hex_mesh: cannot mesh the fixed surface: ";
        const std::string why = e.message.compare(0, prefix.size(), prefix) == 0 ? e.message.substr(prefix.size())
                                                                                : e.message;
        return fail_reported(e.kind == WW::Error_kind::odd_quad_count ? 1 : 3,
                             "cannot mesh with --fixed-surface: " + why +
                                 "; allow the surface to be modified (drop --fixed-surface)");
      }
      if (weave_done && !R.complete) {
        write_degeneracies(nullptr, woven_hexes);
        return fail_reported(3, "the weave did not complete: " + R.message);
      }
      return fail_reported(3, "cannot mesh: " + e.message);
    }
    WW::Make_hex_mesh_result& result = mr.value();
    WW::Hex_mesh& mesh = result.mesh;
    for (const auto& kv : result.seconds) seconds[kv.first] += kv.second;
    // ---------------------------------------------------------------- resolve, pad, improve: the report
    const WW::Finish_report& fr = result.finish;
    for (const auto& n : fr.notes) std::fprintf(stderr, "whisker_weave: note: %s\n", n.c_str());
    const WW::Resolve_report& rr = fr.resolve;
    const bool resolved = fr.resolved;
    write_degeneracies(resolved ? &rr : nullptr, resolved ? rr.hexes_before : woven_hexes);
    const int padding_layers = fr.padding_layers;
    const std::size_t padding_hexes = fr.padding_hexes, edge_splits = fr.edge_splits,
                      inverted_pillows = fr.inverted_pillowed;
    js.str("route", WW::to_string(result.route));
    if (result.route == WW::Mesh_route::paired_elements) {
      js.open("paired_elements");
      js.integer("pairs", long(result.paired.pairs));
      js.integer("construction_hexes", long(result.paired.construction_hexes));
      js.integer("front_quads", long(result.paired.front_quads));
      js.integer("front_loops", long(result.paired.front_loops));
      js.integer("inner_hexes", long(result.paired.inner_hexes));
      js.close();
    }
    js.open("padding");
    js.integer("layers", padding_layers);
    js.integer("hexes_added", long(padding_hexes));
    js.close();
    js.open("first_smoothing");
    js.integer("plain_sweeps", fr.plain_sweeps);
    js.integer("inverted_after_guarded", long(fr.inverted_after_guarded));
    js.integer("inverted_after_plain", long(fr.inverted_after_plain));
    js.close();
    // measured by make_hex_mesh() in its unit frame (scale free); the mesh
    // and the surface are back in the input's coordinates, its nodes bit for bit
    const WW::Quality_report& q = result.quality;
    const WW::Validity_report& valid = result.validity;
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
    write_quality(q, [&] {
      js.integer("edge_splits", long(edge_splits));
      js.integer("inverted_pillowed", long(inverted_pillows));
    });

    // ---------------------------------------------------------------- write
    auto write_all = [&](int final_status, const std::string& final_message) {
      return write_outputs(mesh, surface, final_status, final_message);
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
               (resolved ? "; after resolving them (paper section 5) " + std::to_string(rr.remaining.non_simplicial_meets) +
                               " non-simplicial meets remain" : std::string()) + ")";
      if (opt.write_invalid && write_all(3, msg))
        std::fprintf(stderr, "whisker_weave: --write-invalid: wrote the invalid mesh to %s\n", opt.output.c_str());
      status = 3;
      status_message = msg;
      finish_report();
      std::fprintf(stderr, "whisker_weave: %s\n", msg.c_str());
      return 3;
    }
    if (!write_all(0, "")) { finish_report(); return 4; }
    say("wrote %s: %zu hexes, scaled Jacobian min %.3f mean %.3f\n", opt.output.c_str(), mesh.hexes.size(),
        q.sj_min, q.sj_mean);
    status = 0;
    finish_report();
    return 0;
  } catch (const std::bad_alloc&) {
    return fail_reported(4, "internal error: out of memory");
  } catch (const std::exception& e) {
    return fail_reported(4, std::string("internal error: ") + e.what());
  }
}
