// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
// Node placement: smooth() and untangle() on structured block meshes.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/optimize_quality.h>
#include <CGAL/Whisker_weaving/quality.h>
#include <CGAL/Whisker_weaving/smooth.h>
#include <CGAL/Whisker_weaving/untangle.h>

#include <catch2/catch.hpp>

#include "test_util_blocks.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace WW = CGAL::Whisker_weaving;
namespace HG = CGAL::Whisker_weaving::internal::hex_geometry;

namespace {

const double pi = 3.14159265358979323846;
using Map = std::function<WW::Point_3d(double, double, double)>;


WW::Point_3d box(double u, double v, double w) { return {{2 * u, v, 1.5 * w}}; }
WW::Point_3d cylinder_sector(double u, double v, double w) {
  double r = 1 + u, t = v * pi / 2;
  return {{r * std::cos(t), r * std::sin(t), 2 * w}};
}
WW::Point_3d shell_sector(double u, double v, double w) {
  double r = 1 + u, th = pi / 4 + v * pi / 2, ph = w * pi / 2;
  return {{r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th)}};
}
// a thick C-shaped annulus (330 degrees): plain Laplacian pulls inner nodes badly
WW::Point_3d thick_c(double u, double v, double w) {
  double r = 0.15 + 2 * u, t = v * 330.0 / 180.0 * pi;
  return {{r * std::cos(t), r * std::sin(t), 0.5 * w}};
}

std::size_t inverted_count(const WW::Hex_mesh& m) {
  std::size_t k = 0;
  for (std::size_t h = 0; h < m.hexes.size(); ++h)
    if (WW::is_inverted(WW::internal::hex_points(m, h))) ++k;
  return k;
}

bool surface_bit_identical(const WW::Hex_mesh& a, const WW::Hex_mesh& b) {
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (a.on_surface[i] && std::memcmp(a.points[i].data(), b.points[i].data(), sizeof(WW::Point_3d)) != 0)
      return false;
  return true;
}

void check_untangle(WW::Hex_mesh m, double amp, unsigned seed, double sj_threshold) {
  WW::scramble_interior_nodes(m, amp, seed);
  const WW::Hex_mesh in = m;
  const std::size_t inv0 = inverted_count(m);
  REQUIRE(inv0 > m.hexes.size() / 10);  // the scramble really tangles the mesh
  WW::Untangle_report r = WW::untangle(m);
  INFO("inverted before " << r.inverted_before << " after " << r.inverted_after << ", sj min " << r.sj_min_before
                          << " -> " << r.sj_min_after << ", mean " << r.sj_mean_before << " -> "
                          << r.sj_mean_after << ", " << r.iterations << " L-BFGS its, " << r.seconds << " s");
  CHECK(r.inverted_before == inv0);
  CHECK(r.inverted_after == 0);
  CHECK(inverted_count(m) == 0);
  CHECK(surface_bit_identical(in, m));
  const WW::Quality_report q = WW::compute_quality(m);
  CHECK(q.sj_min > sj_threshold);
  CHECK(r.sj_min_after == Approx(q.sj_min).margin(1e-12));
  CHECK(r.sj_mean_after == Approx(q.sj_mean).margin(1e-9));
  CHECK(r.sj_mean_after > r.sj_mean_before);
  CHECK_FALSE(r.reverted);
}

}  // namespace

TEST_CASE("internal scaled Jacobian agrees with quality.h", "[untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(6, 6, 6, shell_sector);
  WW::scramble_interior_nodes(m, 0.8, 7);
  for (std::size_t h = 0; h < m.hexes.size(); ++h) {
    REQUIRE(HG::hex_scaled_jacobian(m, h) == Approx(WW::scaled_jacobian(m, h)).margin(1e-12));
    HG::Vec3 q[8];
    HG::gather_hex(m.points, m.hexes[h], q);
    REQUIRE(HG::hex_is_valid(q) == !WW::is_inverted(WW::internal::hex_points(m, h)));
  }
}

TEST_CASE("foldover-free energy gradient matches finite differences", "[untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(3, 3, 3, cylinder_sector);
  WW::scramble_interior_nodes(m, 0.9, 3);
  std::vector<int> var(m.points.size(), -1), nodes;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (!m.on_surface[i]) {
      var[i] = int(nodes.size());
      nodes.push_back(int(i));
    }
  HG::Untangle_energy E(m, var, nodes, 1.0 / 128, 1);
  E.eps = 0.3;
  Eigen::VectorXd x(3 * nodes.size()), g(x.size()), gd(x.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
    for (int a = 0; a < 3; ++a) x[3 * k + a] = m.points[nodes[k]][a];
  E(x, g);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    const double h = 1e-6;
    xp[i] += h;
    xm[i] -= h;
    double fp = E(xp, gd), fm = E(xm, gd);
    REQUIRE(g[i] == Approx((fp - fm) / (2 * h)).epsilon(1e-4).margin(1e-5));
  }
}

namespace {
// untangle_corner() on the 8 corners of q in turn (the reference of the lane
// kernels): their energies added to E and their gradients to g, corner after
// corner; `inverted` (when given) counts the corners of negative determinant
void untangle_by_corners(const double q[8][3], double eps2, double th, double g[8][3], double& E,
                         int* inverted = nullptr) {
  static constexpr int F[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  for (int c = 0; c < 8; ++c) {
    double e1[3], e2[3], e3[3], g1[3] = {0, 0, 0}, g2[3] = {0, 0, 0}, g3[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      e1[a] = q[F[c][1]][a] - q[F[c][0]][a];
      e2[a] = q[F[c][2]][a] - q[F[c][0]][a];
      e3[a] = q[F[c][3]][a] - q[F[c][0]][a];
    }
    if (inverted) {
      const double D = e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) + e1[1] * (e2[2] * e3[0] - e2[0] * e3[2]) +
                       e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]);
      if (D < 0) ++*inverted;
    }
    E += HG::untangle_corner(e1, e2, e3, eps2, 2.0 / eps2, th, g1, g2, g3);
    for (int a = 0; a < 3; ++a) {
      g[F[c][1]][a] += g1[a];
      g[F[c][2]][a] += g2[a];
      g[F[c][3]][a] += g3[a];
      g[F[c][0]][a] -= g1[a] + g2[a] + g3[a];
    }
  }
}
}  // namespace

TEST_CASE("the 8-corner energy kernel agrees bit for bit with the corner-by-corner one", "[untangle]") {
  // untangle_hex() computes the 8 corners in SIMD lanes; it must give the
  // same doubles as untangle_corner() called corner after corner (scrambled
  // hexes with inverted corners, a flat hex, eps small and large, a corner so
  // large that its chi leaves the range of the cube root's bit trick)
  WW::Hex_mesh m = WW::make_block_mesh(4, 4, 4, shell_sector);
  WW::scramble_interior_nodes(m, 1.0, 11);
  std::vector<std::array<std::array<double, 3>, 8>> hexes;
  for (const auto& h : m.hexes) {
    std::array<std::array<double, 3>, 8> q;
    for (int i = 0; i < 8; ++i)
      for (int a = 0; a < 3; ++a) q[i][a] = m.points[h[i]][a];
    hexes.push_back(q);
  }
  std::array<std::array<double, 3>, 8> flat = hexes.front();
  for (auto& p : flat) p[2] = 0;  // every corner determinant 0
  hexes.push_back(flat);
  std::array<std::array<double, 3>, 8> huge = hexes.front();
  for (auto& p : huge)
    for (double& c : p) c *= 1e110;  // det ~ 1e330: not finite, chi out of the bit trick's range
  hexes.push_back(huge);
  int inverted_corners = 0;
  for (double eps : {1e-10, 1e-3, 0.3, 40.0})
    for (const auto& h : hexes) {
      double q[8][3], g_ref[8][3] = {}, g_hex[8][3] = {};
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a) q[i][a] = h[i][a];
      const double eps2 = eps * eps, th = 1.0 / 128;
      double E_ref = 0, E_hex = 0;
      untangle_by_corners(q, eps2, th, g_ref, E_ref, &inverted_corners);
      HG::untangle_hex(q, eps2, 2.0 / eps2, th, g_hex, E_hex);
      // bitwise; both NaN counts as equal (the overflowing hex)
      auto same = [](double a, double b) {
        return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
      };
      REQUIRE(same(E_ref, E_hex));
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a) REQUIRE(same(g_ref[i][a], g_hex[i][a]));
    }
  REQUIRE(inverted_corners > 0);
}

