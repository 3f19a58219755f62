// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_HEX_GEOMETRY_H
#define CGAL_WHISKER_WEAVING_INTERNAL_HEX_GEOMETRY_H

/// \file internal/hex_geometry.h
/// Internal helpers shared by `smooth()`, `untangle()` and
/// `optimize_quality()`: corner Jacobians, a Verdict-style scaled Jacobian,
/// node/hex adjacency, `parallel_chunks()` on a pool of persistent worker
/// threads (`Chunk_pool`), classes of nodes sharing no hex, a local max-min node optimiser, and the pieces common to
/// the two L-BFGS energies (free nodes, normalised frame, gradient gather,
/// best-point tracker). Not part of the documented API.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/internal/vec3.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <pthread.h>
#include <signal.h>
#endif

namespace CGAL {
namespace Whisker_weaving {
namespace internal {
namespace hex_geometry {

using Vec3 = std::array<double, 3>;

// the vector operations of internal/vec3.h, also reachable as hex_geometry::
using internal::add;
using internal::cross;
using internal::det3;
using internal::dot;
using internal::norm2;
using internal::scale;
using internal::sub;

// the corner frames: hex_corner_frames() of Hex_mesh.h

/// The 8 corners of hex `h` of `pts`.
inline void gather_hex(const std::vector<Point_3d>& pts, const std::array<int, 8>& h, Vec3 q[8]) {
  for (int i = 0; i < 8; ++i) q[i] = pts[static_cast<std::size_t>(h[i])];
}

/// Determinant of the frame of corner `c` (not normalised).
inline double corner_det(const Vec3 q[8], int c) {
  const auto& f = hex_corner_frames()[c];
  const Vec3& o = q[f[0]];
  return det3(sub(q[f[1]], o), sub(q[f[2]], o), sub(q[f[3]], o));
}

/// Minimum over the 8 corners of the (unnormalised) corner Jacobian determinant.
inline double hex_min_corner_det(const Vec3 q[8]) {
  double m = std::numeric_limits<double>::max();
  for (int c = 0; c < 8; ++c) m = (std::min)(m, corner_det(q, c));
  return m;
}

/// The 9 normalised Jacobian determinants (8 corners then the centre, Verdict's
/// definition). A frame with a zero-length edge gives 0 (Verdict returns
/// DBL_MAX there; here degenerate counts as not valid).
inline void hex_normalized_dets(const Vec3 q[8], double out[9]) {
  const auto& F = hex_corner_frames();
  for (int c = 0; c < 8; ++c) {
    const Vec3& o = q[F[c][0]];
    Vec3 a = sub(q[F[c][1]], o), b = sub(q[F[c][2]], o), d = sub(q[F[c][3]], o);
    double l = norm2(a) * norm2(b) * norm2(d);
    out[c] = l > 0 ? det3(a, b, d) / std::sqrt(l) : 0.0;
  }
  // centre: principal axes
  Vec3 x1 = sub(add(add(q[1], q[2]), add(q[5], q[6])), add(add(q[0], q[3]), add(q[4], q[7])));
  Vec3 x2 = sub(add(add(q[2], q[3]), add(q[6], q[7])), add(add(q[0], q[1]), add(q[4], q[5])));
  Vec3 x3 = sub(add(add(q[4], q[5]), add(q[6], q[7])), add(add(q[0], q[1]), add(q[2], q[3])));
  double l = norm2(x1) * norm2(x2) * norm2(x3);
  out[8] = l > 0 ? det3(x1, x2, x3) / std::sqrt(l) : 0.0;
}

/// True when the 8 corner determinants and the centre determinant are all
/// positive (same sign test as a positive scaled Jacobian, without normalising).
inline bool hex_is_valid(const Vec3 q[8]) {
  for (int c = 0; c < 8; ++c)
    if (!(corner_det(q, c) > 0)) return false;
  Vec3 x1 = sub(add(add(q[1], q[2]), add(q[5], q[6])), add(add(q[0], q[3]), add(q[4], q[7])));
  Vec3 x2 = sub(add(add(q[2], q[3]), add(q[6], q[7])), add(add(q[0], q[1]), add(q[4], q[5])));
  Vec3 x3 = sub(add(add(q[4], q[5]), add(q[6], q[7])), add(add(q[0], q[1]), add(q[2], q[3])));
  return det3(x1, x2, x3) > 0;
}

/// Scaled Jacobian (min of the 9 normalised determinants), in [-1, 1].
inline double hex_scaled_jacobian(const Vec3 q[8]) {
  double d[9];
  hex_normalized_dets(q, d);
  double m = d[0];
  for (int i = 1; i < 9; ++i) m = (std::min)(m, d[i]);
  return m;
}

inline double hex_scaled_jacobian(const Hex_mesh& mesh, std::size_t h) {
  Vec3 q[8];
  gather_hex(mesh.points, mesh.hexes[h], q);
  return hex_scaled_jacobian(q);
}

/// Compressed node -> incident (hex, local corner) lists.
struct Node_hex_adjacency {
  std::vector<std::size_t> offsets;  // size n+1
  std::vector<int> hexes;            // hex indices
  std::vector<int> locals;           // corner index within the hex
  std::size_t begin(std::size_t v) const { return offsets[v]; }
  std::size_t end(std::size_t v) const { return offsets[v + 1]; }
};

inline Node_hex_adjacency make_node_hex_adjacency(const Hex_mesh& mesh) {
  Node_hex_adjacency a;
  const std::size_t n = mesh.points.size();
  a.offsets.assign(n + 1, 0);
  for (const auto& h : mesh.hexes)
    for (int v : h) ++a.offsets[static_cast<std::size_t>(v) + 1];
  for (std::size_t i = 0; i < n; ++i) a.offsets[i + 1] += a.offsets[i];
  a.hexes.resize(a.offsets[n]);
  a.locals.resize(a.offsets[n]);
  std::vector<std::size_t> fill(a.offsets.begin(), a.offsets.end() - 1);
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    for (int i = 0; i < 8; ++i) {
      std::size_t v = static_cast<std::size_t>(mesh.hexes[h][i]);
      a.hexes[fill[v]] = static_cast<int>(h);
      a.locals[fill[v]] = i;
      ++fill[v];
    }
  return a;
}

/// Compressed node -> unique edge neighbours.
inline void make_edge_neighbours(const Hex_mesh& mesh, std::vector<std::size_t>& off,
                                 std::vector<int>& nb) {
  const std::size_t n = mesh.points.size();
  std::vector<std::pair<int, int>> e;
  e.reserve(mesh.hexes.size() * 24);
  for (const auto& h : mesh.hexes)
    for (const auto& ed : hex_edges()) {
      int a = h[ed[0]], b = h[ed[1]];
      e.emplace_back(a, b);
      e.emplace_back(b, a);
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  off.assign(n + 1, 0);
  nb.resize(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    ++off[static_cast<std::size_t>(e[i].first) + 1];
    nb[i] = e[i].second;
  }
  for (std::size_t i = 0; i < n; ++i) off[i + 1] += off[i];
}

/// Checks that every hex refers to existing nodes.
inline bool indices_valid(const Hex_mesh& mesh) {
  const long long n = static_cast<long long>(mesh.points.size());
  for (const auto& h : mesh.hexes)
    for (int v : h)
      if (v < 0 || v >= n) return false;
  return true;
}

/// Average length over the (non-unique) hex edges.
inline double average_edge_length(const Hex_mesh& mesh) {
  double s = 0;
  std::size_t k = 0;
  for (const auto& h : mesh.hexes)
    for (const auto& ed : hex_edges()) {
      s += std::sqrt(norm2(sub(mesh.points[static_cast<std::size_t>(h[ed[0]])],
                               mesh.points[static_cast<std::size_t>(h[ed[1]])])));
      ++k;
    }
  return k ? s / static_cast<double>(k) : 0.0;
}

/// Number of worker threads to use (`requested` <= 0 means all hardware threads).
inline int thread_count(int requested) {
  if (requested > 0) return requested;
  unsigned h = std::thread::hardware_concurrency();
  return h == 0 ? 1 : static_cast<int>(h);
}

/// The persistent workers behind `parallel_chunks()`: started the first
/// time a thread asks for more than one chunk, then waiting on a condition
/// variable (after a short spin) for the next call, so an L-BFGS loop no
/// longer starts and joins threads on every energy evaluation (3.7k calls
/// on threads for a 5k-hex part, 8.4k for a 48k-hex one, --threads 2; the
/// caller waited up to a third of their time for threads to start and
/// finish on a loaded machine). One pool per calling thread
/// (`of_this_thread()`): the solids of `make_hex_meshes()` meshed on threads
/// of their own each get their own workers, as they got their own threads
/// before; the pool is shut down (workers told to stop, then joined) when
/// that thread ends, the main thread's at exit. Its workers are idle then:
/// the thread that owns a pool is the only one handing it work, and it
/// waits for the workers of a call before it returns.
///
/// The chunks are those of `parallel_chunks()`, chunk t on worker t (t >= 1)
/// and chunk 0 on the calling thread. A call made while the thread already
/// runs a chunk (a `parallel_chunks()` inside a `parallel_chunks()` body, on
/// a worker or on the caller) runs its chunks one after the other on that
/// thread, with the same bounds and chunk numbers. An exception thrown by a
/// chunk is rethrown by the call once every chunk has finished (the first,
/// in chunk order); if a worker cannot be started, the calling thread runs
/// that worker's chunks itself.
class Chunk_pool {
 public:
  /// the calling function: runs chunk `t`, [b, e), of the body `body`
  using Invoker = void (*)(const void* body, std::size_t b, std::size_t e, int t);

  Chunk_pool() = default;
  Chunk_pool(const Chunk_pool&) = delete;
  Chunk_pool& operator=(const Chunk_pool&) = delete;
  ~Chunk_pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }

  /// the pool of the calling thread
  static Chunk_pool& of_this_thread() {
    thread_local Chunk_pool pool;
    return pool;
  }

  /// true while the calling thread runs a chunk of a `parallel_chunks()` call
  static bool& in_chunk() {
    thread_local bool inside = false;
    return inside;
  }

  /// Runs chunk t = [min(n, t chunk), min(n, t chunk + chunk)) of `body` for
  /// t = 0 .. nthreads-1 (nthreads >= 2), chunk 0 on the calling thread;
  /// returns when all have finished
  void run(std::size_t n, std::size_t chunk, int nthreads, const void* body, Invoker invoke) {
    const int wanted = nthreads - 1;
    while (static_cast<int>(workers_.size()) < wanted)
      if (!start_worker()) break;  // no thread: the calling thread runs the chunks of the missing workers
    const int helpers = (std::min)(wanted, static_cast<int>(workers_.size()));
    errors_.assign(static_cast<std::size_t>(nthreads), nullptr);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = Job{body, invoke, n, chunk, helpers};
      pending_.store(helpers, std::memory_order_relaxed);
      generation_.store(generation_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    }
    if (helpers > 0) wake_.notify_all();
    for (int t = 0; t < nthreads; ++t)
      if (t == 0 || t > helpers) run_chunk(job_, t);
    // wait for the workers: a short spin (the next call usually follows
    // within microseconds), then the condition variable
    for (int i = 0; i < spin_iterations && pending_.load(std::memory_order_acquire) > 0; ++i) pause();
    if (pending_.load(std::memory_order_acquire) > 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
    }
    for (const std::exception_ptr& e : errors_)
      if (e) std::rethrow_exception(e);
  }

 private:
  struct Job {
    const void* body = nullptr;
    Invoker invoke = nullptr;
    std::size_t n = 0, chunk = 0;
    int helpers = 0;  ///< workers 1..helpers take part
  };

  /// spin iterations of a waiting thread before it blocks (a few µs: they
  /// catch calls that follow each other at once, such as an energy's sum
  /// and its gradient gather; 2000, about 40 µs, was no faster and cost CPU
  /// time on a loaded machine)
  static constexpr int spin_iterations = 200;

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
  }

