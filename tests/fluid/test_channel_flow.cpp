// SPDX-License-Identifier: MIT
// ChannelFlow verification: laminar Poiseuille flow converges with 2nd order on stretched
// grids, 2-D Taylor-Green decay at the analytic rate, constant flow rate held to round-off
// with a momentum source acting, bit-identical restart, clear errors on bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "lesdem/fluid.hpp"
#include "lesdem/io/checkpoint.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

using Explicit = time::LowStorageRK3<time::ExplicitDiffusion>;
using Implicit = time::LowStorageRK3<time::CrankNicolsonWallNormal>;

TEMPLATE_TEST_CASE("laminar Poiseuille flow converges with second order on stretched grids", "[fluid][verification]",
                   Explicit, Implicit) {
  const double nu = 1.0, f = 2.0, ly = 2.0;  // exact u = f/(2 nu) y (ly - y), u_max = 1
  double err[3];
  const int nys[3] = {12, 24, 48};
  for (int n = 0; n < 3; ++n) {
    const int ny = nys[n];
    const Geo g(1.0, ly, 1.0, 2, ny, 2, grid::GeometricStretching{3.0});
    ChannelFlow<Geo, sgs::None, forcing::ConstantPressureGradient, TestType> flow(
        g, FluidProperties{1000.0, nu}, {}, forcing::ConstantPressureGradient{f});
    auto exact = [&](double y) { return f / (2 * nu) * y * (ly - y); };
    flow.set_profile(exact);
    const double dt = 0.9 * flow.stable_dt(0.5);
    const double t_end = 0.6 * ly * ly / nu;  // slowest error mode decays by exp(-6)
    while (flow.time() < t_end) flow.step(dt);
    double e = 0.0;
    for (int j = 0; j < ny; ++j) e = std::max(e, std::abs(flow.u()(0, j, 0) - exact(g.yc(j))));
    err[n] = e;
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  INFO("max errors " << err[0] << " " << err[1] << " " << err[2] << ", orders " << p1 << " " << p2);
  CHECK(err[2] < 5e-3);
  CHECK(p1 > 1.8);
  CHECK(p2 > 1.85);
}

TEMPLATE_TEST_CASE("wall-normal diffusion of a sine mode decays at the analytic rate", "[fluid][verification]",
                   Explicit, Implicit) {
  // u = sin(pi y / ly) is an exact eigenmode with rate nu (pi/ly)^2, for u and (in x) for w
  const double nu = 1e-3, ly = 1.0, k = std::numbers::pi / ly;
  const grid::ChannelGrid<grid::TanhStretching> g(0.1, ly, 0.1, 2, 64, 2, grid::TanhStretching{1.5});
  ChannelFlow<decltype(g), sgs::None, forcing::ConstantPressureGradient, TestType> flow(g, FluidProperties{1000.0, nu});
  flow.set_profile([&](double y) { return std::sin(k * y); });
  for (int kk = 0; kk < 2; ++kk)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 2; ++i) flow.w()(i, j, kk) = 0.5 * std::sin(k * g.yc(j));
  flow.refresh();
  const double a0 = flow.u()(0, 32, 0), b0 = flow.w()(0, 32, 0);
  const double t_end = 0.3 / (nu * k * k);
  const double dt = std::min(flow.stable_dt(0.5), t_end / 40);
  while (flow.time() < t_end - 1e-12) flow.step(std::min(dt, t_end - flow.time()));
  const double rate_u = -std::log(flow.u()(0, 32, 0) / a0) / flow.time();
  const double rate_w = -std::log(flow.w()(0, 32, 0) / b0) / flow.time();
  INFO("rates " << rate_u << " " << rate_w << " analytic " << nu * k * k << " steps " << flow.steps());
  CHECK(rate_u == Approx(nu * k * k).epsilon(2e-3));
  CHECK(rate_w == Approx(nu * k * k).epsilon(2e-3));
}

