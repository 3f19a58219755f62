// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_OPTIMIZE_QUALITY_H
#define CGAL_WHISKER_WEAVING_OPTIMIZE_QUALITY_H

/// \file optimize_quality.h
/// Global shape optimisation of the interior nodes of a valid hex mesh, aimed
/// at the scaled Jacobian: L-BFGS on a barrier energy built from the 9
/// normalised Jacobian determinants of every hex (Verdict's 8 corners and
/// centre). Surface nodes never move; the result never has an inverted hex
/// and never a lower minimum scaled Jacobian than the input.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/internal/hex_geometry.h>
#include <CGAL/Whisker_weaving/internal/progress.h>
#include <CGAL/Whisker_weaving/internal/simd.h>
#include <CGAL/Whisker_weaving/quality.h>

#include <Eigen/Core>
#include <LBFGS.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {

/// \ingroup PkgWhiskerWeavingRef
/// Parameters of `optimize_quality()`.
struct Quality_optimize_options {
  /// exponent of the soft minimum over the 9 normalised determinants of a
  /// hex: \f$M_h = (\sum_k n_k^{-q})^{1/q}\f$ (about 1 / scaled Jacobian)
  double soft_min_exponent = 16.0;
  /// scaled Jacobian the minimum should reach: hexes whose soft minimum is
  /// below it are penalised in the second stage, and candidates reaching it
  /// are preferred (see `optimize_quality()`)
  double target_min = 0.25;
  /// weights of the penalty \f$c\,(M_h - 1/\tau)_+^3\f$ of the stages after
  /// the first (\f$\tau\f$ = `target_min`); one stage per weight
  std::vector<double> penalty_weights = {10.0, 1.0, 100.0};
  /// weight \f$\beta\f$ of the corner condition numbers in the energy of a
  /// hex, \f$\beta \cdot \frac18 \sum_k \kappa_k\f$ with \f$\kappa_k =
  /// |A_k|_F\,|A_k^{-1}|_F / 3\f$ of corner k's edge matrix \f$A_k\f$
  /// (Verdict's hex condition is their maximum). The scaled Jacobian is
  /// blind to edge lengths: without this term the optimisation may shrink
  /// an edge to nothing (edge-length ratios of 1e-7 were measured) to free
  /// the directions at its ends. 0: the scaled-Jacobian energy alone
  double condition_weight = 0.1;
  /// maximal number of L-BFGS iterations of one stage
  int max_iterations = 1000;
  /// the penalty stages (after the first) move only the free nodes within
  /// this many rings of hexes (through shared nodes) around the hexes whose
  /// scaled Jacobian is below 1.2 `target_min` (the penalty is zero on the
  /// others, whose mean term the first stage has already minimised); a
  /// stage with no such hex is skipped. 0: every stage moves every free node
  int penalty_rings = 3;
  /// an L-BFGS stage stops when the energy decreases by less than this
  /// relative amount in one iteration (3e-7 was 15-25 % faster on five
  /// held-out parts, but it changed which padding attempt is kept on two
  /// others, whose mean scaled Jacobian fell by 0.025 and 0.033)
  double delta = 1e-7;
  /// worker threads for the energy/gradient (<= 0: all hardware threads)
  int threads = 0;
  /// receives progress lines while the call runs (empty: silent): during a
  /// stage, the energy evaluations so far; after it, the minimum and mean
  /// scaled Jacobian it reached. At most one line per
  /// `progress_interval_seconds`, none in the first interval
  std::function<void(const std::string&)> progress;
  /// see `progress`
  double progress_interval_seconds = 1.0;
};

/// \ingroup PkgWhiskerWeavingRef
/// What `optimize_quality()` did.
struct Quality_optimize_report : Quality_change {
  int iterations = 0;         ///< L-BFGS iterations over all stages
  std::size_t evaluations = 0;  ///< energy/gradient evaluations
  /// index of the stage whose result was kept (0: mean stage, 1..: penalty
  /// stages), -1 when the input was kept
  int chosen_stage = -1;
  double seconds = 0;  ///< wall-clock time of the call
  std::string message;  ///< human readable summary (e.g. why nothing was done)
};