  /// Starts worker `workers_.size() + 1`; false when no thread could be
  /// started. On POSIX systems the worker blocks the asynchronous signals
  /// (all but those of a fault: SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP,
  /// SIGSYS), so that a signal sent to the process is handled by a thread of
  /// the program: a program that blocks a signal in its own thread for a
  /// while (the CLI, around the renaming of its outputs) keeps it pending
  /// until it unblocks it, as when the workers existed only during a call.
  bool start_worker() {
    const int id = static_cast<int>(workers_.size()) + 1;
#if defined(__unix__) || defined(__APPLE__)
    sigset_t blocked, old;
    sigfillset(&blocked);
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGSYS}) sigdelset(&blocked, sig);
    pthread_sigmask(SIG_BLOCK, &blocked, &old);  // inherited by the new thread
#endif
    bool started = true;
    try {
      workers_.emplace_back(&Chunk_pool::work, this, id);
    } catch (...) {
      started = false;
    }
#if defined(__unix__) || defined(__APPLE__)
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
#endif
    return started;
  }

  /// chunk t of `job` on this thread, its exception (if any) kept for the caller
  void run_chunk(const Job& job, int t) {
    const std::size_t b = (std::min)(job.n, job.chunk * static_cast<std::size_t>(t));
    const std::size_t e = (std::min)(job.n, b + job.chunk);
    bool& inside = in_chunk();
    const bool was_inside = inside;
    inside = true;
    try {
      job.invoke(job.body, b, e, t);
    } catch (...) {
      errors_[static_cast<std::size_t>(t)] = std::current_exception();
    }
    inside = was_inside;
  }

