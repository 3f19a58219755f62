// The Python module `whisker_weaving`: the package's top-level call
// (`make_hex_mesh()`, `make_hex_meshes()` for several bodies, holes and
// cavities) on numpy arrays and meshio meshes, with the library's readers,
// validation, writers and messages.
//
// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// One translation unit, no CGAL header: the same headers as the
// whisker_weave program, which it follows step for step (the same input
// gives the same mesh as the program, array for array).

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/read_surface.h>
#include <CGAL/Whisker_weaving/IO/write_hex_mesh.h>
#include <CGAL/Whisker_weaving/IO/write_surface.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/Weaving_policy.h>
#include <CGAL/Whisker_weaving/assemblies.h>
#include <CGAL/Whisker_weaving/coordinate_frame.h>
#include <CGAL/Whisker_weaving/hex_mesh_validity.h>
#include <CGAL/Whisker_weaving/make_hex_mesh.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/simplify_loops.h>
#include <CGAL/Whisker_weaving/solids.h>
#include <CGAL/Whisker_weaving/surface_stc.h>
#include <CGAL/Whisker_weaving/validate_surface.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
namespace WW = CGAL::Whisker_weaving;

namespace {

/// the exception classes of the module (created in PYBIND11_MODULE, alive as long as the interpreter)
PyObject* invalid_surface_type = nullptr;  // whisker_weaving.InvalidSurface(ValueError)
PyObject* cannot_mesh_type = nullptr;      // whisker_weaving.CannotMesh(RuntimeError)

/// Raises `type(message)` with the attribute `kind` (the `Error_kind` name, e.g. "open_boundary").
[[noreturn]] void raise_error(PyObject* type, const std::string& message, WW::Error_kind kind) {
  // file names in messages may not be UTF-8: undecodable bytes are replaced
  py::object text = py::reinterpret_steal<py::object>(
      PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()), "replace"));
  if (!text) throw py::error_already_set();
  py::object exc = py::reinterpret_steal<py::object>(PyObject_CallFunctionObjArgs(type, text.ptr(), nullptr));
  if (!exc) throw py::error_already_set();
  exc.attr("kind") = py::str(WW::to_string(kind));
  PyErr_SetObject(type, exc.ptr());
  throw py::error_already_set();
}

/// `InvalidSurface` (a ValueError): the input is rejected, the message names the defect
[[noreturn]] void raise_invalid(const WW::Error& e, const std::string& prefix = "input rejected: ") {
  raise_error(invalid_surface_type, prefix + e.message, e.kind);
}

/// `CannotMesh` (a RuntimeError): valid input that cannot be meshed in the requested mode
[[noreturn]] void raise_cannot_mesh(const std::string& message, WW::Error_kind kind = WW::Error_kind::cannot_mesh) {
  raise_error(cannot_mesh_type, message, kind);
}

double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// ------------------------------------------------------------------ arrays in
/// the points of an (n, 3) array of numbers (anything numpy converts to float64)
std::vector<WW::Point_3d> points_from_array(const py::handle& obj, const char* what) {
  // ensure() gives a null array (error cleared) when numpy cannot convert obj
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) {
    throw py::value_error(std::string(what) + " must be an (n, 3) array of coordinates (numbers)");
  }
  if (a.ndim() == 1 && a.shape(0) == 0) return {};  // [] is no points (the validation says the surface is empty)
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + " must be an (n, 3) array of coordinates, not of shape " + shape);
  }
  std::vector<WW::Point_3d> p(static_cast<std::size_t>(a.shape(0)));
  const double* d = a.data();
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = {{d[3 * i], d[3 * i + 1], d[3 * i + 2]}};
  return p;
}

/// the faces of an (m, k) integer array (0-based vertex indices; k = 4 for quads)
std::vector<std::vector<long long>> faces_from_array(const py::handle& obj, const char* what) {
  py::module_ np = py::module_::import("numpy");
  py::array a = np.attr("asarray")(obj);
  const char kind = a.dtype().kind();
  if (a.size() == 0 && a.ndim() == 1) a = np.attr("zeros")(py::make_tuple(0, 4), "int64");  // [] is no quads
  if (kind != 'i' && kind != 'u' && !(a.size() == 0 && kind == 'f'))
    throw py::value_error(std::string(what) + " must be an array of integer vertex indices, not of dtype " +
                          std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != 4) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + " must be an (m, 4) array of vertex indices (one quad a row), not of shape " +
                          shape);
  }
  if (kind == 'u') {
    // unsigned indices beyond the signed 64-bit range would wrap
    const py::object big = a.attr("max")();
    if (a.size() > 0 && py::int_(big) > py::int_(std::numeric_limits<long long>::max()))
      throw py::value_error(std::string(what) + " holds the vertex index " + std::string(py::str(big)) +
                            ", beyond the 64-bit range");
  }
  py::array_t<long long, py::array::c_style | py::array::forcecast> q =
      py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!q) throw py::error_already_set();
  std::vector<std::vector<long long>> f(static_cast<std::size_t>(q.shape(0)));
  const long long* d = q.data();
  for (std::size_t i = 0; i < f.size(); ++i) f[i].assign(d + 4 * i, d + 4 * i + 4);
  return f;
}

// ------------------------------------------------------------------ arrays out
py::array_t<double> points_array(const std::vector<WW::Point_3d>& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.size()), py::ssize_t(3)});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + std::size_t(k)] = p[i][std::size_t(k)];
  return a;
}

template <std::size_t K>
py::array_t<std::int64_t> index_array(const std::vector<std::array<int, K>>& c) {
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(c.size()), static_cast<py::ssize_t>(K)});
  std::int64_t* d = a.mutable_data();
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t k = 0; k < K; ++k) d[K * i + k] = c[i][k];
  return a;
}

template <class T, class Out>
py::array_t<Out> flat_array(const std::vector<T>& v) {
  py::array_t<Out> a(static_cast<py::ssize_t>(v.size()));
  Out* d = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) d[i] = static_cast<Out>(v[i]);
  return a;
}

// ------------------------------------------------------------------ options
/// The options of `mesh()`, checked.
struct Mesh_options {
  bool fixed_surface = false;
  bool allow_invalid = false;
  std::string policy = "default";
  int padding = -1;       // auto (-2: fewest)
  int plain_sweeps = -1;  // auto
  int threads = 0;        // all hardware threads
};

