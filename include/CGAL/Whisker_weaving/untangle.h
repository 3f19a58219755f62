// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_UNTANGLE_H
#define CGAL_WHISKER_WEAVING_UNTANGLE_H

/// \file untangle.h
/// Untangling of a hex mesh with its boundary fixed: the foldover-free
/// energy of Garanzha, Kaporin, Kudryavtseva, Protais, Ray and Sokolov
/// ("Foldover-free maps in 50 lines of code", ACM ToG 2021) on the 8 corner
/// tetrahedra of every hex, minimised by L-BFGS under a decreasing
/// regularisation schedule, followed by a local max-min pass on the worst hexes.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/internal/hex_geometry.h>
#include <CGAL/Whisker_weaving/internal/progress.h>
#include <CGAL/Whisker_weaving/internal/simd.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/optimize_quality.h>

#include <Eigen/Core>
#include <LBFGS.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Parameters of `untangle()`.
struct Untangle_options {
  /// maximal number of regularisation (epsilon) updates
  int max_outer_iterations = 60;
  /// maximal number of L-BFGS iterations for one value of epsilon
  int max_lbfgs_iterations = 100;
  /// an L-BFGS run stops when the energy decreases by less than this
  /// relative amount in one iteration (1e-4 stopped most runs after 1-3
  /// iterations on the tangled meshes of real parts)
  double lbfgs_delta = 1e-6;
  /// while some corner is still inverted, epsilon is set again from the
  /// current minimum determinant (as at the start) every this many outer
  /// iterations (0: never). The update rule only lets epsilon shrink by
  /// about 7% per outer iteration when the energy does not drop, so from
  /// the very tangled start of a real part (epsilon about 3 in the
  /// normalised frame) 30 iterations ended with epsilon still near 0.4 and
  /// hexes inverted; a restart brings it to the scale of what is left.
  int eps_restart_period = 10;
  /// L-BFGS history size
  int lbfgs_memory = 8;
  /// weight of the volume term: energy = (1-theta) f + theta g
  double theta = 1.0 / 128.0;
  /// stop once every corner is positive and the energy decreased by less
  /// than this relative amount in one outer iteration
  double energy_tolerance = 1e-3;
  /// worker threads for the energy/gradient and the final pass on the worst
  /// hexes (<= 0: all hardware threads); the result does not depend on it
  /// (the energies are summed in fixed blocks of hexes, bit for bit the same)
  int threads = 0;
  /// passes of the final local max-min optimisation of the worst hexes (0: none)
  int worst_passes = 8;
  /// hexes whose scaled Jacobian is below this value are targeted by the final pass
  double worst_threshold = 0.7;
  /// at most this many hexes (the worst ones) are targeted per pass
  std::size_t worst_max_hexes = 2000;
  /// local optimisation steps per node in the final pass
  int worst_node_steps = 6;
  /// when the L-BFGS stage leaves no inverted hex, run `optimize_quality()`
  /// (global scaled-Jacobian optimisation) before the final pass; the final
  /// pass then only targets the hexes below `quality.target_min`
  bool optimize_quality = true;
  /// parameters of that optimisation (its `threads` is overridden by `threads`)
  Quality_optimize_options quality;
  /// keep the input positions when the result is lexicographically worse
  /// (more inverted hexes, or as many and a lower minimum scaled Jacobian)
  bool never_worse = true;
  /// receives progress lines while the call runs (empty: silent): after an
  /// untangling pass, the number of hexes still inverted; then, when none
  /// is, the start of the quality optimisation, and its stages (when
  /// `quality.progress` is empty, it gets this one). At most one line per
  /// `progress_interval_seconds`, and the quality line only when the
  /// untangling took at least that long
  std::function<void(const std::string&)> progress;
  /// see `progress`
  double progress_interval_seconds = 1.0;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `untangle()` did. Scaled Jacobians are Verdict's (min over the 8
/// corners and the centre of the normalised Jacobian determinant); a hex is
/// inverted when its scaled Jacobian is not positive.
struct Untangle_report : Quality_change {
  /// total number of L-BFGS iterations
  int iterations = 0;
  /// number of epsilon updates (outer iterations)
  int outer_iterations = 0;
  /// number of energy/gradient evaluations
  std::size_t evaluations = 0;
  /// wall-clock time of the whole call
  double seconds = 0;
  /// wall-clock time of the L-BFGS untangling stage
  double seconds_lbfgs = 0;
  /// wall-clock time of the final pass on the worst hexes
  double seconds_worst_pass = 0;
  /// number of nodes that were allowed to move
  std::size_t free_nodes = 0;
  /// number of node moves accepted by the final pass
  std::size_t worst_pass_moves = 0;
  /// wall-clock time of the quality optimisation (0 when it did not run)
  double seconds_quality = 0;
  /// true when `optimize_quality()` ran and kept one of its stages
  bool quality_improved = false;
  /// true when the result was discarded because it was worse than the input
  bool reverted = false;
  /// human readable summary (e.g. why nothing was done)
  std::string message;
};

namespace internal {
namespace hex_geometry {


/// chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2, computed without cancellation.
inline double untangle_chi(double D, double eps) {
  double s = std::sqrt(eps * eps + D * D);
  return D >= 0 ? 0.5 * (D + s) : 0.5 * eps * eps / (s - D);
}

/// Cube root of a positive finite x: exponent bit trick, then two Halley
/// steps and one Newton step (relative error ~1e-16; inlined, unlike std::cbrt).
inline double untangle_cbrt(double x) {
  if (!(x > 1e-300) || !(x < 1e300)) return std::cbrt(x);
  std::uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  i = i / 3 + 0x2A9F7893782DA1CEull;
  double r;
  std::memcpy(&r, &i, sizeof r);
  for (int k = 0; k < 2; ++k) {
    const double r3 = r * r * r;
    r = r * (r3 + 2 * x) / (2 * r3 + x);
  }
  return r - (r * r * r - x) / (3 * r * r);
}

/// Energy of one corner tetrahedron with edge vectors e1, e2, e3 (reference:
/// the unit right corner). Accumulates dE/de_k into g1, g2, g3. The energy
/// uses `untangle_hex()`, the same computation for the 8 corners of a hex at
/// once; this one is its reference (the tests check they agree bit for bit).
/// `eps2` is eps^2 and `two_over_eps2` is 2 / eps^2.
inline double untangle_corner(const double* e1, const double* e2, const double* e3, double eps2,
                              double two_over_eps2, double theta, double* g1, double* g2, double* g3) {
  const double c1[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2],
                        e2[0] * e3[1] - e2[1] * e3[0]};
  const double c2[3] = {e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2],
                        e3[0] * e1[1] - e3[1] * e1[0]};
  const double c3[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0]};
  const double D = e1[0] * c1[0] + e1[1] * c1[1] + e1[2] * c1[2];
  const double tr = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] +
                    e2[2] * e2[2] + e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2];
  const double s = std::sqrt(eps2 + D * D);
  // chi = (D + s) / 2, and 1/chi without cancellation for D < 0
  double chi, inv_chi;
  if (D >= 0) {
    chi = 0.5 * (D + s);
    inv_chi = 1.0 / chi;
  } else {
    inv_chi = (s - D) * two_over_eps2;
    chi = 1.0 / inv_chi;
  }
  const double chip = 0.5 * (1.0 + D / s);  // d chi / dD
  const double chim23 = untangle_cbrt(chi) * inv_chi;  // chi^(-2/3)
  const double f = tr * chim23;
  const double g = (1.0 + D * D) * inv_chi;
  const double dEdD = ((1.0 - theta) * (-2.0 / 3.0) * f * chip + theta * (2.0 * D - g * chip)) * inv_chi;
  const double a = (1.0 - theta) * 2.0 * chim23;
  for (int k = 0; k < 3; ++k) {
    g1[k] += a * e1[k] + dEdD * c1[k];
    g2[k] += a * e2[k] + dEdD * c2[k];
    g3[k] += a * e3[k] + dEdD * c3[k];
  }
  return (1.0 - theta) * f + theta * g;
}