TEST_CASE("untangle a scrambled 6x6x6 box", "[untangle]") {
  check_untangle(WW::make_block_mesh(6, 6, 6, box), 0.6, 11, 0.9);
}

TEST_CASE("untangle a scrambled 6x6x6 cylinder sector", "[untangle]") {
  check_untangle(WW::make_block_mesh(6, 6, 6, cylinder_sector), 1.0, 12, 0.7);
}

TEST_CASE("untangle a scrambled 6x6x6 spherical-shell sector", "[untangle]") {
  check_untangle(WW::make_block_mesh(6, 6, 6, shell_sector), 1.0, 13, 0.5);
}

TEST_CASE("untangle a heavily scrambled 10x10x10 spherical-shell sector", "[untangle]") {
  check_untangle(WW::make_block_mesh(10, 10, 10, shell_sector), 2.0, 14, 0.3);
}

TEST_CASE("restarting epsilon untangles what the plain schedule leaves tangled", "[untangle]") {
  // a thick C-shaped annulus, scrambled: the plain update rule shrinks
  // epsilon too slowly from its large start and 30 outer iterations end with
  // ~100 hexes inverted (checked below, so the test shows the difference);
  // restarting epsilon every 10 outer iterations (the default) finishes
  WW::Hex_mesh m0 = WW::make_block_mesh(10, 10, 10, thick_c);
  WW::scramble_interior_nodes(m0, 3.0, 1);
  REQUIRE(inverted_count(m0) > m0.hexes.size() / 2);
  WW::Untangle_options o;
  o.optimize_quality = false;  // the L-BFGS stage alone
  o.worst_passes = 0;
  o.max_outer_iterations = 30;
  WW::Hex_mesh plain = m0, restarted = m0;
  o.eps_restart_period = 0;
  const WW::Untangle_report rp = WW::untangle(plain, o);
  o.eps_restart_period = WW::Untangle_options().eps_restart_period;
  REQUIRE(o.eps_restart_period > 0);
  const WW::Untangle_report rr = WW::untangle(restarted, o);
  INFO("plain: " << rp.inverted_after << " inverted after " << rp.outer_iterations << " outer iterations; restarted: "
                 << rr.inverted_after << " after " << rr.outer_iterations);
  CHECK(rp.inverted_after > 0);
  CHECK(rr.inverted_after == 0);
  CHECK(inverted_count(restarted) == 0);
  CHECK(rr.outer_iterations < 30);
}

TEST_CASE("untangle with one thread gives a valid mesh too", "[untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(8, 8, 8, cylinder_sector);
  WW::scramble_interior_nodes(m, 1.0, 15);
  WW::Untangle_options o;
  o.threads = 1;
  WW::Untangle_report r = WW::untangle(m, o);
  CHECK(r.inverted_after == 0);
  CHECK(inverted_count(m) == 0);
}

TEST_CASE("untangle on a valid mesh does not lower the minimum", "[untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(6, 6, 6, shell_sector);
  WW::scramble_interior_nodes(m, 0.1, 16);
  const WW::Hex_mesh in = m;
  REQUIRE(inverted_count(m) == 0);
  WW::Untangle_report r = WW::untangle(m);
  CHECK(r.inverted_after == 0);
  CHECK(r.sj_min_after >= r.sj_min_before);
  CHECK(surface_bit_identical(in, m));
}

TEST_CASE("untangle_near repairs a local fold and moves nothing outside its region", "[untangle]") {
  // a 10x10x10 box with one interior node pushed through its neighbours:
  // only the hexes around it are inverted
  WW::Hex_mesh m = WW::make_block_mesh(10, 10, 10, box);
  const std::size_t centre = ww_test::point_at(m.points, 1.0, 0.5, 0.75);
  REQUIRE(centre < m.points.size());
  REQUIRE_FALSE(m.is_surface_node(centre));
  m.points[centre][0] += 0.35;  // past the next node (spacing 0.2)
  const std::vector<int> bad = WW::inverted_hexes(m);
  REQUIRE(!bad.empty());
  REQUIRE(bad.size() < 16);
  const WW::Hex_mesh in = m;
  WW::Untangle_report r = WW::untangle_near(m, bad, 2);
  CHECK(r.inverted_before == bad.size());
  CHECK(r.inverted_after == 0);
  CHECK(WW::inverted_hexes(m).empty());
  CHECK(r.free_nodes > 0);
  CHECK(r.free_nodes < 200);  // the region, not the 729 interior nodes of the box
  // nodes farther than the region (3 node rings of 0.2-0.25) stay bit-identical
  std::size_t moved = 0, far_moved = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    if (std::memcmp(&m.points[i], &in.points[i], sizeof(WW::Point_3d)) == 0) continue;
    ++moved;
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += (in.points[i][a] - in.points[centre][a]) * (in.points[i][a] - in.points[centre][a]);
    if (std::sqrt(d2) > 1.2) ++far_moved;
  }
  CHECK(moved > 0);
  CHECK(far_moved == 0);
  CHECK(surface_bit_identical(in, m));
  // nothing to do: an empty set of hexes leaves the mesh as it is
  const WW::Hex_mesh fixed = m;
  WW::Untangle_report e = WW::untangle_near(m, {}, 2);
  CHECK(e.free_nodes == 0);
  CHECK(std::memcmp(m.points.data(), fixed.points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);
}

TEST_CASE("smooth never inverts a valid mesh", "[smooth]") {
  for (auto f : {Map(box), Map(cylinder_sector), Map(shell_sector), Map(thick_c)}) {
    WW::Hex_mesh m = WW::make_block_mesh(6, 12, 4, f);
    WW::scramble_interior_nodes(m, 0.15, 21);
    const WW::Hex_mesh in = m;
    REQUIRE(inverted_count(m) == 0);
    WW::Smooth_report r = WW::smooth(m);
    INFO("sj min " << r.sj_min_before << " -> " << r.sj_min_after << ", rejected " << r.moves_rejected);
    CHECK(r.inverted_before == 0);
    CHECK(r.inverted_after == 0);
    CHECK(inverted_count(m) == 0);
    CHECK(surface_bit_identical(in, m));
    CHECK(r.sj_min_after >= r.sj_min_before);
    CHECK(r.sj_mean_after >= r.sj_mean_before);  // keep_mean: the mean never decreases on a valid mesh
  }
}

TEST_CASE("smooth keeps a valid mesh valid where plain Laplacian would invert it", "[smooth]") {
  // a thin V-shaped strip with a sharp kink: full Laplacian steps of the
  // nodes near the kink would invert hexes (those moves must be rejected)
  WW::Hex_mesh m =
      WW::make_block_mesh(16, 8, 2, [](double u, double v, double w) { return WW::Point_3d{{u, 0.2 * v + 3 * std::abs(u - 0.5), 0.3 * w}}; });
  REQUIRE(inverted_count(m) == 0);
  for (bool smart : {true, false}) {
    WW::Hex_mesh mm = m;
    WW::Smooth_options o;
    o.relaxation = 1.0;
    o.smart = smart;
    o.optimize = false;
    WW::Smooth_report r = WW::smooth(mm, o);
    INFO("smart " << smart << ": sj min " << r.sj_min_before << " -> " << r.sj_min_after << ", rejected "
                  << r.moves_rejected);
    CHECK(r.inverted_after == 0);
    CHECK(inverted_count(mm) == 0);
    CHECK(r.moves_rejected > 0);
    if (smart) CHECK(r.sj_min_after >= r.sj_min_before);
  }
}

TEST_CASE("smooth does not increase the number of inverted hexes of a tangled mesh", "[smooth]") {
  WW::Hex_mesh m = WW::make_block_mesh(6, 6, 6, shell_sector);
  WW::scramble_interior_nodes(m, 1.0, 22);
  const WW::Hex_mesh in = m;
  WW::Smooth_report r = WW::smooth(m);
  CHECK(r.inverted_before == inverted_count(in));
  CHECK(r.inverted_after <= r.inverted_before);
  CHECK(inverted_count(m) == r.inverted_after);
  CHECK(surface_bit_identical(in, m));
}

