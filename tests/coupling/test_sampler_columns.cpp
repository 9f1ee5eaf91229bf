// SPDX-License-Identifier: MIT
// The coupling's derived fluid fields computed only in the cell columns round the grains
// (fluid::ColumnSet): every grain must sample exactly what the whole band gives it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "lesdem/coupling/fluid_sampler.hpp"
#include "lesdem/coupling/forces.hpp"
#include "lesdem/coupling/force/added_mass.hpp"
#include "lesdem/coupling/force/pressure_gradient.hpp"
#include "lesdem/coupling/force/saffman_mei_lift.hpp"
#include "lesdem/coupling/force/viscous_stress.hpp"
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/column_set.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/sgs/wale.hpp"
#include "lesdem/grid/channel_grid.hpp"
#include "lesdem/grid/stretching/geometric_stretching.hpp"

namespace {
using ColumnsGrid = lesdem::grid::ChannelGrid<lesdem::grid::GeometricStretching>;
using ColumnsFlow = lesdem::fluid::ChannelFlow<ColumnsGrid, lesdem::fluid::sgs::Wale, lesdem::fluid::forcing::ConstantFlowRate>;
// Every derived field the sampler can store: the pressure gradient, the viscous stress, Du/Dt
// (added mass: two fields) and the vorticity (lift).
using EveryField = lesdem::coupling::Forces<lesdem::coupling::force::PressureGradient, lesdem::coupling::force::ViscousStress,
                                            lesdem::coupling::force::AddedMass, lesdem::coupling::force::SaffmanMeiLift>;

bool same_bits(const lesdem::Vec3& a, const lesdem::Vec3& b) {
  for (int c = 0; c < 3; ++c) {
    const double x = a[c], y = b[c];
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}
bool same_bits(const lesdem::coupling::FluidSample& a, const lesdem::coupling::FluidSample& b) {
  return same_bits(a.velocity, b.velocity) && same_bits(a.pressure_gradient, b.pressure_gradient) &&
         same_bits(a.viscous_stress, b.viscous_stress) && same_bits(a.material_derivative, b.material_derivative) &&
         same_bits(a.vorticity, b.vorticity);
}
}  // namespace

TEST_CASE("a column set holds its marks as x segments per plane, wrapped periodically", "[coupling][columns]") {
  lesdem::fluid::ColumnSet s;
  s.reset(10, 6);
  s.mark_neighbourhood(0, 0);  // wraps to i = 9 and k = 5
  s.mark_neighbourhood(5, 3);
  s.mark(7, 3);  // joins the second point's segment 4..6 into 4..7
  s.finish();
  CHECK(s.size() == 9 + 9 + 1);
  auto segments = [&](int k) {
    std::vector<int> out;
    const lesdem::fluid::RowSegments row = s.row(k);
    for (int g = 0; g < row.count; ++g) out.push_back(row.begin(g)), out.push_back(row.end(g));
    return out;
  };
  CHECK(segments(0) == std::vector<int>{0, 2, 9, 10});
  CHECK(segments(1) == std::vector<int>{0, 2, 9, 10});
  CHECK(segments(5) == std::vector<int>{0, 2, 9, 10});
  CHECK(segments(2) == std::vector<int>{4, 7});
  CHECK(segments(3) == std::vector<int>{4, 8});
  CHECK(segments(4) == std::vector<int>{4, 7});
  CHECK(s.contains(9, 5));
  CHECK_FALSE(s.contains(3, 3));
  // A point on a cell face (x = 3 dx exactly) and one a hair below the domain's end land
  // in the cells the interpolation uses: cell 3 and cell (7, 5).
  s.reset(8, 6);
  s.mark_around(0.375, 0.0, 0.125, 0.125);
  s.mark_around(0.9999999, 0.7499999, 0.125, 0.125);
  s.finish();
  CHECK(s.size() == 18);  // two neighbourhoods of 9, apart
  CHECK(s.contains(2, 0));
  CHECK(s.contains(4, 5));
  CHECK_FALSE(s.contains(5, 0));
  CHECK(s.contains(0, 0));  // the second point's wrapped neighbours
  CHECK(s.contains(6, 4));
}

TEST_CASE("derived fields computed on the grains' columns give every grain the whole band's samples, bit for bit",
          "[coupling][columns]") {
  const ColumnsGrid g(0.06, 0.02, 0.04, 24, 20, 16, lesdem::grid::GeometricStretching{.expansion_ratio = 8.0});
  ColumnsFlow flow(g, lesdem::fluid::FluidProperties{1000.0, 1e-6}, lesdem::fluid::sgs::Wale{},
                   lesdem::fluid::forcing::ConstantFlowRate{.bulk_velocity = 0.2});
  flow.set_turbulent(0.2, 0.012, 0.5, 7);
  const double dt = 0.5 * flow.stable_dt(0.5);
  flow.step(dt);  // a pressure field
  const lesdem::Vec3 gravity(0, -9.81, 0);
  lesdem::coupling::FluidSampler<EveryField, ColumnsGrid> whole(g, gravity), part(g, gravity);
  STATIC_REQUIRE(lesdem::coupling::FluidSampler<EveryField, ColumnsGrid>::stored_fields == 5);

  // Grains in two clusters near the floor, one across the periodic x and z ends, with
  // points on cell faces; a band 8 rows high.
  std::vector<lesdem::Vec3> grains;
  std::uint64_t state = 99;
  auto rnd = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  for (int n = 0; n < 40; ++n) grains.emplace_back(0.02 + 0.008 * rnd(), 1e-4 + 1.5e-3 * rnd(), 0.015 + 0.006 * rnd());
  for (int n = 0; n < 20; ++n)
    grains.emplace_back(0.057 + 0.006 * rnd() - (n % 2) * 0.06, 2e-4 + 1e-3 * rnd(), 0.038 * (n % 3 == 0) + 0.003 * rnd());
  grains.emplace_back(10 * g.dx(), 5e-4, 8 * g.dz());  // on an x face and a z face
  grains.emplace_back(0.0, 3e-4, 0.0);
  double top = 0.0;
  for (const auto& x : grains) top = std::max(top, x.y() + 2.5e-4);
  const int band = g.locate_y(top) + 3;  // as the coupler sets it
  REQUIRE(band < g.ny() - 2);
  lesdem::fluid::ColumnSet cols;
  cols.reset(g.nx(), g.nz());
  for (const auto& x : grains) cols.mark_around(x.x(), x.z(), g.dx(), g.dz());
  cols.finish();
  REQUIRE(cols.size() < static_cast<std::size_t>(g.nx() * g.nz()) / 2);  // the set leaves most columns out

  whole.update(flow, 0.0, band);
  part.update(flow, 0.0, band, &cols);
  flow.step(dt);
  whole.update(flow, dt, band);  // Du/Dt from the previous interval's velocity
  part.update(flow, dt, band, &cols);
  for (const auto& x : grains) {
    const auto a = whole.sample(flow, x), b = part.sample(flow, x);
    INFO("grain at " << x.x() << ", " << x.y() << ", " << x.z());
    CHECK(same_bits(a, b));
    CHECK(a.material_derivative.norm() > 0.0);
  }
  // Away from every grain the restricted sampler has computed nothing: its fields there are
  // still the zeros it started with.
  const lesdem::Vec3 far(0.04, 5e-4, 0.03);
  REQUIRE_FALSE(cols.contains(static_cast<int>(far.x() / g.dx()), static_cast<int>(far.z() / g.dz())));
  CHECK(whole.sample(flow, far).viscous_stress.norm() > 0.0);
  CHECK(part.sample(flow, far).viscous_stress.norm() == 0.0);
  CHECK(part.sample(flow, far).vorticity.norm() == 0.0);
}
