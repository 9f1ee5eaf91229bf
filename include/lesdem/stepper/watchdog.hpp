// SPDX-License-Identifier: MIT
// Run-time watchdogs for long runs: NaN/Inf detection that names the field or grain and
// where it is, a CFL monitor, a maximum-overlap monitor (overlap / d), each stopping the
// run cleanly with the reason (RunStopped) so the driver can write a final checkpoint.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/parallel/communicator.hpp"
#include "lesdem/parallel/serial.hpp"

namespace lesdem {

/// Thrown by a watchdog: the run must stop; what() says why and where.
class RunStopped : public Error {
 public:
  /// `why`: what happened and where.
  explicit RunStopped(const std::string& why) : Error("lesdem: run stopped: " + why) {}
};

/// Limits of a Watchdog (all > 0).
struct WatchdogLimits {
  double max_cfl = 1.0;              ///< stop when dt / stable_dt(CFL = 1) exceeds this
  double max_overlap_ratio = 0.05;   ///< stop when the largest overlap / diameter exceeds this
  long long every = 1;               ///< check every this many steps (>= 1)
};

/// Checks a CoupledStepper's state after a step; throws RunStopped with the location.
class Watchdog {
 public:
  /// Validates the limits (throws lesdem::Error when one is not positive).
  explicit Watchdog(WatchdogLimits lim = {}) : lim_(lim) {
    require_positive("watchdog.max_cfl", lim.max_cfl);
    require_positive("watchdog.max_overlap_ratio", lim.max_overlap_ratio);
    require_at_least("watchdog.every", lim.every, 1);
  }

  double last_cfl() const { return cfl_; }                   ///< CFL of the last fluid check
  double last_overlap_ratio() const { return overlap_; }     ///< overlap / diameter of the last grain check

  /// The observer: checks the fluid and the grains every `every` steps.
  template <class Sim>
  void operator()(Sim& sim) {
    if (sim.steps() % lim_.every != 0) return;
    if constexpr (Sim::has_fluid) check_fluid(sim.fluid(), sim.last_dt(), sim.time());
    if constexpr (Sim::has_grains) check_grains(sim.grains(), sim.time());
  }

  /// Throws RunStopped for a non-finite u, v, w or p, or a CFL above max_cfl (dt in s). A
  /// fluid over ranks scans its own planes and every rank stops when one finds a fault.
  template <class Fluid>
  void check_fluid(const Fluid& f, double dt, double t) {
    const auto& g = f.grid();
    int nz = g.nz(), k0 = 0;  // the planes held here, and the first one's global index
    if constexpr (requires { f.slab(); }) nz = f.slab().nz, k0 = f.slab().k_begin;
    std::string fault;
    auto scan = [&](const auto& fld, const char* name, bool yface) {
      const int ny = yface ? g.ny() + 1 : g.ny();
      for (int k = 0; k < nz && fault.empty(); ++k)
        for (int j = 0; j < ny && fault.empty(); ++j)
          for (int i = 0; i < g.nx(); ++i)
            if (!std::isfinite(fld(i, j, k))) {
              char buf[256];
              std::snprintf(buf, sizeof buf, "non-finite fluid %s = %g at cell (%d, %d, %d), y = %.4g m, t = %.6g s", name,
                            fld(i, j, k), i, j, k + k0, yface ? g.yf(j) : g.yc(j), t);
              fault = buf;
              break;
            }
    };
    scan(f.u(), "u", false), scan(f.v(), "v", true), scan(f.w(), "w", false), scan(f.p(), "p", false);
    stop_if_any(comm_of(f), fault);
    if (dt > 0) {
      cfl_ = dt / f.stable_dt(1.0);  // the smallest over ranks
      if (cfl_ > lim_.max_cfl) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "CFL %.3g above the limit %.3g at t = %.6g s (dt = %.3g s)", cfl_, lim_.max_cfl, t, dt);
        throw RunStopped(buf);
      }
    }
  }

  /// Throws RunStopped for a non-finite grain position or velocity, or an overlap above
  /// max_overlap_ratio. Grains over ranks: every rank stops when one finds a fault.
  template <class Grains>
  void check_grains(const Grains& gr, double t) {
    const auto& p = gr.particles();
    std::string fault;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 x = p.template get<dem::field::Position>(i), v = p.template get<dem::field::Velocity>(i);
      if (!x.allFinite() || !v.allFinite()) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "non-finite grain id %llu: position (%g, %g, %g), velocity (%g, %g, %g), t = %.6g s",
                      static_cast<unsigned long long>(p.template get<dem::field::GlobalId>(i)), x.x(), x.y(), x.z(), v.x(),
                      v.y(), v.z(), t);
        fault = buf;
        break;
      }
    }
    stop_if_any(comm_of(gr), fault);
    if constexpr (requires { gr.max_overlap_ratio(); }) {
      overlap_ = comm_of(gr).max(gr.max_overlap_ratio());
      if (overlap_ > lim_.max_overlap_ratio) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "largest overlap %.3g of a diameter above the limit %.3g at t = %.6g s", overlap_,
                      lim_.max_overlap_ratio, t);
        throw RunStopped(buf);
      }
    }
  }

 private:
  // The part's communicator (a part without one is on one rank).
  template <class Part>
  static auto comm_of(const Part& part) {
    if constexpr (requires { part.comm(); }) return part.comm();
    else return parallel::Serial{};
  }
  // A fault found on any rank stops every rank (none is left waiting in a collective); the
  // rank that found it names it, the others say where to look.
  template <class Comm>
  static void stop_if_any(const Comm& comm, const std::string& fault) {
    const bool here = !fault.empty();
    if (!parallel::any_rank(comm, here)) return;
    if (comm.size() == 1) throw RunStopped(fault);
    throw RunStopped(here ? fault + " (rank " + std::to_string(comm.rank()) + ")" : "a fault on another rank (named in that rank's message)");
  }

  WatchdogLimits lim_;
  double cfl_ = 0, overlap_ = 0;
};

}  // namespace lesdem
