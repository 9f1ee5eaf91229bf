// SPDX-License-Identifier: MIT
// ChannelFlow<..., equations::VolumeAveraged>: the projection meets div(eps u) = -d eps/dt
// (a moving porous slab displaces exactly its volume of water), eps = 1 is the
// incompressible solver, a porous slab carries the same volume flux at every section,
// restart is bit-identical with eps carried, and bad input is refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <typeinfo>
#include <vector>

#include "lesdem/fluid.hpp"
#include "lesdem/io/checkpoint.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;
template <class TimeScheme>
using AveragedWith = ChannelFlow<Geo, sgs::None, forcing::ConstantPressureGradient, TimeScheme, poisson::DefaultFft,
                                 equations::VolumeAveraged>;
using Explicit = time::LowStorageRK3<time::ExplicitDiffusion>;
using Implicit = time::LowStorageRK3<time::CrankNicolsonWallNormal>;
using Averaged = AveragedWith<Explicit>;
using Plain = ChannelFlow<Geo, sgs::None, forcing::ConstantPressureGradient>;

namespace {
// eps per cell (c = i + nx (j + ny k)) from eps(x, y, z) at the cell centres.
template <class F>
std::vector<double> eps_cells(const Geo& g, F&& eps) {
  std::vector<double> e(static_cast<std::size_t>(g.nx()) * g.ny() * g.nz());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        e[i + static_cast<std::size_t>(g.nx()) * (j + static_cast<std::size_t>(g.ny()) * k)] =
            eps((i + 0.5) * g.dx(), g.yc(j), (k + 0.5) * g.dz());
  return e;
}
// A smooth porous slab across the channel: eps = 1 - 0.6 exp(-((y - yc) / w)^2).
double slab(double y, double yc, double w = 0.15) { return 1.0 - 0.6 * std::exp(-std::pow((y - yc) / w, 2)); }
}  // namespace

TEMPLATE_TEST_CASE("volume-averaged: a moving porous slab displaces exactly its own volume of water",
                   "[fluid][volume_averaged]", Explicit, Implicit) {
  const Geo g(1.0, 2.0, 0.5, 4, 48, 2, grid::GeometricStretching{2.0});
  AveragedWith<TestType> flow(g, FluidProperties{1000.0, 1e-3}, {}, forcing::ConstantPressureGradient{0.0});
  const double dt = 1e-3, speed = 0.5;  // the slab rises at 0.5 m/s
  flow.set_void_fraction(eps_cells(g, [](double, double y, double) { return slab(y, 0.8); }), 0.0);
  flow.set_void_fraction(eps_cells(g, [&](double, double y, double) { return slab(y, 0.8 + speed * dt); }), dt);
  flow.step(dt);
  // 1-D continuity from the lower wall: eps_f v at face j = -(d/dt) int_0^{y_j} eps dy, with
  // the rate's small volume mean (the sampled slab's discrete volume changes a little as it
  // moves) removed as the solver does: a closed box keeps its volume of water.
  const auto& eps = flow.void_fraction();
  const auto& ey = flow.face_void_fraction(Staggering::face_y);
  auto rate = [&](int j) { return (slab(g.yc(j), 0.8 + speed * dt) - slab(g.yc(j), 0.8)) / dt; };
  double mean = 0.0;
  for (int j = 0; j < g.ny(); ++j) mean += rate(j) * g.dy(j) / g.ly();
  double flux = 0.0, worst = 0.0, vmin = 0.0;
  for (int j = 1; j < g.ny(); ++j) {
    flux -= (rate(j - 1) - mean) * g.dy(j - 1);
    worst = std::max(worst, std::abs(ey(1, j, 0) * flow.v()(1, j, 0) - flux));
    vmin = std::min(vmin, flow.v()(1, j, 0));
  }
  INFO("worst flux error " << worst << " m/s, strongest counter-flow " << vmin << " m/s");
  CHECK(eps(1, 20, 0) < 1.0);
  CHECK(vmin < -0.1);                    // water streams down through the rising slab
  CHECK(worst < 1e-9 * speed);           // as much as the slab displaces, to the solver tolerance
  // what is left of div(eps u) + d eps / dt is the volume change no closed box can take
  CHECK(std::abs(flow.max_mass_residual() - std::abs(mean)) < 1e-8 * speed / g.dy(0));
  // eps varies in y only (a flat bed): the preconditioner, built on the plane-mean eps, is
  // then the exact inverse
  CHECK(flow.pressure_iterations() <= 2);
}