TEST_CASE("a mesh whose nodes are all surface nodes is left untouched", "[smooth][untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(2, 2, 1, box);  // every node is on the boundary
  // make one hex inverted: nothing can fix it by moving nodes
  std::swap(m.points[0], m.points[1]);
  for (char c : m.on_surface) REQUIRE(c);
  const WW::Hex_mesh in = m;
  WW::Untangle_report r = WW::untangle(m);
  CHECK(r.free_nodes == 0);
  CHECK(r.iterations == 0);
  CHECK(r.inverted_before == inverted_count(in));
  CHECK(r.inverted_before > 0);
  CHECK(r.inverted_after == r.inverted_before);
  CHECK(r.sj_min_after == r.sj_min_before);
  CHECK_FALSE(r.message.empty());
  CHECK(std::memcmp(m.points.data(), in.points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);

  WW::Smooth_report s = WW::smooth(m);
  CHECK(s.free_nodes == 0);
  CHECK(s.inverted_after == s.inverted_before);
  CHECK_FALSE(s.message.empty());
  CHECK(std::memcmp(m.points.data(), in.points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);
}

TEST_CASE("empty mesh and bad indices are reported", "[smooth][untangle]") {
  WW::Hex_mesh e;
  CHECK(WW::untangle(e).free_nodes == 0);
  CHECK(WW::smooth(e).free_nodes == 0);
  WW::Hex_mesh b = WW::make_block_mesh(1, 1, 1, box);
  b.hexes[0][3] = 99;
  CHECK_FALSE(WW::untangle(b).message.empty());
  CHECK_FALSE(WW::smooth(b).message.empty());
}

TEST_CASE("smooth gives the same result on 1 and 2 threads", "[smooth]") {
  WW::Hex_mesh m = WW::make_block_mesh(28, 28, 28, cylinder_sector);
  WW::scramble_interior_nodes(m, 0.3, 23);
  WW::Hex_mesh a = m, b = m;
  WW::Smooth_options o;
  o.iterations = 5;
  o.threads = 1;
  WW::Smooth_report ra = WW::smooth(a, o);
  o.threads = 2;
  WW::Smooth_report rb = WW::smooth(b, o);
  CHECK(ra.moves_accepted == rb.moves_accepted);
  CHECK(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(WW::Point_3d)) == 0);
  CHECK(rb.inverted_after <= rb.inverted_before);
}

TEST_CASE("the local optimisation of smooth gives the same result on 1, 2 and 3 threads", "[smooth]") {
  // a valid mesh: the condition-number pass visits the nodes of its hexes
  // below the threshold, colour class by colour class, on the threads
  WW::Hex_mesh m = WW::make_block_mesh(24, 24, 24, cylinder_sector);
  WW::scramble_interior_nodes(m, 0.3, 31);
  REQUIRE(inverted_count(m) == 0);
  WW::Smooth_options o;
  o.iterations = 0;
  o.optimize_passes = 3;
  o.optimize_threshold = 0.9;
  std::vector<WW::Hex_mesh> out;
  std::vector<WW::Smooth_report> reps;
  for (int t : {1, 2, 3}) {
    out.push_back(m);
    o.threads = t;
    reps.push_back(WW::smooth(out.back(), o));
  }
  REQUIRE(reps[0].optimize_moves > 1000);  // enough nodes for every class to run on the threads
  CHECK(reps[0].sj_min_after >= reps[0].sj_min_before);
  CHECK(reps[0].sj_mean_after >= reps[0].sj_mean_before);
  for (int k : {1, 2}) {
    CHECK(reps[k].optimize_moves == reps[0].optimize_moves);
    CHECK(std::memcmp(out[0].points.data(), out[k].points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);
  }
}

TEST_CASE("the worst-hex pass of untangle gives the same result on 1, 2 and 3 threads", "[untangle]") {
  WW::Hex_mesh m = WW::make_block_mesh(20, 20, 20, shell_sector);
  WW::scramble_interior_nodes(m, 0.3, 32);
  REQUIRE(inverted_count(m) == 0);
  const HG::Node_hex_adjacency adj = HG::make_node_hex_adjacency(m);
  const double min_before = WW::compute_quality(m).sj_min;
  std::vector<WW::Hex_mesh> out;
  std::vector<std::size_t> moves;
  for (int t : {1, 2, 3}) {
    out.push_back(m);
    moves.push_back(HG::optimize_worst_hexes(out.back(), adj, 4, 0.7, 2000, 6, t));
  }
  REQUIRE(moves[0] > 500);
  CHECK(WW::compute_quality(out[0]).sj_min > min_before);
  for (int k : {1, 2}) {
    CHECK(moves[k] == moves[0]);
    CHECK(std::memcmp(out[0].points.data(), out[k].points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);
  }
}

TEST_CASE("the L-BFGS energies are the same, bit for bit, on 1, 2, 3 and 8 threads", "[untangle][optimize_quality]") {
  // The energy is summed in fixed blocks of active hexes, the block sums in
  // block order: per-thread partial sums (the former code) change its last
  // bits with the thread count, and with them the line searches' decisions.
  WW::Hex_mesh m = WW::make_block_mesh(20, 20, 20, shell_sector);
  WW::scramble_interior_nodes(m, 0.45, 43);
  std::vector<int> var_of_node, node_of_var;
  HG::number_free_nodes(m, var_of_node, node_of_var);
  REQUIRE(node_of_var.size() > 4000);
  Eigen::VectorXd x(Eigen::Index(3 * node_of_var.size()));
  for (std::size_t k = 0; k < node_of_var.size(); ++k)
    for (int a = 0; a < 3; ++a) x[Eigen::Index(3 * k + a)] = m.points[std::size_t(node_of_var[k])][a];
  // the quality energy is a barrier (infinite with a hex inverted): on a valid mesh
  WW::Hex_mesh mq = WW::make_block_mesh(20, 20, 20, shell_sector);
  WW::scramble_interior_nodes(mq, 0.3, 44);
  REQUIRE(inverted_count(mq) == 0);
  Eigen::VectorXd xq(x.size());
  for (std::size_t k = 0; k < node_of_var.size(); ++k)
    for (int a = 0; a < 3; ++a) xq[Eigen::Index(3 * k + a)] = mq.points[std::size_t(node_of_var[k])][a];
  std::vector<double> Eu, Eq;
  std::vector<Eigen::VectorXd> Gu, Gq;
  for (int t : {1, 2, 3, 8}) {
    HG::Untangle_energy u(m, var_of_node, node_of_var, 0.5, t);
    u.eps = 0.1;
    Eigen::VectorXd g(x.size());
    Eu.push_back(u(x, g));
    Gu.push_back(g);
    HG::Quality_energy q(mq.points, mq.hexes, var_of_node, node_of_var, t);
    q.condition_weight = 0.1;
    Eq.push_back(q(xq, g));
    Gq.push_back(g);
  }
  REQUIRE(std::isfinite(Eu[0]));
  REQUIRE(std::isfinite(Eq[0]));
  REQUIRE(inverted_count(m) > 0);
  for (std::size_t k = 1; k < Eu.size(); ++k) {
    CHECK(std::memcmp(&Eu[k], &Eu[0], sizeof(double)) == 0);
    CHECK(std::memcmp(&Eq[k], &Eq[0], sizeof(double)) == 0);
    CHECK(std::memcmp(Gu[k].data(), Gu[0].data(), std::size_t(x.size()) * sizeof(double)) == 0);
    CHECK(std::memcmp(Gq[k].data(), Gq[0].data(), std::size_t(x.size()) * sizeof(double)) == 0);
  }
}

TEST_CASE("untangle and optimize_quality give the same mesh on 1, 2, 3 and 8 threads", "[untangle][optimize_quality]") {
  // The L-BFGS energies sum over the active hexes in fixed blocks (not per
  // thread): 4096 hexes are four blocks, so every thread count splits them
  // differently. Before, the per-thread partial sums made the line searches,
  // and so the node positions, depend on the number of threads.
  WW::Hex_mesh m = WW::make_block_mesh(16, 16, 16, thick_c);
  WW::scramble_interior_nodes(m, 0.45, 41);
  REQUIRE(inverted_count(m) > 0);
  std::vector<WW::Hex_mesh> untangled, optimised;
  std::vector<WW::Untangle_report> reps;
  for (int t : {1, 2, 3, 8}) {
    untangled.push_back(m);
    WW::Untangle_options o;
    o.threads = t;
    reps.push_back(WW::untangle(untangled.back(), o));
    WW::Hex_mesh q = WW::make_block_mesh(16, 16, 16, shell_sector);
    WW::scramble_interior_nodes(q, 0.3, 42);
    WW::Quality_optimize_options qo;
    qo.threads = t;
    WW::optimize_quality(q, qo);
    optimised.push_back(std::move(q));
  }
  REQUIRE(reps[0].inverted_after == 0);
  REQUIRE(reps[0].evaluations > 0);
  for (std::size_t k = 1; k < untangled.size(); ++k) {
    CHECK(reps[k].evaluations == reps[0].evaluations);
    CHECK(std::memcmp(untangled[0].points.data(), untangled[k].points.data(),
                      m.points.size() * sizeof(WW::Point_3d)) == 0);
    CHECK(std::memcmp(optimised[0].points.data(), optimised[k].points.data(),
                      optimised[0].points.size() * sizeof(WW::Point_3d)) == 0);
  }
}

TEST_CASE("the quality kernel with corners in lanes agrees bit for bit with qo_hex", "[smooth][optimize_quality]") {
  // qo_hex_lanes() (used by the energy) against qo_hex() (its reference):
  // valid and inverted hexes, with and without the penalty
  WW::Hex_mesh m = WW::make_block_mesh(4, 4, 4, shell_sector);
  WW::scramble_interior_nodes(m, 0.6, 5);
  int valid = 0, invalid = 0;
  for (double c : {0.0, 10.0})
    for (const auto& h : m.hexes) {
      double q[8][3], g_ref[8][3] = {}, g_lanes[8][3] = {};
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a) q[i][a] = m.points[h[i]][a];
      double E_ref = -1, E_lanes = -1;
      const bool ok_ref = HG::qo_hex(q, 16.0, c, 1.0 / 0.9, E_ref, g_ref);
      const bool ok_lanes = HG::qo_hex_lanes(q, 16.0, c, 1.0 / 0.9, E_lanes, g_lanes);
      REQUIRE(ok_ref == ok_lanes);
      ++(ok_ref ? valid : invalid);
      REQUIRE(std::memcmp(&E_ref, &E_lanes, sizeof(double)) == 0);
      REQUIRE(std::memcmp(g_ref, g_lanes, sizeof g_ref) == 0);
    }
  REQUIRE(valid > 0);
  REQUIRE(invalid > 0);
}

TEST_CASE("the quality kernel with the condition term in its lanes agrees bit for bit with the two scalar terms",
          "[smooth][optimize_quality]") {
  // qo_hex_lanes(..., w) (used by the energy) against qo_hex_lanes() then
  // qo_condition_term(w), as the energy called them before they were fused
  WW::Hex_mesh m = WW::make_block_mesh(4, 4, 4, shell_sector);
  WW::scramble_interior_nodes(m, 0.6, 5);
  int valid = 0, invalid = 0;
  for (double c : {0.0, 10.0})
    for (double w : {0.0625, 0.5})
      for (const auto& h : m.hexes) {
        double q[8][3], g_two[8][3] = {}, g_fused[8][3] = {};
        for (int i = 0; i < 8; ++i)
          for (int a = 0; a < 3; ++a) q[i][a] = m.points[h[i]][a];
        double E_two = -1, E_fused = -1;
        const bool ok_two =
            HG::qo_hex_lanes(q, 8.0, c, 1.0 / 0.9, E_two, g_two) && HG::qo_condition_term(q, w, E_two, g_two);
        const bool ok_fused = HG::qo_hex_lanes(q, 8.0, c, 1.0 / 0.9, E_fused, g_fused, w);
        REQUIRE(ok_two == ok_fused);
        ++(ok_two ? valid : invalid);
        if (!ok_two) continue;
        REQUIRE(std::memcmp(&E_two, &E_fused, sizeof(double)) == 0);
        REQUIRE(std::memcmp(g_two, g_fused, sizeof g_two) == 0);
      }
  REQUIRE(valid > 0);
  REQUIRE(invalid > 0);
}

namespace {

using Hex8 = std::array<std::array<double, 3>, 8>;

// bitwise; both NaN counts as equal (the payload of a NaN is not specified)
bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }

bool same_gradient(const double a[8][3], const double b[8][3]) {
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k)
      if (!same_double(a[i][k], b[i][k])) return false;
  return true;
}

// the hexes of a scrambled 4x4x4 spherical-shell block (the generators of the
// two bit-for-bit tests above)
std::vector<Hex8> scrambled_block_hexes(double amp, unsigned seed) {
  WW::Hex_mesh m = WW::make_block_mesh(4, 4, 4, shell_sector);
  WW::scramble_interior_nodes(m, amp, seed);
  std::vector<Hex8> hexes;
  for (const auto& h : m.hexes) {
    Hex8 q;
    for (int i = 0; i < 8; ++i)
      for (int a = 0; a < 3; ++a) q[i][a] = m.points[h[i]][a];
    hexes.push_back(q);
  }
  return hexes;
}

// Hexes for comparing two kernels: the scrambled blocks of the tests above;
// random points (mostly inverted); perturbed cubes (mostly valid); cubes
// sheared nearly flat, with normalised determinants around the quality
// kernel's 1e-12 threshold; a flat hex, a hex shrunk to a point, one with two
// nodes merged, one node far out, inf and NaN coordinates; and scaled copies
// from 1e-150 to 1e154, where the products underflow or overflow (1e110: the
// determinant ~1e330 of the untangle test above) and chi leaves the range of
// the cube root's bit trick.
std::vector<Hex8> nasty_hexes() {
  std::vector<Hex8> hexes = scrambled_block_hexes(1.0, 11);
  for (const Hex8& h : scrambled_block_hexes(0.6, 5)) hexes.push_back(h);
  WW::Hex_mesh cube =
      WW::make_block_mesh(1, 1, 1, [](double u, double v, double w) { return WW::Point_3d{{u, v, w}}; });
  Hex8 unit;
  for (int i = 0; i < 8; ++i)
    for (int a = 0; a < 3; ++a) unit[i][a] = cube.points[cube.hexes[0][i]][a];
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    Hex8 q;
    for (auto& p : q)
      for (double& c : p) c = U(rng);
    hexes.push_back(q);
  }
  for (int n = 0; n < 100; ++n) {
    Hex8 q = unit;
    const double s = std::pow(10.0, 3 * U(rng)), amp = n < 50 ? 0.1 : 0.3;
    for (auto& p : q)
      for (int a = 0; a < 3; ++a) p[a] = s * (p[a] + amp * U(rng)) + 5 * U(rng);
    hexes.push_back(q);
  }
  for (double h : {1e-10, 1e-11, 2e-12, 1.42e-12, 1.41e-12, 1e-12, 1e-13, 1e-16}) {
    Hex8 q = unit;
    for (auto& p : q) {
      p[0] += p[2];  // the top face shifted by 1 along x: the vertical edges nearly in the bottom plane
      p[2] *= h;
    }
    hexes.push_back(q);
  }
  Hex8 flat = unit, point = unit, merged = unit, far = unit, with_inf = unit, with_nan = unit;
  for (auto& p : flat) p[2] = 0;
  for (auto& p : point) p = {{0.5, 0.5, 0.5}};
  merged[6] = merged[7];
  far[6] = {{1e200, -3e199, 7e199}};
  with_inf[3][1] = std::numeric_limits<double>::infinity();
  with_nan[5][0] = std::numeric_limits<double>::quiet_NaN();
  for (const Hex8& q : {flat, point, merged, far, with_inf, with_nan}) hexes.push_back(q);
  const std::size_t n = hexes.size();
  for (double s : {1e-150, 1e-100, 1e-60, 1e-30, 1e30, 1e60, 1e100, 1e110, 1e154})
    for (std::size_t k = 0; k < n; k += 3) {  // a third of them at each scale
      Hex8 q = hexes[k];
      for (auto& p : q)
        for (double& c : p) c *= s;
      hexes.push_back(q);
    }
  return hexes;
}