TEST_CASE("2-D Taylor-Green vortex in the x-z plane decays at the analytic rate", "[fluid][verification]") {
  using G = grid::ChannelGrid<grid::UniformStretching>;
  const double nu = 0.01, k = 2.0 * std::numbers::pi;
  const int n = 32;
  const G g(1.0, 2.0, 1.0, n, 8, n);
  ChannelFlow<G, sgs::None, forcing::ConstantPressureGradient> flow(g, FluidProperties{1000.0, nu});
  for (int kk = 0; kk < n; ++kk)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < n; ++i) {
        const double xu = i * g.dx(), zu = (kk + 0.5) * g.dz(), xw = (i + 0.5) * g.dx(), zw = kk * g.dz();
        flow.u()(i, j, kk) = std::sin(k * xu) * std::cos(k * zu);
        flow.w()(i, j, kk) = -std::cos(k * xw) * std::sin(k * zw);
      }
  flow.refresh();
  auto amplitude = [&] {  // projection on the mode at the channel centre rows (far from walls)
    double a = 0.0;
    for (int kk = 0; kk < n; ++kk)
      for (int i = 0; i < n; ++i)
        a += flow.u()(i, 3, kk) * std::sin(k * i * g.dx()) * std::cos(k * (kk + 0.5) * g.dz());
    return a * 4.0 / (n * n);
  };
  const double a0 = amplitude();
  const double dt = flow.stable_dt(0.5);
  while (flow.time() < 0.5 - 1e-12) flow.step(std::min(dt, 0.5 - flow.time()));
  // discrete (modified-wavenumber) and continuous rates
  const double kmod2 = 2.0 * (2.0 - 2.0 * std::cos(k * g.dx())) / (g.dx() * g.dx());
  const double rate = -std::log(amplitude() / a0) / flow.time();
  INFO("rate " << rate << " analytic " << 2 * nu * k * k << " discrete " << nu * kmod2);
  CHECK(rate == Approx(nu * kmod2).epsilon(2e-3));
  CHECK(rate == Approx(2.0 * nu * k * k).epsilon(1e-2));
  CHECK(flow.max_divergence() * g.dx() / flow.max_velocity() < 1e-13);
}

namespace {
struct Brake {  // a streamwise momentum sink acting in every substage
  int calls = 0;
  template <class Flow>
  void apply(Flow& flow, double dt) {
    ++calls;
    for (int k = 0; k < flow.grid().nz(); ++k)
      for (int j = 0; j < flow.grid().ny(); ++j)
        for (int i = 0; i < flow.grid().nx(); ++i) flow.u()(i, j, k) *= 1.0 - 50.0 * dt;
  }
};
}  // namespace

TEMPLATE_TEST_CASE("constant flow rate holds the bulk velocity to round-off, with a source acting", "[fluid][forcing]",
                   equations::Incompressible, equations::VolumeAveraged) {
  const Geo g(0.3, 0.05, 0.16, 16, 24, 16, grid::GeometricStretching{10.0});
  ChannelFlow<Geo, sgs::Wale, forcing::ConstantFlowRate, Explicit, poisson::DefaultFft, TestType> flow(
      g, FluidProperties{}, {}, forcing::ConstantFlowRate{0.294});
  flow.set_turbulent(0.25, 0.0168, 0.2);
  if constexpr (TestType::volume_averaged) {  // a porous mound on the lower wall
    std::vector<double> eps(static_cast<std::size_t>(g.cells()));
    for (int k = 0; k < 16; ++k)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 16; ++i)
          eps[i + 16 * (j + 24 * static_cast<std::size_t>(k))] =
              g.yc(j) < 0.005 * std::exp(-std::pow((i - 8) / 3.0, 2) - std::pow((k - 8) / 3.0, 2)) ? 0.45 : 1.0;
    flow.set_void_fraction(eps, 0.0);
  }
  Brake brake;
  for (int s = 0; s < 10; ++s) {
    flow.step(flow.stable_dt(0.5), brake);
    CHECK(std::abs(flow.bulk_velocity() - 0.294) < 1e-15 * 0.294 * 10);
  }
  CHECK(brake.calls == 30);
  CHECK(flow.driving_acceleration() > 0.0);
  // the continuity of the equations solved, div u or div(eps u), at round-off / tolerance
  CHECK(flow.max_mass_residual() * g.dy(0) / flow.max_velocity() < 1e-12);
}