/// -1 for None or "auto", else a whole number in [0, hi]
int auto_or_count(const py::object& v, const char* name, long hi) {
  if (v.is_none()) return -1;
  if (py::isinstance<py::str>(v)) {
    if (v.cast<std::string>() == "auto") return -1;
    throw py::value_error(std::string(name) + " must be 'auto', None or a whole number from 0 to " +
                          std::to_string(hi) + ", not '" + v.cast<std::string>() + "'");
  }
  if (py::isinstance<py::bool_>(v) || !py::isinstance(v, py::module_::import("numbers").attr("Integral")))
    throw py::value_error(std::string(name) + " must be 'auto', None or a whole number from 0 to " +
                          std::to_string(hi) + ", not " + std::string(py::repr(v)));
  const py::int_ n(v);
  if (n < py::int_(0) || n > py::int_(hi))
    throw py::value_error(std::string(name) + " must be from 0 to " + std::to_string(hi) + ", not " +
                          py::repr(n).cast<std::string>());
  return n.cast<int>();
}

/// The library's options from the module's (the fixed surface is the
/// caller's to set)
WW::Make_hex_mesh_options library_options(const Mesh_options& opt) {
  WW::Make_hex_mesh_options mo;
  mo.finish.padding = (std::max)(opt.padding, -1);
  mo.finish.unpadded_first = opt.padding == -2;
  mo.finish.plain_sweeps = opt.plain_sweeps;
  mo.finish.threads = opt.threads;
  return mo;
}

Mesh_options make_options(bool fixed_surface, int threads, const std::string& policy, const py::object& padding,
                          const py::object& plain_sweeps, bool allow_invalid) {
  Mesh_options o;
  o.fixed_surface = fixed_surface;
  o.allow_invalid = allow_invalid;
  if (policy != "default" && policy != "none")
    throw py::value_error("unknown policy '" + policy + "' (default or none)");
  o.policy = policy;
  if (threads < 0 || threads > 1024)
    throw py::value_error("threads must be from 1 to 1024, or 0 for all hardware threads, not " +
                          std::to_string(threads));
  o.threads = threads;
  if (py::isinstance<py::str>(padding) && padding.cast<std::string>() == "fewest")
    o.padding = -2;  // Finish_options::unpadded_first
  else if (py::isinstance<py::str>(padding) && padding.cast<std::string>() != "auto")
    throw py::value_error("padding must be 'auto', 'fewest', None or a whole number from 0 to 10, not '" +
                          padding.cast<std::string>() + "'");
  else
    o.padding = auto_or_count(padding, "padding", 10);
  o.plain_sweeps = auto_or_count(plain_sweeps, "plain_sweeps", 10000);
  return o;
}

// ------------------------------------------------------------------ the pipeline (no Python object inside)
/// What a run of the pipeline gives, before it becomes Python objects.
struct Run {
  WW::Error error;              // kind none: meshed
  bool error_is_input = false;  // the input was rejected (InvalidSurface), else CannotMesh
  std::string message;          // the message to raise with
  WW::Hex_mesh mesh;
  WW::Quad_surface surface;  // the surface the mesh conforms to
  bool valid = false;
  std::string invalid_reason;
  bool several = false;  // make_hex_meshes() (several components, or handles)
  bool assembly = false;  // make_hex_mesh_of_assembly() (regions sharing interface quads)
  WW::Assembly regions;   // the assembly's decomposition
  WW::Assembly meshed;    // the assembly as meshed (its loops made simple, unless the surface is fixed)
  WW::Simplify_report assembly_simplify;  // what making its loops simple did
  // one solid (genus 0)
  WW::Surface_report surface_report;
  std::size_t loops = 0, self_intersection_quads = 0, reflex_corners = 0;
  // every solid
  WW::Solid_decomposition decomposition;
  std::vector<WW::Make_hex_mesh_result> solids;  // their meshes moved into `mesh`
  std::vector<std::size_t> first_hex;
  WW::Quality_report quality;
  WW::Validity_report validity;  // one solid
  std::vector<std::string> notes;
  std::map<std::string, double> seconds;
};

/// The whisker_weave program's steps on an assembly (assemblies.h): the
/// regions found, their loops made simple together (unless the surface is
/// fixed), each meshed with that surface kept, joined on the complex
template <class Policy>
void run_assembly(const WW::Polygon_soup& soup, const Mesh_options& opt, const Policy& policy, Run& run) {
  const double t0 = now();
  run.assembly = run.several = true;
  WW::Result<WW::Assembly> a = WW::decompose_assembly(soup);
  if (!a) {
    run.error = a.error();
    run.error_is_input = true;
    run.message = "input rejected: " + a.error().message;
    return;
  }
  run.regions = std::move(a.value());
  run.seconds["validate"] = now() - t0;
  WW::Make_hex_mesh_options mo = library_options(opt);
  mo.fixed_surface = opt.fixed_surface;  // otherwise the regions' loops are made simple together first
  const double t = now();
  WW::Result<WW::Assembly_mesh_result> mr = opt.policy == "none"
                                                ? WW::make_hex_mesh_of_assembly(run.regions, WW::Null_weaving_policy(), mo)
                                                : WW::make_hex_mesh_of_assembly(run.regions, policy, mo);
  run.seconds["regions"] = now() - t;
  if (!mr) {
    run.error = mr.error();
    run.message = "cannot mesh: " + mr.error().message;
    return;
  }
  WW::Assembly_mesh_result& m = mr.value();
  run.mesh = std::move(m.mesh);
  if (m.simplify.modified)
    run.notes.push_back("the regions' loops were made simple together (" +
                        std::to_string(m.simplify.self_intersection_quads_before) + " self-intersection quads): " +
                        std::to_string(run.regions.complex.quads.size()) + " -> " +
                        std::to_string(m.assembly.complex.quads.size()) + " quads");
  run.meshed = std::move(m.assembly);
  run.assembly_simplify = m.simplify;
  run.surface = run.meshed.complex;
  run.first_hex = m.first_hex;
  run.quality = m.quality;
  run.validity = m.validity;
  run.valid = m.valid;
  for (std::size_t k = 0; k < m.regions.size(); ++k) {
    const WW::Make_hex_mesh_result& r = m.regions[k];
    for (const auto& n : r.finish.notes) run.notes.push_back("region " + std::to_string(k + 1) + ": " + n);
    if (!r.validity.valid && run.invalid_reason.empty())
      run.invalid_reason = "region " + std::to_string(k + 1) + ": " +
                           (r.validity.problems.empty() ? std::string("invalid mesh") : r.validity.problems.front());
  }
  if (!run.valid && run.invalid_reason.empty())
    run.invalid_reason = m.validity.problems.empty() ? std::string("invalid mesh") : m.validity.problems.front();
  run.solids = std::move(m.regions);
}