namespace internal {
namespace hex_geometry {

/// Normalised determinant \f$n = \det(a,b,c)/(|a||b||c|)\f$ of a frame and
/// its gradient with respect to a, b, c; false when not positive.
inline bool qo_frame(const double* a, const double* b, const double* c, double& nd, double* ga, double* gb,
                     double* gc) {
  const double bc[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
  const double ca[3] = {c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2], c[0] * a[1] - c[1] * a[0]};
  const double ab[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double D = a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
  const double la2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const double lb2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const double lc2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  const double L = std::sqrt(la2 * lb2 * lc2);
  if (!(L > 0) || !(D > 1e-12 * L)) return false;
  // reciprocals once, products after (divisions were most of the kernel's time)
  const double iL = 1.0 / L, ia = 1.0 / la2, ib = 1.0 / lb2, ic = 1.0 / lc2;
  nd = D * iL;
  for (int k = 0; k < 3; ++k) {
    ga[k] = bc[k] * iL - nd * a[k] * ia;
    gb[k] = ca[k] * iL - nd * b[k] * ib;
    gc[k] = ab[k] * iL - nd * c[k] * ic;
  }
  return true;
}

/// The centre frame of a hex (its principal axes, as in Verdict): axis j is
/// the sum of the 4 edges from the nodes `qo_centre_minus[j]` to the nodes
/// `qo_centre_plus[j]`.
inline constexpr int qo_centre_plus[3][4] = {{1, 2, 5, 6}, {2, 3, 6, 7}, {4, 5, 6, 7}};
/// see `qo_centre_plus`
inline constexpr int qo_centre_minus[3][4] = {{0, 3, 4, 7}, {0, 1, 4, 5}, {0, 1, 2, 3}};

/// the 3 centre-frame axes of the hex q
inline void qo_centre_axes(const double q[8][3], double x[3][3]) {
  for (int j = 0; j < 3; ++j)
    for (int a = 0; a < 3; ++a) {
      x[j][a] = 0;
      for (int i = 0; i < 4; ++i) x[j][a] += q[qo_centre_plus[j][i]][a] - q[qo_centre_minus[j][i]][a];
    }
}

/// The energy of a hex from its 9 normalised determinants `nd` (8 corners,
/// then the centre), \f$M + c\,(M - M_0)_+^3\f$ with the soft minimum
/// \f$M = (\sum_k n_k^{-q})^{1/q}\f$, and its derivatives `w[k]` = dE/dn_k;
/// then adds the gradient to gq, with `corner_grad(k, j, a)` the derivative of
/// corner k's determinant with respect to its edge j (component a) and
/// `centre_grad[j][a]` that of the centre one with respect to axis j.
/// \f$r^q\f$ and \f$S^{1/q}\f$ of the soft minimum: by repeated squaring and
/// square roots when q is a power of two up to 64 (the defaults 8 and 16;
/// `std::pow` was 15 % of a run), by `std::pow` otherwise
inline int qo_power_of_two_steps(double qexp) {
  for (int s = 1, n = 2; s <= 6; ++s, n *= 2)
    if (qexp == n) return s;
  return 0;
}
/// see `qo_power_of_two_steps()`
inline double qo_pow_q(double r, double qexp, int steps) {
  if (steps == 0) return std::pow(r, qexp);
  for (int i = 0; i < steps; ++i) r *= r;
  return r;
}
/// see `qo_power_of_two_steps()`
inline double qo_root_q(double S, double qexp, int steps) {
  if (steps == 0) return std::pow(S, 1.0 / qexp);
  for (int i = 0; i < steps; ++i) S = std::sqrt(S);
  return S;
}

/// Adds `w8` times the centre determinant's derivatives `centre_grad` (edge
/// j, component a) to the corners' gradients `gq`: each centre edge is the
/// sum of four corners minus four others (`qo_centre_plus`, `qo_centre_minus`)
inline void qo_add_centre_gradient(double w8, const double centre_grad[3][3], double gq[8][3]) {
  for (int j = 0; j < 3; ++j)
    for (int a = 0; a < 3; ++a) {
      const double g = w8 * centre_grad[j][a];
      for (int i = 0; i < 4; ++i) {
        gq[qo_centre_plus[j][i]][a] += g;
        gq[qo_centre_minus[j][i]][a] -= g;
      }
    }
}

template <class CornerGrad>
inline double qo_soft_min_energy(const double nd[9], double qexp, double c, double M0, const CornerGrad& corner_grad,
                                 const double centre_grad[3][3], double gq[8][3]) {
  const auto& F = hex_corner_frames();
  double mn = nd[0];
  for (int k = 1; k < 9; ++k) mn = (std::min)(mn, nd[k]);
  double S = 0, t[9];
  const int steps = qo_power_of_two_steps(qexp);
  for (int k = 0; k < 9; ++k) {
    t[k] = qo_pow_q(mn / nd[k], qexp, steps);
    S += t[k];
  }
  const double M = qo_root_q(S, qexp, steps) / mn;
  const double ex = M - M0;
  const bool pen = c > 0 && ex > 0;
  const double E = M + (pen ? c * ex * ex * ex : 0.0);
  const double dE = 1.0 + (pen ? 3.0 * c * ex * ex : 0.0);
  double w[9];
  for (int k = 0; k < 9; ++k) w[k] = -dE * M * t[k] / (S * nd[k]);  // dE/dn_k
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    for (int a = 0; a < 3; ++a) {
      const double g1 = w[k] * corner_grad(k, 0, a), g2 = w[k] * corner_grad(k, 1, a),
                   g3 = w[k] * corner_grad(k, 2, a);
      gq[F[k][1]][a] += g1;
      gq[F[k][2]][a] += g2;
      gq[F[k][3]][a] += g3;
      gq[o][a] -= g1 + g2 + g3;
    }
  }
  qo_add_centre_gradient(w[8], centre_grad, gq);
  return E;
}

/// `qo_soft_min_energy()` with the 8 corner determinants `ndc` and their
/// derivatives `Ga[j][i]` (edge j, component i) in SIMD lanes, `nd8` and
/// `centre_grad` those of the centre: the same IEEE operations in the same
/// order (bit-identical; the sums over k and the gradient additions stay in
/// their order), with the quotients and powers in lanes and the minimum and
/// the sum in registers (the scalar loops' dependency chains went through
/// memory: a fifth of `qo_hex_lanes()`' time, perf).
inline double qo_soft_min_energy_lanes(const Eigen::Array<double, 8, 1>& ndc, double nd8, double qexp, double c,
                                       double M0, const Eigen::Array<double, 8, 1> (&Ga)[3][3],
                                       const double centre_grad[3][3], double gq[8][3]) {
  using A8 = Eigen::Array<double, 8, 1>;
  const auto& F = hex_corner_frames();
  double mn = ndc[0];
  for (int k = 1; k < 8; ++k) mn = ndc[k] < mn ? ndc[k] : mn;  // (std::min)(mn, nd[k])
  mn = nd8 < mn ? nd8 : mn;
  const int steps = qo_power_of_two_steps(qexp);
  A8 t = mn / ndc;
  double t8 = mn / nd8;
  if (steps == 0) {
    for (int k = 0; k < 8; ++k) t[k] = std::pow(t[k], qexp);
    t8 = std::pow(t8, qexp);
  } else {
    for (int i = 0; i < steps; ++i) {
      t = t * t;
      t8 *= t8;
    }
  }
  double S = 0;
  for (int k = 0; k < 8; ++k) S += t[k];
  S += t8;
  const double M = qo_root_q(S, qexp, steps) / mn;
  const double ex = M - M0;
  const bool pen = c > 0 && ex > 0;
  const double E = M + (pen ? c * ex * ex * ex : 0.0);
  const double dE = 1.0 + (pen ? 3.0 * c * ex * ex : 0.0);
  const double kw = -dE * M;
  const A8 w = kw * t / (S * ndc);  // dE/dn_k
  const double w8 = kw * t8 / (S * nd8);
  A8 P[3][3];
  for (int j = 0; j < 3; ++j)
    for (int a = 0; a < 3; ++a) P[j][a] = w * Ga[j][a];
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    for (int a = 0; a < 3; ++a) {
      const double g1 = P[0][a][k], g2 = P[1][a][k], g3 = P[2][a][k];
      gq[F[k][1]][a] += g1;
      gq[F[k][2]][a] += g2;
      gq[F[k][3]][a] += g3;
      gq[o][a] -= g1 + g2 + g3;
    }
  }
  qo_add_centre_gradient(w8, centre_grad, gq);
  return E;
}

/// Energy of one hex, \f$M + c\,(M - M_0)_+^3\f$ with the soft minimum
/// \f$M = (\sum_k n_k^{-q})^{1/q}\f$ over the 9 normalised determinants;
/// adds its gradient to gq. Returns false when a determinant is not positive.
/// The energy uses `qo_hex_lanes()`, the same computation with the corners in
/// SIMD lanes; this is its reference (the tests check they agree bit for bit).
inline bool qo_hex(const double q[8][3], double qexp, double c, double M0, double& E, double gq[8][3]) {
  const auto& F = hex_corner_frames();
  double nd[9], G[9][3][3];
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    double e1[3], e2[3], e3[3];
    for (int a = 0; a < 3; ++a) {
      e1[a] = q[F[k][1]][a] - q[o][a];
      e2[a] = q[F[k][2]][a] - q[o][a];
      e3[a] = q[F[k][3]][a] - q[o][a];
    }
    if (!qo_frame(e1, e2, e3, nd[k], G[k][0], G[k][1], G[k][2])) return false;
  }
  double x[3][3];
  qo_centre_axes(q, x);
  if (!qo_frame(x[0], x[1], x[2], nd[8], G[8][0], G[8][1], G[8][2])) return false;
  E = qo_soft_min_energy(
      nd, qexp, c, M0, [&](int k, int j, int a) { return G[k][j][a]; }, G[8], gq);
  return true;
}

