// SPDX-License-Identifier: MIT
// The z-slab halo exchange against the serial one: on grids whose nz does not divide by the
// rank count (at 4 ranks some leave a rank with no plane, one leaves a single holder), every
// ghost of every staggering, x images, z images and the wall-ghost rows carried with the
// planes, equals the serial exchange_periodic's bit for bit; the divergence of slab fields
// after the exchange equals the serial divergence's planes bit for bit; a slab that is not
// z_slab's is refused with its planes named.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/metrics.hpp"
#include "lesdem/fluid/operators.hpp"
#include "lesdem/fluid/slab_halo.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/grid.hpp"
#include "lesdem/parallel.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
struct Shape {
  int nx, ny, nz;
};
// 6 x 6 x 8 divides at 1, 2, 4 ranks; 5 x 4 x 5 gives planes 2, 2, 1, 0 at 4 ranks; 4 x 4 x 3
// gives 1, 1, 1, 0; 3 x 4 x 1 has a single holder at every rank count.
const std::vector<Shape> shapes{{6, 6, 8}, {5, 4, 5}, {4, 4, 3}, {3, 4, 1}};
const Staggering staggerings[] = {Staggering::centre, Staggering::face_x, Staggering::face_y, Staggering::face_z};

// Distinct values at every interior point and wall-ghost row, -7 in the periodic ghosts.
Field whole_field(const Shape& s, Staggering st, int salt) {
  Field f(s.nx, s.ny, s.nz, st);
  f.fill(-7.0);
  for (int k = 0; k < s.nz; ++k)
    for (int j = -1; j <= f.ny(); ++j)
      for (int i = 0; i < s.nx; ++i) f(i, j, k) = 1.0 + i + 16.0 * (j + 1) + 256.0 * k + 0.25 * salt;
  return f;
}
// This rank's planes of a whole field (interior and wall-ghost rows), periodic ghosts -7.
Field slab_of(const Field& whole, const ZSlab& s) {
  Field f(whole.nx(), whole.staggering() == Staggering::face_y ? whole.ny() - 1 : whole.ny(), s.nz, whole.staggering());
  f.fill(-7.0);
  for (int k = 0; k < s.nz; ++k)
    for (int j = -1; j <= whole.ny(); ++j)
      for (int i = 0; i < whole.nx(); ++i) f(i, j, k) = whole(i, j, s.k_begin + k);
  return f;
}
// Values of the slab (ghosts included, the spare row excluded) that differ from the whole
// field's at the same global (i, j, k), summed over the ranks.
std::int64_t mismatches(const parallel::Mpi& comm, const Field& part, const ZSlab& s, const Field& whole) {
  std::int64_t bad = 0;
  for (int k = -1; k <= s.nz && s.nz > 0; ++k)
    for (int j = -1; j <= part.ny(); ++j)
      for (int i = -1; i <= part.nx(); ++i) bad += part(i, j, k) != whole(i, j, s.k_begin + k);
  return comm.sum(bad);
}
// A grid whose z spacing is exactly 0.125 for any plane count (slab grids then share the
// whole grid's spacing to the bit).
Geo grid_of(const Shape& s, int nz) { return Geo(0.25 * s.nx, 1.0, 0.125 * nz, s.nx, s.ny, nz, grid::GeometricStretching{4.0}); }
}  // namespace

TEST_CASE("slab halo: every ghost equals the serial exchange's, at every rank count and staggering", "[mpi][halo]") {
  const parallel::Mpi comm;
  for (const Shape& s : shapes) {
    const ZSlab slab = z_slab(s.nz, comm);
    for (const Staggering st : staggerings) {
      Field whole = whole_field(s, st, static_cast<int>(st));
      Field part = slab_of(whole, slab);
      exchange_periodic(whole);
      exchange_periodic(part, slab, comm);
      INFO("grid " << s.nx << " x " << s.ny << " x " << s.nz << ", staggering " << static_cast<int>(st) << ", "
                   << comm.size() << " ranks");
      CHECK(mismatches(comm, part, slab, whole) == 0);
    }
  }
}

TEST_CASE("slab halo: the divergence after the exchange equals the serial divergence's planes", "[mpi][halo]") {
  const parallel::Mpi comm;
  for (const Shape& s : shapes) {
    const ZSlab slab = z_slab(s.nz, comm);
    const Geo g = grid_of(s, s.nz);
    Field u = whole_field(s, Staggering::face_x, 1), v = whole_field(s, Staggering::face_y, 2), w = whole_field(s, Staggering::face_z, 3);
    // Non-linear in k, so the z difference is not the same on every plane.
    for (int k = 0; k < s.nz; ++k)
      for (int j = 0; j < s.ny; ++j)
        for (int i = 0; i < s.nx; ++i) w(i, j, k) *= 1.0 + 0.1 * k * k;
    Field pu = slab_of(u, slab), pv = slab_of(v, slab), pw = slab_of(w, slab);
    for (Field* f : {&u, &v, &w}) exchange_periodic(*f);
    for (Field* f : {&pu, &pv, &pw}) exchange_periodic(*f, slab, comm);
    Field div(s.nx, s.ny, s.nz, Staggering::centre);
    ops::divergence(Metrics(g), u, v, w, div);
    std::int64_t bad = 0;
    if (slab.nz > 0) {
      Field pdiv(s.nx, s.ny, slab.nz, Staggering::centre);
      ops::divergence(Metrics(grid_of(s, slab.nz)), pu, pv, pw, pdiv);
      for (int k = 0; k < slab.nz; ++k)
        for (int j = 0; j < s.ny; ++j)
          for (int i = 0; i < s.nx; ++i) bad += pdiv(i, j, k) != div(i, j, slab.k_begin + k);
    }
    INFO("grid " << s.nx << " x " << s.ny << " x " << s.nz << ", " << comm.size() << " ranks");
    CHECK(comm.sum(bad) == 0);
  }
}

TEST_CASE("slab halo: a slab that is not z_slab's, or a field of other planes, is refused", "[mpi][halo]") {
  const parallel::Mpi comm;
  const ZSlab slab = z_slab(8, comm);
  Field f(4, 3, slab.nz, Staggering::centre);
  ZSlab wrong = slab;
  wrong.k_begin += 1;
  CHECK_THROWS_AS(exchange_periodic(f, wrong, comm), Error);  // every rank throws before any message
  Field other(4, 3, slab.nz + 1, Staggering::centre);
  CHECK_THROWS_AS(exchange_periodic(other, slab, comm), Error);
  CHECK_THROWS_WITH(exchange_periodic(other, slab, comm), Catch::Contains("exchange_periodic field planes"));
}
