// SPDX-License-Identifier: MIT
// Grain-wall contacts: the candidates of each plane wall (grains within r + skin of it at a
// neighbour build, which cannot reach it before the next build), and the forces and torques
// of one wall on its candidates, with the same law (its wall material) as grain-grain.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/contact_pass.hpp"
#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/detail/pair_geometry.hpp"
#include "lesdem/dem/domain.hpp"
#include "lesdem/dem/rolling/rolling_resistance.hpp"

namespace lesdem::dem {

/// Signed distance of the centre x (3 coordinates) from the wall, m (> 0 on the grains' side).
inline double wall_distance(const PlaneWall& wall, const double* x) {
  return (Eigen::Map<const Vec3>(x) - wall.point).dot(wall.normal);
}

/// Candidates of every wall (cand[w], in storage order) for grains at g.x within radius +
/// skin of it; the wall history (wall_hist[i nw + w], when the law has one) of every other
/// grain is reset. On several threads each scans its block of grains and the blocks are
/// joined in order: the same lists as one thread.
template <class History>
void find_wall_candidates(const std::vector<PlaneWall>& walls, const GrainColumns& g, double skin,
                          std::vector<std::vector<std::uint32_t>>& cand, History* wall_hist, detail::GrainLoops loops) {
  cand.assign(walls.size(), {});
  const std::size_t nw = walls.size();
  auto scan = [&](std::size_t w, std::ptrdiff_t b, std::ptrdiff_t e, std::vector<std::uint32_t>& out) {
    const PlaneWall& wall = walls[w];
    for (std::ptrdiff_t ii = b; ii < e; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double dist = wall_distance(wall, g.x + 3 * i);
      if (dist < g.radius[i] + skin) out.push_back(static_cast<std::uint32_t>(i));
      else if constexpr (!std::is_empty_v<History>) wall_hist[i * nw + w].reset();
    }
  };
  const auto n = static_cast<std::ptrdiff_t>(g.n);
  if (loops.threads == 1 || nw == 0) {
    for (std::size_t w = 0; w < nw; ++w) scan(w, 0, n, cand[w]);
    return;
  }
  std::vector<std::vector<std::vector<std::uint32_t>>> part(nw);
  for (auto& p : part) p.resize(static_cast<std::size_t>(loops.threads));
  const int used = lesdem::parallel_blocks("lesdem::dem::wall_candidates", 0, n, [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
    for (std::size_t w = 0; w < nw; ++w) scan(w, b, e, part[w][static_cast<std::size_t>(t)]);
  });
  for (std::size_t w = 0; w < nw; ++w)
    for (int t = 0; t < used; ++t) {
      const auto& p = part[w][static_cast<std::size_t>(t)];
      cand[w].insert(cand[w].end(), p.begin(), p.end());
    }
}

/// Adds the force (and torque with rotation) of wall `w` on its candidates `cand` to F (T).
/// wall_hist: nw histories per grain (null for a law without one). Candidates are taken in
/// batches like the grain pairs (contact_pass.hpp): a scan keeps the touching ones, the law
/// runs on a batch in one vectorised loop, a scalar loop adds the results; each grain touches
/// a wall once, so thread blocks of candidates write disjoint grains.
template <bool Rotation, class Contact, class Rolling>
void add_wall_contacts(const std::vector<PlaneWall>& walls, std::size_t w, const std::vector<std::uint32_t>& cand,
                       const GrainColumns& g, const Contact& law_in, const Rolling& rolling_in, double dt,
                       typename Contact::history_type* wall_hist, detail::GrainLoops loops, double* F, double* T) {
  using history_type = typename Contact::history_type;
  constexpr bool has_history = !std::is_empty_v<history_type>;
  constexpr int capacity = 64;
  struct Batch {
    alignas(64) std::uint32_t i[capacity];
    alignas(64) double dist[capacity];
    alignas(64) double f[3][capacity], t[3][capacity];
    history_type h[capacity];
  };
  const PlaneWall wall = walls[w];
  const std::size_t nw = walls.size();
  const double* x = g.x;
  const double* v = g.v;
  const double* rad = g.radius;
  const double* mass = g.mass;
  [[maybe_unused]] const double* omega = g.omega;
  [[maybe_unused]] const double* inertia = g.inertia;
  const Contact law = law_in;
  [[maybe_unused]] const Rolling rolling = rolling_in;
  auto evaluate = [&](Batch& bt, int m) {
    LESDEM_SIMD
    for (int q = 0; q < m; ++q) {
      const std::size_t i = bt.i[q];
      const double ri = rad[i];
      ContactPoint cp = detail::wall_point(wall, bt.dist[q], ri, mass[i], dt);
      const Vec3& n = cp.normal;
      Vec3 vr;
      for (int c = 0; c < 3; ++c) vr[c] = v[3 * i + c] - wall.velocity[c];
      [[maybe_unused]] double a = 0.0;
      [[maybe_unused]] Vec3 wi;
      if constexpr (Rotation) {
        for (int c = 0; c < 3; ++c) wi[c] = omega[3 * i + c];
        a = ri - 0.5 * cp.overlap;
        detail::set_relative_motion(cp, vr, a * wi.cross(n));
      } else {
        detail::set_relative_motion(cp, vr);
      }
      const ContactForce cf = law.force(cp, bt.h[q]);
      for (int c = 0; c < 3; ++c) bt.f[c][q] = cf.fn * n[c] + cf.ft[c];
      if constexpr (Rotation) {
        Vec3 tq = -a * n.cross(cf.ft);
        if constexpr (Rolling::enabled) tq += rolling.torque(cp, cf.fn, wi, ReducedInertia{inertia[i], 1.0});
        for (int c = 0; c < 3; ++c) bt.t[c][q] = tq[c];
      }
    }
  };
  auto scatter = [&](const Batch& bt, int m) {
    for (int q = 0; q < m; ++q) {
      const std::size_t i = bt.i[q];
      if constexpr (has_history) wall_hist[i * nw + w] = bt.h[q];
      for (int c = 0; c < 3; ++c) F[3 * i + c] += bt.f[c][q];
      if constexpr (Rotation)
        for (int c = 0; c < 3; ++c) T[3 * i + c] += bt.t[c][q];
    }
  };
  auto block = [&](std::ptrdiff_t b, std::ptrdiff_t e) {
    Batch bt;
    int q = 0;
    for (std::ptrdiff_t k = b; k < e; ++k) {
      const std::size_t i = cand[static_cast<std::size_t>(k)];
      const double dist = wall_distance(wall, x + 3 * i);
      bt.i[q] = static_cast<std::uint32_t>(i), bt.dist[q] = dist;
      if constexpr (has_history) {  // a grain that does not touch forgets; one that does
        bt.h[q] = wall_hist[i * nw + w];  // gets its history back from the batch
        wall_hist[i * nw + w].reset();
      } else {
        bt.h[q] = history_type{};
      }
      q += dist < rad[i];
      if (q == capacity) {
        evaluate(bt, q), scatter(bt, q);
        q = 0;
      }
    }
    if (q > 0) evaluate(bt, q), scatter(bt, q);
  };
  const auto nc = static_cast<std::ptrdiff_t>(cand.size());
  if (loops.threads == 1 || nc < 2) {
    block(0, nc);
  } else {
    lesdem::parallel_blocks("lesdem::dem::wall_contact", 0, nc, [&](int, std::ptrdiff_t b, std::ptrdiff_t e) { block(b, e); });
  }
}

}  // namespace lesdem::dem