/// `qo_hex()` with the 8 corner frames computed together as Eigen arrays
/// (SIMD lanes; the divisions of `qo_frame()` dominated the scalar loop).
/// Bit-identical to `qo_hex()`: the same IEEE operations in the same order
/// (the tests check it); the centre frame, the powers and the sums stay
/// scalar. Returns false, with gq untouched, when a determinant is not positive.
/// With `w_condition > 0` it also adds `qo_condition_term(q, w_condition)`,
/// computed in the same lanes from the same edges, cross products and
/// determinants, bit-identical to calling that function after this one (the
/// tests check it): the two terms were 63 % of a run's time, the condition
/// term alone 35 % (perf, a 4.8k-hex part).
#if defined(__GNUC__)
__attribute__((flatten))
#endif
inline bool qo_hex_lanes(const double q[8][3], double qexp, double c, double M0, double& E, double gq[8][3],
                         double w_condition = 0) {
  using A8 = Eigen::Array<double, 8, 1>;
  const auto& F = hex_corner_frames();
  A8 a[3], b[3], cc[3];
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    for (int i = 0; i < 3; ++i) {
      a[i][k] = q[F[k][1]][i] - q[o][i];
      b[i][k] = q[F[k][2]][i] - q[o][i];
      cc[i][k] = q[F[k][3]][i] - q[o][i];
    }
  }
  // qo_frame() on the 8 lanes
  const A8 bc[3] = {b[1] * cc[2] - b[2] * cc[1], b[2] * cc[0] - b[0] * cc[2], b[0] * cc[1] - b[1] * cc[0]};
  const A8 ca[3] = {cc[1] * a[2] - cc[2] * a[1], cc[2] * a[0] - cc[0] * a[2], cc[0] * a[1] - cc[1] * a[0]};
  const A8 ab[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const A8 D = a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
  const A8 la2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const A8 lb2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const A8 lc2 = cc[0] * cc[0] + cc[1] * cc[1] + cc[2] * cc[2];
  const A8 L = (la2 * lb2 * lc2).sqrt();
  if (!((L > 0.0) && (D > 1e-12 * L)).all()) return false;  // also when L or D is NaN
  const A8 iL = 1.0 / L, ia = 1.0 / la2, ib = 1.0 / lb2, ic = 1.0 / lc2;
  const A8 ndc = D * iL;
  A8 Ga[3][3];  // Ga[j][i][k]: derivative of corner k's determinant w.r.t. its edge j, component i
  for (int i = 0; i < 3; ++i) {
    Ga[0][i] = bc[i] * iL - ndc * a[i] * ia;
    Ga[1][i] = ca[i] * iL - ndc * b[i] * ib;
    Ga[2][i] = ab[i] * iL - ndc * cc[i] * ic;
  }
  double x[3][3];
  qo_centre_axes(q, x);
  double nd8, G8[3][3];
  if (!qo_frame(x[0], x[1], x[2], nd8, G8[0], G8[1], G8[2])) return false;
  E = qo_soft_min_energy_lanes(ndc, nd8, qexp, c, M0, Ga, G8, gq);
  if (!(w_condition > 0)) return true;
  // qo_condition_term() on the 8 lanes, from the same edges, cross products
  // and determinants (c23 = bc, c31 = ca, c12 = ab, n_j = the squared lengths)
  const A8 d12 = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const A8 d23 = b[0] * cc[0] + b[1] * cc[1] + b[2] * cc[2];
  const A8 d31 = cc[0] * a[0] + cc[1] * a[1] + cc[2] * a[2];
  const A8 Fr = la2 + lb2 + lc2;
  const A8 G = (bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2]) + (ca[0] * ca[0] + ca[1] * ca[1] + ca[2] * ca[2]) +
               (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]);
  if (!((D > 0.0) && (Fr > 0.0) && (G > 0.0)).all()) return false;
  const A8 iD = 1.0 / D, iF = 1.0 / Fr, iG = 1.0 / G;
  const A8 kappa = (Fr * G).sqrt() * iD * (1.0 / 3);
  const A8 sw = w_condition * kappa;
  A8 g1[3], g2[3], g3[3];
  for (int i = 0; i < 3; ++i) {
    const A8 dG1 = (lc2 + lb2) * a[i] - d31 * cc[i] - d12 * b[i];  // half of dG/de1
    const A8 dG2 = (la2 + lc2) * b[i] - d12 * a[i] - d23 * cc[i];
    const A8 dG3 = (lb2 + la2) * cc[i] - d23 * b[i] - d31 * a[i];
    g1[i] = sw * (a[i] * iF + dG1 * iG - bc[i] * iD);
    g2[i] = sw * (b[i] * iF + dG2 * iG - ca[i] * iD);
    g3[i] = sw * (cc[i] * iF + dG3 * iG - ab[i] * iD);
  }
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    sum += kappa[k];
    const int o = F[k][0];
    for (int i = 0; i < 3; ++i) {
      gq[F[k][1]][i] += g1[i][k];
      gq[F[k][2]][i] += g2[i][k];
      gq[F[k][3]][i] += g3[i][k];
      gq[o][i] -= g1[i][k] + g2[i][k] + g3[i][k];
    }
  }
  E += w_condition * sum;
  return true;
}

