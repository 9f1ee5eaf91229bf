// SPDX-License-Identifier: MIT
// The slab pressure solver against the serial one: on stretched channel grids whose nz and
// nx/2 + 1 do not divide by the rank count (uneven FFTW-MPI blocks; at 4 ranks some grids
// leave a rank with no planes or no modes), the distributed solution equals
// FftTridiagonal<Fftw>'s to 1e-13 relative in the max norm, plain and with row weights; the
// discrete Laplacian of the gathered solution gives back the right-hand side to round-off.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/poisson/fft_tridiagonal.hpp"
#include "lesdem/fluid/poisson/slab_fft_tridiagonal.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/grid.hpp"
#include "lesdem/parallel.hpp"

#include "common/reference_laplacian.hpp"
#include "mpi/slab_compare.hpp"

using namespace lesdem;
using namespace lesdem::fluid;
using Geo = grid::ChannelGrid<grid::GeometricStretching>;

namespace {
struct Shape {
  int nx, ny, nz;
};
// 16 x 12 x 24 divides evenly at 1, 2, 4 ranks in z (not in nx/2 + 1 = 9); the others do not:
// 18 x 10 x 10 (planes 3, 3, 3, 1 at 4 ranks), 15 x 8 x 7 (odd nx and nz), 10 x 8 x 3 (at 4 ranks
// the last rank holds no plane and no x-mode), 4 x 6 x 6 (nx/2 + 1 = 3 modes: one rank has none).
const std::vector<Shape> shapes{{16, 12, 24}, {18, 10, 10}, {15, 8, 7}, {10, 8, 3}, {4, 6, 6}};

Geo grid_of(const Shape& s) { return Geo(1.3, 2.0, 0.7, s.nx, s.ny, s.nz, grid::GeometricStretching{6.0}); }

// The same pseudo-random field on every rank (one seed).
void fill_random(Field& f, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int k = 0; k < f.nz(); ++k)
    for (int j = 0; j < f.ny(); ++j)
      for (int i = 0; i < f.nx(); ++i) f(i, j, k) = d(rng);
}
using lesdem::testing::reference_laplacian;
Field apply(const Geo& g, const Field& p, const std::vector<double>* wc = nullptr, const std::vector<double>* wf = nullptr) {
  Field out(g.nx(), g.ny(), g.nz(), Staggering::centre);
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) out(i, j, k) = reference_laplacian(g, p, i, j, k, wc, wf);
  return out;
}
// This rank's planes of a whole-grid field, ghosts set to `ghost`.
Field slab_of(const Field& whole, const ZSlab& s, double ghost) {
  Field f(whole.nx(), whole.ny(), s.nz, Staggering::centre);
  f.fill(ghost);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < whole.ny(); ++j)
      for (int i = 0; i < whole.nx(); ++i) f(i, j, k) = whole(i, j, s.k_begin + k);
  return f;
}
// The whole field from every rank's slab (each value is held by one rank, the others add 0).
Field gather(const parallel::Mpi& comm, const Field& part, const ZSlab& s) {
  Field whole(part.nx(), part.ny(), s.nz_total, Staggering::centre);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < part.ny(); ++j)
      for (int i = 0; i < part.nx(); ++i) whole(i, j, s.k_begin + k) = part(i, j, k);
  comm.sum_in_place(whole.span());
  return whole;
}
using lesdem::testing::max_abs;
using lesdem::testing::relative_difference;
// Whether every ghost of a slab field still holds `ghost` (summed over the ranks).
std::int64_t ghosts_changed(const parallel::Mpi& comm, const Field& f, double ghost) {
  std::int64_t changed = 0;
  for (int k = -1; k <= f.nz(); ++k)
    for (int j = -1; j <= f.ny(); ++j)
      for (int i = -1; i <= f.nx(); ++i) {
        const bool interior = i >= 0 && i < f.nx() && j >= 0 && j < f.ny() && k >= 0 && k < f.nz();
        if (!interior && f(i, j, k) != ghost) ++changed;
      }
  return comm.sum(changed);
}
void report(const parallel::Mpi& comm, const char* what, const Shape& s, double value) {
  if (comm.rank() == 0)
    std::printf("slab poisson, %d ranks, %d x %d x %d, %s: %.3e\n", comm.size(), s.nx, s.ny, s.nz, what, value);
}
}  // namespace

