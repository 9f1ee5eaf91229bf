// SPDX-License-Identifier: MIT
// ContactPass: the grain-grain contact forces and torques of one force evaluation over a
// half Verlet list. Touching pairs are gathered in batches, the law runs on a batch in one
// vectorised loop, and a scalar loop adds the results to both grains in list order. On
// several threads, thread 0 writes straight into F/T and thread t > 0 into its own buffer
// over the rows it can reach; the buffers are added in thread order, so the result is
// deterministic for a given thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/simd.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/contact/contact_law.hpp"
#include "lesdem/dem/detail/grain_loops.hpp"
#include "lesdem/dem/detail/pair_geometry.hpp"
#include "lesdem/dem/neighbor_list.hpp"
#include "lesdem/dem/pair_rows.hpp"
#include "lesdem/dem/rolling/rolling_resistance.hpp"

namespace lesdem::dem {

/// Read-only views of the grain columns a force pass needs (w and inertia: null without
/// rotation).
struct GrainColumns {
  const double* x = nullptr;        ///< positions, 3 n
  const double* v = nullptr;        ///< velocities, 3 n
  const double* radius = nullptr;   ///< n
  const double* mass = nullptr;     ///< n
  const double* omega = nullptr;    ///< angular velocities, 3 n (rotation only)
  const double* inertia = nullptr;  ///< n (rotation only)
  std::size_t n = 0;                ///< grains
};

/// The grain-grain contact forces of one force evaluation (see the file comment); keeps the
/// per-thread buffers between evaluations.
/// \tparam Contact a ContactLaw  \tparam Rolling a RollingResistance  \tparam Rotation grains spin
template <class Contact, class Rolling, bool Rotation>
class ContactPass {
 public:
  using history_type = typename Contact::history_type;  ///< per-contact memory of the law
  /// True when the law keeps a per-contact history.
  static constexpr bool has_history = !std::is_empty_v<history_type>;

  /// Sets F (and T with rotation) to the contact forces (torques) of every touching pair of
  /// `list`; hist holds one history per list entry (null for a law without one). Returns the
  /// number of touching pairs.
  std::size_t run(const GrainColumns& g, const NeighborList& list, history_type* hist, const Contact& law,
                  const Rolling& rolling, double dt, int nt, double* F, double* T) {
    return run(g, PairRows::all(list), list.shifts(), hist, law, rolling, dt, nt, F, T);
  }

  /// The same over the pairs `pr` names (a subset of a list whose periodic shifts are `sh`;
  /// hist is indexed by list entry): grains of no evaluated pair get zero force.
  std::size_t run(const GrainColumns& g, const PairRows& pr, const std::array<Vec3, 27>& sh, history_type* hist, const Contact& law,
                  const Rolling& rolling, double dt, int nt, double* F, double* T) {
    const std::size_t n = g.n;
    std::fill(F, F + 3 * n, 0.0);
    if constexpr (Rotation) std::fill(T, T + 3 * n, 0.0);
    if (pr.rows) return run_rows<true>(g, pr, sh, hist, law, rolling, dt, nt, F, T);
    return run_rows<false>(g, pr, sh, hist, law, rolling, dt, nt, F, T);
  }

