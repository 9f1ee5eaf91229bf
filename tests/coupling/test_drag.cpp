// SPDX-License-Identifier: MIT
// Drag closures: each against values computed independently (Python, from PHYSICS.md),
// and shared physics checks over every model of DragClosure.
#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>

#include "lesdem/coupling/drag/di_felice.hpp"
#include "lesdem/coupling/drag/ergun.hpp"
#include "lesdem/coupling/drag/gidaspow.hpp"
#include "lesdem/coupling/drag/schiller_naumann.hpp"
#include "lesdem/coupling/drag/stokes.hpp"
#include "lesdem/coupling/drag/terminal_velocity.hpp"
#include "lesdem/coupling/drag/wen_yu.hpp"
#include "lesdem/coupling/force/fluid_force.hpp"

using namespace lesdem::coupling;

namespace {
constexpr double d = 5e-4, rho = 1000.0, mu = 1e-3;
DragInput at(double eps, double w) { return {d, eps, w, rho, mu}; }
}  // namespace

TEST_CASE("Gidaspow matches its formula on both branches", "[coupling][drag]") {
  const drag::Gidaspow g;
  CHECK(g.coefficient(at(0.5, 0.01)) == Approx(4.1560652813114975e-05).epsilon(1e-12));
  CHECK(g.coefficient(at(0.7, 0.1)) == Approx(3.973740707665661e-05).epsilon(1e-12));
  CHECK(g.coefficient(at(0.85, 0.05)) == Approx(1.6126080873150673e-05).epsilon(1e-12));
  CHECK(g.coefficient(at(0.99, 0.3)) == Approx(2.7375497296235747e-05).epsilon(1e-12));
  CHECK(g.coefficient(at(0.6, 3.0)) == Approx(0.0007134033317526823).epsilon(1e-12));
  // The branch switch: Ergun just below 0.8, Wen-Yu at 0.8.
  CHECK(g.coefficient(at(0.7999999, 0.05)) == Approx(drag::Ergun{}.coefficient(at(0.7999999, 0.05))));
  CHECK(g.coefficient(at(0.8, 0.05)) == drag::WenYu{}.coefficient(at(0.8, 0.05)));
}

TEST_CASE("Di Felice, Schiller-Naumann and Stokes match their formulas", "[coupling][drag]") {
  const drag::DiFelice df;
  CHECK(df.coefficient(at(0.5, 0.01)) == Approx(3.353336990802355e-05).epsilon(1e-12));
  CHECK(df.coefficient(at(0.9, 0.05)) == Approx(1.4792688057244022e-05).epsilon(1e-12));
  CHECK(df.coefficient(at(1.0, 0.07)) == Approx(1.4276958100470951e-05).epsilon(1e-12));
  const drag::SchillerNaumann sn;
  CHECK(sn.coefficient(at(0.5, 0.001)) == Approx(5.151449901100342e-06).epsilon(1e-12));  // eps ignored
  CHECK(sn.coefficient(at(1.0, 0.07)) == Approx(1.2842699582847452e-05).epsilon(1e-12));
  CHECK(sn.coefficient(at(1.0, 5.0)) == Approx(0.0002159844949342983).epsilon(1e-12));  // Re = 2500: C_D = 0.44
  CHECK(drag::Stokes{}.coefficient(at(1.0, 1.0)) == Approx(4.7123889803846896e-06).epsilon(1e-14));
}

using Closures = std::tuple<drag::Gidaspow, drag::WenYu, drag::Ergun, drag::DiFelice, drag::SchillerNaumann, drag::Stokes>;

TEMPLATE_LIST_TEST_CASE("every closure: finite at zero slip, drag force grows with slip and with packing",
                        "[coupling][drag]", Closures) {
  const TestType c;
  for (double eps : {0.45, 0.6, 0.79, 0.8, 0.95, 1.0}) {
    const double k0 = c.coefficient(at(eps, 0.0));
    REQUIRE(std::isfinite(k0));
    REQUIRE(k0 >= 0.0);
    if (eps < 1.0) REQUIRE(k0 > 0.0);  // only Ergun vanishes, and only in clear fluid
    double last_force = 0.0;
    for (double w = 1e-4; w < 10.0; w *= 1.5) {
      const double k = c.coefficient(at(eps, w));
      REQUIRE(std::isfinite(k));
      REQUIRE(k * w > last_force);  // |F| increasing in slip
      last_force = k * w;
    }
  }
  // Hindrance: a denser suspension never drags less (within a branch).
  CHECK(c.coefficient(at(0.6, 0.05)) >= c.coefficient(at(0.7, 0.05)) * (1 - 1e-12));
}

