// SPDX-License-Identifier: MIT
// Void-fraction methods and interpolation on the stretched channel grid: volume
// conservation (across periodic boundaries and at walls), the thin-wall-cell case of the
// paper's grid, and exactness of interpolation on linear fields.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <tuple>

#include "lesdem/coupling/interpolation.hpp"
#include "lesdem/coupling/void_fraction_field.hpp"
#include "lesdem/coupling/voidfraction/centre.hpp"
#include "lesdem/coupling/voidfraction/divided.hpp"
#include "lesdem/coupling/voidfraction/kernel.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"

using namespace lesdem;
using namespace lesdem::coupling;
using Grid = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
Grid small_grid() { return Grid(0.02, 0.01, 0.01, 10, 24, 8, grid::GeometricStretching{.expansion_ratio = 6.0}); }

struct PointGrains {
  std::vector<Vec3> x;
  std::vector<double> r;
  double volume() const {
    double v = 0;
    for (double ri : r) v += 4.0 / 3.0 * M_PI * ri * ri * ri;
    return v;
  }
};

PointGrains random_grains(const Grid& g, int n, double radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-0.2 * g.lx(), 1.2 * g.lx()), uy(radius, g.ly() - radius),
      uz(-0.3 * g.lz(), 1.3 * g.lz());
  PointGrains gr;
  for (int i = 0; i < n; ++i) {
    gr.x.emplace_back(ux(rng), uy(rng), uz(rng));  // some outside [0, L): periodic images
    gr.r.push_back(radius);
  }
  // PointGrains touching both walls and straddling the periodic corners.
  gr.x.emplace_back(0.0, radius, 0.0), gr.r.push_back(radius);
  gr.x.emplace_back(g.lx() - 1e-9, g.ly() - radius, g.lz() - 1e-9), gr.r.push_back(radius);
  return gr;
}
}  // namespace

using Methods = std::tuple<voidfraction::Centre, voidfraction::Divided, voidfraction::Kernel>;

TEMPLATE_LIST_TEST_CASE("void fraction conserves grain volume to round-off", "[coupling][voidfraction]", Methods) {
  const Grid g = small_grid();
  const PointGrains gr = random_grains(g, 200, 2.5e-4, 7);
  GrainWeights w;
  w.build(TestType{}, g, gr.x.size(), [&](std::size_t i) { return gr.x[i]; }, [&](std::size_t i) { return gr.r[i]; });
  for (std::size_t i = 0; i < gr.x.size(); ++i) {
    double s = 0;
    for (auto e = w.begin(i); e < w.end(i); ++e) {
      REQUIRE(w.weight(e) >= 0.0);
      s += w.weight(e);
    }
    REQUIRE(s == Approx(1.0).epsilon(1e-13));
  }
  VoidFractionField vf{.minimum = 1e-9};
  vf.update(g, w, [&](std::size_t i) { return 4.0 / 3.0 * M_PI * std::pow(gr.r[i], 3); });
  double solid = 0;
  for (std::size_t c = 0; c < vf.eps.size(); ++c) solid += (1.0 - vf.eps[c]) * cell_volume(g, static_cast<std::int64_t>(c));
  CHECK(vf.clamped_volume == 0.0);
  CHECK(solid == Approx(gr.volume()).epsilon(1e-12));
}

TEST_CASE("on the paper's wall-refined grid only the Kernel keeps a packed bed physical", "[coupling][voidfraction]") {
  // The paper's y grading (first cell 5.4e-5 m, ~9x thinner than a grain), a short box.
  const Grid g(0.01, 0.05, 0.01, 5, 150, 10, grid::GeometricStretching{.expansion_ratio = 19.0});
  REQUIRE(g.dy(0) < 6e-5);
  // A square-packed monolayer of 0.5 mm grains resting on the wall (solid fraction ~0.52).
  PointGrains gr;
  const double d = 5e-4;
  for (double x = 0.5 * d; x < g.lx(); x += d)
    for (double z = 0.5 * d; z < g.lz(); z += d) gr.x.emplace_back(x, 0.5 * d, z), gr.r.push_back(0.5 * d);
  auto eps_min = [&](auto method) {
    GrainWeights w;
    w.build(method, g, gr.x.size(), [&](std::size_t i) { return gr.x[i]; }, [&](std::size_t i) { return gr.r[i]; });
    VoidFractionField vf{.minimum = 1e-12};
    vf.update(g, w, [&](std::size_t i) { return 4.0 / 3.0 * M_PI * std::pow(gr.r[i], 3); });
    double m = 1.0;  // the unclamped porosity
    for (std::size_t c = 0; c < vf.solid.size(); ++c)
      m = std::min(m, 1.0 - vf.solid[c] / cell_volume(g, static_cast<std::int64_t>(c)));
    return m;
  };
  CHECK(eps_min(voidfraction::Centre{}) < 0.0);    // all solid volume crammed into thin cells
  CHECK(eps_min(voidfraction::Divided{}) < 0.3);   // still far below any packing
  const double k = eps_min(voidfraction::Kernel{.smoothing = 0.5});
  CHECK(k > 0.4);                                  // a physical porosity everywhere
  CHECK(k < 0.75);                                 // and the bed is still seen
}