  /// worker `id` (1 ..): waits for a call it takes part in, runs its chunk
  void work(int id) {
    std::uint64_t seen = 0;
    for (;;) {
      for (int i = 0; i < spin_iterations && generation_.load(std::memory_order_acquire) == seen; ++i) pause();
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_.load(std::memory_order_acquire) != seen; });
        if (stop_) return;
        seen = generation_.load(std::memory_order_relaxed);
        job = job_;
      }
      if (id > job.helpers) continue;
      run_chunk(job, id);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.notify_one();
      }
    }
  }

  std::vector<std::thread> workers_;        ///< worker t is workers_[t - 1]
  std::mutex mutex_;                        ///< guards job_, stop_ and the waits
  std::condition_variable wake_, done_;     ///< a new call / the last worker finished
  Job job_;                                 ///< the current call
  std::atomic<std::uint64_t> generation_{0};  ///< number of calls so far
  std::atomic<int> pending_{0};             ///< workers of the current call not finished yet
  bool stop_ = false;                       ///< shutting down
  std::vector<std::exception_ptr> errors_;  ///< per chunk, of the current call
};

/// Runs `f(begin, end, thread_id)` on `nthreads` contiguous chunks of [0, n)
/// (chunk t: [min(n, t c), min(n, t c + c)) with c = ceil(n / nthreads),
/// on `Chunk_pool` worker t, chunk 0 on the calling thread); on the calling
/// thread alone when n is below `min_items` (the default suits items of a
/// hex or two; items that each cost a node's neighbourhood pay for the
/// hand-over to the workers from a few dozen on). Inside a chunk of another
/// call the chunks run one after the other on the calling thread.
template <class F>
void parallel_chunks(std::size_t n, int nthreads, const F& f, std::size_t min_items = 2048) {
  if (nthreads <= 1 || n < (std::max)(min_items, std::size_t(2))) {
    f(std::size_t(0), n, 0);
    return;
  }
  const std::size_t chunk = (n + static_cast<std::size_t>(nthreads) - 1) / static_cast<std::size_t>(nthreads);
  if (Chunk_pool::in_chunk()) {  // nested: the same chunks, here
    for (int t = 0; t < nthreads; ++t) {
      const std::size_t b = (std::min)(n, chunk * static_cast<std::size_t>(t));
      f(b, (std::min)(n, b + chunk), t);
    }
    return;
  }
  Chunk_pool::of_this_thread().run(n, chunk, nthreads, &f, [](const void* body, std::size_t b, std::size_t e, int t) {
    (*static_cast<const F*>(body))(b, e, t);
  });
}