TEST_CASE("volume-averaged: a porous slab across the flow carries the same flux at every section, faster inside",
          "[fluid][volume_averaged]") {
  const Geo g(1.0, 2.0, 0.5, 32, 24, 4, grid::GeometricStretching{2.0});
  Averaged flow(g, FluidProperties{1000.0, 1e-2}, {}, forcing::ConstantPressureGradient{0.0});
  flow.set_void_fraction(eps_cells(g, [](double x, double, double) { return 1.0 - 0.5 * std::exp(-std::pow((x - 0.5) / 0.1, 2)); }), 0.0);
  flow.set_laminar(1.0);
  flow.step(1e-3);
  const auto& ex = flow.face_void_fraction(Staggering::face_x);
  std::vector<double> q(g.nx(), 0.0);
  for (int i = 0; i < g.nx(); ++i)
    for (int k = 0; k < g.nz(); ++k)
      for (int j = 0; j < g.ny(); ++j) q[i] += ex(i, j, k) * flow.u()(i, j, k) * g.dy(j) * g.dz();
  double spread = 0.0;
  for (int i = 0; i < g.nx(); ++i) spread = std::max(spread, std::abs(q[i] - q[0]));
  INFO("superficial flux " << q[0] << " m^3/s, spread " << spread << ", " << flow.pressure_iterations() << " CG iterations");
  CHECK(spread < 1e-9 * q[0]);
  // in the slab (eps 0.5) the interstitial velocity is about twice that upstream
  const double inside = flow.u()(16, 12, 1), outside = flow.u()(0, 12, 1);
  INFO("interstitial velocity inside / upstream " << inside / outside << ", eps ratio " << ex(0, 12, 1) / ex(16, 12, 1));
  CHECK(inside / outside > 1.5);
}

TEST_CASE("volume-averaged with eps = 1 is the incompressible solver", "[fluid][volume_averaged]") {
  const Geo g(1.0, 2.0, 0.6, 16, 24, 12, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 2e-3};
  Averaged a(g, props, {}, forcing::ConstantPressureGradient{0.1});
  Plain b(g, props, {}, forcing::ConstantPressureGradient{0.1});
  a.set_turbulent(1.0, 0.06, 0.2);
  b.set_turbulent(1.0, 0.06, 0.2);
  a.set_void_fraction(std::vector<double>(static_cast<std::size_t>(16 * 24 * 12), 1.0), 0.0);
  const double dt = 0.5 * b.stable_dt();
  for (int s = 0; s < 5; ++s) {
    a.step(dt);
    b.step(dt);
  }
  double diff = 0.0, scale = 0.0;
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 16; ++i) {
        diff = std::max({diff, std::abs(a.u()(i, j, k) - b.u()(i, j, k)), std::abs(a.w()(i, j, k) - b.w()(i, j, k)),
                         std::abs(a.v()(i, j, k) - b.v()(i, j, k))});
        scale = std::max(scale, std::abs(b.u()(i, j, k)));
      }
  INFO("max difference " << diff << " of " << scale);
  CHECK(diff < 1e-11 * scale);
  CHECK(a.pressure_iterations() <= 1);  // the preconditioner is then the exact inverse
}

