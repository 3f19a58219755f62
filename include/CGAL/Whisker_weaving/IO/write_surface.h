// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_IO_WRITE_SURFACE_H
#define CGAL_WHISKER_WEAVING_IO_WRITE_SURFACE_H

/// \file IO/write_surface.h
/// Writing a `Quad_surface` as OFF, OBJ or legacy VTK polydata, never leaving
/// a half-written file (write to a temporary in the same folder, then rename),
/// and `Staged_file`, the temporary that the other writers use too.

#include <CGAL/Whisker_weaving/Error.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <utility>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// lower-case extension of `path` with its dot (".vtk"), or "" when none
inline std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of("/\\");
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// the folder part of `path` with its trailing separator ("out/" for
/// "out/a.vtk", "" for "a.vtk", "/" for "/a.vtk")
inline std::string folder_prefix(const std::string& path) {
#ifdef _WIN32
  const auto slash = path.find_last_of("/\\");
#else
  const auto slash = path.find_last_of('/');
#endif
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

/// the function told about temporary files (see `set_temporary_file_hook()`)
inline std::atomic<void (*)(const char*, bool)>& temporary_file_hook_slot() {
  static std::atomic<void (*)(const char*, bool)> hook{nullptr};
  return hook;
}

inline void notify_temporary_file(const std::string& path, bool created) {
  if (auto hook = temporary_file_hook_slot().load()) hook(path.c_str(), created);
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// A function told about every temporary file the writers create:
/// `hook(path, true)` just before the file `path` is created, `hook(path,
/// false)` once it is gone (renamed to its final name, or removed). Between
/// the two calls `path` may exist and is the writer's own. A program that
/// wants to remove the temporaries when it is interrupted (a signal handler
/// cannot run destructors) keeps these names and unlinks them; the package
/// itself installs no signal handler. The hook is called on the writing
/// thread; it must not throw.
using Temporary_file_hook = void (*)(const char* path, bool created);

/// \ingroup PkgWhiskerWeavingRef
/// Installs `hook` (nullptr: none, the default) and returns the previous one.
inline Temporary_file_hook set_temporary_file_hook(Temporary_file_hook hook) {
  return internal::temporary_file_hook_slot().exchange(hook);
}

/// \ingroup PkgWhiskerWeavingRef
/// An output file being written: the data goes to a new temporary file in
/// the folder of `final_path` (so that the rename stays on one file system),
/// named `.ww-tmp-XXXXXXXX` (short whatever the length of the final name,
/// created exclusively: never an existing file). `commit()` renames it to
/// `final_path`; otherwise the destructor removes it. `final_path` itself is
/// not touched before `commit()`, so several files can be written first and
/// committed together, or all discarded when one of them fails.
class Staged_file {
 public:
  /// creates the temporary for `final_path` (see `ok()`)
  explicit Staged_file(std::string final_path) : final_(std::move(final_path)) {
    static std::atomic<unsigned long long> counter{0};
    static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
    std::random_device rd;
    std::mt19937_64 rng((static_cast<unsigned long long>(rd()) << 32) ^ rd() ^ (counter++ * 0x9E3779B97F4A7C15ull));
    const std::string folder = internal::folder_prefix(final_);
    for (int attempt = 0; attempt < 100; ++attempt) {
      std::string name = folder + ".ww-tmp-";
      for (int i = 0; i < 8; ++i) name += digits[rng() % 36];
      internal::notify_temporary_file(name, true);
      errno = 0;
      // "x": created exclusively (C11 / C++17), with the usual permissions (umask)
      if (std::FILE* f = std::fopen(name.c_str(), "wx")) {
        std::fclose(f);
        tmp_ = std::move(name);
        return;
      }
      const int e = errno;
      internal::notify_temporary_file(name, false);
      if (e != EEXIST) {
        status_ = Status(Error_kind::write_failed,
                         "cannot create '" + final_ + "': cannot create a temporary file in its folder ('" +
                             name + "'" + (e ? std::string(": ") + std::strerror(e) : std::string()) + ")");
        return;
      }
    }
    status_ = Status(Error_kind::write_failed,
                     "cannot create '" + final_ + "': no free temporary file name in its folder");
  }
  Staged_file(const Staged_file&) = delete;
  Staged_file& operator=(const Staged_file&) = delete;
  ~Staged_file() { discard(); }
  /// true when the temporary was created (else `status()` says why)
  bool ok() const { return status_.ok(); }
  /// why the temporary could not be created (`ok()` otherwise)
  const Status& status() const { return status_; }
  /// the temporary file (empty when it could not be created)
  const std::string& path() const { return tmp_; }
  /// the path given to the constructor, where `commit()` puts the file
  const std::string& final_path() const { return final_; }
  /// removes the temporary (when not committed)
  void discard() {
    if (tmp_.empty()) return;
    std::remove(tmp_.c_str());
    internal::notify_temporary_file(tmp_, false);
    tmp_.clear();
  }
  /// renames the temporary to the final path (replacing a file of that name)
  Status commit() {
    if (!ok()) return status_;
    if (tmp_.empty()) return Status(Error_kind::write_failed, "'" + final_ + "' was already committed or discarded");
    if (std::rename(tmp_.c_str(), final_.c_str()) != 0) {
      const int e = errno;
#ifdef _WIN32
      // Windows' rename does not replace an existing file
      std::remove(final_.c_str());
      if (std::rename(tmp_.c_str(), final_.c_str()) == 0) {
        internal::notify_temporary_file(tmp_, false);
        tmp_.clear();
        return Status();
      }
#endif
      const std::string t = tmp_;
      discard();
      return Status(Error_kind::write_failed, "cannot rename the temporary file '" + t + "' to '" + final_ + "'" +
                                                  (e ? std::string(": ") + std::strerror(e) : std::string()));
    }
    internal::notify_temporary_file(tmp_, false);
    tmp_.clear();
    return Status();
  }

 private:
  std::string final_, tmp_;
  Status status_;
};

namespace internal {

/// the former name of `Staged_file`
using Temporary_file = Staged_file;

/// Writes a text file through `writer(std::ostream&)` into the temporary of
/// `file` (not committed). Numbers are written with full precision.
template <class Writer>
Status write_text_file(Staged_file& file, Writer&& writer) {
  if (!file.ok()) return file.status();
  const std::string& path = file.final_path();
  std::ofstream out(file.path(), std::ios::out | std::ios::trunc);
  if (!out)
    return Status(Error_kind::write_failed,
                  "cannot create '" + path + "' (temporary '" + file.path() + "' could not be opened)");
  out.precision(std::numeric_limits<double>::max_digits10);
  writer(out);
  out.flush();
  if (!out) return Status(Error_kind::write_failed, "error while writing '" + path + "'");
  out.close();
  if (out.fail()) return Status(Error_kind::write_failed, "error while closing '" + path + "'");
  return Status();
}

/// Writes a text file through `writer(std::ostream&)` into a temporary, then
/// renames it to `path`. Numbers are written with full precision.
template <class Writer>
Status write_text_file_atomically(const std::string& path, Writer&& writer) {
  Staged_file file(path);
  Status st = write_text_file(file, std::forward<Writer>(writer));
  return st.ok() ? file.commit() : st;
}

inline bool is_quad_surface_extension(const std::string& ext) {
  return ext == ".off" || ext == ".obj" || ext == ".vtk";
}

}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// true when `write_quad_surface()` knows the extension of `path` (`.off`,
/// `.obj`, `.vtk`, any case)
inline bool can_write_quad_surface(const std::string& path) {
  return internal::is_quad_surface_extension(internal::lower_extension(path));
}

/// \ingroup PkgWhiskerWeavingRef
/// Writes `surface` into the temporary of `file`, the format chosen by the
/// extension of `file.final_path()` as in `write_quad_surface(path, surface)`;
/// `file.commit()` then puts it in place.
inline Status write_quad_surface(Staged_file& file, const Quad_surface& surface) {
  const std::string& path = file.final_path();
  const std::string ext = internal::lower_extension(path);
  if (ext == ".off") {
    return internal::write_text_file(file, [&](std::ostream& out) {
      out << "OFF\n" << surface.points.size() << ' ' << surface.quads.size() << " 0\n";
      for (const auto& p : surface.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      for (const auto& q : surface.quads)
        out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
    });
  }
  if (ext == ".obj") {
    return internal::write_text_file(file, [&](std::ostream& out) {
      out << "# quad surface written by Whisker weaving\n";
      for (const auto& p : surface.points) out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      for (const auto& q : surface.quads)
        out << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
    });
  }
  if (ext == ".vtk") {
    return internal::write_text_file(file, [&](std::ostream& out) {
      out << "# vtk DataFile Version 3.0\nquad surface written by Whisker weaving\nASCII\n"
          << "DATASET POLYDATA\nPOINTS " << surface.points.size() << " double\n";
      for (const auto& p : surface.points) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      out << "POLYGONS " << surface.quads.size() << ' ' << 5 * surface.quads.size() << '\n';
      for (const auto& q : surface.quads)
        out << "4 " << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3] << '\n';
    });
  }
  return Status(Error_kind::unsupported_format,
                "cannot write '" + path + "': unknown surface extension '" + ext +
                    "' (supported: .off, .obj, .vtk)");
}

/// \ingroup PkgWhiskerWeavingRef
/// Writes `surface` to `path`, the format chosen by the extension (case
/// insensitive): `.off`, `.obj` or `.vtk` (legacy ASCII POLYDATA). Coordinates
/// are written with `max_digits10` digits (they read back exactly). The file
/// is written to a temporary in the same folder (`Staged_file`), then renamed:
/// `path` is either left untouched or completely written.
/// \return `Error_kind::unsupported_format` for another extension,
/// `Error_kind::write_failed` when the file cannot be written; the messages name `path`.
inline Status write_quad_surface(const std::string& path, const Quad_surface& surface) {
  if (!can_write_quad_surface(path))
    return Status(Error_kind::unsupported_format, "cannot write '" + path + "': unknown surface extension '" +
                                                      internal::lower_extension(path) + "' (supported: .off, .obj, .vtk)");
  Staged_file file(path);
  Status st = write_quad_surface(file, surface);
  return st.ok() ? file.commit() : st;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