// the gradient slots start from arbitrary values: the kernels add to them
void fill_start_gradient(double g[8][3]) {
  for (int i = 0; i < 8; ++i)
    for (int a = 0; a < 3; ++a) g[i][a] = 0.125 * (i + 1) - 0.3 * a;
}

// true when this build and CPU run the AVX2 kernels; else a warning that
// `kernel` is not checked, only its portable fallback
bool avx2_kernel_checked(const char* kernel) {
  bool avx2 = false;
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
  avx2 = WW::internal::has_avx2();
#endif
  if (!avx2) WARN("no AVX2 kernel on this build or CPU: " << kernel << " not checked, only the fallback");
  return avx2;
}

}  // namespace

TEST_CASE("the AVX2 untangle kernel agrees bit for bit with the portable ones", "[untangle]") {
  // untangle_hex_avx2() (used by the energy on a CPU with AVX2) against
  // untangle_hex() (the fallback) on the nasty hexes, eps small and large;
  // untangle_hex() against untangle_corner() corner by corner on the same
  // hexes whether the CPU has AVX2 or not
  const std::vector<Hex8> hexes = nasty_hexes();
  [[maybe_unused]] const bool avx2 = avx2_kernel_checked("untangle_hex_avx2()");
  std::size_t calls = 0, differ_fallback = 0, differ_avx2 = 0, nan_energies = 0;
  for (double eps : {1e-10, 1e-3, 0.3, 40.0})
    for (double th : {1.0 / 128, 0.5})
      for (const Hex8& h : hexes) {
        double q[8][3];
        for (int i = 0; i < 8; ++i)
          for (int a = 0; a < 3; ++a) q[i][a] = h[i][a];
        const double eps2 = eps * eps;
        double g_ref[8][3], g_hex[8][3], E_ref = 0.375, E_hex = 0.375;
        fill_start_gradient(g_ref);
        fill_start_gradient(g_hex);
        untangle_by_corners(q, eps2, th, g_ref, E_ref);
        HG::untangle_hex(q, eps2, 2.0 / eps2, th, g_hex, E_hex);
        ++calls;
        if (std::isnan(E_hex)) ++nan_energies;
        if (!same_double(E_ref, E_hex) || !same_gradient(g_ref, g_hex)) ++differ_fallback;
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
        if (avx2) {
          double g_avx[8][3], E_avx = 0.375;
          fill_start_gradient(g_avx);
          HG::untangle_hex_avx2(q, eps2, 2.0 / eps2, th, g_avx, E_avx);
          if (!same_double(E_hex, E_avx) || !same_gradient(g_hex, g_avx)) ++differ_avx2;
        }
#endif
      }
  INFO(calls << " kernel calls, " << nan_energies << " with a NaN energy");
  CHECK(differ_fallback == 0);
  CHECK(differ_avx2 == 0);
  CHECK(nan_energies > 0);  // the overflowing and NaN hexes are in
  CHECK(calls > 5000);
}