/// Quality of the neighbourhood of node v: number of incident hexes that are
/// not valid (scaled Jacobian <= 0) and the minimum incident scaled Jacobian.
inline std::pair<int, double> node_local_quality(const Hex_mesh& mesh, const Node_hex_adjacency& adj,
                                                 std::size_t v) {
  int bad = 0;
  double mn = 2.0;
  Vec3 q[8];
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    double s = hex_scaled_jacobian(q);
    if (!(s > 0)) ++bad;
    mn = (std::min)(mn, s);
  }
  return {bad, mn};
}

/// Largest corner condition number (`CGAL::Whisker_weaving::corner_condition()`)
/// of the hexes around node v.
inline double node_max_condition(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v) {
  double mx = 0;
  Vec3 q[8];
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    for (int c = 0; c < 8; ++c) mx = (std::max)(mx, corner_condition_of(q, c));
  }
  return mx;
}

/// Number of invalid hexes around node v.
inline int node_invalid_count(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v) {
  int bad = 0;
  Vec3 q[8];
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    if (!hex_is_valid(q)) ++bad;
  }
  return bad;
}

/// Soft minimum over all 9 normalised determinants of the hexes around v
/// (smooth surrogate of the local min scaled Jacobian, for a search direction).
inline double node_soft_min(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v,
                            double sharpness) {
  Vec3 q[8];
  double d[9];
  double mn = 2.0;
  // two passes: find min, then log-sum-exp shifted for stability
  thread_local std::vector<double> vals;
  vals.clear();
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    hex_normalized_dets(q, d);
    for (double x : d) {
      vals.push_back(x);
      mn = (std::min)(mn, x);
    }
  }
  double s = 0;
  for (double x : vals) s += std::exp(-sharpness * (x - mn));
  return mn - std::log(s) / sharpness;
}