/// The whisker_weave program's steps on a polygon soup (the same checks, the
/// same calls, the same messages): validation and decomposition into solids,
/// then `make_hex_mesh()` for one genus-0 solid, `make_hex_meshes()` otherwise.
template <class Policy>
void run_pipeline(const WW::Polygon_soup& soup, const Mesh_options& opt, const Policy& policy, Run& run) {
  const double t0 = now();
  auto fail = [&](bool input, const WW::Error& e, const std::string& message) {
    run.error = e;
    run.error_is_input = input;
    run.message = message;
  };
  WW::Validation_options validation;
  validation.allow_handles = true;
  WW::Result<WW::Solid_decomposition> dec = WW::decompose_into_solids(soup, validation);
  if (!dec && WW::is_assembly_input(dec.error())) return run_assembly(soup, opt, policy, run);
  if (!dec) {
    if (dec.error().kind == WW::Error_kind::cannot_mesh)
      return fail(false, dec.error(), "cannot mesh: " + dec.error().message);
    return fail(true, dec.error(), "input rejected: " + dec.error().message);
  }
  run.decomposition = std::move(dec.value());
  WW::Solid_decomposition& d = run.decomposition;
  for (const WW::Shell& sh : d.shells) run.notes.insert(run.notes.end(), sh.report.notes.begin(), sh.report.notes.end());
  run.notes.insert(run.notes.end(), d.notes.begin(), d.notes.end());
  WW::Make_hex_mesh_options mo = library_options(opt);
  mo.fixed_surface = opt.fixed_surface;
  run.several = d.shells.size() > 1 || d.shells.front().report.genus > 0;
  if (run.several) {
    // ---------------------------------------------------------------- several components, or handles
    if (opt.fixed_surface)
      for (std::size_t k = 0; k < d.shells.size(); ++k)
        if (!d.shells[k].report.even) {
          const WW::Status st = WW::check_even(d.shells[k].report);
          return fail(true, st,
                      "input rejected: component " + std::to_string(k + 1) + ": " + st.message +
                          " (fixed_surface forbids making it even)");
        }
    run.seconds["validate"] = now() - t0;
    const double t = now();
    WW::Result<WW::Make_hex_meshes_result> mr = opt.policy == "none"
                                                    ? WW::make_hex_meshes(d, WW::Null_weaving_policy(), mo)
                                                    : WW::make_hex_meshes(d, policy, mo);
    run.seconds["solids"] = now() - t;
    if (!mr) return fail(false, mr.error(), "cannot mesh: " + mr.error().message);
    WW::Make_hex_meshes_result& m = mr.value();
    run.mesh = std::move(m.mesh);
    run.surface = std::move(m.surface);
    run.first_hex = m.first_hex;
    run.quality = m.quality;
    run.valid = m.valid;
    for (std::size_t k = 0; k < m.solids.size(); ++k) {
      const WW::Make_hex_mesh_result& r = m.solids[k];
      for (const auto& n : r.finish.notes) run.notes.push_back("solid " + std::to_string(k + 1) + ": " + n);
      if (!r.validity.valid && run.invalid_reason.empty())
        run.invalid_reason = "solid " + std::to_string(k + 1) + ": " +
                             (r.validity.problems.empty() ? std::string("invalid mesh") : r.validity.problems.front());
    }
    run.solids = std::move(m.solids);
    return;
  }
  // ---------------------------------------------------------------- one solid, genus 0
  const WW::Shell& shell = d.shells.front();
  run.surface = shell.surface;
  run.surface_report = shell.report;
  {
    // the report's loop counts, in the unit frame as the program computes them
    WW::Quad_surface unit = shell.surface;
    WW::to_internal(unit, WW::unit_frame(unit));
    const WW::Surface_stc stc = WW::compute_surface_stc(unit);
    run.loops = stc.loops.size();
    run.self_intersection_quads = stc.self_intersection_quads.size();
  }
  run.seconds["validate"] = now() - t0;
  if (!shell.report.even && opt.fixed_surface) {
    const WW::Status st = WW::check_even(shell.report);
    return fail(true, st, "input rejected: " + st.message + " (fixed_surface forbids making it even)");
  }
  const double t = now();
  WW::Weave_visitor_base visitor;
  WW::Result<WW::Make_hex_mesh_result> mr =
      opt.policy == "none" ? WW::make_hex_mesh(run.surface, WW::Null_weaving_policy(), mo, visitor)
                           : WW::make_hex_mesh(run.surface, policy, mo, visitor);
  run.seconds["mesh"] = now() - t;
  if (!mr) return fail(false, mr.error(), "cannot mesh: " + mr.error().message);
  WW::Make_hex_mesh_result& r = mr.value();
  run.mesh = std::move(r.mesh);
  run.quality = r.quality;
  run.validity = r.validity;
  run.valid = r.validity.valid;
  run.reflex_corners = WW::reflex_quad_corners(run.surface).size();
  run.notes.insert(run.notes.end(), r.finish.notes.begin(), r.finish.notes.end());
  if (!run.valid)
    run.invalid_reason = r.validity.problems.empty() ? std::string("invalid mesh") : r.validity.problems.front();
  r.mesh = WW::Hex_mesh();
  run.solids.push_back(std::move(r));
}