TEST_CASE("the AVX2 quality kernel agrees bit for bit with the portable ones", "[smooth][optimize_quality]") {
  // qo_hex_lanes_avx2() (used by the energy on a CPU with AVX2) against
  // qo_hex_lanes() (the fallback) on the nasty hexes: exponents that are
  // powers of two (repeated squaring) and not (std::pow), with and without the
  // penalty and the condition term; the return value, the energy and the
  // gradient, also where it returns false. And, whether the CPU has AVX2 or
  // not, qo_hex_lanes() against qo_hex() (+ qo_condition_term()) on the same hexes.
  const std::vector<Hex8> hexes = nasty_hexes();
  [[maybe_unused]] const bool avx2 = avx2_kernel_checked("qo_hex_lanes_avx2()");
  std::size_t calls = 0, valid = 0, invalid = 0, differ_fallback = 0, differ_avx2 = 0;
  for (double qexp : {16.0, 8.0, 3.0, 2.5})
    for (double c : {0.0, 10.0})
      for (double w : {0.0, 0.0625, 0.5})
        for (const Hex8& h : hexes) {
          double q[8][3];
          for (int i = 0; i < 8; ++i)
            for (int a = 0; a < 3; ++a) q[i][a] = h[i][a];
          double g_ref[8][3], g_lanes[8][3], E_ref = -1, E_lanes = -1;
          fill_start_gradient(g_ref);
          fill_start_gradient(g_lanes);
          bool ok_ref = HG::qo_hex(q, qexp, c, 1.0 / 0.9, E_ref, g_ref);
          if (ok_ref && w > 0) ok_ref = HG::qo_condition_term(q, w, E_ref, g_ref);
          const bool ok_lanes = HG::qo_hex_lanes(q, qexp, c, 1.0 / 0.9, E_lanes, g_lanes, w);
          ++calls;
          ++(ok_lanes ? valid : invalid);
          // as in the tests above, the energy and the gradient only where they are defined
          if (ok_ref != ok_lanes || (ok_ref && (!same_double(E_ref, E_lanes) || !same_gradient(g_ref, g_lanes))))
            ++differ_fallback;
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
          if (avx2) {
            double g_avx[8][3], E_avx = -1;
            fill_start_gradient(g_avx);
            const bool ok_avx = HG::qo_hex_lanes_avx2(q, qexp, c, 1.0 / 0.9, E_avx, g_avx, w);
            if (ok_avx != ok_lanes || !same_double(E_lanes, E_avx) || !same_gradient(g_lanes, g_avx)) ++differ_avx2;
          }
#endif
        }
  INFO(calls << " kernel calls, " << valid << " valid, " << invalid << " not");
  CHECK(differ_fallback == 0);
  CHECK(differ_avx2 == 0);
  CHECK(valid > calls / 10);
  CHECK(invalid > calls / 10);
}

TEST_CASE("the energies give the same doubles with and without the AVX2 kernels", "[untangle][optimize_quality]") {
  // Untangle_energy and Quality_energy with use_avx2 (the default on a CPU
  // with AVX2) and without, on 1 and 2 threads: the energy and the gradient
  // bit for bit
  WW::Hex_mesh m = WW::make_block_mesh(10, 10, 10, shell_sector);
  WW::scramble_interior_nodes(m, 0.45, 43);
  WW::Hex_mesh mq = WW::make_block_mesh(10, 10, 10, shell_sector);
  WW::scramble_interior_nodes(mq, 0.3, 44);
  REQUIRE(inverted_count(m) > 0);
  REQUIRE(inverted_count(mq) == 0);
  std::vector<int> var_of_node, node_of_var;
  HG::number_free_nodes(m, var_of_node, node_of_var);
  Eigen::VectorXd x(Eigen::Index(3 * node_of_var.size())), xq(x.size());
  for (std::size_t k = 0; k < node_of_var.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      x[Eigen::Index(3 * k + a)] = m.points[std::size_t(node_of_var[k])][a];
      xq[Eigen::Index(3 * k + a)] = mq.points[std::size_t(node_of_var[k])][a];
    }
  if (!WW::internal::has_avx2()) WARN("no AVX2 kernel on this build or CPU: both runs use the fallback");
  auto same = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::memcmp(a.data(), b.data(), std::size_t(a.size()) * sizeof(double)) == 0;
  };
  for (int t : {1, 2}) {
    double Eu[2], Eq[2], Eqp[2];
    Eigen::VectorXd Gu[2], Gq[2], Gqp[2];
    for (int avx = 0; avx < 2; ++avx) {
      HG::Untangle_energy u(m, var_of_node, node_of_var, 0.5, t);
      u.eps = 0.1;
      u.use_avx2 = avx == 1;
      Gu[avx].resize(x.size());
      Eu[avx] = u(x, Gu[avx]);
      HG::Quality_energy q(mq.points, mq.hexes, var_of_node, node_of_var, t);
      q.condition_weight = 0.1;
      q.use_avx2 = avx == 1;
      Gq[avx].resize(x.size());
      Eq[avx] = q(xq, Gq[avx]);
      q.penalty = 10;  // with the penalty, and with a soft-min exponent that is not a power of two
      q.penalty_from = 1.0 / 0.5;
      q.qexp = 6;
      Gqp[avx].resize(x.size());
      Eqp[avx] = q(xq, Gqp[avx]);
    }
    REQUIRE(std::isfinite(Eu[0]));
    REQUIRE(std::isfinite(Eq[0]));
    REQUIRE(std::isfinite(Eqp[0]));
    CHECK(std::memcmp(&Eu[0], &Eu[1], sizeof(double)) == 0);
    CHECK(std::memcmp(&Eq[0], &Eq[1], sizeof(double)) == 0);
    CHECK(std::memcmp(&Eqp[0], &Eqp[1], sizeof(double)) == 0);
    CHECK(same(Gu[0], Gu[1]));
    CHECK(same(Gq[0], Gq[1]));
    CHECK(same(Gqp[0], Gqp[1]));
  }
}