/// Energy of the 8 corner tetrahedra of one hex (corner c: origin F[c][0],
/// edges to F[c][1..3]) added to `sum` corner after corner; their gradients
/// are added to gq in the same order. Bit-identical to `untangle_corner()`
/// called corner by corner (the same IEEE operations in the same order), but
/// the 8 corners are computed together as Eigen arrays, in SIMD lanes: the
/// serial dependency chain of one corner (divisions, the cube root's
/// refinement steps) was what bounded the scalar loop.
#if defined(__GNUC__)
__attribute__((flatten))
#endif
inline void untangle_hex(const double q[8][3], double eps2, double two_over_eps2, double theta, double gq[8][3],
                         double& sum) {
  using A8 = Eigen::Array<double, 8, 1>;
  static constexpr int F[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  A8 e1[3], e2[3], e3[3];
  for (int c = 0; c < 8; ++c)
    for (int a = 0; a < 3; ++a) {
      e1[a][c] = q[F[c][1]][a] - q[F[c][0]][a];
      e2[a][c] = q[F[c][2]][a] - q[F[c][0]][a];
      e3[a][c] = q[F[c][3]][a] - q[F[c][0]][a];
    }
  const A8 c1[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2], e2[0] * e3[1] - e2[1] * e3[0]};
  const A8 c2[3] = {e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2], e3[0] * e1[1] - e3[1] * e1[0]};
  const A8 c3[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const A8 D = e1[0] * c1[0] + e1[1] * c1[1] + e1[2] * c1[2];
  const A8 tr = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2] +
                e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2];
  const A8 s = (eps2 + D * D).sqrt();
  // D >= 0: chi = (D + s) / 2, then 1 / chi; D < 0: 1 / chi = (s - D) 2 / eps^2, then chi
  const auto pos = D >= 0.0;
  const A8 t = pos.select(0.5 * (D + s), (s - D) * two_over_eps2);
  const A8 u = t.inverse();
  const A8 chi = pos.select(t, u), inv_chi = pos.select(u, t);
  // cube root of chi as in untangle_cbrt(): the bit trick, then the refinement steps
  A8 r;
  bool slow = false;
  for (int c = 0; c < 8; ++c) {
    const double x = chi[c];
    slow = slow || !(x > 1e-300) || !(x < 1e300);
    std::uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    i = i / 3 + 0x2A9F7893782DA1CEull;
    std::memcpy(&r[c], &i, sizeof i);
  }
  for (int k = 0; k < 2; ++k) {
    const A8 r3 = r * r * r;
    r = r * (r3 + 2.0 * chi) / (2.0 * r3 + chi);
  }
  r = r - (r * r * r - chi) / (3.0 * r * r);
  if (slow)
    for (int c = 0; c < 8; ++c)
      if (!(chi[c] > 1e-300) || !(chi[c] < 1e300)) r[c] = std::cbrt(chi[c]);
  const A8 chip = 0.5 * (1.0 + D / s);
  const A8 chim23 = r * inv_chi;
  const A8 f = tr * chim23;
  const A8 g = (1.0 + D * D) * inv_chi;
  const double k_f = (1.0 - theta) * (-2.0 / 3.0), k_a = (1.0 - theta) * 2.0, k_e = 1.0 - theta;
  const A8 dEdD = (k_f * f * chip + theta * (2.0 * D - g * chip)) * inv_chi;
  const A8 a = k_a * chim23;
  A8 G1[3], G2[3], G3[3];
  for (int k = 0; k < 3; ++k) {
    G1[k] = a * e1[k] + dEdD * c1[k];
    G2[k] = a * e2[k] + dEdD * c2[k];
    G3[k] = a * e3[k] + dEdD * c3[k];
  }
  const A8 Ec = k_e * f + theta * g;
  for (int c = 0; c < 8; ++c) {
    sum += Ec[c];
    const int o = F[c][0], ia = F[c][1], ib = F[c][2], ic = F[c][3];
    for (int k = 0; k < 3; ++k) {
      gq[ia][k] += G1[k][c];
      gq[ib][k] += G2[k][c];
      gq[ic][k] += G3[k][c];
      gq[o][k] -= G1[k][c] + G2[k][c] + G3[k][c];
    }
  }
}