// ------------------------------------------------------------------ the report (the program's --report JSON, as a dict)
py::dict quality_dict(const WW::Quality_report& q, const WW::Finish_report* f) {
  py::dict d;
  d["sj_min"] = q.sj_min;
  d["sj_mean"] = q.sj_mean;
  d["inverted"] = q.inverted;
  d["below_0_2"] = q.below_0_2;
  d["below_0_5"] = q.below_0_5;
  d["condition_max"] = q.condition_max;
  if (f) {
    d["edge_splits"] = f->edge_splits;
    d["inverted_pillowed"] = f->inverted_pillowed;
  }
  d["sj_histogram_edges"] = q.histogram_edges;
  d["sj_histogram"] = q.sj_histogram;
  return d;
}

py::dict weave_dict(const WW::Weave_report& R) {
  py::dict w;
  w["complete"] = R.complete;
  w["proposed"] = R.proposed;
  w["accepted"] = R.accepted;
  w["rejected"] = R.rejected;
  w["kicked_back_cells"] = R.kicked_back_cells;
  w["restarts"] = R.restarts;
  w["curve_relaxations"] = R.curve_relaxations;
  py::list off;
  if (!R.rules_at_end.geometry) off.append("geometry");
  if (!R.rules_at_end.connectivity) off.append("connectivity");
  w["rules_off"] = off;
  py::dict ops;
  ops["cross"] = R.crosses;
  ops["blind_chord"] = R.blind_chords;
  ops["join"] = R.joins;
  ops["auto_join"] = R.auto_joins;
  w["operations"] = ops;
  w["rejected_by_reason"] = R.rejected_by_reason;
  w["curves"] = R.curves;
  w["curves_shrunk"] = R.curves_shrunk;
  w["seconds"] = R.seconds;
  return w;
}

py::dict degeneracies_dict(const WW::Make_hex_mesh_result& r) {
  const WW::Degeneracy_report& D = r.degeneracies;
  const WW::Finish_report& f = r.finish;
  py::dict g;
  g["through_cells"] = D.through_cells;
  g["non_simplicial_meets"] = D.non_simplicial_meets;
  g["non_distinct_sup_cells"] = D.non_distinct_sup_cells;
  g["boundary_dihedral"] = D.boundary_dihedral;
  g["total"] = D.total();
  g["pillows_inserted"] = f.resolved ? f.resolve.pillows : 0;
  g["boundary_layers"] = f.resolved ? f.resolve.boundary_layers : 0;
  g["separated_faces"] = f.resolved ? f.resolve.separated_faces : 0;
  if (f.resolved) {
    g["hexes_before_resolve"] = f.resolve.hexes_before;
    py::dict rem;
    rem["through_cells"] = f.resolve.remaining.through_cells;
    rem["non_simplicial_meets"] = f.resolve.remaining.non_simplicial_meets;
    rem["non_distinct_sup_cells"] = f.resolve.remaining.non_distinct_sup_cells;
    rem["boundary_dihedral"] = f.resolve.remaining.boundary_dihedral;
    g["remaining"] = rem;
  }
  return g;
}

py::list notes_list(const std::vector<std::string>& notes) {
  py::list l;
  for (const auto& n : notes) l.append(n);
  return l;
}

py::dict seconds_dict(const Run& run, double total) {
  py::dict s;
  std::map<std::string, double> sec = run.seconds;
  for (const WW::Make_hex_mesh_result& r : run.solids) {
    if (!run.several) sec["weave"] += r.weave.seconds;
    if (!run.several)
      for (const auto& kv : r.finish.seconds) sec[kv.first] += kv.second;
  }
  for (const auto& kv : sec) s[py::str(kv.first)] = kv.second;
  s["total"] = total;
  return s;
}

py::dict report_one(const Run& run, double total) {
  const WW::Make_hex_mesh_result& r = run.solids.front();
  const WW::Surface_report& sr = run.surface_report;
  py::dict rep;
  py::dict in;
  in["quads"] = sr.quads;
  in["vertices"] = sr.vertices;
  in["loops"] = run.loops;
  in["self_intersection_quads"] = run.self_intersection_quads;
  in["genus"] = sr.genus;
  in["even"] = sr.even;
  in["repaired_orientation"] = sr.repaired_orientation || sr.was_inward;
  in["flipped_quads"] = sr.flipped_quads;
  in["was_inward"] = sr.was_inward;
  rep["input"] = in;
  py::dict s;
  const WW::Simplify_report& simp = r.simplify;
  s["modified"] = simp.modified || sr.repaired_orientation || sr.was_inward;
  s["quads"] = run.surface.quads.size();
  s["collapsed"] = simp.collapsed;
  s["pillowed_quads"] = simp.pillowed_quads;
  s["doublets"] = simp.doublets;
  s["reflex_corners"] = run.reflex_corners;
  if (simp.modified) {
    s["min_angle_before"] = simp.min_angle_before;
    s["min_angle_after"] = simp.min_angle_after;
    s["mean_min_angle_before"] = simp.mean_angle_before;
    s["mean_min_angle_after"] = simp.mean_angle_after;
  }
  rep["surface"] = s;
  rep["weave"] = weave_dict(r.weave);
  rep["degeneracies"] = degeneracies_dict(r);
  rep["route"] = WW::to_string(r.route);
  if (r.route == WW::Mesh_route::paired_elements) {
    py::dict pe;
    pe["pairs"] = r.paired.pairs;
    pe["construction_hexes"] = r.paired.construction_hexes;
    pe["front_quads"] = r.paired.front_quads;
    pe["front_loops"] = r.paired.front_loops;
    pe["inner_hexes"] = r.paired.inner_hexes;
    rep["paired_elements"] = pe;
  }
  py::dict pad;
  pad["layers"] = r.finish.padding_layers;
  pad["hexes_added"] = r.finish.padding_hexes;
  rep["padding"] = pad;
  py::dict fs;
  fs["plain_sweeps"] = r.finish.plain_sweeps;
  fs["inverted_after_guarded"] = r.finish.inverted_after_guarded;
  fs["inverted_after_plain"] = r.finish.inverted_after_plain;
  rep["first_smoothing"] = fs;
  std::vector<int> per_node(run.mesh.points.size(), 0);
  for (const auto& h : run.mesh.hexes)
    for (int c : h) per_node[std::size_t(c)]++;
  py::dict m;
  m["hexes"] = run.mesh.hexes.size();
  m["nodes"] = run.mesh.points.size();
  m["max_hexes_per_node"] = per_node.empty() ? 0 : *std::max_element(per_node.begin(), per_node.end());
  m["valid"] = run.validity.valid;
  m["euler_characteristic"] = run.validity.euler_characteristic;
  py::list problems;
  for (std::size_t i = 0; i < run.validity.problems.size() && i < 10; ++i) problems.append(run.validity.problems[i]);
  m["problems"] = problems;
  rep["mesh"] = m;
  rep["quality"] = quality_dict(run.quality, &r.finish);
  rep["seconds"] = seconds_dict(run, total);
  rep["notes"] = notes_list(run.notes);
  return rep;
}