 private:
  template <bool Subset>
  std::size_t run_rows(const GrainColumns& g, const PairRows& pr, const std::array<Vec3, 27>& sh, history_type* hist, const Contact& law,
                       const Rolling& rolling, double dt, int nt, double* F, double* T) {
    const std::size_t n = g.n;
    const Kernel kernel{g, pr, sh, hist, law, rolling, dt};
    if (nt == 1) {
      std::size_t nc = 0;
      kernel.template rows<Subset>(0, pr.count, F, T, nc);
      return nc;
    }
    fbuf_.resize(static_cast<std::size_t>(nt));
    tbuf_.resize(static_cast<std::size_t>(nt));
    range_.assign(static_cast<std::size_t>(nt), {0, 0});
    nc_.assign(static_cast<std::size_t>(nt), 0);  // kept: no allocation per force evaluation
    auto& nc = nc_;
    lesdem::parallel_blocks("lesdem::dem::contact", 0, static_cast<std::ptrdiff_t>(pr.count), [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      const auto ts = static_cast<std::size_t>(t);
      if (t == 0) {
        kernel.template rows<Subset>(static_cast<std::size_t>(b), static_cast<std::size_t>(e), F, T, nc[0]);
        return;
      }
      if (b == e) return;  // no rows: range_[t] stays empty
      const std::size_t lo = pr.grain(static_cast<std::size_t>(b));
      std::size_t hi = pr.grain(static_cast<std::size_t>(e - 1)) + 1;
      for (std::uint32_t k = pr.off[b]; k < pr.off[e]; ++k) hi = std::max<std::size_t>(hi, pr.nb[k] + 1);
      range_[ts] = {lo, hi};
      auto& fb = fbuf_[ts];
      if (fb.size() < 3 * n) fb.resize(3 * n);
      std::fill(fb.begin() + static_cast<std::ptrdiff_t>(3 * lo), fb.begin() + static_cast<std::ptrdiff_t>(3 * hi), 0.0);
      double* tb = nullptr;
      if constexpr (Rotation) {
        auto& tv = tbuf_[ts];
        if (tv.size() < 3 * n) tv.resize(3 * n);
        std::fill(tv.begin() + static_cast<std::ptrdiff_t>(3 * lo), tv.begin() + static_cast<std::ptrdiff_t>(3 * hi), 0.0);
        tb = tv.data();
      }
      kernel.template rows<Subset>(static_cast<std::size_t>(b), static_cast<std::size_t>(e), fb.data(), tb, nc[ts]);
    });
    detail::GrainLoops{nt}.for_each("lesdem::dem::contact_reduce", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t pi) {
      const auto p = static_cast<std::size_t>(pi);
      for (int t = 1; t < nt; ++t) {
        const auto& rg = range_[static_cast<std::size_t>(t)];
        if (p < rg.first || p >= rg.second) continue;
        const double* fb = fbuf_[static_cast<std::size_t>(t)].data();
        for (int d = 0; d < 3; ++d) F[3 * p + d] += fb[3 * p + d];
        if constexpr (Rotation) {
          const double* tb = tbuf_[static_cast<std::size_t>(t)].data();
          for (int d = 0; d < 3; ++d) T[3 * p + d] += tb[3 * p + d];
        }
      }
    });
    std::size_t tot = 0;
    for (auto c : nc) tot += c;
    return tot;
  }

  /// Touching pairs found by a scan of the list, then evaluated by one vectorised loop and
  /// added to the grains by a scalar one. In a dense bed about half the entries touch, at
  /// random: the scan is branch-free (every entry is written to the next slot, which only
  /// advances when it touches) because a mispredicted branch per entry cost more than the law.
  struct PairBatch {
    static constexpr int capacity = 64;
    alignas(64) std::uint32_t i[capacity], j[capacity], k[capacity];
    alignas(64) double d[3][capacity], r2[capacity];
    alignas(64) double f[3][capacity], ti[3][capacity], tj[3][capacity];
    history_type h[capacity];  // copied in and out by the scalar passes, so that the
                               // vectorised loop sees plain strided members
  };

  /// One pass's inputs, and the three loops over list rows.
  struct Kernel {
    const GrainColumns& g;
    const PairRows& list;
    const std::array<Vec3, 27>& sh;
    history_type* hist;
    Contact law;
    Rolling rolling;
    double dt;

    /// Contact forces of rows [b, e) added to F (and torques to T); nc += touching pairs.
    /// Subset: rows and entries are mapped (PairRows::rows, entry); otherwise identities.
    template <bool Subset>
    void rows(std::size_t b, std::size_t e, double* F, double* T, std::size_t& nc) const {
      const double* x = g.x;
      const double* rad = g.radius;
      const std::uint32_t* off = list.off;
      const std::uint32_t* nb = list.nb;
      const std::uint8_t* img = list.img;
      PairBatch batch;
      int q = 0;
      std::size_t count = 0;
      for (std::size_t r = b; r < e; ++r) {
        std::size_t i = r;
        if constexpr (Subset) i = list.rows[r];
        const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2], ri = rad[i];
        for (std::uint32_t kk = off[r]; kk < off[r + 1]; ++kk) {
          std::uint32_t k = kk;
          if constexpr (Subset) k = list.entry[kk];
          const std::size_t j = nb[kk];
          const detail::Separation s = detail::separation(xi0, xi1, xi2, x + 3 * j, sh[img[kk]]);
          batch.i[q] = static_cast<std::uint32_t>(i), batch.j[q] = static_cast<std::uint32_t>(j), batch.k[q] = k;
          batch.d[0][q] = s.d[0], batch.d[1][q] = s.d[1], batch.d[2][q] = s.d[2], batch.r2[q] = s.r2;
          if constexpr (has_history) {  // a pair that does not touch forgets; one that does
            batch.h[q] = hist[k];       // gets its history back from the batch
            hist[k].reset();
          }
          q += detail::touching(s.r2, ri + rad[j]);
          if (q == PairBatch::capacity) {
            evaluate(batch, q);
            scatter(batch, q, F, T);
            count += static_cast<std::size_t>(q);
            q = 0;
          }
        }
      }
      if (q > 0) {
        evaluate(batch, q);
        scatter(batch, q, F, T);
        count += static_cast<std::size_t>(q);
      }
      nc += count;
    }