TEST_CASE("z_slab splits the planes as FFTW-MPI's blocks, contiguous and complete", "[mpi][slab]") {
  const parallel::Mpi comm;
  for (int nz : {1, 3, 6, 7, 10, 24}) {
    const ZSlab mine = z_slab(nz, comm);
    CHECK(comm.sum(std::int64_t{mine.nz}) == nz);
    int next = 0;
    for (int r = 0; r < comm.size(); ++r) {
      const ZSlab s = z_slab(nz, comm.size(), r);
      if (s.nz > 0) CHECK(s.k_begin == next);
      CHECK(s.nz >= 0);
      next += s.nz;
    }
    CHECK(next == nz);
    CHECK(z_slab(nz, parallel::Serial{}).nz == nz);
  }
  CHECK(z_slab(3, 4, 3).nz == 0);  // more ranks than planes: the last holds none
  CHECK_THROWS_WITH(z_slab(3, 4, 4), Catch::Contains("z_slab rank") && Catch::Contains("[0, 3]"));
  CHECK_THROWS_WITH(z_slab(0, 1, 0), Catch::Contains("z_slab nz_total"));
}

TEST_CASE("slab FFTW-MPI pressure solve equals the serial solver's to 1e-13", "[mpi][slab][poisson]") {
  const parallel::Mpi comm;
  for (const Shape& s : shapes) {
    CAPTURE(s.nx, s.ny, s.nz, comm.size());
    const Geo g = grid_of(s);
    Field exact(s.nx, s.ny, s.nz, Staggering::centre);
    fill_random(exact, 7);
    const Field rhs = apply(g, exact);

    Field serial = rhs;
    poisson::FftTridiagonal<poisson::Fftw>(g).solve(serial);

    poisson::SlabFftTridiagonal solver(g, comm);
    const ZSlab slab = solver.slab();
    CHECK(slab.nz == z_slab(s.nz, comm).nz);
    CHECK(comm.sum(std::int64_t{solver.modes()}) == s.nx / 2 + 1);  // every x-mode on one rank
    if (comm.size() == 4 && s.nz == 3) CHECK(comm.sum(std::int64_t{slab.nz == 0}) == 1);  // one rank idle in z
    if (comm.size() == 4 && s.nx == 4) CHECK(comm.sum(std::int64_t{solver.modes() == 0}) == 1);  // one idle in x-modes
    Field phi = slab_of(rhs, slab, 7.5);
    solver.solve(phi);
    const double rel = relative_difference(comm, phi, slab, serial);
    report(comm, "max |distributed - serial| / max |serial|", s, rel);
    CHECK(rel <= 1e-13);
    CHECK(ghosts_changed(comm, phi, 7.5) == 0);

    // The same solve again repeats bit for bit.
    Field again = slab_of(rhs, slab, 7.5);
    solver.solve(again);
    CHECK(comm.sum(std::int64_t{again.span().size() == phi.span().size() &&
                                std::equal(again.span().begin(), again.span().end(), phi.span().begin())
                                    ? 0
                                    : 1}) == 0);
  }
}

