// SPDX-License-Identifier: MIT
// The communicator policies: Mpi's reductions over all ranks equal Serial's reductions of the
// same values taken one rank at a time in rank order, bit for bit, and every rank gets the
// same bits; a ring of send/receives delivers each rank its neighbour's values; bad
// arguments throw lesdem::Error naming them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "lesdem/parallel.hpp"

using namespace lesdem;

namespace {
// What rank r contributes: not exactly representable sums, so the order of the additions shows.
double value_of(int r) { return 1.0 / (r + 3) + std::sin(0.37 * r); }
}  // namespace

static_assert(parallel::Communicator<parallel::Serial>);
static_assert(parallel::Communicator<parallel::Mpi>);
static_assert(!parallel::Communicator<int>);

TEST_CASE("Mpi's reductions equal Serial's in rank order, the same bits on every rank", "[mpi][communicator]") {
  const parallel::Mpi comm;
  const parallel::Serial one;
  const int p = comm.size(), r = comm.rank();
  REQUIRE(p >= 1);
  REQUIRE(r >= 0);
  REQUIRE(r < p);
  CHECK(one.rank() == 0);
  CHECK(one.size() == 1);

  // Serial reduces one rank's value to itself; the rank-order sum of the values is the sum
  // that every rank must get from Mpi.
  double serial_sum = 0.0, serial_max = -1e300;
  std::int64_t serial_isum = 0, serial_imax = 0;
  for (int q = 0; q < p; ++q) {
    serial_sum += one.sum(value_of(q));
    serial_max = std::max(serial_max, one.max(value_of(q)));
    const std::int64_t big = (std::int64_t{q} + 1) << 40;  // past 2^53 for many ranks: exact integers only
    serial_isum += one.sum(big);
    serial_imax = std::max(serial_imax, one.max(std::int64_t{1000} - 7 * q));
  }
  const double s = comm.sum(value_of(r));
  CHECK(s == serial_sum);
  CHECK(-comm.max(-s) == comm.max(s));  // the minimum over ranks equals the maximum: same bits everywhere
  CHECK(comm.max(value_of(r)) == serial_max);
  CHECK(comm.sum((std::int64_t{r} + 1) << 40) == serial_isum);
  CHECK(comm.max(std::int64_t{1000} - 7 * r) == serial_imax);
  CHECK(comm.sum(std::int64_t{1}) == p);

  std::vector<double> v(5), expected(5, 0.0), alone(5);
  for (int i = 0; i < 5; ++i) v[i] = (i + 1) * value_of(r);
  for (int q = 0; q < p; ++q)
    for (int i = 0; i < 5; ++i) expected[i] += (i + 1) * value_of(q);
  alone = v;
  one.sum_in_place(alone);
  CHECK(alone == v);  // one rank: unchanged
  comm.sum_in_place(v);
  CHECK(v == expected);
  comm.barrier();
}

TEST_CASE("sendrecv passes values around a ring of ranks; Serial's is a copy", "[mpi][communicator]") {
  const parallel::Mpi comm;
  const int p = comm.size(), r = comm.rank();
  const int next = (r + 1) % p, prev = (r + p - 1) % p;
  const std::vector<double> send{1.0 * r, 10.0 * r + 0.5, -3.25 * r};
  std::vector<double> recv(3, -1.0);
  comm.sendrecv(send, next, recv, prev, 7);
  const std::vector<double> from_prev{1.0 * prev, 10.0 * prev + 0.5, -3.25 * prev};
  CHECK(comm.sum(std::int64_t{recv == from_prev ? 0 : 1}) == 0);

  std::vector<double> copy(3, 0.0);
  parallel::Serial{}.sendrecv(send, 0, copy, 0, 0);
  CHECK(copy == send);
}

TEST_CASE("communicators reject bad ranks, tags and sizes with lesdem::Error", "[mpi][communicator]") {
  const parallel::Mpi comm;
  const parallel::Serial one;
  std::vector<double> a(3, 1.0), b(3), short_buf(2);
  CHECK_THROWS_WITH(one.sendrecv(a, 1, b, 0, 0), Catch::Contains("Serial::sendrecv dest") && Catch::Contains("0 (the only rank)"));
  CHECK_THROWS_WITH(one.sendrecv(a, 0, short_buf, 0, 0), Catch::Contains("recv size"));
  CHECK_THROWS_WITH(comm.sendrecv(a, comm.size(), b, 0, 0), Catch::Contains("parallel::Mpi::sendrecv dest"));
  CHECK_THROWS_WITH(comm.sendrecv(a, 0, b, -1, 0), Catch::Contains("parallel::Mpi::sendrecv source"));
  CHECK_THROWS_WITH(comm.sendrecv(a, 0, b, 0, 40000), Catch::Contains("[0, 32767]"));
  // Fewer values arrive than asked for: every rank sends 2 to itself and expects 3.
  std::vector<double> three(3);
  CHECK_THROWS_WITH(comm.sendrecv(short_buf, comm.rank(), three, comm.rank(), 1), Catch::Contains("values received"));
}

TEST_CASE("Mpi counts what it sends: messages to other ranks and their bytes, collectives", "[mpi][communicator]") {
  const parallel::Mpi comm;
  parallel::Mpi::traffic() = {};
  const int next = (comm.rank() + 1) % comm.size(), prev = (comm.rank() + comm.size() - 1) % comm.size();
  std::vector<double> out(5, 1.0), in(5);
  comm.sendrecv(out, next, in, prev, 3);  // to another rank unless alone
  comm.sendrecv(out, comm.rank(), in, comm.rank(), 4);  // to itself: a copy, not counted
  const double s = comm.sum(1.0);
  const parallel::MpiTraffic t = parallel::Mpi::traffic();
  CHECK(s == comm.size());
  CHECK(t.messages == (comm.size() > 1 ? 1 : 0));
  CHECK(t.bytes == (comm.size() > 1 ? 40 : 0));
  CHECK(t.collectives == (comm.size() > 1 ? 1 : 0));  // one rank reduces nothing
  CHECK(t.all_to_all == 0);
}