/// Whether node v's neighbourhood at its current position is better than
/// `cur` in the order of `optimize_node_max_min()` (fewer invalid incident
/// hexes, or as many and a minimum scaled Jacobian above `cur.second` +
/// 1e-12); when it is, `out` receives its `node_local_quality()` and
/// `first` the adjacency slot of its worst hex. Stops at the first hex that
/// decides "no", hex `first` tried first (the worst one at `cur`: a rejected
/// candidate costs a hex or two, not the whole neighbourhood). The count and
/// the minimum do not depend on the order, so the answer and `out` are those
/// of `node_local_quality()`.
inline bool node_quality_beats(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v,
                               std::pair<int, double> cur, std::size_t& first, std::pair<int, double>& out) {
  const std::size_t b = adj.begin(v), e = adj.end(v);
  int bad = 0;
  double mn = 2.0;
  std::size_t worst = first;
  Vec3 q[8];
  for (std::size_t i = 0; i < e - b; ++i) {
    // slot `first`, then the others in adjacency order
    const std::size_t k = i == 0 ? first : (b + i - 1 < first ? b + i - 1 : b + i);
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    const double sj = hex_scaled_jacobian(q);
    if (!(sj > 0)) ++bad;
    if (sj < mn) worst = k;
    mn = (std::min)(mn, sj);
    if (bad > cur.first || (bad == cur.first && mn <= cur.second + 1e-12)) return false;
  }
  out = {bad, mn};
  first = worst;
  return true;
}

/// The adjacency slot of the hex with the lowest scaled Jacobian around v
inline std::size_t node_worst_slot(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v) {
  std::size_t worst = adj.begin(v);
  double mn = std::numeric_limits<double>::infinity();
  Vec3 q[8];
  for (std::size_t k = adj.begin(v); k < adj.end(v); ++k) {
    gather_hex(mesh.points, mesh.hexes[static_cast<std::size_t>(adj.hexes[k])], q);
    const double sj = hex_scaled_jacobian(q);
    if (sj < mn) {
      mn = sj;
      worst = k;
    }
  }
  return worst;
}

/// Moves node v (a free node) to locally maximise the minimum scaled Jacobian
/// of its incident hexes. A move is accepted only when it does not increase
/// the number of invalid incident hexes and strictly increases the local
/// minimum (or decreases the number of invalid ones), and, when no incident
/// hex is invalid, when the largest corner condition number around v stays
/// at most max(its value before, `condition_cap`): the scaled Jacobian alone
/// would let an edge shrink to nothing. Returns true if v moved.
///
/// The finite-difference gradient is computed again only after a move (a
/// step that found nothing keeps v, so the gradient, where it is); the
/// candidates are tested with `node_quality_beats()`. Both give the results
/// of recomputing everything, bit for bit (the worst-hex pass was 16 % of a
/// run, most of it on rejected candidates and repeated gradients).
inline bool optimize_node_max_min(Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v,
                                  double h_local, int steps, double condition_cap = 10.0) {
  if (adj.begin(v) == adj.end(v) || !(h_local > 0)) return false;
  bool moved = false;
  std::pair<int, double> cur = node_local_quality(mesh, adj, v);
  std::size_t first = node_worst_slot(mesh, adj, v);
  // the condition bound, once the neighbourhood is valid (before, every
  // corner with a non-positive determinant has an infinite condition number)
  double cond_bound = cur.first == 0 ? (std::max)(node_max_condition(mesh, adj, v), condition_cap)
                                     : std::numeric_limits<double>::infinity();
  double step = 0.25 * h_local;
  Vec3 g{{0, 0, 0}};
  bool have_gradient = false;
  for (int it = 0; it < steps && step > 1e-6 * h_local; ++it) {
    const Vec3 p0 = mesh.points[v];
    // finite-difference gradient of the soft min (at p0: unchanged since the last step when it found nothing)
    const double fd = 1e-6 * h_local;
    if (!have_gradient) {
      for (int a = 0; a < 3; ++a) {
        mesh.points[v][a] = p0[a] + fd;
        double fp = node_soft_min(mesh, adj, v, 40.0);
        mesh.points[v][a] = p0[a] - fd;
        double fm = node_soft_min(mesh, adj, v, 40.0);
        mesh.points[v][a] = p0[a];
        g[a] = (fp - fm) / (2 * fd);
      }
      have_gradient = true;
    }
    double gn = std::sqrt(norm2(g));
    bool improved = false;
    std::array<Vec3, 7> dirs;
    int nd = 0;
    if (gn > 0) dirs[nd++] = scale(g, 1.0 / gn);
    // compass fall-back directions
    const Vec3 axes[6] = {{{1, 0, 0}}, {{-1, 0, 0}}, {{0, 1, 0}}, {{0, -1, 0}}, {{0, 0, 1}}, {{0, 0, -1}}};
    for (int a = 0; a < 6; ++a) dirs[nd++] = axes[a];
    for (int di = 0; di < nd && !improved; ++di) {
      double s = step;
      for (int half = 0; half < 5 && !improved; ++half, s *= 0.5) {
        mesh.points[v] = add(p0, scale(dirs[di], s));
        std::pair<int, double> nq;
        std::size_t slot = first;
        if (node_quality_beats(mesh, adj, v, cur, slot, nq) &&
            (nq.first > 0 || node_max_condition(mesh, adj, v) <= cond_bound)) {
          if (cur.first > 0 && nq.first == 0)
            cond_bound = (std::max)(node_max_condition(mesh, adj, v), condition_cap);
          cur = nq;
          first = slot;
          improved = true;
        } else {
          mesh.points[v] = p0;
        }
      }
    }
    if (!improved) {
      step *= 0.25;
    } else {
      moved = true;
      have_gradient = false;
    }
  }
  return moved;
}