TEST_CASE("slab solve with y-dependent row weights equals the serial weighted solve", "[mpi][slab][poisson]") {
  const parallel::Mpi comm;
  for (const Shape& s : shapes) {
    CAPTURE(s.nx, s.ny, s.nz, comm.size());
    const Geo g = grid_of(s);
    std::vector<double> wc(s.ny), wf(s.ny + 1, 1.0);
    for (int j = 0; j < s.ny; ++j) wc[j] = 0.35 + 0.65 * std::pow(std::sin(0.7 * j), 2);  // a layered bed
    for (int j = 1; j < s.ny; ++j) wf[j] = 0.5 * (wc[j - 1] + wc[j]);
    Field exact(s.nx, s.ny, s.nz, Staggering::centre);
    fill_random(exact, 11);
    const Field rhs = apply(g, exact, &wc, &wf);

    poisson::FftTridiagonal<poisson::Fftw> serial_solver(g);
    serial_solver.set_row_weights(wc, wf);
    Field serial(rhs);
    serial_solver.solve_weighted(rhs, serial);

    poisson::SlabFftTridiagonal solver(g, comm);
    solver.set_row_weights(wc, wf);
    const Field part_rhs = slab_of(rhs, solver.slab(), 0.0);
    Field phi(s.nx, s.ny, solver.slab().nz, Staggering::centre);
    solver.solve_weighted(part_rhs, phi);
    const double rel = relative_difference(comm, phi, solver.slab(), serial);
    report(comm, "weighted, max |distributed - serial| / max |serial|", s, rel);
    CHECK(rel <= 1e-13);
  }
}

TEST_CASE("slab solve of a manufactured solution: its Laplacian gives back the right-hand side", "[mpi][slab][poisson]") {
  const parallel::Mpi comm;
  for (const Shape& s : shapes) {
    CAPTURE(s.nx, s.ny, s.nz, comm.size());
    const Geo g = grid_of(s);
    Field exact(s.nx, s.ny, s.nz, Staggering::centre);
    fill_random(exact, 23);
    const Field rhs = apply(g, exact);

    poisson::SlabFftTridiagonal solver(g, comm);
    Field phi = slab_of(rhs, solver.slab(), 0.0);
    solver.solve(phi);
    const Field whole = gather(comm, phi, solver.slab());
    const Field back = apply(g, whole);
    double residual = 0.0;
    for (int k = 0; k < s.nz; ++k)
      for (int j = 0; j < s.ny; ++j)
        for (int i = 0; i < s.nx; ++i) residual = std::max(residual, std::abs(back(i, j, k) - rhs(i, j, k)));
    residual /= max_abs(rhs);
    // The gauge: the exact field up to a constant (the solver pins the first row's plane mean).
    double shift = 0.0;
    for (int k = 0; k < s.nz; ++k)
      for (int i = 0; i < s.nx; ++i) shift += (whole(i, 0, k) - exact(i, 0, k)) / (s.nx * s.nz);
    double err = 0.0;
    for (int k = 0; k < s.nz; ++k)
      for (int j = 0; j < s.ny; ++j)
        for (int i = 0; i < s.nx; ++i) err = std::max(err, std::abs(whole(i, j, k) - exact(i, j, k) - shift));
    err /= max_abs(exact);
    report(comm, "max |L phi - rhs| / max |rhs|", s, residual);
    report(comm, "max |phi - exact - c| / max |exact|", s, err);
    CHECK(residual <= 1e-13);
    CHECK(err <= 1e-11);
  }
}

TEST_CASE("slab solver rejects a field that is not this rank's slab", "[mpi][slab][poisson]") {
  const parallel::Mpi comm;
  const Geo g = grid_of({16, 12, 24});
  poisson::SlabFftTridiagonal solver(g, comm);
  Field wrong(16, 12, solver.slab().nz + 1, Staggering::centre);
  CHECK_THROWS_WITH(solver.solve(wrong), Catch::Contains("SlabFftTridiagonal field phi extent") &&
                                             Catch::Contains("this rank's z-slab"));
  const std::vector<double> few(5, 1.0);
  CHECK_THROWS_WITH(solver.set_row_weights(few, few), Catch::Contains("set_row_weights sizes"));
}