#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
/// `qo_hex_lanes()` compiled for AVX2 (4 doubles per register instead of
/// SSE2's 2: it was half of a run's time, perf), chosen at run time by
/// `Quality_energy` when `has_avx2()`. Bit-identical to `qo_hex_lanes()`
/// (hence to `qo_hex()` and, with `w_condition > 0`, to
/// `qo_condition_term()` after it): the same IEEE operations in the same
/// order per lane, no FMA, the same early returns (also on NaN), and the
/// minimum, the sums over the corners and the gradient additions in the same
/// serial order, from the lanes stored to memory (the tests check it). The
/// centre frame, the powers by `std::pow` (when the exponent is not a power
/// of two) and the roots stay scalar, as there.
__attribute__((target("avx2"), flatten)) inline bool qo_hex_lanes_avx2(const double q[8][3], double qexp, double c,
                                                                       double M0, double& E, double gq[8][3],
                                                                       double w_condition = 0) {
  using simd::V8;
  const auto& F = hex_corner_frames();
  // the corners' edges, lane k = corner k: the same subtractions as qo_hex_lanes(), done in the lanes
  double o8[3][8], a8[3][8], b8[3][8], c8[3][8];
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 3; ++i) {
      o8[i][k] = q[F[k][0]][i];
      a8[i][k] = q[F[k][1]][i];
      b8[i][k] = q[F[k][2]][i];
      c8[i][k] = q[F[k][3]][i];
    }
  V8 a[3], b[3], cc[3];
  for (int i = 0; i < 3; ++i) {
    const V8 o = simd::load(o8[i]);
    a[i] = simd::load(a8[i]) - o;
    b[i] = simd::load(b8[i]) - o;
    cc[i] = simd::load(c8[i]) - o;
  }
  // qo_frame() on the 8 lanes
  const V8 bc[3] = {b[1] * cc[2] - b[2] * cc[1], b[2] * cc[0] - b[0] * cc[2], b[0] * cc[1] - b[1] * cc[0]};
  const V8 ca[3] = {cc[1] * a[2] - cc[2] * a[1], cc[2] * a[0] - cc[0] * a[2], cc[0] * a[1] - cc[1] * a[0]};
  const V8 ab[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const V8 D = a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
  const V8 la2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  const V8 lb2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
  const V8 lc2 = cc[0] * cc[0] + cc[1] * cc[1] + cc[2] * cc[2];
  const V8 L = simd::sqrt(la2 * lb2 * lc2);
  const V8 zero = simd::broadcast(0.0);
  if (!simd::all(simd::both(simd::greater(L, zero), simd::greater(D, 1e-12 * L)))) return false;  // also NaN
  const V8 iL = 1.0 / L, ia = 1.0 / la2, ib = 1.0 / lb2, ic = 1.0 / lc2;
  const V8 ndc = D * iL;
  V8 Ga[3][3];  // Ga[j][i]: derivative of the corners' determinants w.r.t. their edge j, component i
  for (int i = 0; i < 3; ++i) {
    Ga[0][i] = bc[i] * iL - ndc * a[i] * ia;
    Ga[1][i] = ca[i] * iL - ndc * b[i] * ib;
    Ga[2][i] = ab[i] * iL - ndc * cc[i] * ic;
  }
  double x[3][3];
  qo_centre_axes(q, x);
  double nd8, G8[3][3];
  if (!qo_frame(x[0], x[1], x[2], nd8, G8[0], G8[1], G8[2])) return false;
  // qo_soft_min_energy_lanes()
  double nd[8];
  simd::store(ndc, nd);
  double mn = nd[0];
  for (int k = 1; k < 8; ++k) mn = nd[k] < mn ? nd[k] : mn;
  mn = nd8 < mn ? nd8 : mn;
  const int steps = qo_power_of_two_steps(qexp);
  V8 t = mn / ndc;
  double t8 = mn / nd8;
  double tk[8];
  if (steps == 0) {
    simd::store(t, tk);
    for (int k = 0; k < 8; ++k) tk[k] = std::pow(tk[k], qexp);
    t = simd::load(tk);
    t8 = std::pow(t8, qexp);
  } else {
    for (int i = 0; i < steps; ++i) {
      t = t * t;
      t8 *= t8;
    }
    simd::store(t, tk);
  }
  double S = 0;
  for (int k = 0; k < 8; ++k) S += tk[k];
  S += t8;
  const double M = qo_root_q(S, qexp, steps) / mn;
  const double ex = M - M0;
  const bool pen = c > 0 && ex > 0;
  E = M + (pen ? c * ex * ex * ex : 0.0);
  const double dE = 1.0 + (pen ? 3.0 * c * ex * ex : 0.0);
  const double kw = -dE * M;
  const V8 w = kw * t / (S * ndc);  // dE/dn_k
  const double w8 = kw * t8 / (S * nd8);
  double P[3][3][8];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) simd::store(w * Ga[j][i], P[j][i]);
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    for (int i = 0; i < 3; ++i) {
      const double g1 = P[0][i][k], g2 = P[1][i][k], g3 = P[2][i][k];
      gq[F[k][1]][i] += g1;
      gq[F[k][2]][i] += g2;
      gq[F[k][3]][i] += g3;
      gq[o][i] -= g1 + g2 + g3;
    }
  }
  qo_add_centre_gradient(w8, G8, gq);
  if (!(w_condition > 0)) return true;
  // qo_condition_term() on the 8 lanes, as in qo_hex_lanes()
  const V8 d12 = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const V8 d23 = b[0] * cc[0] + b[1] * cc[1] + b[2] * cc[2];
  const V8 d31 = cc[0] * a[0] + cc[1] * a[1] + cc[2] * a[2];
  const V8 Fr = la2 + lb2 + lc2;
  const V8 G = (bc[0] * bc[0] + bc[1] * bc[1] + bc[2] * bc[2]) + (ca[0] * ca[0] + ca[1] * ca[1] + ca[2] * ca[2]) +
               (ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]);
  if (!simd::all(simd::both(simd::both(simd::greater(D, zero), simd::greater(Fr, zero)), simd::greater(G, zero))))
    return false;
  const V8 iD = 1.0 / D, iF = 1.0 / Fr, iG = 1.0 / G;
  const V8 kappa = simd::sqrt(Fr * G) * iD * (1.0 / 3);
  const V8 sw = w_condition * kappa;
  double g1[3][8], g2[3][8], g3[3][8];
  for (int i = 0; i < 3; ++i) {
    const V8 dG1 = (lc2 + lb2) * a[i] - d31 * cc[i] - d12 * b[i];  // half of dG/de1
    const V8 dG2 = (la2 + lc2) * b[i] - d12 * a[i] - d23 * cc[i];
    const V8 dG3 = (lb2 + la2) * cc[i] - d23 * b[i] - d31 * a[i];
    simd::store(sw * (a[i] * iF + dG1 * iG - bc[i] * iD), g1[i]);
    simd::store(sw * (b[i] * iF + dG2 * iG - ca[i] * iD), g2[i]);
    simd::store(sw * (cc[i] * iF + dG3 * iG - ab[i] * iD), g3[i]);
  }
  double kap[8];
  simd::store(kappa, kap);
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    sum += kap[k];
    const int o = F[k][0];
    for (int i = 0; i < 3; ++i) {
      gq[F[k][1]][i] += g1[i][k];
      gq[F[k][2]][i] += g2[i][k];
      gq[F[k][3]][i] += g3[i][k];
      gq[o][i] -= g1[i][k] + g2[i][k] + g3[i][k];
    }
  }
  E += w_condition * sum;
  return true;
}
#endif  // CGAL_WHISKER_WEAVING_AVX2_KERNELS