/// Items (node neighbourhoods) per thread from which the node loops of the
/// smoothing and of the worst-hex pass run on several threads.
constexpr std::size_t node_items_per_thread = 32;

/// Splits `nodes` into classes of nodes that share no hex, greedily in the
/// order given (each node takes the first class none of its hex neighbours
/// is in): the nodes of one class can move concurrently, race-free, and each
/// class keeps the order of `nodes`. `colour` is scratch space of one int per
/// mesh node, all -1 on entry and on return.
inline std::vector<std::vector<std::size_t>> independent_node_classes(const Hex_mesh& mesh,
                                                                     const Node_hex_adjacency& adj,
                                                                     const std::vector<std::size_t>& nodes,
                                                                     std::vector<int>& colour) {
  std::vector<std::vector<std::size_t>> classes;
  std::vector<char> used;
  for (std::size_t v : nodes) {
    used.assign(classes.size() + 1, 0);
    for (std::size_t j = adj.begin(v); j < adj.end(v); ++j)
      for (int u : mesh.hexes[static_cast<std::size_t>(adj.hexes[j])]) {
        const int c = colour[static_cast<std::size_t>(u)];
        if (c >= 0) used[static_cast<std::size_t>(c)] = 1;
      }
    std::size_t c = 0;
    while (used[c]) ++c;
    if (c == classes.size()) classes.emplace_back();
    classes[c].push_back(v);
    colour[v] = static_cast<int>(c);
  }
  for (std::size_t v : nodes) colour[v] = -1;
  return classes;
}

/// Hex scaled Jacobians of all hexes of `mesh`: min, mean and count <= 0.
struct Sj_stats {
  double min = 0, mean = 0;
  std::size_t inverted = 0;
};

/// min, mean and count <= 0 of given per-hex scaled Jacobians (all zero when empty)
inline Sj_stats sj_stats_of(const std::vector<double>& sj) {
  Sj_stats st;
  if (sj.empty()) return st;
  st.min = std::numeric_limits<double>::max();
  double s = 0;
  for (double x : sj) {
    st.min = (std::min)(st.min, x);
    s += x;
    if (!(x > 0)) ++st.inverted;
  }
  st.mean = s / static_cast<double>(sj.size());
  return st;
}

inline Sj_stats sj_stats(const Hex_mesh& mesh, int nthreads, std::vector<double>* per_hex = nullptr) {
  const std::size_t n = mesh.hexes.size();
  if (n == 0) return Sj_stats();
  std::vector<double> local(n);
  parallel_chunks(n, nthreads, [&](std::size_t b, std::size_t e, int) {
    Vec3 q[8];
    for (std::size_t h = b; h < e; ++h) {
      gather_hex(mesh.points, mesh.hexes[h], q);
      local[h] = hex_scaled_jacobian(q);
    }
  });
  const Sj_stats st = sj_stats_of(local);
  if (per_hex) per_hex->swap(local);
  return st;
}

// ---- common to smooth(), untangle() and optimize_quality()

/// Message of the early exit when a hex refers to a node that does not exist.
constexpr const char* message_bad_indices = "hex refers to a node index out of range; nothing done";
/// Message of the early exit when no node of a hex may move.
constexpr const char* message_no_free_node = "no free node (every node of a hex is a surface node): nothing can move";
/// Message of the early exit when the average edge length is zero (or not finite).
constexpr const char* message_degenerate = "degenerate mesh (zero average edge length); nothing done";

/// The report of one call of `smooth()`, `untangle()` or `optimize_quality()`
/// and the wall-clock time since the call started: every exit goes through
/// `finish()` so that `seconds` is always filled in.
template <class Report>
struct Timed_report {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();  ///< start of the call
  Report rep;  ///< the report being filled in
  /// the report, with `seconds` set to the time since `start`
  Report finish() {
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rep;
  }
  /// early exit: the report with `message`, and `seconds`
  Report finish(const char* message) {
    rep.message = message;
    return finish();
  }
};

// ---- common to the L-BFGS energies of untangle() and optimize_quality()