TEST_CASE("the Stokes limit of the single-sphere closures", "[coupling][drag]") {
  // Re -> 0: Schiller-Naumann and Wen-Yu (eps = 1) tend to 3 pi mu d.
  const double stokes = drag::Stokes{}.coefficient(at(1.0, 0.0));
  CHECK(drag::SchillerNaumann{}.coefficient(at(1.0, 1e-12)) == Approx(stokes).epsilon(1e-6));
  CHECK(drag::WenYu{}.coefficient(at(1.0, 1e-12)) == Approx(stokes).epsilon(1e-6));
}

TEST_CASE("terminal velocity balances buoyant weight and drag", "[coupling][drag]") {
  // The paper's bead: d = 0.5 mm glass in water; Schiller-Naumann value computed independently.
  const double vt = drag::terminal_velocity(drag::SchillerNaumann{}, d, 2500.0, 1000.0, 1e-6, 9.81);
  CHECK(vt == Approx(0.07343576398986025).epsilon(1e-10));
  // Stokes: analytic (rho_p - rho_f) g d^2 / (18 mu).
  const double vs = drag::terminal_velocity(drag::Stokes{}, 1e-5, 2500.0, 1000.0, 1e-6, 9.81);
  CHECK(vs == Approx(1500.0 * 9.81 * 1e-10 / 18e-3).epsilon(1e-12));
  CHECK_THROWS_AS(drag::terminal_velocity(drag::Stokes{}, 1e-5, 900.0, 1000.0, 1e-6, 9.81), lesdem::Error);
  CHECK_THROWS_AS(drag::terminal_velocity(drag::Stokes{}, -1.0, 2500.0, 1000.0, 1e-6, 9.81), lesdem::Error);
  // the void fraction is in (0, 1]: eps = 0 (no fluid around the grain), negative, > 1 or NaN are refused by name
  for (double eps : {0.0, -0.2, 1.5, std::nan("")})
    CHECK_THROWS_WITH(drag::terminal_velocity(drag::Gidaspow{}, d, 2500.0, 1000.0, 1e-6, 9.81, eps),
                      Catch::Contains("terminal_velocity eps") && Catch::Contains("(0, 1]"));
  CHECK(drag::terminal_velocity(drag::Gidaspow{}, d, 2500.0, 1000.0, 1e-6, 9.81, 0.6) > 0.0);
}

#include "lesdem/coupling/force/saffman_mei_lift.hpp"

TEST_CASE("Saffman-Mei lift matches its formula on both Reynolds branches and is returned to the fluid",
          "[coupling][lift]") {
  const lesdem::coupling::force::SaffmanMeiLift lift;
  FluidSample f;
  f.vorticity = lesdem::Vec3(0, 0, 50.0);
  const GrainSample g{lesdem::Vec3::Zero(), 5e-4, 1.636e-7};
  for (auto [w, ref] : {std::pair{0.1, -3.739976154043299e-08}, std::pair{0.01, -2.1478241344866675e-08}}) {
    f.velocity = lesdem::Vec3(w, 0, 0);  // Re_p = 50 (Mei's high branch) and 5 (low branch)
    GrainForcing out;
    lift.contribute(f, g, out);
    CHECK(out.explicit_force.y() == Approx(ref).epsilon(1e-12));
    CHECK(out.explicit_force.x() == 0.0);
    CHECK(out.returned_force == out.explicit_force);  // a disturbance force
  }
  GrainForcing none;
  f.vorticity = lesdem::Vec3::Zero();
  lift.contribute(f, g, none);
  CHECK(none.explicit_force.norm() == 0.0);  // no shear, no lift
}
