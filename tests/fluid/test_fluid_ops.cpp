// SPDX-License-Identifier: MIT
// Operator-level checks: the direct Poisson solver (manufactured solution, both FFT
// backends), projection to round-off, discrete kinetic-energy conservation of the
// advection operator, and the SGS closures on known gradients.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "lesdem/fluid.hpp"

#include "common/reference_laplacian.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
void fill_random(Field& f, int ny_points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int k = 0; k < f.nz(); ++k)
    for (int j = 0; j < ny_points; ++j)
      for (int i = 0; i < f.nx(); ++i) f(i, j, k) = d(rng);
}
using lesdem::testing::reference_laplacian;
// max |phi - exact - c| / max |exact|, c the mean offset of the first row (the solver's gauge).
double gauge_error(const Field& phi, const Field& exact, int ny) {
  const int nx = phi.nx(), nz = phi.nz();
  double shift = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) shift += (phi(i, 0, k) - exact(i, 0, k)) / (nx * nz);
  double err = 0.0, sol_max = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        err = std::max(err, std::abs(phi(i, j, k) - exact(i, j, k) - shift));
        sol_max = std::max(sol_max, std::abs(exact(i, j, k)));
      }
  return err / sol_max;
}
}  // namespace

#if defined(LESDEM_HAS_FFTW3)
#define LESDEM_TEST_FFTS poisson::EigenFft, poisson::Fftw
#else
#define LESDEM_TEST_FFTS poisson::EigenFft
#endif

TEMPLATE_TEST_CASE("FFT-tridiagonal Poisson solver is exact on a stretched grid", "[fluid][poisson]", LESDEM_TEST_FFTS) {
  const int nx = GENERATE(16, 12), nz = GENERATE(8, 10);
  const Geo g(1.3, 2.0, 0.7, nx, 24, nz, grid::GeometricStretching{6.0});
  Field exact(nx, 24, nz, Staggering::centre), phi(exact);
  fill_random(exact, 24, 7);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < nx; ++i) phi(i, j, k) = reference_laplacian(g, exact, i, j, k);
  poisson::FftTridiagonal<TestType> solver(g);
  solver.solve(phi);
  const double err = gauge_error(phi, exact, 24);
  INFO("max relative error " << err);
  CHECK(err < 1e-11);
}

TEST_CASE("FFT-tridiagonal solver with y-dependent weights is exact for div(w(y) grad)", "[fluid][poisson]") {
  const Geo g(1.3, 2.0, 0.7, 12, 24, 10, grid::GeometricStretching{6.0});
  std::vector<double> wc(24), wf(25, 1.0);
  for (int j = 0; j < 24; ++j) wc[j] = 0.35 + 0.65 * std::pow(std::sin(0.7 * j), 2);  // a layered bed
  for (int j = 1; j < 24; ++j) wf[j] = 0.5 * (wc[j - 1] + wc[j]);
  Field exact(12, 24, 10, Staggering::centre), phi(exact), plain(exact);
  fill_random(exact, 24, 11);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 12; ++i) phi(i, j, k) = reference_laplacian(g, exact, i, j, k, &wc, &wf);
  poisson::FftTridiagonal<> solver(g);
  solver.solve_weighted(phi, plain);  // no weights set yet: the Laplacian's inverse (rhs kept)
  solver.set_row_weights(wc, wf);
  solver.solve_weighted(phi, phi);
  const double err = gauge_error(phi, exact, 24);
  INFO("max relative error " << err);
  CHECK(err < 1e-11);
  CHECK(gauge_error(plain, exact, 24) > 1e-2);  // the weights matter
  CHECK_THROWS_WITH(solver.set_row_weights(wc, wc), Catch::Contains("set_row_weights"));
}