/// Numbers the free nodes (nodes of a hex that are not surface nodes) in
/// index order: `node_of_var[k]` is the k-th free node and `var_of_node[i]`
/// its number (-1 for the other nodes). The L-BFGS variables are the
/// coordinates of free node k at 3k, 3k+1, 3k+2.
inline void number_free_nodes(const Hex_mesh& mesh, std::vector<int>& var_of_node, std::vector<int>& node_of_var) {
  const std::size_t N = mesh.points.size();
  var_of_node.assign(N, -1);
  node_of_var.clear();
  std::vector<char> used(N, 0);
  for (const auto& h : mesh.hexes)
    for (int v : h) used[static_cast<std::size_t>(v)] = 1;
  for (std::size_t i = 0; i < N; ++i)
    if (used[i] && !mesh.is_surface_node(i)) {
      var_of_node[i] = static_cast<int>(node_of_var.size());
      node_of_var.push_back(static_cast<int>(i));
    }
}

/// The frame the energies are minimised in: centred on the mean node, with
/// average edge length 1. The energies are scale invariant or nearly so;
/// this makes the L-BFGS tolerances and the epsilon schedule independent of
/// the size of the part.
struct Normalised_frame {
  Vec3 centre{{0, 0, 0}};  ///< mean of the nodes (input frame)
  double length = 0;       ///< average hex edge length (input frame)
  /// sets the frame of `mesh`; false when the average edge length is zero or not finite
  bool set(const Hex_mesh& mesh) {
    length = average_edge_length(mesh);
    if (!(length > 0) || !std::isfinite(length)) return false;
    for (const auto& p : mesh.points) centre = add(centre, p);
    centre = scale(centre, 1.0 / static_cast<double>(mesh.points.size()));
    return true;
  }
  /// input frame -> normalised frame
  Vec3 to_normalised(const Vec3& p) const { return scale(sub(p, centre), 1.0 / length); }
  /// normalised frame -> input frame
  Vec3 to_input(const Vec3& p) const { return add(centre, scale(p, length)); }
};