TEMPLATE_TEST_CASE("volume-averaged restart carries eps and its rate: bit-identical", "[fluid][volume_averaged][checkpoint]",
                   Explicit, Implicit) {
  using Averaged = AveragedWith<TestType>;
  const Geo g(1.0, 2.0, 0.5, 8, 16, 4, grid::GeometricStretching{2.0});
  auto eps_at = [&](double t) {
    return eps_cells(g, [t](double x, double y, double) { return slab(y, 0.7 + 0.3 * t + 0.05 * std::sin(6.28 * x)); });
  };
  const double dt = 2e-3;
  auto make = [&] {
    Averaged f(g, FluidProperties{1000.0, 1e-3}, {}, forcing::ConstantPressureGradient{0.5});
    f.set_laminar(0.5);
    return f;
  };
  Averaged a = make();
  a.set_void_fraction(eps_at(0), 0.0);
  a.step(dt);
  a.set_void_fraction(eps_at(dt), dt);
  a.step(dt);
  // One file per instantiation: ctest runs the Explicit and Implicit cases side by side.
  const auto path = std::filesystem::temp_directory_path() / ("lesdem_va_restart_" + std::to_string(typeid(TestType).hash_code()) + ".bin");
  io::save_checkpoint(path, a);
  Averaged b = make();
  io::load_checkpoint(path, b);
  for (Averaged* f : {&a, &b}) {
    f->step(dt);
    f->set_void_fraction(eps_at(3 * dt), dt);
    f->step(dt);
  }
  bool same = true;
  for (std::size_t q = 0; q < a.u().size(); ++q) same = same && a.u().data()[q] == b.u().data()[q];
  for (std::size_t q = 0; q < a.p().size(); ++q) same = same && a.p().data()[q] == b.p().data()[q];
  CHECK(same);
  CHECK(a.void_fraction()(3, 5, 1) == b.void_fraction()(3, 5, 1));
  std::filesystem::remove(path);
}

TEST_CASE("volume-averaged bad input gives a clear lesdem::Error", "[fluid][volume_averaged][errors]") {
  const Geo g(1.0, 2.0, 0.5, 4, 8, 2, grid::GeometricStretching{2.0});
  const FluidProperties props{1000.0, 1e-3};
  CHECK_THROWS_WITH(Averaged(g, props, {}, {}, equations::VolumeAveraged{.tolerance = 0.0}),
                    Catch::Contains("VolumeAveraged.tolerance"));
  CHECK_THROWS_WITH(Averaged(g, props, {}, {}, equations::VolumeAveraged{.max_iterations = 0}),
                    Catch::Contains("VolumeAveraged.max_iterations"));
  Averaged f(g, props);
  CHECK_THROWS_WITH(f.set_void_fraction(std::vector<double>(10, 1.0), 0.0), Catch::Contains("void-fraction cells"));
  std::vector<double> e(64, 1.0);
  e[7] = 0.0;
  CHECK_THROWS_WITH(f.set_void_fraction(e, 0.0), Catch::Contains("void fraction of cell 7") && Catch::Contains("(0, 1]"));
  e[7] = std::nan("");
  CHECK_THROWS_WITH(f.set_void_fraction(e, 0.0), Catch::Contains("void fraction of cell 7"));
  e[7] = 0.5;
  CHECK_THROWS_WITH(f.set_void_fraction(e, -1.0), Catch::Contains("interval since the previous void fraction"));
  // a contrast of 1000 cannot converge in one iteration
  Averaged tight(g, props, {}, forcing::ConstantPressureGradient{1.0}, equations::VolumeAveraged{.max_iterations = 1});
  tight.set_void_fraction(eps_cells(g, [](double x, double, double) { return x < 0.5 ? 1.0 : 1e-3; }), 0.0);
  tight.set_laminar(1.0);
  CHECK_THROWS_WITH(tight.step(1e-3), Catch::Contains("VolumeAveraged.max_iterations"));
}