py::dict report_several(const Run& run, double total) {
  const WW::Solid_decomposition& d = run.decomposition;
  py::dict rep;
  std::size_t quads = 0, vertices = 0, cavities = 0;
  py::list genus, quads_of;
  for (const WW::Shell& sh : d.shells) {
    quads += sh.report.quads;
    vertices += sh.report.vertices;
    cavities += sh.role == WW::Shell::cavity ? 1 : 0;
    genus.append(sh.report.genus);
    quads_of.append(sh.report.quads);
  }
  py::dict in;
  in["quads"] = quads;
  in["vertices"] = vertices;
  in["components"] = d.shells.size();
  in["component_quads"] = quads_of;
  in["genus"] = genus;
  in["solids"] = d.solids.size();
  in["cavities"] = cavities;
  rep["input"] = in;
  py::list per_solid;
  long euler = 0;
  for (std::size_t k = 0; k < run.solids.size(); ++k) {
    const WW::Make_hex_mesh_result& r = run.solids[k];
    const WW::Shell& outer = d.shells[std::size_t(d.solids[k].outer)];
    const std::size_t hexes =
        (k + 1 < run.first_hex.size() ? run.first_hex[k + 1] : run.mesh.hexes.size()) - run.first_hex[k];
    euler += r.validity.euler_characteristic;
    py::dict s;
    s["block"] = k + 1;
    s["quads"] = outer.surface.quads.size();
    s["genus"] = outer.report.genus;
    s["cavities"] = d.solids[k].cavities.size();
    py::list cuts;
    for (const WW::Cut_disc& c : r.cuts) {
      py::dict cd;
      cd["loop_edges"] = c.loop_edges;
      cd["disc_quads"] = c.disc_quads;
      cuts.append(cd);
    }
    s["cuts"] = cuts;
    s["surface_modified"] = r.simplify.modified;
    s["hexes"] = hexes;
    s["valid"] = r.validity.valid;
    s["padding_layers"] = r.finish.padding_layers;
    s["sj_min"] = r.quality.sj_min;
    s["sj_mean"] = r.quality.sj_mean;
    s["inverted"] = r.quality.inverted;
    s["condition_max"] = r.quality.condition_max;
    s["weave"] = weave_dict(r.weave);
    s["degeneracies"] = degeneracies_dict(r);
    py::list notes;
    for (const auto& n : r.finish.notes) notes.append(n);
    s["notes"] = notes;
    per_solid.append(s);
  }
  rep["solids"] = per_solid;
  py::dict m;
  m["hexes"] = run.mesh.hexes.size();
  m["nodes"] = run.mesh.points.size();
  m["blocks"] = run.solids.size();
  m["valid"] = run.valid;
  m["euler_characteristic"] = euler;
  rep["mesh"] = m;
  rep["quality"] = quality_dict(run.quality, nullptr);
  rep["seconds"] = seconds_dict(run, total);
  rep["notes"] = notes_list(run.notes);
  return rep;
}

py::dict report_assembly(const Run& run, double total) {
  const WW::Assembly& A = run.regions;
  py::dict rep;
  py::dict in;
  in["quads"] = A.complex.quads.size();
  in["vertices"] = A.complex.points.size();
  in["regions"] = A.regions.size();
  in["interfaces"] = A.interfaces.size();
  in["non_manifold_edges"] = A.non_manifold_edges;
  in["empty_cavities"] = A.empty_cavities;
  rep["input"] = in;
  py::list per_region, per_interface;
  const WW::Assembly& M = run.meshed;
  for (std::size_t k = 0; k < run.solids.size(); ++k) {
    const WW::Make_hex_mesh_result& r = run.solids[k];
    py::dict s;
    s["block"] = k + 1;
    s["quads"] = M.regions[k].surface.quads.size();
    s["cavities"] = M.regions[k].cavity_quads.size();
    s["volume"] = M.regions[k].volume;
    s["hexes"] = (k + 1 < run.first_hex.size() ? run.first_hex[k + 1] : run.mesh.hexes.size()) - run.first_hex[k];
    s["valid"] = r.validity.valid;
    s["sj_min"] = r.quality.sj_min;
    s["sj_mean"] = r.quality.sj_mean;
    s["inverted"] = r.quality.inverted;
    per_region.append(s);
  }
  for (const WW::Assembly_interface& i : M.interfaces) {
    py::dict d;
    d["regions"] = py::make_tuple(i.a + 1, i.b + 1);
    d["quads"] = i.faces.size();
    per_interface.append(d);
  }
  rep["regions"] = per_region;
  rep["interfaces"] = per_interface;
  py::dict sf;
  sf["modified"] = run.assembly_simplify.modified;
  sf["quads"] = M.complex.quads.size();
  sf["self_intersection_quads_before"] = run.assembly_simplify.self_intersection_quads_before;
  sf["collapsed"] = run.assembly_simplify.collapsed;
  sf["pillowed_quads"] = run.assembly_simplify.pillowed_quads;
  sf["doublets"] = run.assembly_simplify.doublets;
  rep["surface"] = sf;
  py::dict m;
  m["hexes"] = run.mesh.hexes.size();
  m["nodes"] = run.mesh.points.size();
  m["blocks"] = run.solids.size();
  m["valid"] = run.valid;
  m["euler_characteristic"] = run.validity.euler_characteristic;
  rep["mesh"] = m;
  rep["quality"] = quality_dict(run.quality, nullptr);
  rep["seconds"] = seconds_dict(run, total);
  rep["notes"] = notes_list(run.notes);
  return rep;
}