/// Adds \f$w\,\sum_k \kappa_k\f$ over the 8 corners of the hex q to E and its
/// gradient to gq, with \f$\kappa_k = |A_k|_F\,|A_k^{-1}|_F / 3\f$ the
/// condition number of corner k's edge matrix \f$A_k = (e_1, e_2, e_3)\f$:
/// \f$\kappa = \sqrt{F\,G}/(3D)\f$ with \f$F = \sum |e_i|^2\f$,
/// \f$G = \sum |e_i \times e_j|^2\f$ (the adjugate's Frobenius norm) and
/// \f$D = \det A\f$. Returns false when a corner determinant is not positive.
inline bool qo_condition_term(const double q[8][3], double w, double& E, double gq[8][3]) {
  const auto& F = hex_corner_frames();
  auto dot = [](const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  auto cross = [](const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    const int o = F[k][0];
    double e[3][3];
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a) e[j][a] = q[F[k][j + 1]][a] - q[o][a];
    double c23[3], c31[3], c12[3];
    cross(e[1], e[2], c23);
    cross(e[2], e[0], c31);
    cross(e[0], e[1], c12);
    const double D = dot(e[0], c23);
    const double n1 = dot(e[0], e[0]), n2 = dot(e[1], e[1]), n3 = dot(e[2], e[2]);
    const double d12 = dot(e[0], e[1]), d23 = dot(e[1], e[2]), d31 = dot(e[2], e[0]);
    const double Fr = n1 + n2 + n3, G = dot(c23, c23) + dot(c31, c31) + dot(c12, c12);
    if (!(D > 0) || !(Fr > 0) || !(G > 0)) return false;  // also NaN
    const double iD = 1.0 / D, iF = 1.0 / Fr, iG = 1.0 / G;
    const double kappa = std::sqrt(Fr * G) * iD * (1.0 / 3);
    sum += kappa;
    // d kappa / d e_j = kappa (dF/(2F) + dG/(2G) - dD/D)
    const double s = w * kappa;
    for (int a = 0; a < 3; ++a) {
      const double dG1 = (n3 + n2) * e[0][a] - d31 * e[2][a] - d12 * e[1][a];  // half of dG/de1
      const double dG2 = (n1 + n3) * e[1][a] - d12 * e[0][a] - d23 * e[2][a];
      const double dG3 = (n2 + n1) * e[2][a] - d23 * e[1][a] - d31 * e[0][a];
      const double g1 = s * (e[0][a] * iF + dG1 * iG - c23[a] * iD);
      const double g2 = s * (e[1][a] * iF + dG2 * iG - c31[a] * iD);
      const double g3 = s * (e[2][a] * iF + dG3 * iG - c12[a] * iD);
      gq[F[k][1]][a] += g1;
      gq[F[k][2]][a] += g2;
      gq[F[k][3]][a] += g3;
      gq[o][a] -= g1 + g2 + g3;
    }
  }
  E += w * sum;
  return true;
}

/// The global energy over the hexes with a free node; +infinity as soon as
/// a determinant is not positive (a barrier: the line search backs off).
class Quality_energy : public Free_node_hexes {
 public:
  Quality_energy(const std::vector<Point_3d>& points, const std::vector<std::array<int, 8>>& hexes,
                 const std::vector<int>& var_of_node, const std::vector<int>& node_of_var, int nthreads)
      : Free_node_hexes(points, hexes, var_of_node, node_of_var, nthreads) {}