TEST_CASE("quality energy gradient matches finite differences", "[smooth][optimize_quality]") {
  WW::Hex_mesh m = WW::make_block_mesh(3, 3, 3, shell_sector);
  WW::scramble_interior_nodes(m, 0.3, 31);
  REQUIRE(inverted_count(m) == 0);
  std::vector<int> var(m.points.size(), -1), nodes;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (!m.on_surface[i]) {
      var[i] = int(nodes.size());
      nodes.push_back(int(i));
    }
  for (double c : {0.0, 2.0})
    for (double beta : {0.0, 0.5}) {
      HG::Quality_energy E(m.points, m.hexes, var, nodes, 1);
      E.penalty = c;
      E.condition_weight = beta;
      E.penalty_from = 1.0 / 0.9;  // penalise almost every hex
      Eigen::VectorXd x(3 * nodes.size()), g(x.size()), gd(x.size());
      for (std::size_t k = 0; k < nodes.size(); ++k)
        for (int a = 0; a < 3; ++a) x[3 * k + a] = m.points[nodes[k]][a];
      const double E0 = E(x, g);
      REQUIRE(std::isfinite(E0));
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        Eigen::VectorXd xp = x, xm = x;
        const double h = 1e-6;
        xp[i] += h;
        xm[i] -= h;
        const double fp = E(xp, gd), fm = E(xm, gd);
        REQUIRE(g[i] == Approx((fp - fm) / (2 * h)).epsilon(1e-4).margin(1e-5));
      }
    }
}

TEST_CASE("the condition term of the quality energy: value at a cube, gradient, and a barrier", "[smooth][optimize_quality]") {
  // the unit cube in VTK order
  double q[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  double E = 0, g[8][3] = {};
  REQUIRE(HG::qo_condition_term(q, 0.25, E, g));
  CHECK(E == Approx(0.25 * 8).epsilon(1e-12));  // 8 corners of condition number 1
  for (auto& row : g)
    for (double x : row) CHECK(x == Approx(0).margin(1e-12));  // a minimum
  // a sheared and stretched hex: analytic gradient against central differences
  double r[8][3];
  for (int i = 0; i < 8; ++i) {
    r[i][0] = q[i][0] + 0.3 * q[i][2] + 0.05 * i;
    r[i][1] = 1.7 * q[i][1] - 0.02 * i * i;
    r[i][2] = 0.6 * q[i][2] + 0.1 * q[i][0];
  }
  double E0 = 0, g0[8][3] = {};
  REQUIRE(HG::qo_condition_term(r, 1.0, E0, g0));
  CHECK(E0 > 8.0);
  for (int i = 0; i < 8; ++i)
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-6, keep = r[i][a];
      double Ep = 0, Em = 0, d[8][3] = {};
      r[i][a] = keep + h;
      REQUIRE(HG::qo_condition_term(r, 1.0, Ep, d));
      r[i][a] = keep - h;
      REQUIRE(HG::qo_condition_term(r, 1.0, Em, d));
      r[i][a] = keep;
      CHECK(g0[i][a] == Approx((Ep - Em) / (2 * h)).epsilon(1e-5).margin(1e-7));
    }
  // shrinking one edge: grows without bound (the scaled Jacobian would not move)
  double prev = E0;
  for (double t : {1e-1, 1e-2, 1e-3}) {
    double s[8][3];
    std::memcpy(s, q, sizeof s);
    for (int i : {1, 2, 5, 6}) s[i][0] = t;
    double Et = 0, d[8][3] = {};
    REQUIRE(HG::qo_condition_term(s, 1.0, Et, d));
    CHECK(Et > prev);
    prev = Et;
  }
  // an inverted corner: refused
  double m[8][3];
  std::memcpy(m, q, sizeof m);
  m[0][0] = 1.5;
  double Em = 0, d[8][3] = {};
  CHECK_FALSE(HG::qo_condition_term(m, 1.0, Em, d));
}

TEST_CASE("optimize_quality raises the mean, never lowers the minimum, keeps the surface", "[smooth][optimize_quality]") {
  for (auto f : {Map(box), Map(cylinder_sector), Map(shell_sector), Map(thick_c)}) {
    WW::Hex_mesh m = WW::make_block_mesh(6, 8, 5, f);
    WW::scramble_interior_nodes(m, 0.3, 32);
    const WW::Hex_mesh in = m;
    REQUIRE(inverted_count(m) == 0);
    WW::Quality_optimize_report r = WW::optimize_quality(m);
    const WW::Quality_report q = WW::compute_quality(m);
    INFO("sj min " << r.sj_min_before << " -> " << r.sj_min_after << ", mean " << r.sj_mean_before << " -> "
                   << r.sj_mean_after << ", stage " << r.chosen_stage << ", " << r.iterations << " its");
    CHECK(inverted_count(m) == 0);
    CHECK(surface_bit_identical(in, m));
    CHECK(r.chosen_stage >= 0);
    CHECK(r.sj_min_after >= r.sj_min_before);
    CHECK(r.sj_mean_after > r.sj_mean_before + 0.02);
    CHECK(r.sj_min_after == Approx(q.sj_min).margin(1e-12));
    CHECK(r.sj_mean_after == Approx(q.sj_mean).margin(1e-9));
  }
}

TEST_CASE("optimize_quality leaves a tangled mesh alone", "[smooth][optimize_quality]") {
  WW::Hex_mesh m = WW::make_block_mesh(5, 5, 5, box);
  WW::scramble_interior_nodes(m, 1.0, 33);
  REQUIRE(inverted_count(m) > 0);
  const WW::Hex_mesh in = m;
  WW::Quality_optimize_report r = WW::optimize_quality(m);
  CHECK(r.chosen_stage == -1);
  CHECK_FALSE(r.message.empty());
  CHECK(std::memcmp(m.points.data(), in.points.data(), m.points.size() * sizeof(WW::Point_3d)) == 0);
}

TEST_CASE("untangle + quality optimisation beats untangle alone on the mean", "[smooth][untangle][optimize_quality]") {
  WW::Hex_mesh m = WW::make_block_mesh(6, 6, 6, thick_c);
  WW::scramble_interior_nodes(m, 1.0, 34);
  REQUIRE(inverted_count(m) > 0);
  WW::Hex_mesh a = m, b = m;
  WW::Untangle_options plain;
  plain.optimize_quality = false;
  WW::Untangle_report ra = WW::untangle(a, plain);
  WW::Untangle_report rb = WW::untangle(b);
  INFO("without: min " << ra.sj_min_after << " mean " << ra.sj_mean_after << "; with: min " << rb.sj_min_after
                       << " mean " << rb.sj_mean_after);
  CHECK(ra.inverted_after == 0);
  CHECK(rb.inverted_after == 0);
  CHECK(rb.quality_improved);
  CHECK(rb.sj_mean_after > ra.sj_mean_after);
  CHECK(surface_bit_identical(m, b));
}