TEST_CASE("restart from a checkpoint is bit-identical; damaged checkpoints are refused", "[fluid][checkpoint]") {
  const Geo g(0.3, 0.05, 0.16, 16, 16, 8, grid::GeometricStretching{6.0});
  using Flow = ChannelFlow<Geo, sgs::Wale, forcing::ConstantFlowRate>;
  const auto dir = std::filesystem::temp_directory_path() / ("lesdem_fluid_ckpt_" + std::to_string(::getpid()));
  const auto file = dir / "fluid.ckpt";
  Flow a(g, FluidProperties{});
  a.set_turbulent(0.294, 0.0168, 0.2);
  for (int s = 0; s < 3; ++s) a.step(a.stable_dt(0.5)), a.sample_statistics();
  io::save_checkpoint(file, a);
  for (int s = 0; s < 4; ++s) a.step(a.stable_dt(0.5)), a.sample_statistics();
  Flow b(g, FluidProperties{});
  io::load_checkpoint(file, b);
  CHECK(b.steps() == 3);
  for (int s = 0; s < 4; ++s) b.step(b.stable_dt(0.5)), b.sample_statistics();
  CHECK(a.time() == b.time());
  CHECK(std::memcmp(a.u().data(), b.u().data(), a.u().size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.v().data(), b.v().data(), a.v().size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.w().data(), b.w().data(), a.w().size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.p().data(), b.p().data(), a.p().size() * sizeof(double)) == 0);
  CHECK(a.statistics().sums() == b.statistics().sums());
  // a truncated file is refused with a clear error, and the state is untouched
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size / 2);
  Flow c(g, FluidProperties{});
  CHECK_THROWS_AS(io::load_checkpoint(file, c), lesdem::Error);
  CHECK(c.steps() == 0);
  // a checkpoint of another grid is refused
  io::save_checkpoint(file, b);
  Flow d(Geo(0.3, 0.05, 0.16, 16, 16, 8, grid::GeometricStretching{7.0}), FluidProperties{});
  CHECK_THROWS_WITH(io::load_checkpoint(file, d), Catch::Contains("grid"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("bad fluid input gives a clear lesdem::Error", "[fluid][errors]") {
  const Geo g(0.3, 0.05, 0.16, 8, 8, 8, grid::GeometricStretching{2.0});
  CHECK_THROWS_WITH((ChannelFlow<Geo>(g, FluidProperties{1000.0, -1e-6})), Catch::Contains("FluidProperties.viscosity"));
  CHECK_THROWS_WITH((ChannelFlow<Geo>(g, FluidProperties{0.0, 1e-6})), Catch::Contains("FluidProperties.density"));
  CHECK_THROWS_WITH((ChannelFlow<Geo, sgs::Wale>(g, FluidProperties{}, sgs::Wale{-0.3})), Catch::Contains("Wale.cw"));
  ChannelFlow<Geo> flow(g, FluidProperties{});
  flow.set_laminar(0.3);
  CHECK_THROWS_WITH(flow.stable_dt(1.5), Catch::Contains("cfl"));
  CHECK_THROWS_WITH(flow.stable_dt(0.0), Catch::Contains("cfl"));
  CHECK_THROWS_WITH(flow.step(-1e-3), Catch::Contains("dt"));
  CHECK(flow.stable_dt(1.0) == Approx(2.0 * flow.stable_dt(0.5)).epsilon(1e-12));
  // a NaN or infinite start velocity is refused before it fills the field
  const double u_before = flow.bulk_velocity();
  CHECK_THROWS_WITH(flow.set_laminar(std::nan("")), Catch::Contains("set_laminar ub = nan") && Catch::Contains("finite"));
  CHECK_THROWS_WITH(flow.set_laminar(HUGE_VAL), Catch::Contains("set_laminar ub = inf"));
  CHECK_THROWS_WITH(flow.set_turbulent(std::nan(""), 0.01), Catch::Contains("set_turbulent ub"));
  CHECK(flow.bulk_velocity() == u_before);
  CHECK(std::isfinite(flow.max_velocity()));
  CHECK_NOTHROW(flow.set_laminar(-0.3));  // a reversed flow is a flow
}

TEST_CASE("each wall's shear stress: Poiseuille's on both, the two differ in a perturbed field, their mean is the both-wall value",
          "[fluid][wall_stress]") {
  const Geo g(0.3, 0.05, 0.16, 8, 32, 8, grid::GeometricStretching{2.0});
  ChannelFlow<Geo> flow(g, FluidProperties{1000.0, 1e-6});
  flow.set_laminar(0.3);
  const double bottom = flow.wall_shear_stress(ChannelWall::bottom), top = flow.wall_shear_stress(ChannelWall::top);
  // Poiseuille: tau_w = 3 nu U_b / delta (first-cell gradient: within the grid's first-order estimate)
  CHECK(bottom == Approx(3e-6 * 0.3 / 0.025).epsilon(0.05));
  CHECK(top == Approx(bottom).epsilon(1e-12));
  CHECK(flow.wall_shear_stress() == Approx(0.5 * (bottom + top)).epsilon(1e-12));
  // A perturbed field differs wall by wall; the both-wall value stays their mean.
  flow.set_turbulent(0.3, 0.02, 0.3, 7);
  const double b2 = flow.wall_shear_stress(ChannelWall::bottom), t2 = flow.wall_shear_stress(ChannelWall::top);
  CHECK(std::abs(b2 - t2) > 1e-9 * std::abs(b2));  // the walls are sampled apart (one wall twice would give 0)
  CHECK(flow.wall_shear_stress() == Approx(0.5 * (b2 + t2)).epsilon(1e-12));
}

TEST_CASE("Crank-Nicolson is consistent with the explicit scheme (2nd order in dt)",
          "[fluid][verification]") {
  const Geo g(0.3, 0.05, 0.16, 12, 16, 12, grid::GeometricStretching{4.0});
  // sgs::None: with WALE the difference converges at first order only (open, see
  // docs/fluid-notes.md), so the variable-viscosity implicit path is not covered here
  using Ex = ChannelFlow<Geo, sgs::None, forcing::ConstantFlowRate, Explicit>;
  using Cn = ChannelFlow<Geo, sgs::None, forcing::ConstantFlowRate, Implicit>;
  const FluidProperties props{1000.0, 2e-5};  // viscous enough that the y-diffusion matters
  Ex probe(g, props);
  probe.set_turbulent(0.294, 0.03, 0.3);
  const double dt0 = 0.5 * probe.stable_dt(0.5), t_end = 8 * dt0;
  auto difference = [&](int refine) {
    Ex a(g, props);
    Cn b(g, props);
    a.set_turbulent(0.294, 0.03, 0.3);
    b.set_turbulent(0.294, 0.03, 0.3);
    const int n = 8 * refine;
    for (int s = 0; s < n; ++s) a.step(t_end / n), b.step(t_end / n);
    double d = 0.0, ref = 0.0;
    for (int k = 0; k < 12; ++k)
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 12; ++i) {
          d += std::pow(a.u()(i, j, k) - b.u()(i, j, k), 2) + std::pow(a.w()(i, j, k) - b.w()(i, j, k), 2) +
               std::pow(a.v()(i, j, k) - b.v()(i, j, k), 2);
          ref += std::pow(a.u()(i, j, k) - 0.294, 2);
        }
    return std::sqrt(d / ref);
  };
  const double d1 = difference(1), d2 = difference(2);
  INFO("relative difference " << d1 << " (dt) " << d2 << " (dt/2), ratio " << d1 / d2);
  CHECK(d1 < 1e-2);
  CHECK(d1 / d2 > 3.0);
}