#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
/// `untangle_hex()` compiled for AVX2 (4 doubles per register instead of
/// SSE2's 2), chosen at run time by `Untangle_energy` when `has_avx2()`.
/// Bit-identical to `untangle_hex()`, hence to `untangle_corner()` corner by
/// corner: the same IEEE operations in the same order per lane, no FMA, the
/// cube root's bit trick per lane (AVX2 has no 64-bit integer division) with
/// the same `std::cbrt` fallback out of its range, and the energies and
/// gradients added in the same serial order, from the lanes stored to memory
/// (the tests check it).
__attribute__((target("avx2"), flatten)) inline void untangle_hex_avx2(const double q[8][3], double eps2,
                                                                       double two_over_eps2, double theta,
                                                                       double gq[8][3], double& sum) {
  using simd::V8;
  static constexpr int F[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  // the corners' edges, lane c = corner c: the same subtractions as untangle_hex(), done in the lanes
  double o8[3][8], p1[3][8], p2[3][8], p3[3][8];
  for (int c = 0; c < 8; ++c)
    for (int a = 0; a < 3; ++a) {
      o8[a][c] = q[F[c][0]][a];
      p1[a][c] = q[F[c][1]][a];
      p2[a][c] = q[F[c][2]][a];
      p3[a][c] = q[F[c][3]][a];
    }
  V8 e1[3], e2[3], e3[3];
  for (int a = 0; a < 3; ++a) {
    const V8 o = simd::load(o8[a]);
    e1[a] = simd::load(p1[a]) - o;
    e2[a] = simd::load(p2[a]) - o;
    e3[a] = simd::load(p3[a]) - o;
  }
  const V8 c1[3] = {e2[1] * e3[2] - e2[2] * e3[1], e2[2] * e3[0] - e2[0] * e3[2], e2[0] * e3[1] - e2[1] * e3[0]};
  const V8 c2[3] = {e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2], e3[0] * e1[1] - e3[1] * e1[0]};
  const V8 c3[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const V8 D = e1[0] * c1[0] + e1[1] * c1[1] + e1[2] * c1[2];
  const V8 tr = e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2] + e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2] +
                e3[0] * e3[0] + e3[1] * e3[1] + e3[2] * e3[2];
  const V8 s = simd::sqrt(eps2 + D * D);
  // D >= 0: chi = (D + s) / 2, then 1 / chi; D < 0: 1 / chi = (s - D) 2 / eps^2, then chi
  const V8 pos = simd::greater_equal(D, simd::broadcast(0.0));
  const V8 t = simd::select(pos, 0.5 * (D + s), (s - D) * two_over_eps2);
  const V8 u = 1.0 / t;
  const V8 chi = simd::select(pos, t, u), inv_chi = simd::select(pos, u, t);
  // cube root of chi as in untangle_cbrt(): the bit trick, then the refinement steps
  double chik[8], rk[8];
  simd::store(chi, chik);
  bool slow = false;
  for (int c = 0; c < 8; ++c) {
    const double x = chik[c];
    slow = slow || !(x > 1e-300) || !(x < 1e300);
    std::uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    i = i / 3 + 0x2A9F7893782DA1CEull;
    std::memcpy(&rk[c], &i, sizeof i);
  }
  V8 r = simd::load(rk);
  for (int k = 0; k < 2; ++k) {
    const V8 r3 = r * r * r;
    r = r * (r3 + 2.0 * chi) / (2.0 * r3 + chi);
  }
  r = r - (r * r * r - chi) / (3.0 * r * r);
  if (slow) {
    simd::store(r, rk);
    for (int c = 0; c < 8; ++c)
      if (!(chik[c] > 1e-300) || !(chik[c] < 1e300)) rk[c] = std::cbrt(chik[c]);
    r = simd::load(rk);
  }
  const V8 chip = 0.5 * (1.0 + D / s);
  const V8 chim23 = r * inv_chi;
  const V8 f = tr * chim23;
  const V8 g = (1.0 + D * D) * inv_chi;
  const double k_f = (1.0 - theta) * (-2.0 / 3.0), k_a = (1.0 - theta) * 2.0, k_e = 1.0 - theta;
  const V8 dEdD = (k_f * f * chip + theta * (2.0 * D - g * chip)) * inv_chi;
  const V8 a = k_a * chim23;
  double G1[3][8], G2[3][8], G3[3][8], Ec[8];
  for (int k = 0; k < 3; ++k) {
    simd::store(a * e1[k] + dEdD * c1[k], G1[k]);
    simd::store(a * e2[k] + dEdD * c2[k], G2[k]);
    simd::store(a * e3[k] + dEdD * c3[k], G3[k]);
  }
  simd::store(k_e * f + theta * g, Ec);
  for (int c = 0; c < 8; ++c) {
    sum += Ec[c];
    const int o = F[c][0], ia = F[c][1], ib = F[c][2], ic = F[c][3];
    for (int k = 0; k < 3; ++k) {
      gq[ia][k] += G1[k][c];
      gq[ib][k] += G2[k][c];
      gq[ic][k] += G3[k][c];
      gq[o][k] -= G1[k][c] + G2[k][c] + G3[k][c];
    }
  }
}
#endif  // CGAL_WHISKER_WEAVING_AVX2_KERNELS

