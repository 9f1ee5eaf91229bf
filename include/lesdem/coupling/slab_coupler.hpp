// SPDX-License-Identifier: MIT
// The coupling over z slabs (a fluid::ChannelFlow and a dem::System on parallel::Mpi, the
// same slabs): each rank runs the whole-grid Coupler on its own slab widened by `halo` planes
// of each neighbour (the extended slab). Its grains' weights, sampling stencils and
// momentum reach into those planes; before eps and the face source are formed, each rank
// adds the shares its neighbours spread into its planes and copies the sums back into their
// halo planes (the summing halo), so every cell a rank reads holds every grain's share. The
// fluid the extended slab samples is the rank's planes plus copies of its neighbours' edge
// planes, refreshed at each interval's start. The grains must stay on their rank for the
// interval (dem::System::defer_migration, migrate_now at the interval's start: CoupledStepper
// does both), so the per-grain state of an interval stays valid.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/coupling/coupler.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/parallel/communicator.hpp"

namespace lesdem::coupling {

/// The summing halo of an extended slab: nz own planes between `halo` planes of each
/// neighbour (plane k of the extended slab is global plane k_begin - halo + k).
template <class Comm>
struct SlabHalo {
  Comm comm{};
  int nx = 1, ny = 1, nz = 1, halo = 1;  ///< cells of the extended slab's planes; own planes; halo planes a side
  int prev = 0, next = 0;                ///< the neighbouring slabs' ranks
  /// Adds the neighbours' shares in this rank's planes (their halo planes) to its own
  /// cells, then copies the sums into the neighbours' halo planes; `components` values a
  /// cell, cells numbered i + nx (j + ny k). Only the rows j < every rank's `rows` are
  /// exchanged (above them every rank's values are zero). Returns those rows. Collective.
  int sum(std::vector<double>& cells, int components, int rows) const {
    rows = static_cast<int>(comm.max(std::int64_t{rows}));
    if (rows == 0) return 0;
    const std::size_t plane_all = static_cast<std::size_t>(nx) * ny * components;
    const std::size_t band = static_cast<std::size_t>(nx) * std::min(rows, ny) * components;
    // Pack the band rows of `count` planes from `first` (planes are plane_all apart).
    send_buffer.resize(band * static_cast<std::size_t>(halo)), recv_buffer.resize(send_buffer.size());
    auto exchange = [&](int send_first, int to, int recv_first, int from, bool add, int tag) {
      std::vector<double>& out = send_buffer;
      std::vector<double>& in = recv_buffer;
      for (int k = 0; k < halo; ++k)
        std::copy_n(cells.data() + plane_all * static_cast<std::size_t>(send_first + k), band, out.data() + band * static_cast<std::size_t>(k));
      comm.sendrecv(std::span<const double>(out), to, std::span<double>(in), from, tag);
      for (int k = 0; k < halo; ++k) {
        double* o = cells.data() + plane_all * static_cast<std::size_t>(recv_first + k);
        const double* q = in.data() + band * static_cast<std::size_t>(k);
        if (add)
          for (std::size_t c = 0; c < band; ++c) o[c] += q[c];
        else
          std::copy_n(q, band, o);
      }
    };
    // The lower halo holds the previous slab's top planes, the upper halo the next's bottom.
    exchange(0, prev, nz, next, true, 500);             // my lower halo -> prev's top own planes
    exchange(nz + halo, next, halo, prev, true, 501);   // my upper halo -> next's bottom own planes
    exchange(halo, prev, nz + halo, next, false, 502);  // my bottom own planes -> prev's upper halo
    exchange(nz, next, 0, prev, false, 503);            // my top own planes -> next's lower halo
    return rows;
  }
  /// The exchanges' packed planes, kept between calls so that an interval allocates nothing
  /// once the band has been as high before.
  ///@{
  mutable std::vector<double> send_buffer, recv_buffer;
  ///@}
};

/// The coupling engine of a scene over z slabs, with the interface of Coupler
/// (begin / external / after_substep / end / source / void_fraction / save / load).
/// \tparam Policy a coupling policy  \tparam Fluid a fluid::ChannelFlow on parallel::Mpi
/// \tparam Grains a dem::System on the same communicator and slabs
template <class Policy, class Fluid, class Grains>
class SlabCoupler {
  using Grid = typename Fluid::grid_type;
  using Comm = typename Fluid::comm_type;
  using Properties = std::remove_cvref_t<decltype(std::declval<const Fluid&>().properties())>;