/// What the L-BFGS energies of `untangle()` and `optimize_quality()` share:
/// the node positions (the free ones overwritten by `set_x()`), the hexes
/// with a free node ("active"), and the layout that turns per-hex corner
/// gradients into the gradient over the free nodes. Each hex writes its 24
/// gradient entries to its own slot and every free node then sums its slots
/// in a fixed order, so the result does not depend on the number of threads.
class Free_node_hexes {
 public:
  /// `var_of_node` and `node_of_var` as made by `number_free_nodes()`
  Free_node_hexes(const std::vector<Point_3d>& points, const std::vector<std::array<int, 8>>& hexes,
                  const std::vector<int>& var_of_node, const std::vector<int>& node_of_var, int nthreads)
      : node_of_var_(node_of_var), nthreads_(nthreads) {
    P_.resize(3 * points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      for (int a = 0; a < 3; ++a) P_[3 * i + a] = points[i][a];
    auto active = [&](const std::array<int, 8>& h) {
      for (int v : h)
        if (var_of_node[static_cast<std::size_t>(v)] >= 0) return true;
      return false;
    };
    // counted first: no spare capacity (and no copy while growing) on a large mesh
    act_.reserve(static_cast<std::size_t>(std::count_if(hexes.begin(), hexes.end(), active)));
    for (const auto& h : hexes)
      if (active(h)) act_.push_back(h);
    // goff_[k]..goff_[k+1]: the slots (8 * hex + corner) of free node k in hgrad_
    const std::size_t nv = node_of_var.size();
    goff_.assign(nv + 1, 0);
    for (const auto& h : act_)
      for (int v : h) {
        const int x = var_of_node[static_cast<std::size_t>(v)];
        if (x >= 0) ++goff_[static_cast<std::size_t>(x) + 1];
      }
    for (std::size_t i = 0; i < nv; ++i) goff_[i + 1] += goff_[i];
    gidx_.resize(goff_[nv]);
    std::vector<std::size_t> fill(goff_.begin(), goff_.end() - 1);
    for (std::size_t h = 0; h < act_.size(); ++h)
      for (int i = 0; i < 8; ++i) {
        const int x = var_of_node[static_cast<std::size_t>(act_[h][i])];
        if (x >= 0) gidx_[fill[static_cast<std::size_t>(x)]++] = static_cast<int>(h * 8 + static_cast<std::size_t>(i));
      }
    hgrad_.assign(act_.size() * 24, 0.0);
  }

  /// number of hexes with a free node
  std::size_t number_of_active_hexes() const { return act_.size(); }

  /// writes x into the free nodes
  void set_x(const Eigen::VectorXd& x) {
    for (std::size_t k = 0; k < node_of_var_.size(); ++k)
      for (int a = 0; a < 3; ++a)
        P_[3 * static_cast<std::size_t>(node_of_var_[k]) + a] = x[static_cast<Eigen::Index>(3 * k + a)];
  }

 protected:
  /// Active hexes per block of `sum_over_hexes()`: the energy is summed
  /// block by block, each block from zero, and the block sums in block
  /// order, so the result does not depend on the number of threads (the
  /// blocks, not the threads, fix the order of the additions).
  static constexpr std::size_t sum_block = 1024;

  /// Runs `kernel(q, gq, sum)` on every active hex, on the threads: `q` are
  /// its 8 corners, `gq` (zeroed) receives its gradient, and the kernel adds
  /// its energy to the running `sum` of the block of `sum_block` hexes it is
  /// in (it is not handed a per-hex subtotal, so each energy keeps its own
  /// order of additions). A kernel returning false stops its thread, and the
  /// other threads at their next block (the answer is false whatever they
  /// would find); then false is returned and the slots are partly stale.
  /// Otherwise `E` is the sum of the block sums, in block order: the same
  /// for any thread count.
  template <class Kernel>
  bool sum_over_hexes(const Kernel& kernel, double& E) {
    const int T = (std::max)(nthreads_, 1);
    const std::size_t n = act_.size(), nblocks = (n + sum_block - 1) / sum_block;
    std::vector<double> part(nblocks, 0.0);
    std::vector<char> bad(static_cast<std::size_t>(T), 0);
    std::atomic<bool> failed{false};
    parallel_chunks(nblocks, T, [&](std::size_t bb, std::size_t be, int t) {
      for (std::size_t blk = bb; blk < be; ++blk) {
        if (failed.load(std::memory_order_relaxed)) return;
        double sum = 0;
        const std::size_t b = blk * sum_block, e = (std::min)(n, b + sum_block);
        for (std::size_t h = b; h < e; ++h) {
          double q[8][3], gq[8][3] = {};
          for (int i = 0; i < 8; ++i) {
            const double* p = &P_[3 * static_cast<std::size_t>(act_[h][i])];
            q[i][0] = p[0];
            q[i][1] = p[1];
            q[i][2] = p[2];
          }
          if (!kernel(q, gq, sum)) {
            bad[static_cast<std::size_t>(t)] = 1;
            failed.store(true, std::memory_order_relaxed);
            return;
          }
          double* out = &hgrad_[24 * h];
          for (int i = 0; i < 8; ++i)
            for (int a = 0; a < 3; ++a) out[3 * i + a] = gq[i][a];
        }
        part[blk] = sum;
      }
    }, 2);
    for (char b : bad)
      if (b) return false;
    E = 0;
    for (double p : part) E += p;
    return true;
  }

  /// gradient over the free nodes from the per-hex slots of the last `sum_over_hexes()`
  void gather_gradient(Eigen::VectorXd& grad) const {
    parallel_chunks(node_of_var_.size(), nthreads_, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t v = b; v < e; ++v) {
        double g[3] = {0, 0, 0};
        for (std::size_t k = goff_[v]; k < goff_[v + 1]; ++k) {
          const double* s = &hgrad_[3 * static_cast<std::size_t>(gidx_[k])];
          g[0] += s[0];
          g[1] += s[1];
          g[2] += s[2];
        }
        for (int a = 0; a < 3; ++a) grad[static_cast<Eigen::Index>(3 * v + static_cast<std::size_t>(a))] = g[a];
      }
    });
  }

  const std::vector<int>& node_of_var_;  ///< free node k is node node_of_var_[k]
  int nthreads_;                          ///< worker threads
  std::vector<double> P_;                 ///< node positions, x y z per node
  std::vector<std::array<int, 8>> act_;   ///< hexes with a free node
  std::vector<std::size_t> goff_;         ///< slots of free node k: gidx_[goff_[k]..goff_[k+1])
  std::vector<int> gidx_;                 ///< slot = 8 * active hex + corner
  std::vector<double> hgrad_;             ///< per-hex corner gradients, 24 per active hex
};

/// LBFGS++ functor adaptor that keeps the best point seen: a failed line
/// search throws in LBFGS++, and this way no progress is lost.
template <class Energy>
struct Best_point_tracker {
  Energy* E;             ///< the energy
  Eigen::VectorXd best;  ///< best point seen
  double best_f = std::numeric_limits<double>::infinity();  ///< its energy
  /// called after each evaluation when set (progress lines)
  std::function<void()> after_evaluation = {};
  /// energy and gradient at x, remembering the best point
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const double f = (*E)(x, g);
    if (after_evaluation) after_evaluation();
    if (f < best_f) {
      best_f = f;
      best = x;
    }
    return f;
  }
};

}  // namespace hex_geometry
}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