TEST_CASE("untangle reports its progress when asked, and the same result as without", "[untangle]") {
  WW::Hex_mesh a = WW::make_block_mesh(6, 6, 6, shell_sector);
  WW::scramble_interior_nodes(a, 1.0, 5);
  WW::Hex_mesh b = a;
  REQUIRE(!WW::inverted_hexes(a).empty());
  std::vector<std::string> lines;
  WW::Untangle_options o;
  o.progress = [&](const std::string& l) { lines.push_back(l); };
  o.progress_interval_seconds = 0;  // a line after every pass
  const WW::Untangle_report ra = WW::untangle(a, o);
  const WW::Untangle_report rb = WW::untangle(b);
  CHECK(ra.inverted_after == 0);
  REQUIRE(lines.size() >= 2);
  CHECK(lines.front().find("untangling: pass 1, ") != std::string::npos);
  CHECK(lines.front().find(" of " + std::to_string(a.hexes.size()) + " hexes inverted") != std::string::npos);
  // a line per pass, then the start of the quality optimisation, then a line per stage of it
  int passes = 0, quality_start = -1, stages = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find("untangling: pass ") != std::string::npos) {
      CHECK(quality_start < 0);
      ++passes;
    } else if (lines[i].find("no hex inverted; optimising the scaled Jacobians") != std::string::npos) {
      quality_start = int(i);
    } else if (lines[i].find("quality: stage " + std::to_string(stages + 1) + " of 4, scaled Jacobian min ") !=
                   std::string::npos ||
               (lines[i].find("quality: stage " + std::to_string(stages + 1) + " of 4, no hex below ") !=
                    std::string::npos &&
                lines[i].find(": skipped") != std::string::npos)) {
      CHECK(quality_start >= 0);
      ++stages;
    } else if (lines[i].find("quality: stage " + std::to_string(stages + 1) + " of 4, ") != std::string::npos &&
               lines[i].find(" evaluations, ") != std::string::npos) {
      CHECK(quality_start >= 0);  // during the stage
    } else {
      FAIL_CHECK("unexpected line: " << lines[i]);
    }
  }
  CHECK(passes == ra.outer_iterations);
  CHECK(quality_start == passes);
  CHECK(stages == 4);
  // the progress only reads: the positions are the same
  CHECK(a.points == b.points);
  CHECK(rb.outer_iterations == ra.outer_iterations);
}

TEST_CASE("smooth's plain sweeps bring a scrambled block back near its grid", "[smooth]") {
  // a box block is harmonic: unguarded Jacobi sweeps converge to the grid
  WW::Hex_mesh a = WW::make_block_mesh(8, 8, 8, [](double x, double y, double z) { return WW::Point_3d{{x, y, z}}; });
  WW::scramble_interior_nodes(a, 1.0, 3);
  WW::Hex_mesh b = a;
  REQUIRE(WW::inverted_hexes(a).size() > 50);
  WW::Smooth_options plain;
  plain.plain_sweeps = 300;
  const WW::Smooth_report ra = WW::smooth(a, plain);
  const WW::Smooth_report rb = WW::smooth(b);
  CHECK(ra.plain_sweeps == 300);
  CHECK(rb.plain_sweeps == 0);
  CHECK(ra.inverted_after == 0);
  CHECK(ra.inverted_after < rb.inverted_after);
  CHECK(ra.sj_min_after > 0.9);
}

TEST_CASE("smooth reports its progress when asked, and the same result as without", "[smooth]") {
  WW::Hex_mesh a = WW::make_block_mesh(6, 6, 6, shell_sector);
  WW::scramble_interior_nodes(a, 0.3, 7);
  WW::Hex_mesh b = a;
  std::vector<std::string> lines;
  WW::Smooth_options o;
  o.progress = [&](const std::string& l) { lines.push_back(l); };
  o.progress_interval_seconds = 0;  // a line after every sweep and pass
  const WW::Smooth_report ra = WW::smooth(a, o);
  WW::smooth(b);
  int sweeps = 0, passes = 0;
  for (const auto& l : lines) {
    if (l.find("smoothing: sweep " + std::to_string(sweeps + 1) + " of at most 50, largest move ") !=
        std::string::npos)
      ++sweeps;
    else if (l.find("smoothing: local optimisation pass " + std::to_string(passes + 1) + " of 2, ") !=
             std::string::npos)
      ++passes;
    else
      FAIL_CHECK("unexpected line: " << l);
  }
  CHECK(sweeps == ra.iterations);
  CHECK(passes >= 1);
  CHECK(a.points == b.points);
}

// ---- parallel_chunks() on the persistent workers of Chunk_pool

namespace {

struct Chunk_record {
  std::size_t b, e;
  int t;
  std::thread::id thread;
};

// the chunks one parallel_chunks() call ran, sorted by chunk number
std::vector<Chunk_record> record_chunks(std::size_t n, int nthreads, std::size_t min_items = 2) {
  std::mutex m;
  std::vector<Chunk_record> seen;
  HG::parallel_chunks(n, nthreads, [&](std::size_t b, std::size_t e, int t) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back({b, e, t, std::this_thread::get_id()});
  }, min_items);
  std::sort(seen.begin(), seen.end(), [](const Chunk_record& a, const Chunk_record& c) { return a.t < c.t; });
  return seen;
}

}  // namespace

TEST_CASE("parallel_chunks: the chunks of the former per-call threads, chunk 0 on the caller", "[smooth][untangle]") {
  for (int T : {2, 3, 8})
    for (std::size_t n : {std::size_t(2), std::size_t(5), std::size_t(7), std::size_t(1000), std::size_t(1001)}) {
      INFO("n " << n << ", " << T << " threads");
      const std::vector<Chunk_record> seen = record_chunks(n, T);
      REQUIRE(seen.size() == std::size_t(T));  // every chunk once, empty ones too
      const std::size_t chunk = (n + std::size_t(T) - 1) / std::size_t(T);
      std::vector<int> hits(n, 0);
      for (int t = 0; t < T; ++t) {
        const Chunk_record& c = seen[std::size_t(t)];
        CHECK(c.t == t);
        CHECK(c.b == (std::min)(n, chunk * std::size_t(t)));
        CHECK(c.e == (std::min)(n, c.b + chunk));
        for (std::size_t i = c.b; i < c.e; ++i) ++hits[i];
        if (t > 0) CHECK(c.thread != seen[0].thread);  // on a worker
      }
      CHECK(seen[0].thread == std::this_thread::get_id());
      CHECK(std::count(hits.begin(), hits.end(), 1) == std::ptrdiff_t(n));
    }
  // below min_items (or with one thread): one chunk, on the caller
  const std::vector<Chunk_record> alone = record_chunks(100, 4, 2048);
  REQUIRE(alone.size() == 1);
  CHECK((alone[0].b == 0 && alone[0].e == 100 && alone[0].t == 0));
  CHECK(alone[0].thread == std::this_thread::get_id());
}

TEST_CASE("parallel_chunks keeps its workers from one call to the next", "[smooth][untangle]") {
  // the per-call threads of the former code had a new id every call
  const std::vector<Chunk_record> a = record_chunks(64, 3), b = record_chunks(64, 3);
  REQUIRE((a.size() == 3 && b.size() == 3));
  CHECK(a[1].thread == b[1].thread);
  CHECK(a[2].thread == b[2].thread);
  CHECK(a[1].thread != a[2].thread);
  // fewer threads: the first workers; more: the pool grows, the first ones stay
  const std::vector<Chunk_record> c = record_chunks(64, 2), d = record_chunks(64, 5);
  CHECK(c[1].thread == a[1].thread);
  REQUIRE(d.size() == 5);
  CHECK(d[1].thread == a[1].thread);
  CHECK(d[2].thread == a[2].thread);
}

TEST_CASE("parallel_chunks inside a parallel_chunks body runs its chunks on that thread", "[smooth][untangle]") {
  const int T = 3;
  const std::size_t n = 30, m = 10;
  std::mutex mu;
  std::vector<std::vector<Chunk_record>> inner(T);
  std::vector<std::thread::id> outer(T);
  std::vector<long> sums(T, 0);
  HG::parallel_chunks(n, T, [&](std::size_t, std::size_t, int t) {
    outer[std::size_t(t)] = std::this_thread::get_id();
    HG::parallel_chunks(m, T, [&](std::size_t b, std::size_t e, int u) {
      {
        std::lock_guard<std::mutex> lock(mu);
        inner[std::size_t(t)].push_back({b, e, u, std::this_thread::get_id()});
      }
      for (std::size_t i = b; i < e; ++i) sums[std::size_t(t)] += long(i);
    }, 2);
  }, 2);
  for (int t = 0; t < T; ++t) {
    INFO("outer chunk " << t);
    REQUIRE(inner[std::size_t(t)].size() == std::size_t(T));
    for (int u = 0; u < T; ++u) {
      const Chunk_record& c = inner[std::size_t(t)][std::size_t(u)];  // in chunk order: one after the other
      CHECK(c.t == u);
      CHECK(c.b == std::size_t(4 * u));
      CHECK(c.e == (std::min)(m, std::size_t(4 * u + 4)));
      CHECK(c.thread == outer[std::size_t(t)]);
    }
    CHECK(sums[std::size_t(t)] == 45);
  }
  // and the pool works normally afterwards
  CHECK(record_chunks(9, 3).size() == 3);
}