/// The global energy over the active hexes (those with a free node).
class Untangle_energy : public Free_node_hexes {
 public:
  Untangle_energy(const Hex_mesh& scaled, const std::vector<int>& var_of_node,
                  const std::vector<int>& node_of_var, double theta, int nthreads)
      : Free_node_hexes(scaled.points, scaled.hexes, var_of_node, node_of_var, nthreads), theta_(theta) {}

  double eps = 1.0;
  std::size_t evaluations = 0;
  /// the hexes go through `untangle_hex_avx2()` (true, the default on a CPU with AVX2:
  /// `has_avx2()`; ignored on one without) or `untangle_hex()` (false); both give the
  /// same doubles, so this changes only the speed (the tests compare the two)
  bool use_avx2 = has_avx2();

  /// energy (and gradient) at x
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    ++evaluations;
    set_x(x);
    const double eps2 = eps * eps, two_over_eps2 = 2.0 / eps2, th = theta_;
    double E = 0;
    // never fails (chi > 0 for eps > 0); each corner goes straight into the
    // running sum, not through a per-hex subtotal, which keeps the result
    // bit-identical to the former corner-by-corner loop; the kernel is
    // chosen once per evaluation, not per hex
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
    if (use_avx2 && has_avx2())
      sum_over_hexes(
          [&](const double q[8][3], double gq[8][3], double& sum) {
            untangle_hex_avx2(q, eps2, two_over_eps2, th, gq, sum);
            return true;
          },
          E);
    else
#endif
      sum_over_hexes(
          [&](const double q[8][3], double gq[8][3], double& sum) {
            untangle_hex(q, eps2, two_over_eps2, th, gq, sum);
            return true;
          },
          E);
    gather_gradient(grad);
    if (!std::isfinite(E)) E = std::numeric_limits<double>::max();
    return E;
  }

  /// minimum corner determinant over the active hexes at the last set_x
  double min_det() const {
    const std::size_t nh = act_.size();
    const int T = nthreads_;
    std::vector<double> part(static_cast<std::size_t>((std::max)(T, 1)), std::numeric_limits<double>::max());
    parallel_chunks(nh, T, [&](std::size_t b, std::size_t e, int t) {
      double m = std::numeric_limits<double>::max();
      Vec3 q[8];
      for (std::size_t h = b; h < e; ++h) {
        for (int i = 0; i < 8; ++i) {
          const double* p = &P_[3 * static_cast<std::size_t>(act_[h][i])];
          q[i] = {{p[0], p[1], p[2]}};
        }
        m = (std::min)(m, hex_min_corner_det(q));
      }
      part[static_cast<std::size_t>(t)] = m;
    });
    double m = std::numeric_limits<double>::max();
    for (double p : part) m = (std::min)(m, p);
    return m;
  }

 private:
  double theta_;
};

