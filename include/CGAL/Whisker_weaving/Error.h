// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_ERROR_H
#define CGAL_WHISKER_WEAVING_ERROR_H

/// \file Error.h
/// Errors as values: a kind and a message naming the defect and where it is.

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// The kinds of defects and failures reported by the package.
enum class Error_kind {
  none = 0,
  unreadable_file,        ///< missing, empty, truncated or garbage file
  unsupported_format,     ///< unknown file extension or format version
  index_out_of_range,     ///< a face refers to a vertex that does not exist
  non_finite_coordinate,  ///< NaN or infinite coordinate
  non_quad_face,          ///< a face that is not a quadrilateral
  open_boundary,          ///< an edge used by only one face (hole, unmerged seam)
  non_manifold_edge,      ///< an edge used by three or more faces
  non_manifold_vertex,    ///< a vertex whose faces do not form one fan
  several_components,     ///< more than one connected component
  genus_not_zero,         ///< not a topological sphere
  degenerate_quad,        ///< zero area, repeated vertex
  odd_quad_count,         ///< an odd number of quads has no all-hex mesh
  inconsistent_orientation, ///< orientation that cannot be repaired
  crossing_shells,        ///< two closed components that cross each other (no solid is bounded by them)
  inclusion,              ///< a closed component inside a solid and oriented like it: a region of its own (an assembly, `decompose_assembly()`)
  cannot_mesh,            ///< valid input that cannot be meshed in the requested mode
  write_failed,           ///< the output could not be written
  internal                ///< a bug: an invariant of the algorithm failed
};

/// \ingroup PkgWhiskerWeavingRef
/// Short stable name of an error kind (used in reports).
inline const char* to_string(Error_kind k) {
  switch (k) {
    case Error_kind::none: return "none";
    case Error_kind::unreadable_file: return "unreadable_file";
    case Error_kind::unsupported_format: return "unsupported_format";
    case Error_kind::index_out_of_range: return "index_out_of_range";
    case Error_kind::non_finite_coordinate: return "non_finite_coordinate";
    case Error_kind::non_quad_face: return "non_quad_face";
    case Error_kind::open_boundary: return "open_boundary";
    case Error_kind::non_manifold_edge: return "non_manifold_edge";
    case Error_kind::non_manifold_vertex: return "non_manifold_vertex";
    case Error_kind::several_components: return "several_components";
    case Error_kind::genus_not_zero: return "genus_not_zero";
    case Error_kind::degenerate_quad: return "degenerate_quad";
    case Error_kind::odd_quad_count: return "odd_quad_count";
    case Error_kind::inconsistent_orientation: return "inconsistent_orientation";
    case Error_kind::crossing_shells: return "crossing_shells";
    case Error_kind::inclusion: return "inclusion";
    case Error_kind::cannot_mesh: return "cannot_mesh";
    case Error_kind::write_failed: return "write_failed";
    case Error_kind::internal: return "internal";
  }
  return "unknown";
}

/// \ingroup PkgWhiskerWeavingRef
/// An error value: what went wrong (`kind`) and a human-readable message
/// naming the defect and its location, e.g. `quad 17 has a NaN coordinate at vertex 5`.
struct Error {
  Error_kind kind = Error_kind::none;  ///< what went wrong (`Error_kind::none`: nothing)
  std::string message;                ///< the defect and where it is (empty when `ok()`)
  /// "no error"
  Error() = default;
  /// an error of kind `k` with message `m`
  Error(Error_kind k, std::string m) : kind(k), message(std::move(m)) {}
  /// true when this is "no error" (used as the status of functions returning nothing)
  bool ok() const { return kind == Error_kind::none; }
};

/// \ingroup PkgWhiskerWeavingRef
/// The status returned by functions that produce no value: `ok()` when they succeeded.
using Status = Error;

/// \ingroup PkgWhiskerWeavingRef
/// Either a value or an `Error`. A minimal `expected`-like type (C++17 has none).
template <class T>
class Result {
 public:
  /// a result holding `value`
  Result(T value) : v_(std::move(value)) {}
  /// a result holding the error `e`
  Result(Error e) : v_(std::move(e)) {}
  /// true when a value is held
  bool ok() const { return v_.index() == 0; }
  /// same as `ok()`
  explicit operator bool() const { return ok(); }
  /// the value held; throws `std::logic_error` when an error is held
  T& value() {
    if (!ok()) throw std::logic_error("Result::value() on an error: " + error().message);
    return std::get<0>(v_);
  }
  /// the value held; throws `std::logic_error` when an error is held
  const T& value() const {
    if (!ok()) throw std::logic_error("Result::value() on an error: " + error().message);
    return std::get<0>(v_);
  }
  /// the error held, or an `Error` of kind `Error_kind::none` when a value is held
  const Error& error() const {
    static const Error no_error;
    return ok() ? no_error : std::get<1>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