TEST_CASE("projection leaves div u at round-off on every stretching", "[fluid][poisson]") {
  auto check = [](auto grid) {
    ChannelFlow<decltype(grid)> flow(grid, FluidProperties{});
    fill_random(flow.u(), grid.ny(), 1);
    fill_random(flow.w(), grid.ny(), 2);
    fill_random(flow.v(), grid.ny() + 1, 3);
    flow.refresh();
    REQUIRE(flow.max_divergence() > 1.0);
    flow.project();
    double hmin = std::min(grid.dx(), grid.dz());
    for (int j = 0; j < grid.ny(); ++j) hmin = std::min(hmin, grid.dy(j));
    const double ratio = flow.max_divergence() * hmin / flow.max_velocity();
    INFO("max|div u| h / max|u| = " << ratio);
    CHECK(ratio < 1e-13);
  };
  check(grid::ChannelGrid<grid::UniformStretching>(0.3, 0.05, 0.16, 16, 16, 16));
  check(Geo(0.3, 0.05, 0.16, 16, 32, 12, grid::GeometricStretching{19.0}));
  check(grid::ChannelGrid<grid::TanhStretching>(0.3, 0.05, 0.16, 12, 24, 16, grid::TanhStretching{2.5}));
}

TEST_CASE("skew-symmetric advection conserves discrete kinetic energy to round-off", "[fluid][advection]") {
  const Geo g(1.0, 2.0, 0.8, 12, 20, 10, grid::GeometricStretching{8.0});
  const Metrics m(g);
  Field u(12, 20, 10, Staggering::face_x), v(12, 20, 10, Staggering::face_y), w(12, 20, 10, Staggering::face_z);
  Field hu(u), hv(v), hw(w);
  fill_random(u, 20, 11);
  fill_random(v, 21, 12);
  fill_random(w, 20, 13);
  update_ghosts(u);
  update_ghosts(v);
  update_ghosts(w);
  // not divergence-free on purpose: the skew form conserves energy for any field
  ops::momentum_rhs<false>(m, u, v, w, 0.0, nullptr, hu, hv, hw, ops::RhsTerms{true, false, false});
  double dke = 0.0, scale = 0.0;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 12; ++i) {
        const double a = u(i, j, k) * hu(i, j, k) * g.dy(j) + w(i, j, k) * hw(i, j, k) * g.dy(j) +
                         (j > 0 ? v(i, j, k) * hv(i, j, k) * g.dyc(j) : 0.0);
        dke += a;
        scale += std::abs(a);
      }
  INFO("sum u.H V = " << dke << " vs sum |.| = " << scale);
  REQUIRE(scale > 1.0);
  CHECK(std::abs(dke) / scale < 1e-14);
  // and the viscous operator alone dissipates
  ops::momentum_rhs<false>(m, u, v, w, 1e-3, nullptr, hu, hv, hw, ops::RhsTerms{false, true, true});
  double diss = 0.0;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 12; ++i)
        diss += u(i, j, k) * hu(i, j, k) * g.dy(j) + w(i, j, k) * hw(i, j, k) * g.dy(j) +
                (j > 0 ? v(i, j, k) * hv(i, j, k) * g.dyc(j) : 0.0);
  CHECK(diss < 0.0);
}

TEST_CASE("Smagorinsky matches its formula on a known gradient", "[fluid][sgs]") {
  const sgs::VelocityGradient g{{{0.1, 2.0, -0.3}, {0.4, -0.5, 0.2}, {0.7, 0.1, 0.4}}};
  double s2 = 0.0;  // S_ij S_ij by hand
  const double S[3][3] = {{0.1, 1.2, 0.2}, {1.2, -0.5, 0.15}, {0.2, 0.15, 0.4}};
  for (auto& r : S)
    for (double x : r) s2 += x * x;
  const sgs::SgsCell cell{1e-3, 2e-4, 0.02, 1e-6};
  const sgs::Smagorinsky smag{};
  const double f = 1.0 - std::exp(-(2e-4 * 0.02 / 1e-6) / 26.0);
  CHECK(smag.nu_t(g, cell) == Approx(std::pow(0.17 * 1e-3 * f, 2) * std::sqrt(2.0 * s2)).epsilon(1e-13));
  sgs::Smagorinsky plain{0.1, 26.0, false};
  CHECK(plain.nu_t(g, cell) == Approx(1e-8 * std::sqrt(2.0 * s2)).epsilon(1e-13));
  CHECK_THROWS_WITH(sgs::Smagorinsky{-0.1}.validate(), Catch::Contains("Smagorinsky.cs"));
}