  double qexp = 8;            ///< soft-min exponent
  double penalty = 0;         ///< penalty weight c
  double penalty_from = 4;    ///< M_0 = 1 / target
  double condition_weight = 0;  ///< beta: weight of the mean corner condition number
  std::size_t evaluations = 0;  ///< energy/gradient evaluations
  /// the hexes go through `qo_hex_lanes_avx2()` (true, the default on a CPU with AVX2:
  /// `has_avx2()`; ignored on one without) or `qo_hex_lanes()` (false); both give the
  /// same doubles, so this changes only the speed (the tests compare the two)
  bool use_avx2 = has_avx2();

  /// energy (and gradient) at x
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    ++evaluations;
    set_x(x);
    double E = 0;
    const double wc = condition_weight > 0 ? condition_weight / 8 : 0;
    bool valid;
    // the kernel is chosen once per evaluation, not per hex
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
    if (use_avx2 && has_avx2())
      valid = sum_over_hexes(
          [&](const double q[8][3], double gq[8][3], double& sum) {
            double Eh = 0;
            if (!qo_hex_lanes_avx2(q, qexp, penalty, penalty_from, Eh, gq, wc)) return false;
            sum += Eh;
            return true;
          },
          E);
    else
#endif
      valid = sum_over_hexes(
          [&](const double q[8][3], double gq[8][3], double& sum) {
            double Eh = 0;
            if (!qo_hex_lanes(q, qexp, penalty, penalty_from, Eh, gq, wc)) return false;
            sum += Eh;
            return true;
          },
          E);
    if (!valid) {
      grad.setZero();
      return std::numeric_limits<double>::infinity();
    }
    gather_gradient(grad);
    return std::isfinite(E) ? E : std::numeric_limits<double>::infinity();
  }
};

/// L-BFGS settings of `optimize_quality()` and `untangle()`: stop on the
/// relative energy decrease over one iteration (`delta`) or at
/// `max_iterations`, not on the gradient norm (`epsilon` is only a floor).
/// LBFGSSolver keeps a reference to its parameters: keep the result alive.
inline LBFGSpp::LBFGSParam<double> lbfgs_param(int memory, double delta, int max_iterations) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = memory;
  param.epsilon = 1e-8;
  param.epsilon_rel = 0;
  param.past = 1;
  param.delta = delta;
  param.max_iterations = max_iterations;
  param.max_linesearch = 40;
  return param;
}

/// What the set-up stage of `optimize_quality()` (`quality_optimize_set_up()`)
/// computes: the thread count, the quality before the call, the numbering of
/// the free nodes (`number_free_nodes()`) and the normalised frame.
struct Quality_optimize_set_up {
  int T = 1;                                ///< worker threads
  Sj_stats before;                          ///< scaled Jacobians of the input
  std::vector<int> var_of_node, node_of_var;  ///< see `number_free_nodes()`
  /// normalised frame (the energy is scale invariant; this only conditions
  /// the L-BFGS tolerances)
  Normalised_frame frame;
};

/// Set-up stage of `optimize_quality()`: fills `s` and the "before" (and
/// "after", for an early exit) fields of `rep`. Returns the message of the
/// early exit when there is nothing to do (bad indices, no hex, an inverted
/// hex, no free node, a degenerate mesh), nullptr otherwise.
inline const char* quality_optimize_set_up(const Hex_mesh& mesh, const Quality_optimize_options& opt,
                                           Quality_optimize_report& rep, Quality_optimize_set_up& s) {
  if (!indices_valid(mesh)) return message_bad_indices;
  s.T = thread_count(opt.threads);
  s.before = sj_stats(mesh, s.T);
  rep.sj_min_before = rep.sj_min_after = s.before.min;
  rep.sj_mean_before = rep.sj_mean_after = s.before.mean;
  rep.inverted_before = rep.inverted_after = s.before.inverted;
  if (mesh.hexes.empty() || s.before.inverted > 0)
    return mesh.hexes.empty() ? "no hex" : "the mesh has inverted hexes; nothing done (untangle first)";
  number_free_nodes(mesh, s.var_of_node, s.node_of_var);
  if (s.node_of_var.empty()) return message_no_free_node;
  if (!s.frame.set(mesh)) return message_degenerate;
  return nullptr;
}

/// the nodes of `mesh` in the normalised frame
inline std::vector<Point_3d> normalised_points(const Hex_mesh& mesh, const Normalised_frame& frame) {
  const std::size_t N = mesh.points.size();
  std::vector<Point_3d> work(N);
  for (std::size_t i = 0; i < N; ++i) work[i] = frame.to_normalised(mesh.points[i]);
  return work;
}

/// the L-BFGS variables of the nodes `nodes` of `points`: node k's
/// coordinates at 3k, 3k+1, 3k+2
inline Eigen::VectorXd variables_of(const std::vector<Point_3d>& points, const std::vector<int>& nodes) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(3 * nodes.size()));
  for (std::size_t k = 0; k < nodes.size(); ++k)
    for (int a = 0; a < 3; ++a)
      x[static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(a))] = points[static_cast<std::size_t>(nodes[k])][a];
  return x;
}

/// The stages of `optimize_quality()` after its set-up: `run_stage()` for
/// each stage (0: the mean stage, then one penalty stage per weight), each
/// from the result of the previous, then `keep_best()`. The global L-BFGS
/// variables `x` are the free nodes in the normalised frame; candidates
/// are compared in the input frame.
struct Quality_optimizer : Quality_optimize_set_up {
  Hex_mesh& mesh;
  const Quality_optimize_options& opt;
  Quality_optimize_report& rep;
  const std::size_t N;  ///< number of nodes
  /// the nodes in the normalised frame; a penalty stage with
  /// `penalty_rings` writes x into it to build its local energy
  std::vector<Point_3d> work;
  Quality_energy energy;  ///< the energy over all free nodes
  Eigen::VectorXd x, g;   ///< the free nodes (the current stage result) and a gradient
  std::vector<Point_3d> saved;  ///< the free nodes of the input (input frame)
  Sj_stats best;                ///< quality of the best candidate so far (the input at first)
  Eigen::VectorXd best_x;       ///< the best stage result, when `have_best`
  bool have_best = false;       ///< a stage result is better than the input
  /// a named object: LBFGSSolver keeps a reference to its parameters
  const LBFGSpp::LBFGSParam<double> param;
  LBFGSpp::LBFGSSolver<double> solver;  ///< of the stages on all free nodes
  const int stages;                     ///< 1 + number of penalty weights
  Progress_lines progress;
  std::size_t evaluations_before = 0;  ///< of the local energies of earlier stages