    /// The law on the batch's m touching pairs: force on i (j gets minus it) and both torques.
    void evaluate(PairBatch& bt, int m) const {
      const double* v = g.v;
      const double* rad = g.radius;
      const double* mass = g.mass;
      [[maybe_unused]] const double* w = g.omega;
      [[maybe_unused]] const double* inertia = g.inertia;
      const Contact lw = law;
      [[maybe_unused]] const Rolling rl = rolling;
      const double h = dt;
      LESDEM_SIMD
      for (int q = 0; q < m; ++q) {
        const std::size_t i = bt.i[q], j = bt.j[q];
        const double dist = std::sqrt(bt.r2[q]), inv = 1.0 / dist;
        const double ri = rad[i], rj = rad[j];
        ContactPoint cp = detail::pair_point(bt.d[0][q], bt.d[1][q], bt.d[2][q], dist, inv, ri, rj, mass[i], mass[j], h);
        const Vec3& n = cp.normal;
        Vec3 vr;
        for (int c = 0; c < 3; ++c) vr[c] = v[3 * i + c] - v[3 * j + c];
        [[maybe_unused]] double ai = 0.0, aj = 0.0;
        [[maybe_unused]] Vec3 wi, wj;
        if constexpr (Rotation) {
          ai = ri - 0.5 * cp.overlap, aj = rj - 0.5 * cp.overlap;
          for (int c = 0; c < 3; ++c) wi[c] = w[3 * i + c], wj[c] = w[3 * j + c];
          detail::set_relative_motion(cp, vr, (ai * wi + aj * wj).cross(n));
        } else {
          detail::set_relative_motion(cp, vr);
        }
        const ContactForce cf = lw.force(cp, bt.h[q]);
        for (int c = 0; c < 3; ++c) bt.f[c][q] = cf.fn * n[c] + cf.ft[c];
        if constexpr (Rotation) {
          const Vec3 nxft = n.cross(cf.ft);
          Vec3 tqi = -ai * nxft, tqj = -aj * nxft;
          if constexpr (Rolling::enabled) {
            const Vec3 tr = rl.torque(cp, cf.fn, wi - wj, ReducedInertia{inertia[i] * inertia[j], inertia[i] + inertia[j]});
            tqi += tr, tqj -= tr;
          }
          for (int c = 0; c < 3; ++c) bt.ti[c][q] = tqi[c], bt.tj[c][q] = tqj[c];
        }
      }
    }

    /// Adds the batch's forces and torques to both grains of each pair, in list order, and
    /// puts the updated histories back.
    void scatter(const PairBatch& bt, int m, double* F, double* T) const {
      for (int q = 0; q < m; ++q) {
        const std::size_t i = bt.i[q], j = bt.j[q];
        if constexpr (has_history) hist[bt.k[q]] = bt.h[q];
        for (int c = 0; c < 3; ++c) F[3 * i + c] += bt.f[c][q], F[3 * j + c] -= bt.f[c][q];
        if constexpr (Rotation)
          for (int c = 0; c < 3; ++c) T[3 * i + c] += bt.ti[c][q], T[3 * j + c] += bt.tj[c][q];
      }
    }
  };

  std::vector<std::vector<double>> fbuf_, tbuf_;
  std::vector<std::pair<std::size_t, std::size_t>> range_;
  std::vector<std::size_t> nc_;  // touching pairs per thread
};

}  // namespace lesdem::dem