TEST_CASE("WALE: nu_t = 0 in pure shear, y^3 at a wall, its formula otherwise", "[fluid][sgs]") {
  const sgs::Wale wale{};
  const sgs::SgsCell cell{1e-3, 1e-3, 0.0, 1e-6};
  CHECK(wale.nu_t(sgs::VelocityGradient{{{0, 35.0, 0}, {0, 0, 0}, {0, 0, 0}}}, cell) == 0.0);
  CHECK(wale.nu_t(sgs::VelocityGradient{{{0, 0, 0}, {0, 0, 0}, {0, -7.0, 0}}}, cell) == 0.0);
  // near-wall expansion of a no-slip, divergence-free field: nu_t ~ y^3
  auto grad = [](double x, double y) {
    return sgs::VelocityGradient{{{0.3 * std::cos(x) * y, 1.0 + 0.3 * std::sin(x) + 0.2 * y, 0.0},
                                  {0.15 * std::sin(x) * y * y, -0.3 * std::cos(x) * y, 0.0},
                                  {-0.2 * std::sin(x) * y, 0.2 * std::cos(x) + 0.1 * y, 0.0}}};
  };
  const double a = wale.nu_t(grad(0.7, 2e-4), cell), b = wale.nu_t(grad(0.7, 1e-4), cell);
  REQUIRE(b > 0.0);
  CHECK(a / b == Approx(8.0).epsilon(0.01));
  // a general gradient: the formula evaluated independently
  const sgs::VelocityGradient g{{{0.1, 2.0, -0.3}, {0.4, -0.5, 0.2}, {0.7, 0.1, 0.4}}};
  double g2[3][3], sd2 = 0, s2 = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      g2[i][j] = 0;
      for (int k = 0; k < 3; ++k) g2[i][j] += g[i][k] * g[k][j];
    }
  const double tr = (g2[0][0] + g2[1][1] + g2[2][2]) / 3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double sd = 0.5 * (g2[i][j] + g2[j][i]) - (i == j ? tr : 0.0), s = 0.5 * (g[i][j] + g[j][i]);
      sd2 += sd * sd;
      s2 += s * s;
    }
  const double expect = std::pow(0.325e-3, 2) * std::pow(sd2, 1.5) / (std::pow(s2, 2.5) + std::pow(sd2, 1.25));
  CHECK(wale.nu_t(g, cell) == Approx(expect).epsilon(1e-13));
  CHECK_THROWS_WITH(sgs::Wale{1.5}.validate(), Catch::Contains("Wale.cw"));
}

TEST_CASE("WALE in a channel: zero for a laminar (pure shear) profile, zero wall viscosity", "[fluid][sgs]") {
  const Geo g(0.3, 0.05, 0.16, 8, 16, 8, grid::GeometricStretching{5.0});
  ChannelFlow<Geo, sgs::Wale> flow(g, FluidProperties{});
  flow.set_laminar(0.3);
  double mx = 0.0;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 8; ++i) mx = std::max(mx, std::abs(flow.nu_t()(i, j, k)));
  CHECK(mx == 0.0);
  flow.set_turbulent(0.3, 0.017, 0.2);
  CHECK(flow.nu_t()(3, 0, 3) > 0.0);
  CHECK(flow.nu_t()(3, -1, 3) == -flow.nu_t()(3, 0, 3));  // edge average at the wall is 0
  CHECK(flow.nu_t()(3, 16, 3) == -flow.nu_t()(3, 15, 3));
}

TEST_CASE("sgs::None carries no nu_t storage and no work", "[fluid][sgs]") {
  using G = grid::ChannelGrid<grid::UniformStretching>;
  using Dns = ChannelFlow<G, sgs::None>;
  using Les = ChannelFlow<G, sgs::Wale>;
  static_assert(std::is_empty_v<Dns::nu_t_storage>);
  static_assert(!Dns::has_nu_t && Les::has_nu_t);
  static_assert(sizeof(Dns) + sizeof(Field) <= sizeof(Les));
  SUCCEED();
}