  /// `set_up` as filled by `quality_optimize_set_up()` (which returned nullptr)
  Quality_optimizer(Quality_optimize_set_up&& set_up, Hex_mesh& m, const Quality_optimize_options& o,
                    Quality_optimize_report& r)
      : Quality_optimize_set_up(std::move(set_up)),
        mesh(m),
        opt(o),
        rep(r),
        N(m.points.size()),
        work(normalised_points(m, frame)),
        energy(work, m.hexes, var_of_node, node_of_var, T),
        x(variables_of(work, node_of_var)),
        g(x.size()),
        saved(saved_free_nodes()),
        best(before),
        param(lbfgs_param(8, o.delta, o.max_iterations)),
        solver(param),
        stages(1 + static_cast<int>(o.penalty_weights.size())),
        progress(o.progress, o.progress_interval_seconds) {
    energy.qexp = opt.soft_min_exponent;
    energy.penalty_from = opt.target_min > 0 ? 1.0 / opt.target_min : 1e300;
    energy.condition_weight = (std::max)(0.0, opt.condition_weight);
  }

  /// the free nodes of `mesh` (input frame), in variable order
  std::vector<Point_3d> saved_free_nodes() const {
    std::vector<Point_3d> s(node_of_var.size());
    for (std::size_t k = 0; k < node_of_var.size(); ++k) s[k] = mesh.points[static_cast<std::size_t>(node_of_var[k])];
    return s;
  }

  /// writes the variables y (normalised frame) into the free nodes of `mesh` (input frame)
  void write(const Eigen::VectorXd& y) {
    for (std::size_t k = 0; k < node_of_var.size(); ++k) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = y[static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(a))];
      mesh.points[static_cast<std::size_t>(node_of_var[k])] = frame.to_input(p);
    }
  }

  /// the order in which candidates are compared
  std::pair<double, double> key(const Sj_stats& s) const {
    return std::make_pair((std::min)(s.min, opt.target_min), s.mean);
  }

  /// L-BFGS on `e` from v, which is left at the best point seen (also when the
  /// line search gives up); false, v untouched, when e is infinite at v
  bool minimize_from(Quality_energy& e, Eigen::VectorXd& v, Eigen::VectorXd& gv, LBFGSpp::LBFGSSolver<double>& sol,
                     int& its, std::function<void()> say) {
    Best_point_tracker<Quality_energy> tr{&e, v};
    if (opt.progress) tr.after_evaluation = std::move(say);
    tr.best_f = e(v, gv);
    if (!std::isfinite(tr.best_f)) return false;
    double f = tr.best_f;
    try {
      its = sol.minimize(tr, v, f);
    } catch (const std::exception&) {
      its = 0;  // line search gave up: keep the best point seen
    }
    v = tr.best;
    return true;
  }

  /// The variables of penalty stage s with `penalty_rings`: the free nodes
  /// within `penalty_rings` rings of hexes of the hexes below 1.2
  /// `target_min` (measured at x, which this writes into `work`), numbered
  /// into local_var / local_node as by `number_free_nodes()`. Returns false
  /// when the stage is to be skipped: no hex below (the penalty is zero
  /// everywhere; a progress line says so) or no free node near them.
  bool penalty_region(int s, std::vector<int>& local_var, std::vector<int>& local_node) {
    for (std::size_t k = 0; k < node_of_var.size(); ++k)
      for (int a = 0; a < 3; ++a)
        work[static_cast<std::size_t>(node_of_var[k])][a] = x[static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(a))];
    std::vector<char> near(N, 0);
    bool any = false;
    for (const auto& h : mesh.hexes) {
      std::array<Point_3d, 8> p;
      for (int i = 0; i < 8; ++i) p[static_cast<std::size_t>(i)] = work[static_cast<std::size_t>(h[static_cast<std::size_t>(i)])];
      if (scaled_jacobian(p) < 1.2 * opt.target_min) {
        any = true;
        for (int v : h) near[static_cast<std::size_t>(v)] = 1;
      }
    }
    if (!any) {  // the penalty is zero everywhere
      if (progress.due())
        progress.say("  quality: stage %d of %d, no hex below %.3f: skipped\n", s + 1, stages, 1.2 * opt.target_min);
      return false;
    }
    for (int ring = 0; ring < opt.penalty_rings; ++ring) {
      std::vector<char> next = near;
      for (const auto& h : mesh.hexes) {
        bool touches = false;
        for (int v : h) touches = touches || near[static_cast<std::size_t>(v)];
        if (touches)
          for (int v : h) next[static_cast<std::size_t>(v)] = 1;
      }
      near.swap(next);
    }
    local_var.assign(N, -1);
    for (int v : node_of_var)
      if (near[static_cast<std::size_t>(v)]) {
        local_var[static_cast<std::size_t>(v)] = static_cast<int>(local_node.size());
        local_node.push_back(v);
      }
    return !local_node.empty();
  }

  /// stage s on all free nodes, from x (left at the result); false when the
  /// energy is infinite at x
  bool minimize_all(int s, double penalty, int& its) {
    energy.penalty = penalty;
    return minimize_from(energy, x, g, solver, its, [&] {
      if (progress.due())
        progress.say("  quality: stage %d of %d, %zu evaluations, %.0f s\n", s + 1, stages,
                     evaluations_before + energy.evaluations, progress.elapsed());
    });
  }

  /// stage s on the nodes `local_node` of `penalty_region()` alone (`work`
  /// holds x), with the same energy; the result is written back into x.
  /// False when the energy is infinite at the start.
  bool minimize_near(int s, double penalty, const std::vector<int>& local_var, const std::vector<int>& local_node,
                     int& its) {
    Quality_energy local(work, mesh.hexes, local_var, local_node, T);
    local.qexp = energy.qexp;
    local.penalty_from = energy.penalty_from;
    local.condition_weight = energy.condition_weight;
    local.penalty = penalty;
    Eigen::VectorXd y = variables_of(work, local_node), gy(y.size());
    LBFGSpp::LBFGSSolver<double> local_solver(param);
    const bool ran = minimize_from(local, y, gy, local_solver, its, [&] {
      if (progress.due())
        progress.say("  quality: stage %d of %d, %zu evaluations, %zu of %zu nodes free, %.0f s\n", s + 1, stages,
                     evaluations_before + energy.evaluations + local.evaluations, local_node.size(),
                     node_of_var.size(), progress.elapsed());
    });
    if (!ran) return false;
    for (std::size_t k = 0; k < local_node.size(); ++k) {
      const std::size_t v = static_cast<std::size_t>(var_of_node[static_cast<std::size_t>(local_node[k])]);
      for (int a = 0; a < 3; ++a)
        x[static_cast<Eigen::Index>(3 * v + static_cast<std::size_t>(a))] = y[static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(a))];
    }
    evaluations_before += local.evaluations;
    return true;
  }

  /// Stage s: its variables (all free nodes, or, a penalty stage with
  /// `penalty_rings`, those near the hexes below the target), its
  /// minimisation, then its result measured in the input frame and kept if
  /// it is the best candidate so far. Returns false when the energy was
  /// infinite at the start (the later stages are not run).
  bool run_stage(int s) {
    const double penalty = s == 0 ? 0.0 : opt.penalty_weights[static_cast<std::size_t>(s - 1)];
    std::vector<int> local_var, local_node;  // empty: all free nodes (x itself)
    if (s > 0 && opt.penalty_rings > 0 && !penalty_region(s, local_var, local_node)) return true;  // skipped
    int its = 0;
    if (!(local_node.empty() ? minimize_all(s, penalty, its) : minimize_near(s, penalty, local_var, local_node, its)))
      return false;
    rep.iterations += its;
    write(x);
    const Sj_stats st = sj_stats(mesh, T);
    if (progress.due())
      progress.say("  quality: stage %d of %d, scaled Jacobian min %.3f mean %.3f, %.0f s\n", s + 1, stages, st.min,
                   st.mean, progress.elapsed());
    if (st.inverted == 0 && st.min >= before.min && key(st) > key(best)) {
      best = st;
      best_x = x;
      have_best = true;
      rep.chosen_stage = s;
    }
    return true;
  }

  /// Last stage: the best candidate (or the input) into `mesh`, the
  /// evaluations and the quality after into `rep`; returns the report's message
  const char* keep_best() {
    rep.evaluations = evaluations_before + energy.evaluations;
    if (have_best) {
      write(best_x);
    } else {
      for (std::size_t k = 0; k < node_of_var.size(); ++k) mesh.points[static_cast<std::size_t>(node_of_var[k])] = saved[k];
    }
    const Sj_stats after = sj_stats(mesh, T);
    rep.sj_min_after = after.min;
    rep.sj_mean_after = after.mean;
    rep.inverted_after = after.inverted;
    return have_best ? "improved" : "no stage improved on the input; input positions kept";
  }
};

}  // namespace hex_geometry
}  // namespace internal