TEST_CASE("an exception in a chunk comes out of parallel_chunks once every chunk has finished", "[smooth][untangle]") {
  std::vector<int> done(4, 0);
  bool thrown = false;
  try {
    HG::parallel_chunks(40, 4, [&](std::size_t, std::size_t, int t) {
      if (t == 2) throw std::runtime_error("chunk 2");
      std::this_thread::sleep_for(std::chrono::milliseconds(t == 3 ? 50 : 0));
      done[std::size_t(t)] = 1;
    }, 2);
  } catch (const std::runtime_error& e) {
    thrown = std::string(e.what()) == "chunk 2";
  }
  CHECK(thrown);
  CHECK(done == std::vector<int>({1, 1, 0, 1}));  // the slow chunk 3 had finished
  // the pool is still usable
  CHECK(record_chunks(40, 4).size() == 4);
}

TEST_CASE("parallel_chunks from several threads at once: each gets its chunks, and its pool ends with it",
          "[smooth][untangle]") {
  // as make_hex_meshes() does with solids on threads of their own
  const int callers = 3, T = 3, rounds = 200;
  std::vector<long> totals(callers, 0);
  std::vector<std::thread> threads;
  for (int c = 0; c < callers; ++c)
    threads.emplace_back([&totals, c] {
      for (int r = 0; r < rounds; ++r) {
        std::vector<long> part(T, 0);
        HG::parallel_chunks(1000, T, [&](std::size_t b, std::size_t e, int t) {
          for (std::size_t i = b; i < e; ++i) part[std::size_t(t)] += long(i) + c;
        }, 2);
        for (long p : part) totals[std::size_t(c)] += p;
      }
    });
  for (auto& th : threads) th.join();  // returns: the callers' pools were shut down at their end
  for (int c = 0; c < callers; ++c) CHECK(totals[std::size_t(c)] == long(rounds) * (499500L + 1000L * c));
}

// `body(smoother, report)` on a Smoother of `m` with `o` (its threads), its guarded moves prepared
template <class Body>
void with_prepared_smoother(WW::Hex_mesh& m, const WW::Smooth_options& o, const Body& body) {
  WW::Smooth_report rep;
  HG::Smooth_set_up set_up;
  REQUIRE(HG::smooth_set_up(m, o.threads, rep, set_up));
  HG::Smoother s(std::move(set_up), m, o, rep, o.threads);
  s.prepare_guarded_moves();
  body(s, rep);
}

// the smoother's cache of scaled Jacobians equals a fresh measure of every hex of `m`, bit for bit
bool sj_cache_exact(const WW::Hex_mesh& m, const HG::Smoother& s) {
  std::vector<double> fresh;
  HG::sj_stats(m, 1, &fresh);
  return fresh.size() == s.sj.size() && std::memcmp(fresh.data(), s.sj.data(), fresh.size() * sizeof(double)) == 0;
}

TEST_CASE("smooth's cache of scaled Jacobians stays exact when its moves reuse what acceptable() measured",
          "[smooth]") {
  // a move accepted by acceptable() writes the scaled Jacobians it measured
  // into the cache instead of measuring them again; the cache must equal a
  // fresh measure of every hex, bit for bit, after each stage
  WW::Smooth_options o;
  o.iterations = 4;
  o.optimize_passes = 2;
  o.optimize_threshold = 0.9;
  o.threads = 2;
  for (bool keep_mean : {true, false}) {
    INFO("keep_mean " << keep_mean);
    WW::Hex_mesh m = WW::make_block_mesh(12, 12, 12, cylinder_sector);
    WW::scramble_interior_nodes(m, keep_mean ? 0.3 : 0.6, 71);
    REQUIRE((inverted_count(m) == 0) == keep_mean);  // the second mesh is tangled: node_local_quality's rule
    with_prepared_smoother(m, o, [&](HG::Smoother& s, const WW::Smooth_report& rep) {
      CHECK(s.keep_mean == keep_mean);
      s.guarded_sweeps();
      CHECK(rep.moves_accepted > 100);
      CHECK(sj_cache_exact(m, s));
      s.local_optimisation();
      CHECK(sj_cache_exact(m, s));
    });
  }
  // the local optimisation alone (its moves need a valid neighbourhood)
  WW::Hex_mesh m = WW::make_block_mesh(16, 16, 16, cylinder_sector);
  WW::scramble_interior_nodes(m, 0.3, 31);
  REQUIRE(inverted_count(m) == 0);
  o.iterations = 0;
  with_prepared_smoother(m, o, [&](HG::Smoother& s, const WW::Smooth_report& rep) {
    s.local_optimisation();
    CHECK(rep.optimize_moves > 100);
    CHECK(sj_cache_exact(m, s));
  });
}

TEST_CASE("acceptable() stopping at the deciding hex answers as measuring every hex", "[smooth]") {
  for (bool keep_mean : {true, false}) {
    INFO("keep_mean " << keep_mean);
    WW::Hex_mesh m = WW::make_block_mesh(8, 8, 8, shell_sector);
    WW::scramble_interior_nodes(m, keep_mean ? 0.3 : 0.6, 72);
    WW::Smooth_options o;
    o.threads = 1;
    with_prepared_smoother(m, o, [&](HG::Smoother& s, const WW::Smooth_report&) {
      REQUIRE(s.keep_mean == keep_mean);
      std::mt19937 rng(5);
      std::uniform_real_distribution<double> U(-1, 1);
      std::size_t yes = 0, no = 0;
      std::vector<double> at;
      for (std::size_t v : s.free_nodes) {
        const std::pair<int, double> q0 = s.cached_quality(v);
        const double s0 = s.cached_sum(v);
        const WW::Point_3d p0 = m.points[v];
        for (int k = 0; k < 6; ++k) {
          // towards the edge average (often accepted), or a random step of 0.003 to 0.3
          const double r = 0.003 * std::pow(10.0, k % 3);
          const WW::Point_3d a = s.edge_average(v);
          const double f = 0.5 * (k + 1);
          m.points[v] = k < 2 ? WW::Point_3d{{p0[0] + f * (a[0] - p0[0]), p0[1] + f * (a[1] - p0[1]),
                                             p0[2] + f * (a[2] - p0[2])}}
                              : WW::Point_3d{{p0[0] + r * U(rng), p0[1] + r * U(rng), p0[2] + r * U(rng)}};
          // the rule on every hex (the former code)
          int bad = 0;
          double mn = 2.0, sum = 0;
          std::vector<double> full;
          for (std::size_t j = s.adj.begin(v); j < s.adj.end(v); ++j) {
            const double x = HG::hex_scaled_jacobian(m, std::size_t(s.adj.hexes[j]));
            full.push_back(x);
            if (!(x > 0)) ++bad;
            mn = (std::min)(mn, x);
            sum += x;
          }
          const bool expected = keep_mean ? bad == 0 && mn >= q0.second && sum >= s0
                                          : bad < q0.first || (bad == q0.first && mn >= q0.second);
          bool measured = false;
          const bool got = s.acceptable(v, q0, s0, at, measured);
          CHECK(got == expected);
          if (got) {
            CHECK(measured);
            CHECK((at.size() == full.size() && std::memcmp(at.data(), full.data(), full.size() * sizeof(double)) == 0));
          }
          (expected ? yes : no) += 1;
        }
        m.points[v] = p0;
      }
      CHECK(yes > 20);  // both answers were exercised
      CHECK(no > 20);
    });
  }
}