// ------------------------------------------------------------------ the result object
/// What `whisker_weaving.mesh()` returns.
struct Mesh_result {
  WW::Hex_mesh mesh;
  WW::Quad_surface surface;
  bool valid = false;
  py::object points, hexes, block, origin, on_surface, scaled_jacobian, condition, surface_points, surface_quads, report;
};

/// Meshes `soup` (GIL released during the pipeline); raises on failure.
Mesh_result mesh_soup(const WW::Polygon_soup& soup, const Mesh_options& opt) {
  Run run;
  const double t0 = now();
  {
    py::gil_scoped_release release;
    run_pipeline(soup, opt, WW::Default_weaving_policy(), run);
  }
  const double total = now() - t0;
  if (!run.error.ok() || !run.message.empty()) {
    if (run.error_is_input) raise_error(invalid_surface_type, run.message, run.error.kind);
    raise_cannot_mesh(run.message, run.error.kind == WW::Error_kind::none ? WW::Error_kind::cannot_mesh : run.error.kind);
  }
  if (!run.valid && !opt.allow_invalid)
    raise_cannot_mesh("no valid hex mesh: " + run.invalid_reason +
                      " (allow_invalid=True returns it anyway, with valid == False)");
  Mesh_result r;
  r.valid = run.valid;
  r.report = run.assembly ? report_assembly(run, total) : run.several ? report_several(run, total) : report_one(run, total);
  r.mesh = std::move(run.mesh);
  r.surface = std::move(run.surface);
  const WW::Hex_mesh& m = r.mesh;
  r.points = points_array(m.points);
  r.hexes = index_array(m.hexes);
  r.block = flat_array<int, std::int32_t>(m.block);
  r.origin = flat_array<std::uint8_t, std::uint8_t>(m.origin);
  r.on_surface = flat_array<char, std::uint8_t>(m.on_surface);
  std::vector<double> sj(m.hexes.size());
  for (std::size_t h = 0; h < sj.size(); ++h) sj[h] = WW::scaled_jacobian(m, h);
  r.scaled_jacobian = flat_array<double, double>(sj);
  // the largest corner condition number, as the program's files give it
  std::vector<double> cond(m.hexes.size());
  for (std::size_t h = 0; h < cond.size(); ++h) cond[h] = WW::internal::verdict_hex_condition(m, h);
  r.condition = flat_array<double, double>(cond);
  r.surface_points = points_array(r.surface.points);
  r.surface_quads = index_array(r.surface.quads);
  return r;
}

WW::Polygon_soup soup_from_arrays(const py::handle& points, const py::handle& quads) {
  WW::Polygon_soup soup;
  soup.points = points_from_array(points, "points");
  soup.faces = faces_from_array(quads, "quads");
  return soup;
}

/// The file as read by the library's readers, or the exception naming the defect.
WW::Polygon_soup read_soup(const std::string& path) {
  WW::Result<WW::Polygon_soup> soup = [&] {
    py::gil_scoped_release release;
    return WW::read_polygon_soup(path);
  }();
  if (!soup) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 && errno == ENOENT) {
      PyErr_SetObject(PyExc_FileNotFoundError, py::make_tuple(ENOENT, std::strerror(ENOENT), path).ptr());
      throw py::error_already_set();
    }
    raise_invalid(soup.error());
  }
  return std::move(soup.value());
}

// ------------------------------------------------------------------ meshio
/// The quads of a meshio.Mesh ("quad" cell blocks, and the corners of
/// "quad8"/"quad9"); other surface cells are refused by name.
WW::Polygon_soup soup_from_meshio(const py::object& m) {
  if (!py::hasattr(m, "points") || !py::hasattr(m, "cells"))
    throw py::value_error("mesh_meshio() needs a meshio.Mesh (an object with points and cells), not " +
                          std::string(py::str(py::type::of(m))));
  py::module_ np = py::module_::import("numpy");
  py::array pts = np.attr("asarray")(m.attr("points"));
  if (pts.ndim() == 2 && pts.shape(1) == 2)
    throw py::value_error("the meshio mesh has 2D points (shape (" + std::to_string(pts.shape(0)) +
                          ", 2)): a closed surface in 3D is needed");
  WW::Polygon_soup soup;
  soup.points = points_from_array(pts, "the meshio mesh's points");
  std::size_t block = 0;
  for (const py::handle cb : m.attr("cells")) {
    const std::string type = py::str(cb.attr("type"));
    py::array data = np.attr("asarray")(cb.attr("data"));
    ++block;
    if (type == "quad" || type == "quad8" || type == "quad9") {
      if (data.ndim() != 2 || data.shape(1) < 4)
        throw py::value_error("the meshio mesh's cell block " + std::to_string(block) + " (" + type +
                              ") is not an array of quads");
      std::vector<std::vector<long long>> f =
          faces_from_array(data.attr("__getitem__")(py::make_tuple(py::slice(py::none(), py::none(), py::none()),
                                                                   py::slice(0, 4, 1))),
                           "the meshio quads");
      for (auto& q : f) soup.faces.push_back(std::move(q));
    } else if (type == "triangle" || type == "triangle6" || type == "triangle7" || type == "polygon" ||
               type.rfind("polygon", 0) == 0) {
      throw py::value_error(
          "input rejected: the meshio mesh has a cell block of " + std::to_string(py::len(data)) + " '" + type +
          "' cells (block " + std::to_string(block) + "): only quad surfaces can be meshed");
    }
    // vertices, lines and volume cells are ignored, as the readers do
  }
  if (soup.faces.empty())
    throw py::value_error("input rejected: the meshio mesh has no quad cells (a closed quad surface is needed)");
  return soup;
}

py::object meshio_of(const Mesh_result& r) {
  py::module_ meshio;
  try {
    meshio = py::module_::import("meshio");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    throw py::import_error("mesh_meshio() needs the meshio package (Debian: python3-meshio)");
  }
  py::list cells;
  cells.append(py::make_tuple("hexahedron", r.hexes));
  // meshio's cell data: one array per cell block
  auto one_block = [](const py::object& a) {
    py::list l;
    l.append(a);
    return l;
  };
  py::dict cell_data;
  cell_data["scaled_jacobian"] = one_block(r.scaled_jacobian);
  cell_data["condition"] = one_block(r.condition);
  if (!r.mesh.block.empty()) cell_data["block"] = one_block(r.block);
  if (!r.mesh.origin.empty()) cell_data["origin"] = one_block(r.origin);
  py::dict point_data;
  if (!r.mesh.on_surface.empty()) point_data["on_surface"] = r.on_surface;
  return meshio.attr("Mesh")(r.points, cells, py::arg("point_data") = point_data, py::arg("cell_data") = cell_data);
}

}  // namespace