/// \ingroup PkgWhiskerWeavingRef
/// Improves the scaled Jacobians of a valid hex mesh by moving its interior
/// nodes (`on_surface[i] == 0`); surface nodes are never written to.
///
/// Every hex gets the energy \f$M_h = (\sum_{k=1}^{9} n_k^{-q})^{1/q}\f$, a
/// soft version of 1 / (its scaled Jacobian), where \f$n_k\f$ are Verdict's
/// 9 normalised Jacobian determinants (8 corners and the centre), plus
/// \f$\beta\,\frac18\sum_k \kappa_k\f$, the mean condition number of its
/// 8 corner edge matrices weighted by `condition_weight` (the scaled
/// Jacobian does not see edge lengths: alone, it lets edges shrink to
/// nothing, and it has local optima there; with the term, the corpus meshes
/// reach higher minima and means, benchmark/Whisker_weaving/quality.md); the energy
/// is infinite when a determinant is not positive, so L-BFGS (whose line
/// search backs off from infinite values) cannot invert a hex. Stage 0
/// minimises \f$\sum_h M_h\f$ (raises the mean); each further stage, from
/// the result of the previous, adds \f$c\,(M_h - 1/\tau)_+^3\f$ with \f$c\f$
/// from `penalty_weights` and \f$\tau\f$ = `target_min` (lifts the hexes
/// below the target without touching the others); with `penalty_rings` > 0
/// (the default) these stages move only the nodes within that many rings of
/// the hexes below 1.2 \f$\tau\f$, and a stage with none is skipped. Of the input and the
/// stage results, the one kept is the one with no inverted hex, a minimum not
/// below the input's, and the largest (min(minimum, `target_min`), mean)
/// in lexicographic order.
///
/// A mesh with an inverted hex, or without free nodes, is left untouched
/// (`message` says so).
inline Quality_optimize_report optimize_quality(Hex_mesh& mesh, const Quality_optimize_options& opt = {}) {
  namespace HG = internal::hex_geometry;
  HG::Timed_report<Quality_optimize_report> call;
  HG::Quality_optimize_set_up set_up;
  if (const char* why = HG::quality_optimize_set_up(mesh, opt, call.rep, set_up)) return call.finish(why);
  HG::Quality_optimizer optimizer(std::move(set_up), mesh, opt, call.rep);
  for (int s = 0; s < optimizer.stages; ++s)
    if (!optimizer.run_stage(s)) break;
  return call.finish(optimizer.keep_best());
}

}  // namespace Whisker_weaving
}  // namespace CGAL

#endif