 public:
  /// The extended slab's fluid: what the whole-grid Coupler reads of a fluid.
  class SlabFluid {
   public:
    using grid_type = Grid;                                                      ///< the extended slab's grid
    static constexpr bool volume_averaged = volume_averaged_fluid<Fluid>;       ///< as the fluid's
    SlabFluid(const Grid& g, const Properties& props)
        : grid_(g), props_(props), u_(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_x), v_(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_y),
          w_(g.nx(), g.ny(), g.nz(), fluid::Staggering::face_z), p_(g.nx(), g.ny(), g.nz(), fluid::Staggering::centre) {}
    const Grid& grid() const { return grid_; }                           ///< the extended slab's grid
    const Properties& properties() const { return props_; }  ///< the fluid's
    double driving_acceleration() const { return drive_; }               ///< the fluid's
    const fluid::Field& u() const { return u_; }                         ///< m/s
    const fluid::Field& v() const { return v_; }                         ///< m/s
    const fluid::Field& w() const { return w_; }                         ///< m/s
    const fluid::Field& p() const { return p_; }                         ///< kinematic pressure
    /// Copies the fluid's planes and the neighbours' edge planes (whole planes, ghosts in x
    /// and y included). Collective.
    void fill(const Fluid& f, const SlabHalo<Comm>& h) {
      drive_ = f.driving_acceleration();
      props_ = f.properties();
      auto copy = [&](const fluid::Field& from, fluid::Field& to, int tag) {
        const std::size_t plane = static_cast<std::size_t>(from.index(-1, -1, 1) - from.index(-1, -1, 0));
        const std::size_t nz = static_cast<std::size_t>(h.nz), halo = static_cast<std::size_t>(h.halo);
        const double* a = from.data() + from.index(-1, -1, 0);
        double* b = to.data() + to.index(-1, -1, 0);
        std::copy_n(a, plane * nz, b + plane * halo);
        // Below: the previous slab's top planes (each rank sends its top to the next); above:
        // the next slab's bottom planes.
        h.comm.sendrecv(std::span<const double>(a + plane * (nz - halo), plane * halo), h.next, std::span<double>(b, plane * halo), h.prev, tag);
        h.comm.sendrecv(std::span<const double>(a, plane * halo), h.prev, std::span<double>(b + plane * (nz + halo), plane * halo), h.next, tag + 1);
      };
      copy(f.u(), u_, 600), copy(f.v(), v_, 602), copy(f.w(), w_, 604), copy(f.p(), p_, 606);
    }

   private:
    Grid grid_;
    Properties props_;
    double drive_ = 0.0;
    fluid::Field u_, v_, w_, p_;
  };
  using Inner = Coupler<Policy, SlabFluid, Grains, SlabHalo<Comm>>;

  /// Validates the policy and builds the extended slab of `halo_planes` a side (>= 1, at
  /// most every rank's own plane count; lesdem::Error naming it otherwise).
  SlabCoupler(const Policy& policy, const Fluid& fluid, const Grains& grains, int halo_planes = 2)
      : halo_(make_halo(fluid, halo_planes)), fluid_(extended_grid(fluid.grid(), fluid.slab(), halo_planes), fluid.properties()),
        inner_(policy, fluid_, grains, halo_, (fluid.slab().k_begin - halo_planes) * fluid.grid().dz()),
        policy_(policy), slab_(fluid.slab()), dz_(fluid.grid().dz()) {
    const auto& g = fluid.grid();
    if constexpr (Inner::returns_momentum) {
      source_.ax = fluid::Field(g.nx(), g.ny(), slab_.nz, fluid::Staggering::face_x);
      source_.ay = fluid::Field(g.nx(), g.ny(), slab_.nz, fluid::Staggering::face_y);
      source_.az = fluid::Field(g.nx(), g.ny(), slab_.nz, fluid::Staggering::face_z);
    }
  }