PYBIND11_MODULE(whisker_weaving, m) {
  m.doc() =
      "Whisker Weaving: an all-hexahedral volume mesh whose boundary is a given closed quad surface\n"
      "(Folwell & Mitchell, Reliable Whisker Weaving via Curve Contraction).\n\n"
      "mesh(points, quads, ...) meshes a surface given as numpy arrays, mesh_meshio(m) a meshio.Mesh,\n"
      "read_surface(path) reads a surface file with the library's readers. A rejected input raises\n"
      "InvalidSurface (a ValueError) whose message names the defect; valid input that cannot be meshed\n"
      "raises CannotMesh (a RuntimeError). Both have the attribute `kind` (e.g. 'open_boundary').\n"
      "The same input gives the same arrays, whatever the number of threads.";
  m.attr("__version__") = "0.1.0";

  invalid_surface_type = PyErr_NewExceptionWithDoc(
      "whisker_weaving.InvalidSurface",
      "The input is not a closed, manifold, consistently orientable quad surface that can bound a hex mesh\n"
      "(or a file cannot be read). The message names the defect and where it is; `kind` is its\n"
      "Error_kind name ('open_boundary', 'index_out_of_range', 'non_quad_face', ...).",
      PyExc_ValueError, nullptr);
  cannot_mesh_type = PyErr_NewExceptionWithDoc(
      "whisker_weaving.CannotMesh",
      "Valid input that cannot be meshed in the requested mode (fixed_surface, an inclusion, a weave that\n"
      "does not complete, a mesh left invalid). `kind` is its Error_kind name (usually 'cannot_mesh').",
      PyExc_RuntimeError, nullptr);
  if (!invalid_surface_type || !cannot_mesh_type) throw py::error_already_set();
  m.attr("InvalidSurface") = py::handle(invalid_surface_type);  // the module keeps a reference too
  m.attr("CannotMesh") = py::handle(cannot_mesh_type);

  py::class_<Mesh_result>(m, "HexMesh",
                          "A hex mesh made by mesh() or mesh_meshio(); its boundary is `surface_points`/"
                          "`surface_quads`. The arrays are copies (numpy, writable).")
      .def_readonly("points", &Mesh_result::points, "node coordinates, (N, 3) float64, the input's units")
      .def_readonly("hexes", &Mesh_result::hexes,
                    "8 node indices per hex (0-based), (H, 8) int64, VTK_HEXAHEDRON order: bottom 0-1-2-3\n"
                    "counter-clockwise seen from above, top 4-7 above it")
      .def_readonly("block", &Mesh_result::block,
                    "(H,) int32: the solid (1, 2, ...) of each hex when the input had several bodies, "
                    "holes or cavities, or its region for an assembly; empty for one ball")
      .def_readonly("origin", &Mesh_result::origin,
                    "(H,) uint8: the stage that made each hex (1 weave, 2 resolution_pillow, 3 padding, "
                    "4 edge_split, 5 inverted_pillow); empty when the library did not record it")
      .def_readonly("on_surface", &Mesh_result::on_surface, "(N,) uint8: 1 for the nodes of the boundary surface")
      .def_readonly("scaled_jacobian", &Mesh_result::scaled_jacobian,
                    "(H,) float64: Verdict's scaled Jacobian of each hex (negative: inverted)")
      .def_readonly("condition", &Mesh_result::condition,
                    "(H,) float64: the largest corner condition number of each hex (Verdict's hex condition, "
                    "as ParaView's \"Condition\"; 1e30/3 for an inverted hex)")
      .def_readonly("surface_points", &Mesh_result::surface_points,
                    "the surface the mesh conforms to (the input after orientation repair and loop "
                    "simplification): (n, 3) float64")
      .def_readonly("surface_quads", &Mesh_result::surface_quads,
                    "its quads, (m, 4) int64, indices into surface_points, oriented outward")
      .def_readonly("report", &Mesh_result::report,
                    "what every stage did, as the whisker_weave program's --report JSON: input, surface, weave, "
                    "degeneracies, padding, mesh (hexes, nodes, valid, euler_characteristic), quality (sj_min, "
                    "sj_mean, inverted, condition_max, histogram), seconds, notes")
      .def_readonly("valid", &Mesh_result::valid,
                    "True when the mesh is a valid hex mesh (always, unless allow_invalid=True)")
      .def_property_readonly("number_of_hexes", [](const Mesh_result& r) { return r.mesh.hexes.size(); })
      .def_property_readonly("number_of_nodes", [](const Mesh_result& r) { return r.mesh.points.size(); })
      .def(
          "write",
          [](const Mesh_result& r, const std::string& path, bool scaled_jacobian) {
            if (!WW::can_write_hex_mesh(path)) {
              const std::string ext = WW::internal::lower_extension(path);
              throw py::value_error("cannot write '" + path + "': " +
                                    (ext == ".exo" || ext == ".e"
                                         ? std::string("this module was built without Exodus II support")
                                         : std::string("unknown hex mesh format (use .vtk .vtu .mesh .msh .exo)")));
            }
            WW::Write_options wo;
            wo.scaled_jacobian = scaled_jacobian;
            WW::Status st;
            {
              py::gil_scoped_release release;
              st = WW::write_hex_mesh(path, r.mesh, wo);
            }
            if (!st.ok()) {
              PyErr_SetString(PyExc_OSError, st.message.c_str());
              throw py::error_already_set();
            }
          },
          py::arg("path"), py::arg("scaled_jacobian") = true,
          "Writes the mesh with the library's writers; the format from the extension: .vtk .vtu .mesh .msh\n"
          "(and .exo/.e when built with Exodus II). Written to a temporary, then renamed: no half-written file.\n"
          "Raises OSError when the file cannot be written.")
      .def(
          "write_surface",
          [](const Mesh_result& r, const std::string& path) {
            if (!WW::can_write_quad_surface(path))
              throw py::value_error("cannot write '" + path + "': unknown surface format (use .off .obj .vtk)");
            WW::Status st;
            {
              py::gil_scoped_release release;
              st = WW::write_quad_surface(path, r.surface);
            }
            if (!st.ok()) {
              PyErr_SetString(PyExc_OSError, st.message.c_str());
              throw py::error_already_set();
            }
          },
          py::arg("path"), "Writes the boundary surface (.off .obj .vtk), as whisker_weave --surface-out.")
      .def("__repr__", [](const Mesh_result& r) {
        return "<whisker_weaving.HexMesh: " + std::to_string(r.mesh.hexes.size()) + " hexes, " +
               std::to_string(r.mesh.points.size()) + " nodes" + (r.valid ? "" : ", INVALID") + ">";
      });

  m.def(
      "mesh",
      [](const py::object& points, const py::object& quads, bool fixed_surface, int threads, const std::string& policy,
         const py::object& padding, const py::object& plain_sweeps, bool allow_invalid) {
        const Mesh_options o = make_options(fixed_surface, threads, policy, padding, plain_sweeps, allow_invalid);
        return mesh_soup(soup_from_arrays(points, quads), o);
      },
      py::arg("points"), py::arg("quads"), py::kw_only(), py::arg("fixed_surface") = false, py::arg("threads") = 0,
      py::arg("policy") = "default", py::arg("padding") = py::none(), py::arg("plain_sweeps") = py::none(),
      py::arg("allow_invalid") = false,
      "mesh(points, quads, *, fixed_surface=False, threads=0, policy='default', padding=None,\n"
      "     plain_sweeps=None, allow_invalid=False) -> HexMesh\n\n"
      "Meshes the volume inside the closed quad surface (points: (n, 3) coordinates; quads: (m, 4)\n"
      "0-based vertex indices) with hexahedra whose boundary is that surface, as the whisker_weave\n"
      "program does: several bodies, through-holes and cavities included (then `block` says the solid),\n"
      "and assemblies (regions sharing interface quads, each meshed with its surface kept; `block` says\n"
      "the region, the report lists the regions and interfaces).\n"
      "fixed_surface: never modify the surface (CannotMesh when that makes meshing impossible);\n"
      "threads: worker threads (0: all; the mesh is the same with any number); policy: 'default' or\n"
      "'none' (the pure algorithm); padding: layers added under the surface (0-10; None/'auto'; 'fewest': none, then 1 layer, the first kept that meets the quality goals);\n"
      "plain_sweeps: unguarded smoothing sweeps (0-10000; None/'auto'); allow_invalid: return a mesh\n"
      "that is not valid (valid == False) instead of raising CannotMesh.\n"
      "Raises InvalidSurface (ValueError) naming the defect of a rejected input, ValueError for arrays of\n"
      "the wrong shape or type, CannotMesh (RuntimeError) for valid input that cannot be meshed.\n"
      "The GIL is released while meshing.");

  m.def(
      "mesh_meshio",
      [](const py::object& mesh, bool fixed_surface, int threads, const std::string& policy, const py::object& padding,
         const py::object& plain_sweeps) {
        const Mesh_options o = make_options(fixed_surface, threads, policy, padding, plain_sweeps, false);
        const Mesh_result r = mesh_soup(soup_from_meshio(mesh), o);
        return meshio_of(r);
      },
      py::arg("mesh"), py::kw_only(), py::arg("fixed_surface") = false, py::arg("threads") = 0,
      py::arg("policy") = "default", py::arg("padding") = py::none(), py::arg("plain_sweeps") = py::none(),
      "mesh_meshio(mesh, *, fixed_surface=False, threads=0, policy='default', padding=None,\n"
      "            plain_sweeps=None) -> meshio.Mesh\n\n"
      "mesh() on a meshio.Mesh whose \"quad\" cells (all blocks, in order) are the surface; vertices, lines\n"
      "and volume cells are ignored, triangles or polygons refused. Returns a meshio.Mesh with one\n"
      "\"hexahedron\" cell block, the cell data \"scaled_jacobian\" and, when present, \"block\" and\n"
      "\"origin\", and the point data \"on_surface\". meshio is imported only here.");

  m.def(
      "read_surface",
      [](const std::string& path) {
        WW::Polygon_soup soup = read_soup(path);
        // validated as mesh() validates it (whole soup, then each closed component)
        {
          WW::Validation_options validation;
          validation.allow_handles = true;
          WW::Result<WW::Solid_decomposition> dec = [&] {
            py::gil_scoped_release release;
            return WW::decompose_into_solids(soup, validation);
          }();
          if (!dec && WW::is_assembly_input(dec.error())) {  // validated as an assembly
            WW::Result<WW::Assembly> a = [&] {
              py::gil_scoped_release release;
              return WW::decompose_assembly(soup);
            }();
            if (!a) raise_invalid(a.error());
          } else if (!dec) {
            if (dec.error().kind == WW::Error_kind::cannot_mesh) raise_cannot_mesh("cannot mesh: " + dec.error().message);
            raise_invalid(dec.error());
          }
        }
        std::vector<std::array<int, 4>> quads(soup.faces.size());
        for (std::size_t i = 0; i < quads.size(); ++i)
          for (int k = 0; k < 4; ++k) quads[i][std::size_t(k)] = int(soup.faces[i][std::size_t(k)]);
        return py::make_tuple(points_array(soup.points), index_array(quads));
      },
      py::arg("path"),
      "read_surface(path) -> (points, quads)\n\n"
      "Reads a quad surface with the library's readers (the whisker_weave program's input formats:\n"
      ".off .obj .vtk .msh .mesh ..., chosen by the extension) and\n"
      "validates it as mesh() does. Returns the file's vertices ((n, 3) float64) and quads ((m, 4) int64,\n"
      "0-based) as they are in the file (not reoriented), so that mesh(*read_surface(path)) gives the\n"
      "mesh the whisker_weave program makes of that file. Raises FileNotFoundError for a missing file,\n"
      "InvalidSurface (ValueError) naming the defect of an unreadable file or an invalid surface.");
}
