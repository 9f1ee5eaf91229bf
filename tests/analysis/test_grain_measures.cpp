// SPDX-License-Identifier: MIT
// The measurements a bedform study takes of grains and flow, on inputs with known answers:
// resultant forces by grain id through a re-sort, the displacement of a frozen bed across a
// periodic seam, the radial profile of a cone, and Reynolds stresses at stations of a flow
// whose moments are set by hand.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/grain_displacement.hpp"
#include "lesdem/analysis/radial_profile.hpp"
#include "lesdem/analysis/resultant_forces.hpp"
#include "lesdem/analysis/station_stresses.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/dem/particles.hpp"

using namespace lesdem;
using Store = dem::Particles<dem::field::Position, dem::field::Velocity, dem::field::Mass, dem::field::GlobalId>;

TEST_CASE("resultant forces are m dv/dt per grain id, whatever the storage order", "[analysis][forces]") {
  Store pa;
  for (int q = 0; q < 3; ++q) {
    const auto i = pa.add();
    pa.get<dem::field::Mass>(i) = 1.0 + q;
    pa.get<dem::field::Velocity>(i) = Vec3(q, 0, 0);
  }
  analysis::ResultantForces f(2);  // follows ids 0 and 1 only
  f.snapshot(pa);
  // storage reversed (a re-sort), each grain accelerated by (1, 2, 3) m/s over 0.5 s
  std::vector<std::size_t> order{2, 1, 0};
  pa.permute(order);
  for (std::size_t i = 0; i < 3; ++i) pa.get<dem::field::Velocity>(i) += Vec3(1, 2, 3);
  f.update(pa, 0.5);
  for (std::uint64_t id = 0; id < 2; ++id) {
    const double m = 1.0 + static_cast<double>(id);
    CHECK(f.force(id, 0) == Approx(2 * m));
    CHECK(f.force(id, 1) == Approx(4 * m));
    CHECK(f.force(id, 2) == Approx(6 * m));
  }
  CHECK_FALSE(f.follows(2));
  CHECK(f.force(2, 0) == 0.0);
  CHECK(f.by_id().size() == 6);
  CHECK_THROWS_AS(analysis::ResultantForces(0), lesdem::Error);
}

TEST_CASE("the displacement of a frozen bed takes minimum images across periodic seams", "[analysis][displacement]") {
  Store pa;
  for (int q = 0; q < 2; ++q) pa.add();
  pa.get<dem::field::Position>(0) = Vec3(0.001, 0.002, 0.0995);
  pa.get<dem::field::Position>(1) = Vec3(0.05, 0.002, 0.05);
  const analysis::DisplacementSince d0(pa);
  CHECK(d0.max_displacement(pa, 0.0, 0.1) == 0.0);
  pa.get<dem::field::Position>(0) = Vec3(0.001, 0.002, 0.0005);  // wrapped across z = 0.1: moved 1 mm
  pa.get<dem::field::Position>(1) = Vec3(0.0502, 0.0021, 0.05);
  CHECK(d0.max_displacement(pa, 0.0, 0.1) == Approx(0.001));
  CHECK(d0.max_displacement(pa, 0.0, 0.0) == Approx(0.099));  // not periodic: the whole jump
}

TEST_CASE("the radial profile of a cone is the cone's height at each ring's area-weighted mean radius", "[analysis][profile]") {
  analysis::BedGrid g;
  g.nx = g.nz = 200;
  g.dx = g.dz = 2e-4;
  analysis::BedHeightMap map(g);
  const double xc = 0.02, zc = 0.02, R = 0.01, H = 0.004;
  for (std::size_t k = 0; k < g.nz; ++k)
    for (std::size_t i = 0; i < g.nx; ++i) map(i, k) = std::max(0.0, H * (1.0 - std::hypot(g.x(i) - xc, g.z(k) - zc) / R));
  const double dr = 1e-3;
  const auto h = analysis::radial_profile(map, xc, zc, dr, 14);
  REQUIRE(h.size() == 14);
  for (std::size_t b = 0; b < 9; ++b) {
    const double r1 = b * dr, r2 = (b + 1) * dr;
    const double r_mean = 2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1);  // area-weighted
    CHECK(h[b] == Approx(H * (1.0 - r_mean / R)).margin(3e-5));
  }
  CHECK(h[12] == 0.0);  // outside the cone
  CHECK(analysis::radial_profile(map, 10.0, 10.0, dr, 3) == std::vector<double>(3, 0.0));  // no bins in its rings
  CHECK_THROWS_AS(analysis::radial_profile(map, xc, zc, 0.0, 3), lesdem::Error);
}

namespace {
// A flow of 4 x 3 x 2 cells with u, v set by hand: u(i, j, k) = face value, v likewise.
struct Grid3 {
  int nx() const { return 4; }
  int ny() const { return 3; }
  int nz() const { return 2; }
  double dx() const { return 0.01; }
  double dz() const { return 0.01; }
};
struct Faces {
  std::vector<double> a;
  int sx, sy;
  double operator()(int i, int j, int k) const { return a[static_cast<std::size_t>((k * sy + j) * sx + i)]; }
  double& operator()(int i, int j, int k) { return a[static_cast<std::size_t>((k * sy + j) * sx + i)]; }
};
struct Flow {
  Faces uf{std::vector<double>(5 * 4 * 2, 0.0), 5, 4}, vf{std::vector<double>(5 * 4 * 2, 0.0), 5, 4};
  const Faces& u() const { return uf; }
  const Faces& v() const { return vf; }
};
}  // namespace

TEST_CASE("station stresses: means and covariances of the centre values over the samples", "[analysis][stresses]") {
  analysis::StationStresses st(Grid3{}, {0.015, -0.005}, 0.012);  // cells i = 1 and i = 3 (wrapped), plane k = 1
  CHECK(st.cell_x(0) == 1);
  CHECK(st.cell_x(1) == 3);
  CHECK(st.cell_z() == 1);
  Flow f;
  // two samples at cell (1, 2, 1): u centre 1 then 3, v centre 2 then -2
  for (double s : {1.0, -1.0}) {
    f.uf(1, 2, 1) = f.uf(2, 2, 1) = 2.0 - s;
    f.vf(1, 2, 1) = f.vf(1, 3, 1) = 2.0 * s;
    st.sample(f);
  }
  CHECK(st.samples() == 2);
  const auto m = st.at(0, 2);
  CHECK(m.u_mean == Approx(2.0));
  CHECK(m.v_mean == Approx(0.0).margin(1e-15));
  CHECK(m.uu == Approx(1.0));
  CHECK(m.vv == Approx(4.0));
  CHECK(m.uv == Approx(-2.0));
  CHECK(st.at(1, 0).uu == 0.0);
  CHECK_THROWS_AS(analysis::StationStresses(Grid3{}, {}, 0.0), lesdem::Error);
}