/// Mean length of the hex edges at node v.
inline double local_edge_length(const Hex_mesh& mesh, const Node_hex_adjacency& adj, std::size_t v) {
  double s = 0;
  int k = 0;
  for (std::size_t j = adj.begin(v); j < adj.end(v); ++j) {
    const auto& h = mesh.hexes[static_cast<std::size_t>(adj.hexes[j])];
    const auto& f = hex_corner_frames()[adj.locals[j]];
    for (int a = 1; a < 4; ++a) {
      s += std::sqrt(norm2(sub(mesh.points[static_cast<std::size_t>(h[f[a]])], mesh.points[v])));
      ++k;
    }
  }
  return k ? s / k : 0.0;
}

/// Final pass: local max-min optimisation of the free nodes of the worst hexes.
/// Returns the number of accepted node moves.
///
/// Each pass takes the nodes of the hexes below `threshold` (at most
/// `max_hexes` of them, the worst), worst hex first, and splits them into
/// classes of nodes sharing no hex (`independent_node_classes()`); the
/// classes are visited in turn, the nodes of one class on the threads. The
/// result does not depend on the number of threads.
inline std::size_t optimize_worst_hexes(Hex_mesh& mesh, const Node_hex_adjacency& adj, int passes,
                                        double threshold, std::size_t max_hexes, int node_steps,
                                        int nthreads) {
  std::size_t moves = 0;
  std::vector<double> sj;
  // nodes that could not be improved are not retried unless a node of one
  // of their hexes moved since
  std::vector<char> stuck(mesh.points.size(), 0);
  std::vector<int> colour(mesh.points.size(), -1);
  const int T = (std::max)(nthreads, 1);
  for (int pass = 0; pass < passes; ++pass) {
    sj_stats(mesh, nthreads, &sj);
    std::vector<std::size_t> worst;
    for (std::size_t h = 0; h < sj.size(); ++h)
      if (sj[h] < threshold) worst.push_back(h);
    if (worst.empty()) break;
    if (worst.size() > max_hexes) {
      std::nth_element(worst.begin(), worst.begin() + static_cast<std::ptrdiff_t>(max_hexes), worst.end(),
                       [&](std::size_t a, std::size_t b) { return sj[a] < sj[b]; });
      worst.resize(max_hexes);
    }
    std::sort(worst.begin(), worst.end(), [&](std::size_t a, std::size_t b) { return sj[a] < sj[b]; });
    std::vector<char> seen(mesh.points.size(), 0);
    std::vector<std::size_t> nodes;
    for (std::size_t h : worst)
      for (int v : mesh.hexes[h]) {
        std::size_t u = static_cast<std::size_t>(v);
        if (!mesh.is_surface_node(u) && !seen[u] && !stuck[u]) {
          seen[u] = 1;
          nodes.push_back(u);
        }
      }
    // outcome[v]: 1 moved, 2 could not be improved (one slot per node: race-free)
    std::vector<char> outcome(mesh.points.size(), 0);
    for (const auto& cls : independent_node_classes(mesh, adj, nodes, colour))
      parallel_chunks(cls.size(), T, [&](std::size_t b, std::size_t e, int) {
        for (std::size_t i = b; i < e; ++i) {
          const std::size_t v = cls[i];
          outcome[v] = optimize_node_max_min(mesh, adj, v, local_edge_length(mesh, adj, v), node_steps) ? 1 : 2;
        }
      }, node_items_per_thread * static_cast<std::size_t>(T));
    std::size_t moved = 0;
    for (std::size_t v : nodes)
      if (outcome[v] == 2) stuck[v] = 1;
    for (std::size_t v : nodes)
      if (outcome[v] == 1) {
        ++moved;
        for (std::size_t j = adj.begin(v); j < adj.end(v); ++j)
          for (int u : mesh.hexes[static_cast<std::size_t>(adj.hexes[j])]) stuck[static_cast<std::size_t>(u)] = 0;
      }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace hex_geometry
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Moves the interior nodes of `mesh` (those with `on_surface[i] == 0`) so
/// that no hex is inverted; surface nodes are never written to.
///
/// The mesh is first normalised (centred, average edge length 1). Then the
/// foldover-free energy of Garanzha et al. 2021,
/// \f$ \sum_t (1-\theta)\,\mathrm{tr}(J_t^TJ_t)/\chi(\det J_t,\varepsilon)^{2/3}
///    + \theta\,(1+\det J_t^2)/\chi(\det J_t,\varepsilon) \f$
/// with \f$\chi(D,\varepsilon) = (D+\sqrt{\varepsilon^2+D^2})/2\f$, is summed over
/// the 8 corner tetrahedra of every hex (reference: the unit cube corner) and
/// minimised by L-BFGS for a decreasing sequence of \f$\varepsilon\f$ (the
/// paper's update rule, restarted every `eps_restart_period` outer iterations
/// while a corner is still inverted). Energy and gradient are evaluated on several threads.
/// When no hex is inverted any more, `optimize_quality()` then maximises the
/// scaled Jacobians globally (option `optimize_quality`). A final pass moves
/// the free nodes of the hexes with the lowest scaled Jacobian (below
/// `worst_threshold`, or below `quality.target_min` after a successful
/// quality optimisation) to maximise the minimum scaled Jacobian of their
/// neighbourhood.
///
/// With `never_worse`, a result with more inverted hexes than the input (or
/// as many and a lower minimum) is discarded and the input positions kept.
/// A mesh without free nodes is left untouched (`message` says so).
inline Untangle_report untangle(Hex_mesh& mesh, const Untangle_options& opt = {}) {
  using Clock = std::chrono::steady_clock;
  internal::hex_geometry::Timed_report<Untangle_report> call;
  Untangle_report& rep = call.rep;
  const int T = internal::hex_geometry::thread_count(opt.threads);
  if (!internal::hex_geometry::indices_valid(mesh)) return call.finish(internal::hex_geometry::message_bad_indices);
  const internal::hex_geometry::Sj_stats before = internal::hex_geometry::sj_stats(mesh, T);
  rep.sj_min_before = rep.sj_min_after = before.min;
  rep.sj_mean_before = rep.sj_mean_after = before.mean;
  rep.inverted_before = rep.inverted_after = before.inverted;

  const std::size_t N = mesh.points.size();
  std::vector<int> var_of_node, node_of_var;
  internal::hex_geometry::number_free_nodes(mesh, var_of_node, node_of_var);
  rep.free_nodes = node_of_var.size();
  if (node_of_var.empty()) return call.finish(internal::hex_geometry::message_no_free_node);

  // ---- normalise: centre and average edge length 1
  internal::hex_geometry::Normalised_frame frame;
  if (!frame.set(mesh)) return call.finish(internal::hex_geometry::message_degenerate);
  Hex_mesh work;
  work.hexes = mesh.hexes;
  work.on_surface = mesh.on_surface;
  work.points.resize(N);
  for (std::size_t i = 0; i < N; ++i) work.points[i] = frame.to_normalised(mesh.points[i]);

  // ---- foldover-free energy, decreasing epsilon
  // (in a block: the energy's per-hex data and the L-BFGS vectors are freed
  // before optimize_quality() builds its own, which lowers the peak memory)
  bool untangled = false;  // every corner determinant positive at the end
  {
    const auto t1 = Clock::now();
    internal::Progress_lines progress(opt.progress, opt.progress_interval_seconds);
    internal::hex_geometry::Untangle_energy energy(work, var_of_node, node_of_var, opt.theta, T);
    const Eigen::Index n = static_cast<Eigen::Index>(3 * node_of_var.size());
    Eigen::VectorXd x(n), g(n);
    for (std::size_t k = 0; k < node_of_var.size(); ++k)
      for (int a = 0; a < 3; ++a) x[static_cast<Eigen::Index>(3 * k + a)] = work.points[static_cast<std::size_t>(node_of_var[k])][a];
    energy.set_x(x);
    double dmin = energy.min_det();
    energy.eps = dmin > 0 ? 1e-10 : std::sqrt(1e-12 + 0.04 * dmin * dmin);
    // the free nodes of `work` from x (at the end, and for a progress line)
    auto write_work = [&](const Eigen::VectorXd& y) {
      for (std::size_t k = 0; k < node_of_var.size(); ++k)
        for (int a = 0; a < 3; ++a)
          work.points[static_cast<std::size_t>(node_of_var[k])][a] = y[static_cast<Eigen::Index>(3 * k + a)];
    };
    {
      const LBFGSpp::LBFGSParam<double> param =
          internal::hex_geometry::lbfgs_param(opt.lbfgs_memory, opt.lbfgs_delta, opt.max_lbfgs_iterations);
      LBFGSpp::LBFGSSolver<double> solver(param);
      for (int outer = 0; outer < opt.max_outer_iterations; ++outer) {
        const double E_prev = energy(x, g);
        internal::hex_geometry::Best_point_tracker<internal::hex_geometry::Untangle_energy> tr{&energy, x, E_prev};
        double fx = E_prev;
        int its = 0;
        try {
          its = solver.minimize(tr, x, fx);
        } catch (const std::exception&) {
          its = param.max_iterations;  // line search gave up: keep the best point seen
        }
        if (tr.best_f <= fx || !std::isfinite(fx)) {
          x = tr.best;
          fx = tr.best_f;
        }
        rep.iterations += its;
        ++rep.outer_iterations;
        energy.set_x(x);
        const double E = fx;
        dmin = energy.min_det();
        const double sigma = (std::max)(1.0 - E / E_prev, 0.1);
        const double mu = (1.0 - sigma) * internal::hex_geometry::untangle_chi(dmin, energy.eps);
        if (dmin < mu)
          energy.eps = 2.0 * std::sqrt(mu * (mu - dmin));
        else
          energy.eps = 1e-10;
        if (dmin <= 0 && opt.eps_restart_period > 0 && (outer + 1) % opt.eps_restart_period == 0)
          energy.eps = std::sqrt(1e-12 + 0.04 * dmin * dmin);  // the initial rule, from where we are now
        if (progress.due()) {
          write_work(x);
          progress.say("  untangling: pass %d, %zu of %zu hexes inverted, %.0f s\n", outer + 1,
                       internal::hex_geometry::sj_stats(work, T).inverted, work.hexes.size(), progress.elapsed());
        }
        if (dmin > 0 && std::abs(E_prev - E) <= opt.energy_tolerance * std::abs(E)) break;
      }
      write_work(x);
    }
    rep.evaluations = energy.evaluations;
    rep.seconds_lbfgs = std::chrono::duration<double>(Clock::now() - t1).count();
    untangled = dmin > 0;
  }

  // ---- global quality optimisation, when nothing is inverted
  double worst_threshold = opt.worst_threshold;
  if (opt.optimize_quality) {
    const auto tq = Clock::now();
    if (opt.progress && untangled && rep.seconds_lbfgs >= opt.progress_interval_seconds)
      opt.progress("  untangling: no hex inverted; optimising the scaled Jacobians\n");
    Quality_optimize_options qo = opt.quality;
    qo.threads = T;
    if (!qo.progress) {
      qo.progress = opt.progress;
      qo.progress_interval_seconds = opt.progress_interval_seconds;
    }
    const Quality_optimize_report qr = optimize_quality(work, qo);
    rep.quality_improved = qr.chosen_stage >= 0;
    if (rep.quality_improved) worst_threshold = (std::min)(worst_threshold, qo.target_min);
    rep.seconds_quality = std::chrono::duration<double>(Clock::now() - tq).count();
  }

  // ---- final pass on the worst hexes
  const auto t2 = Clock::now();
  if (opt.worst_passes > 0) {
    internal::hex_geometry::Node_hex_adjacency adj = internal::hex_geometry::make_node_hex_adjacency(work);
    rep.worst_pass_moves = internal::hex_geometry::optimize_worst_hexes(work, adj, opt.worst_passes, worst_threshold,
                                                          opt.worst_max_hexes, opt.worst_node_steps, T);
  }
  rep.seconds_worst_pass = std::chrono::duration<double>(Clock::now() - t2).count();

  // ---- write back the free nodes only, in the input frame
  std::vector<Point_3d> saved;
  if (opt.never_worse) {
    saved.reserve(node_of_var.size());
    for (int v : node_of_var) saved.push_back(mesh.points[static_cast<std::size_t>(v)]);
  }
  for (int v : node_of_var) {
    const std::size_t u = static_cast<std::size_t>(v);
    mesh.points[u] = frame.to_input(work.points[u]);
  }
  internal::hex_geometry::Sj_stats after = internal::hex_geometry::sj_stats(mesh, T);
  if (opt.never_worse && (after.inverted > before.inverted ||
                          (after.inverted == before.inverted && after.min < before.min))) {
    for (std::size_t k = 0; k < node_of_var.size(); ++k) mesh.points[static_cast<std::size_t>(node_of_var[k])] = saved[k];
    after = before;
    rep.reverted = true;
    rep.message = "result worse than the input; input positions kept";
  }
  rep.sj_min_after = after.min;
  rep.sj_mean_after = after.mean;
  rep.inverted_after = after.inverted;
  if (rep.message.empty())
    rep.message = after.inverted == 0 ? "no inverted hex" : "some hexes are still inverted";
  return call.finish();
}

/// \ingroup PkgWhiskerWeavingRef
/// `untangle()` restricted to a neighbourhood of the hexes `hexes`: the
/// hexes within `rings` node rings of them (a hex is one ring further when
/// it shares a node with the region) form a submesh whose free nodes are the
/// interior nodes of `mesh` that no hex outside the region uses; every other
/// node stays where it is. For a few hexes left inverted in a large mesh
/// (after a global `untangle()`, or around a pillow just inserted) it costs
/// the size of the region instead of the mesh.
///
/// The report's qualities and counts are those of the region's hexes (the
/// rest of the mesh does not change). Hex indices out of range are ignored;
/// an empty `hexes` does nothing.
inline Untangle_report untangle_near(Hex_mesh& mesh, const std::vector<int>& hexes, int rings,
                                     const Untangle_options& options = {}) {
  const std::size_t H = mesh.hexes.size(), N = mesh.points.size();
  Untangle_report none;
  if (!internal::hex_geometry::indices_valid(mesh)) {
    none.message = internal::hex_geometry::message_bad_indices;
    return none;
  }
  std::vector<char> in(H, 0);
  std::vector<std::size_t> frontier;
  for (int h : hexes)
    if (h >= 0 && static_cast<std::size_t>(h) < H && !in[static_cast<std::size_t>(h)]) {
      in[static_cast<std::size_t>(h)] = 1;
      frontier.push_back(static_cast<std::size_t>(h));
    }
  if (frontier.empty()) {
    none.message = "no hex to untangle around";
    return none;
  }
  const internal::hex_geometry::Node_hex_adjacency adj = internal::hex_geometry::make_node_hex_adjacency(mesh);
  for (int r = 0; r < rings && !frontier.empty(); ++r) {
    std::vector<std::size_t> next;
    for (std::size_t h : frontier)
      for (int v : mesh.hexes[h])
        for (std::size_t k = adj.begin(static_cast<std::size_t>(v)); k < adj.end(static_cast<std::size_t>(v)); ++k) {
          const std::size_t o = static_cast<std::size_t>(adj.hexes[k]);
          if (!in[o]) {
            in[o] = 1;
            next.push_back(o);
          }
        }
    frontier.swap(next);
  }
  // the submesh: its nodes are fixed when on the surface or used outside the region
  Hex_mesh sub;
  std::vector<int> local(N, -1), global;
  for (std::size_t h = 0; h < H; ++h) {
    if (!in[h]) continue;
    std::array<int, 8> q;
    for (int c = 0; c < 8; ++c) {
      const std::size_t v = static_cast<std::size_t>(mesh.hexes[h][static_cast<std::size_t>(c)]);
      if (local[v] < 0) {
        local[v] = static_cast<int>(global.size());
        global.push_back(static_cast<int>(v));
        sub.points.push_back(mesh.points[v]);
      }
      q[static_cast<std::size_t>(c)] = local[v];
    }
    sub.hexes.push_back(q);
  }
  sub.on_surface.assign(global.size(), 0);
  for (std::size_t i = 0; i < global.size(); ++i) {
    const std::size_t v = static_cast<std::size_t>(global[i]);
    bool fixed = mesh.is_surface_node(v);
    for (std::size_t k = adj.begin(v); k < adj.end(v) && !fixed; ++k)
      fixed = !in[static_cast<std::size_t>(adj.hexes[k])];
    sub.on_surface[i] = fixed ? 1 : 0;
  }
  // progress lines of the region say so
  Untangle_options region_options = options;
  if (options.progress) {
    const std::string tag = "  [region of " + std::to_string(sub.hexes.size()) + " hexes] ";
    region_options.progress = [&options, tag](const std::string& line) {
      const std::size_t text = line.find_first_not_of(' ');
      options.progress(tag + (text == std::string::npos ? line : line.substr(text)));
    };
  }
  Untangle_report rep = untangle(sub, region_options);
  for (std::size_t i = 0; i < global.size(); ++i)
    if (!sub.on_surface[i]) mesh.points[static_cast<std::size_t>(global[i])] = sub.points[i];
  return rep;
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