  /// Starts an interval: the extended slab's fluid is refreshed, then the whole-grid
  /// coupler's begin. Throws lesdem::Error on every rank when a grain's reach leaves the
  /// extended slab (more halo planes, or the grains migrated first).
  void begin(const Fluid& fluid, Grains& grains, double dt, double dt_dem) {
    check_reach(grains);
    fluid_.fill(fluid, halo_);
    inner_.begin(fluid_, grains, dt, dt_dem);
    // eps of the own planes, the fluid's cell numbering.
    const auto& e = inner_.void_fraction();
    if (e.eps.empty()) return;  // no void fraction in this scene
    const std::size_t plane = static_cast<std::size_t>(halo_.nx) * halo_.ny, own = plane * static_cast<std::size_t>(halo_.nz);
    const std::size_t first = plane * static_cast<std::size_t>(halo_.halo);
    eps_.minimum = e.minimum;
    eps_.eps.assign(e.eps.begin() + static_cast<std::ptrdiff_t>(first), e.eps.begin() + static_cast<std::ptrdiff_t>(first + own));
    eps_.fluid_per_solid.assign(e.fluid_per_solid.begin() + static_cast<std::ptrdiff_t>(first),
                                e.fluid_per_solid.begin() + static_cast<std::ptrdiff_t>(first + own));
    if (!e.solid.empty())
      eps_.solid.assign(e.solid.begin() + static_cast<std::ptrdiff_t>(first), e.solid.begin() + static_cast<std::ptrdiff_t>(first + own));
    eps_.band_rows = e.band_rows;
  }
  auto external() { return inner_.external(); }                        ///< the DEM step's hook
  void after_substep(const Grains& grains) { inner_.after_substep(grains); }  ///< see Coupler::after_substep
  /// Ends the interval: the face source of the own planes (two-way).
  void end(const Fluid&, const Grains& grains) {
    inner_.end(fluid_, grains);
    if constexpr (Inner::returns_momentum) {
      const FaceSource& s = inner_.source();
      auto copy = [&](const fluid::Field& from, fluid::Field& to) {
        const std::size_t plane = static_cast<std::size_t>(from.index(-1, -1, 1) - from.index(-1, -1, 0));
        std::copy_n(from.data() + from.index(-1, -1, halo_.halo), plane * static_cast<std::size_t>(slab_.nz), to.data() + to.index(-1, -1, 0));
      };
      copy(s.ax, source_.ax), copy(s.ay, source_.ay), copy(s.az, source_.az);
      source_.rows = s.rows;
    }
  }
  const FaceSource& source() const { return source_; }               ///< the own planes' source (two-way)
  const VoidFractionField& void_fraction() const { return eps_; }    ///< eps of the own planes
  double void_fraction_interval() const { return inner_.void_fraction_interval(); }  ///< see Coupler
  /// The extended slab's eps (halo planes included), for tests and diagnostics.
  const VoidFractionField& extended_void_fraction() const { return inner_.void_fraction(); }
  int halo_planes() const { return halo_.halo; }  ///< halo planes a side
  /// Saves / restores the interval state (per rank: the extended slab's sampler).
  template <class Writer>
  void save(Writer& w, const std::string& prefix = "coupling.") const { inner_.save(w, prefix); }
  /// Restores what save() wrote.
  template <class Reader>
  void load(const Reader& r, const std::string& prefix = "coupling.") { inner_.load(r, prefix); }

 private:
  static SlabHalo<Comm> make_halo(const Fluid& f, int halo) {
    const fluid::ZSlab& s = f.slab();
    const auto& comm = f.comm();
    require_at_least("coupling halo_planes", halo, 1);
    const int holders = fluid::slab_holders(s.nz_total, comm.size());
    if (holders != comm.size())
      throw Error("coupling over z slabs: ranks", std::to_string(comm.size()),
                  "<= the planes' holders (" + std::to_string(holders) + " of " + std::to_string(s.nz_total) + " planes): every rank needs planes");
    const std::int64_t fewest = -comm.max(std::int64_t{-s.nz});
    if (fewest < halo)
      throw Error("coupling halo_planes", std::to_string(halo), "<= the fewest planes of a rank (" + std::to_string(fewest) + ")");
    SlabHalo<Comm> h;
    h.comm = comm, h.nx = f.grid().nx(), h.ny = f.grid().ny(), h.nz = s.nz, h.halo = halo;
    h.prev = (comm.rank() + comm.size() - 1) % comm.size(), h.next = (comm.rank() + 1) % comm.size();
    return h;
  }
  static Grid extended_grid(const Grid& g, const fluid::ZSlab& s, int halo) {
    const int nz = s.nz + 2 * halo;
    return Grid(g.lx(), g.ly(), g.dz() * nz, g.nx(), g.ny(), nz, g.stretching());
  }
  // Every grain's reach (its void-fraction support) must lie inside the extended slab.
  void check_reach(const Grains& grains) const {
    const auto& p = grains.particles();
    const double* x = p.template data<dem::field::Position>();
    const double* r = p.template data<dem::field::Radius>();
    const double lo = (slab_.k_begin - halo_.halo) * dz_, hi = lo + (slab_.nz + 2 * halo_.halo) * dz_;
    double worst = 0.0, at = 0.0;
    for (std::size_t i = 0; i < grains.size(); ++i) {
      double reach = r[i] + dz_;  // cell-bound methods: the grain's cells and a stencil cell
      if constexpr (requires { policy_.void_fraction.cutoff; policy_.void_fraction.smoothing; })
        reach = std::max(reach, policy_.void_fraction.cutoff * policy_.void_fraction.smoothing * 2.0 * r[i] + dz_);
      const double out = std::max(lo - (x[3 * i + 2] - reach), (x[3 * i + 2] + reach) - hi);
      if (out > worst) worst = out, at = x[3 * i + 2];
    }
    if (halo_.comm.max(worst) > 0.0)
      throw Error("coupling halo_planes", std::to_string(halo_.halo),
                  "enough planes for every grain's reach (a grain at z " + std::to_string(at) + " m reaches " + std::to_string(worst) +
                      " m past rank " + std::to_string(halo_.comm.rank()) + "'s extended slab; more halo planes, or migrate the grains first)");
  }

  SlabHalo<Comm> halo_;
  SlabFluid fluid_;
  Inner inner_;
  Policy policy_;
  fluid::ZSlab slab_;
  double dz_ = 0.0;
  VoidFractionField eps_;
  FaceSource source_;
};

}  // namespace lesdem::coupling