TEST_CASE("void fraction rejects a minimum outside (0, 1) and a bad kernel", "[coupling][voidfraction]") {
  CHECK_THROWS_AS((VoidFractionField{.minimum = 0.0}.validate()), Error);
  CHECK_THROWS_AS((VoidFractionField{.minimum = 1.0}.validate()), Error);
  CHECK_THROWS_WITH((voidfraction::Kernel{.smoothing = -1.0}.validated()), Catch::Contains("smoothing"));
}

TEST_CASE("interpolation is exact on linear fields and periodic in x and z", "[coupling][interpolation]") {
  const Grid g = small_grid();
  // A field linear in y at y-faces (exact), x-periodic sinus checks wrap continuity.
  auto fy = [&](int, int j, int) { return 3.0 * g.yf(j) + 1.0; };
  auto fc = [&](int, int j, int) { return 2.0 * g.yc(j); };  // linear, zero at the wall
  for (double y : {0.0, 1e-5, 0.001, 0.004, 0.0099, 0.01}) {
    CHECK(interpolate(g, fy, v_face, Vec3(0.003, y, 0.002)) == Approx(3.0 * y + 1.0).epsilon(1e-12));
    if (y <= g.yc(g.ny() - 1))  // below the last centre: linear, and 0 at the bottom wall
      CHECK(interpolate(g, fc, u_face, Vec3(0.003, y, 0.002)) == Approx(2.0 * y).epsilon(1e-12));
  }
  CHECK(interpolate(g, fc, u_face, Vec3(0.003, g.ly(), 0.002)) == 0.0);  // no-slip top wall
  auto fx = [&](int i, int, int) { return std::sin(2 * M_PI * i / g.nx()); };
  const double a = interpolate(g, fx, u_face, Vec3(1e-12, 0.005, 0.001));
  const double b = interpolate(g, fx, u_face, Vec3(g.lx() - 1e-12, 0.005, 0.001));
  CHECK(a == Approx(b).margin(1e-9));
  CHECK(interpolate(g, fx, u_face, Vec3(g.lx() + 0.25 * g.dx(), 0.005, 0.0)) ==
        Approx(interpolate(g, fx, u_face, Vec3(0.25 * g.dx(), 0.005, 0.0))));
  // Neumann fields stay constant between the last centre and the wall.
  auto one = [](int, int, int) { return 1.0; };
  CHECK(interpolate(g, one, cell_centre, Vec3(0.001, 0.0, 0.001)) == 1.0);
  CHECK(interpolate(g, one, u_face, Vec3(0.001, 0.0, 0.001)) == 0.0);
}

TEST_CASE("the grains' fluid parcels add up to the water their cells hold, clamped or not", "[coupling][voidfraction]") {
  // PointGrains packed into a few thin wall cells (Centre: each grain wholly in its centre's cell)
  // overfill them: eps is clamped at 0.1 there. Each grain's parcel, V_p sum_c w
  // fluid_per_solid, must share out the water the cell has (eps V), not the clamp's 1/9 of
  // every grain's volume, which in an overfilled cell is more water than there is.
  const Grid g = small_grid();
  std::vector<Vec3> x;
  const double r = 2.5e-4;
  for (int a = 0; a < 40; ++a)  // a layer of overlapping grains (accounting only) on the floor: ~10 per thin cell
    for (int c = 0; c < 20; ++c) x.emplace_back(5e-4 * (a + 0.5), 1.2 * r, 5e-4 * (c + 0.5));
  for (std::size_t i = 0; i < 200; ++i) x.emplace_back(2e-3 * (static_cast<double>(i % 10) + 0.5), 5e-3, 1.25e-3 * (static_cast<double>(i / 10 % 8) + 0.5));
  GrainWeights w;
  w.build(voidfraction::Centre{}, g, x.size(), [&](std::size_t i) { return x[i]; }, [&](std::size_t) { return r; });
  VoidFractionField vf{.minimum = 0.1};
  const double vp = 4.0 / 3.0 * M_PI * r * r * r;
  vf.update(g, w, [&](std::size_t) { return vp; });
  REQUIRE(vf.clamped_volume > 0.0);  // the floor cells are overfilled
  std::vector<double> parcels(vf.eps.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (auto e = w.begin(i); e < w.end(i); ++e)
      parcels[static_cast<std::size_t>(w.cell(e))] += vp * w.weight(e) * vf.fluid_per_solid[static_cast<std::size_t>(w.cell(e))];
  int clamped = 0, open = 0;
  for (std::size_t c = 0; c < vf.eps.size(); ++c) {
    if (vf.solid[c] == 0.0) continue;
    const double water = vf.eps[c] * cell_volume(g, static_cast<std::int64_t>(c));
    (vf.eps[c] == vf.minimum ? clamped : open) += 1;
    CHECK(parcels[c] == Approx(water).epsilon(1e-12));
  }
  CHECK(clamped > 0);
  CHECK(open > 0);
}
