// SPDX-License-Identifier: MIT
// Channel grid and stretching laws: the paper's grid (Table II), symmetry, bad input.
#include <catch2/catch.hpp>

#include <cmath>

#include "lesdem/grid.hpp"

using namespace lesdem::grid;

TEMPLATE_TEST_CASE("every stretching gives a valid symmetric grid", "[grid]", UniformStretching,
                   GeometricStretching, TanhStretching) {
  TestType s{};
  if constexpr (std::is_same_v<TestType, GeometricStretching>) s.expansion_ratio = 8.0;
  const ChannelGrid<TestType> g(1.0, 2.0, 0.5, 8, 32, 4, s);
  CHECK(g.yf(0) == 0.0);
  CHECK(g.yf(32) == 2.0);
  double sum = 0.0;
  for (int j = 0; j < g.ny(); ++j) {
    REQUIRE(g.dy(j) > 0.0);
    CHECK(g.yc(j) == Approx(0.5 * (g.yf(j) + g.yf(j + 1))));
    CHECK(g.dy(j) == Approx(g.dy(g.ny() - 1 - j)).epsilon(1e-12));  // mirror symmetric
    CHECK(g.locate_y(g.yc(j)) == j);
    sum += g.dy(j);
  }
  CHECK(sum == Approx(2.0).epsilon(1e-14));
  CHECK(g.dx() == Approx(0.125));
  CHECK(g.dz() == Approx(0.125));
  CHECK(g.locate_y(-1.0) == 0);
  CHECK(g.locate_y(3.0) == g.ny() - 1);
  CHECK(g.dyc(0) == g.dy(0));
  CHECK(g.dyc(5) == Approx(g.yc(5) - g.yc(4)));
}

TEST_CASE("the paper's grid reproduces Table II (dy+ = 0.91 at the wall, 17.2 at the centre)", "[grid]") {
  const double u_star = 0.0168, nu = 1e-6;
  const ChannelGrid<GeometricStretching> g(0.3, 0.05, 0.16, 150, 150, 160, GeometricStretching{19.0});
  CHECK(g.dx() == Approx(2e-3));
  CHECK(g.dz() == Approx(1e-3));
  CHECK(g.dy(0) == Approx(5.42e-5).epsilon(0.005));
  CHECK(g.dy(74) / g.dy(0) == Approx(19.0).epsilon(1e-10));
  CHECK(g.dy(0) * u_star / nu == Approx(0.91).margin(0.005));
  CHECK(g.dy(74) * u_star / nu == Approx(17.2).margin(0.1));
  CHECK(g.dy(75) == Approx(g.dy(74)).epsilon(1e-12));
  // the same grid from the first-cell height (blockMesh-style)
  const ChannelGrid<GeometricStretching> h(0.3, 0.05, 0.16, 150, 150, 160, GeometricStretching{1.0, g.dy(0)});
  for (int j = 0; j <= 150; ++j) REQUIRE(h.yf(j) == Approx(g.yf(j)).epsilon(1e-9));
  // bench64 grading (peers/openfoam-channel/grading.py 32 0.025 5.95e-5 -> r = 1.1215...)
  const ChannelGrid<GeometricStretching> b(0.3, 0.05, 0.16, 64, 64, 64, GeometricStretching{1.0, 5.95e-5});
  CHECK(b.dy(0) == Approx(5.95e-5).epsilon(1e-9));
}

TEST_CASE("tanh stretching clusters at the walls as beta grows", "[grid]") {
  const ChannelGrid<TanhStretching> a(1, 2, 1, 4, 64, 4, TanhStretching{1.0});
  const ChannelGrid<TanhStretching> b(1, 2, 1, 4, 64, 4, TanhStretching{3.0});
  CHECK(b.dy(0) < a.dy(0));
  CHECK(b.dy(32) > a.dy(32));
  const double beta = 3.0;
  CHECK(b.yf(1) == Approx(1.0 + std::tanh(beta * (2.0 / 64 - 1.0)) / std::tanh(beta)));
}

TEST_CASE("bad grid input gives a clear lesdem::Error", "[grid]") {
  using G = ChannelGrid<UniformStretching>;
  CHECK_THROWS_AS(G(-1.0, 1, 1, 4, 8, 4), lesdem::Error);
  CHECK_THROWS_WITH(G(1.0, 0.0, 1, 4, 8, 4), Catch::Contains("ChannelGrid.ly"));
  CHECK_THROWS_WITH(G(1.0, 1.0, 1, 0, 8, 4), Catch::Contains("ChannelGrid.nx"));
  CHECK_THROWS_WITH(G(1.0, 1.0, 1, 4, 2, 4), Catch::Contains("ChannelGrid.ny"));
  using Geo = ChannelGrid<GeometricStretching>;
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 9, 4, GeometricStretching{2.0}), Catch::Contains("even"));
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{1.0, 0.6}), Catch::Contains("first_cell"));
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{-3.0}), Catch::Contains("expansion_ratio"));
  // an absurdly thin wall cell is refused, with the bound relative to the channel height
  CHECK_THROWS_WITH(Geo(1, 0.05, 1, 4, 150, 4, GeometricStretching{0.0, 1e-300}),
                    Catch::Contains("GeometricStretching.first_cell = 1e-300") && Catch::Contains("1e-6 ly"));
  CHECK_THROWS_WITH(Geo(1, 0.05, 1, 4, 150, 4, GeometricStretching{0.0, 4.9e-8}), Catch::Contains("first_cell"));
  CHECK_NOTHROW(Geo(1, 0.05, 1, 4, 150, 4, GeometricStretching{0.0, 5.1e-8}));  // 1e-6 ly = 5e-8 m
  // few cells: a per-cell growth of 10 bounds it (4 cells per half: dy1 >= h 9 / 9999)
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{0.0, 4.4e-4}), Catch::Contains("per-cell growth"));
  CHECK_NOTHROW(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{0.0, 4.6e-4}));
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{0.0, std::nan("")}), Catch::Contains("first_cell = nan"));
  CHECK_THROWS_WITH(Geo(1, 1, 1, 4, 8, 4, GeometricStretching{0.0, -1e-3}), Catch::Contains("first_cell"));
  CHECK_THROWS_WITH(ChannelGrid<TanhStretching>(1, 1, 1, 4, 8, 4, TanhStretching{-1.0}), Catch::Contains("beta"));
  // a user law that inverts cells is refused
  struct Inverting {
    using category = grid_stretching_tag;
    std::vector<double> faces(int ny, double ly) const {
      std::vector<double> f(static_cast<std::size_t>(ny) + 1);
      for (int j = 0; j <= ny; ++j) f[static_cast<std::size_t>(j)] = ly * j / ny;
      std::swap(f[1], f[2]);
      return f;
    }
  };
  CHECK_THROWS_WITH(ChannelGrid<Inverting>(1, 1, 1, 4, 8, 4), Catch::Contains("inverts"));
}
