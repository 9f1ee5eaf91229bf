// SPDX-License-Identifier: MIT
// Bad-input sweep of the DEM: contact laws, rolling policies, SystemConfig and what it holds
// (Domain, PlaneWall, Outflow), System's setters and add_grain, the insertion helpers and the
// time-step functions. Each parameter gets NaN, +-inf, -1, 0, 1e-300, 1e300 (integers -1, 0,
// the largest; enumerations 7 and -1); the rows say which are refused (a lesdem::Error
// naming the parameter) and which accepted; the aggregates' field counts are checked.
#include <catch2/catch.hpp>

#include "common/parameter_sweep.hpp"
#include "lesdem/dem.hpp"

namespace sw = lesdem::test::sweep;
namespace dem = lesdem::dem;
using lesdem::Vec3;

namespace {
// A Poisson ratio in (-1, 0.5]: -1, 1e300 and the non-finite refused; 0 and 1e-300 fine.
constexpr sw::Classes kPoisson = sw::non_finite | sw::negative | sw::huge;
// A restitution in (0, 1].
constexpr sw::Classes kRestitution = sw::non_finite | sw::negative | sw::zero | sw::huge;
// "< 0 = not set, else >= 0 and finite": NaN and +inf refused (-inf reads as not set).
constexpr sw::Classes kUnsetOrNonNegative = sw::nan | sw::pos_inf;
}  // namespace

TEST_CASE("dem parameter sweep: contact laws", "[dem][sweep]") {
  using dem::contact::HertzMindlin;
  using H = HertzMindlin;
  auto validate = [](const auto& law) { (void)law.validated(); };
  sw::aggregate<H>("HertzMindlin", H{}, validate,
                   {sw::real<H>("dem.contact.youngs_modulus", &H::youngs_modulus, sw::not_positive),
                    sw::real<H>("dem.contact.poisson_ratio", &H::poisson_ratio, kPoisson),
                    sw::real<H>("dem.contact.restitution", &H::restitution, kRestitution),
                    sw::real<H>("dem.contact.friction", &H::friction, sw::not_non_negative),
                    sw::real<H>("dem.contact.wall_friction", &H::wall_friction, kUnsetOrNonNegative),
                    // 0 = the grains' material
                    sw::real<H>("dem.contact.wall_youngs_modulus", &H::wall_youngs_modulus, sw::not_positive & ~sw::zero),
                    sw::real<H>("dem.contact.wall_poisson_ratio", &H::wall_poisson_ratio, kPoisson),
                    sw::enumeration<H>("dem.contact.restitution_model", &H::restitution_model),
                    sw::enumeration<H>("dem.contact.coulomb_limit", &H::coulomb_limit)},
                   1 /* normal: derived */);

  using F = dem::contact::HertzFrictionless;
  sw::aggregate<F>("HertzFrictionless", F{}, validate,
                   {sw::real<F>("dem.contact.youngs_modulus", &F::youngs_modulus, sw::not_positive),
                    sw::real<F>("dem.contact.poisson_ratio", &F::poisson_ratio, kPoisson),
                    sw::real<F>("dem.contact.restitution", &F::restitution, kRestitution),
                    sw::real<F>("dem.contact.wall_youngs_modulus", &F::wall_youngs_modulus, sw::not_positive & ~sw::zero),
                    sw::real<F>("dem.contact.wall_poisson_ratio", &F::wall_poisson_ratio, kPoisson),
                    sw::enumeration<F>("dem.contact.restitution_model", &F::restitution_model)},
                   1 /* normal */);

  using L = dem::contact::LinearSpringDashpot;
  sw::aggregate<L>("LinearSpringDashpot", L{}, validate,
                   {sw::real<L>("dem.contact.normal_stiffness", &L::normal_stiffness, sw::not_positive),
                    sw::real<L>("dem.contact.tangential_stiffness_ratio", &L::tangential_stiffness_ratio, sw::not_non_negative),
                    sw::real<L>("dem.contact.restitution", &L::restitution, kRestitution),
                    sw::real<L>("dem.contact.friction", &L::friction, sw::not_non_negative),
                    sw::real<L>("dem.contact.wall_friction", &L::wall_friction, kUnsetOrNonNegative),
                    sw::enumeration<L>("dem.contact.restitution_model", &L::restitution_model),
                    sw::enumeration<L>("dem.contact.coulomb_limit", &L::coulomb_limit)},
                   3 /* damping, tangential_damping, attraction: derived */);

  // set_law validates the same way, and leaves the law unchanged when it throws
  dem::System<H> s;
  H bad{};
  bad.restitution = std::nan("");
  CHECK_THROWS_WITH(s.set_law(bad), Catch::Contains("dem.contact.restitution"));
  CHECK(s.law().restitution == H{}.restitution);
}

TEST_CASE("dem parameter sweep: rolling resistance", "[dem][sweep]") {
  using R = dem::rolling::ConstantTorque;
  sw::aggregate<R>("rolling::ConstantTorque", R{}, [](const R& r) { (void)r.validated(); },
                   {sw::real<R>("dem.rolling.coefficient", &R::coefficient, sw::not_non_negative),
                    sw::real<R>("dem.rolling.wall_coefficient", &R::wall_coefficient, kUnsetOrNonNegative)});
  sw::check_covered<dem::rolling::None>("rolling::None", 0);
}

TEST_CASE("dem parameter sweep: SystemConfig, Domain, PlaneWall, Outflow", "[dem][sweep]") {
  using dem::contact::HertzMindlin;
  using C = dem::SystemConfig;
  auto build = [](const C& c) { dem::System<HertzMindlin> s(HertzMindlin{}, c); };
  C valid;
  valid.domain.hi = Vec3(4e-3, 4e-3, 4e-3);
  valid.domain.periodic = {true, false, true};
  valid.walls = {dem::PlaneWall::floor(0.0)};
  valid.outflow = {true, 1, 3e-3};
  sw::aggregate<C>(
      "SystemConfig", valid, build,
      {sw::custom<C>("domain", [](C&, sw::Bad) {}, sw::none, sw::none),    // swept below
       sw::custom<C>("walls", [](C&, sw::Bad) {}, sw::none, sw::none),     // swept below
       sw::custom<C>("outflow", [](C&, sw::Bad) {}, sw::none, sw::none),   // swept below
       sw::vec3<C>("dem.gravity", &C::gravity, sw::non_finite),
       // a huge skin makes every grain a neighbour of every other: slow, not wrong
       sw::real<C>("dem.skin", &C::skin, sw::not_non_negative),
       sw::integer<C>("dem.resort_interval", &C::resort_interval, sw::negative),  // 0 = never
       sw::real<C>("dem.dt_safety", &C::dt_safety, sw::non_finite | sw::negative | sw::zero | sw::huge),
       sw::flag<C>("allow_unsafe_dt", &C::allow_unsafe_dt),
       sw::integer<C>("parallel_threshold", &C::parallel_threshold, sw::none),
       sw::custom<C>("sleep", [](C&, sw::Bad) {}, sw::none, sw::none)});  // swept below

  // Sleeping (enabled): positive speeds with wake >= sleep, a positive load change and quiet
  // time, a check interval >= 1
  using Z = dem::Sleeping;
  auto with_sleep = [&](const Z& z) { C c = valid; c.sleep = z; build(c); };
  Z on;
  on.enabled = true;
  sw::aggregate<Z>("Sleeping", on, with_sleep,
                   {sw::flag<Z>("enabled", &Z::enabled),
                    sw::real<Z>("dem.sleep.sleep_speed", &Z::sleep_speed, sw::not_positive | sw::huge),  // huge: above wake_speed
                    sw::real<Z>("dem.sleep.wake_speed", &Z::wake_speed, sw::not_positive | sw::tiny),   // tiny: below sleep_speed
                    sw::real<Z>("dem.sleep.force_change", &Z::force_change, sw::not_positive),
                    sw::real<Z>("dem.sleep.quiet_time", &Z::quiet_time, sw::not_positive),
                    sw::integer<Z>("dem.sleep.check_interval", &Z::check_interval, sw::negative | sw::zero)});

  // Domain: finite corners; hi > lo on the periodic axes (x here)
  using D = dem::Domain;
  auto with_domain = [&](const D& d) { C c = valid; c.domain = d; build(c); };
  sw::aggregate<D>("Domain", valid.domain, with_domain,
                   {sw::vec3<D>("dem.domain.lo|dem.domain.hi", &D::lo, sw::non_finite | sw::huge),  // lo.x = 1e300 > hi.x
                    // a huge periodic length is accepted (the neighbour grid coarsens), a tiny
                    // one too: the neighbour list refuses it (< 3 cut-offs) at the first step
                    sw::vec3<D>("dem.domain.hi", &D::hi, sw::reals & ~sw::huge & ~sw::tiny),
                    sw::custom<D>("periodic", [](D&, sw::Bad) {}, sw::none, sw::none)});

  // PlaneWall: finite point and velocity; a non-zero normal of finite norm (normalised)
  using W = dem::PlaneWall;
  auto with_wall = [&](const W& w) { C c = valid; c.walls = {w}; build(c); };
  sw::aggregate<W>("PlaneWall", dem::PlaneWall::floor(0.0), with_wall,
                   {sw::vec3<W>("dem.wall.point", &W::point, sw::non_finite),
                    sw::vec3<W>("dem.wall.normal", &W::normal, sw::non_finite | sw::huge),  // |n|^2 overflows
                    sw::vec3<W>("dem.wall.velocity", &W::velocity, sw::non_finite)});
  {
    W w = dem::PlaneWall::floor(0.0);
    w.normal = Vec3::Zero();
    CHECK_THROWS_WITH(with_wall(w), Catch::Contains("dem.wall.normal"));
  }

  // Outflow (enabled): an axis in [0, 2] that is not periodic; a finite position
  using O = dem::Outflow;
  auto with_outflow = [&](const O& o) { C c = valid; c.outflow = o; build(c); };
  sw::aggregate<O>("Outflow", valid.outflow, with_outflow,
                   {sw::flag<O>("enabled", &O::enabled),
                    sw::integer<O>("dem.outflow.axis", &O::axis, sw::negative | sw::zero | sw::huge),  // 0 = x is periodic
                    sw::real<O>("dem.outflow.position", &O::position, sw::non_finite)});
  // disabled, the outflow's values are not read
  sw::run<O>("Outflow (disabled)", O{false, 0, 0.0}, with_outflow,
             {sw::integer<O>("dem.outflow.axis", &O::axis, sw::none),
              sw::real<O>("dem.outflow.position", &O::position, sw::none)});
}

TEST_CASE("dem parameter sweep: System setters, add_grain, step", "[dem][sweep]") {
  using S = dem::System<dem::contact::HertzMindlin>;
  const Vec3 x(0.5, 0.5, 0.5);
  // radius and density > 0, finite, with a finite non-zero mass; position, velocity, omega finite
  sw::calls("System", {
      sw::real_arg("dem.grain.radius", [&](double r) { S s; s.add_grain(x, r, 2500.0); }, sw::reals),
      sw::real_arg("dem.grain.density", [&](double rho) { S s; s.add_grain(x, 0.25e-3, rho); }, sw::not_positive),
      sw::vec3_arg("dem.grain.position", [&](Vec3 p) { S s; s.add_grain(p, 0.25e-3, 2500.0); }, x, sw::non_finite),
      sw::vec3_arg("dem.grain.position/velocity", [&](Vec3 v) { S s; s.add_grain(x, 0.25e-3, 2500.0, v); }, Vec3::Zero(),
                   sw::non_finite),
      sw::vec3_arg("dem.grain.omega", [&](Vec3 w) { S s; s.add_grain(x, 0.25e-3, 2500.0, Vec3::Zero(), w); }, Vec3::Zero(),
                   sw::non_finite),
      sw::vec3_arg("dem.gravity", [](Vec3 g) { S s; s.set_gravity(g); }, Vec3(0, -9.81, 0), sw::non_finite),
      // 0 < dt <= dt_safety x critical time
      sw::real_arg("dem.dt", [&](double dt) { S s; s.add_grain(x, 0.25e-3, 2500.0); s.step(dt); },
                   sw::not_positive | sw::huge),
  });
}

TEST_CASE("dem parameter sweep: insertion", "[dem][sweep]") {
  namespace ins = dem::insertion;
  const ins::Box box{Vec3::Zero(), Vec3(2e-3, 2e-3, 2e-3)};
  using Dm = ins::Diameters;
  sw::aggregate<Dm>("insertion::Diameters", Dm{}, [&](const Dm& d) { (void)ins::random_fill(box, 4, d, 1); },
                    {// 1e300 > d_max; 1e-300 makes a valid (tiny) first grain
                     sw::real<Dm>("dem.insertion.d_min|dem.insertion.d_max", &Dm::d_min, sw::not_positive | sw::huge),
                     // 1e300 cannot fit the region
                     sw::real<Dm>("dem.insertion.d_max|dem.insertion.region", &Dm::d_max, sw::reals)});
  using B = ins::Box;
  sw::aggregate<B>("insertion::Box", box, [](const B& b) { (void)ins::random_fill(b, 4, Dm{}, 1); },
                   {// lo.x = 1e300 or hi.x <= d: no room (region); a huge hi is a huge box
                    sw::vec3<B>("dem.insertion.box.lo|dem.insertion.region", &B::lo, sw::non_finite | sw::huge),
                    sw::vec3<B>("dem.insertion.box.hi|dem.insertion.region", &B::hi, sw::reals & ~sw::huge)});
  using Cy = ins::Cylinder;
  const Cy cyl{Vec3::Zero(), 2e-3, 0.0, 2e-3};
  sw::aggregate<Cy>("insertion::Cylinder", cyl, [](const Cy& c) { (void)ins::random_fill(c, 4, Dm{}, 1); },
                    {sw::vec3<Cy>("dem.insertion.cylinder.centre", &Cy::centre, sw::non_finite),
                     sw::real<Cy>("dem.insertion.cylinder.radius|dem.insertion.region", &Cy::radius,
                                  sw::reals & ~sw::huge),
                     sw::real<Cy>("dem.insertion.cylinder.y_lo|dem.insertion.region", &Cy::y_lo, sw::non_finite | sw::huge),
                     sw::real<Cy>("dem.insertion.cylinder.y_hi|dem.insertion.region", &Cy::y_hi, sw::reals & ~sw::huge)});
  sw::calls("insertion", {
      // count: "as many as fit" (a full region stops the fill)
      sw::integer_arg<std::size_t>("count", [&](std::size_t n) { (void)ins::random_fill(box, n, Dm{}, 1); }, sw::none),
      sw::integer_arg<std::size_t>("dem.insertion.max_attempts",
                                   [&](std::size_t n) { (void)ins::random_fill(box, 4, Dm{}, 1, {}, n); }, sw::zero | sw::huge),
      // lattice: d > 0 finite; spacing >= d, at most 1e8 spheres in the box
      sw::real_arg("dem.insertion.diameter|dem.insertion.spacing", [&](double d) { (void)ins::lattice(box, d, 1e-3); },
                   sw::not_positive | sw::huge),  // 1e300 > spacing
      sw::real_arg("dem.insertion.spacing", [&](double a) { (void)ins::lattice(box, 1e-301, a); },
                   sw::nan | sw::neg_inf | sw::negative | sw::zero | sw::tiny),
      sw::vec3_arg("dem.insertion.box.lo", [](Vec3 lo) { (void)ins::lattice(B{lo, Vec3(2e-3, 2e-3, 2e-3)}, 5e-4, 5e-4); },
                   Vec3::Zero(), sw::non_finite),
  });
}

TEST_CASE("dem parameter sweep: time-step functions", "[dem][sweep]") {
  sw::calls("rayleigh_time", {
      sw::real_arg("dem.radius", [](double v) { (void)dem::rayleigh_time(v, 2500, 5e6, 0.45); }, sw::not_positive),
      sw::real_arg("dem.density", [](double v) { (void)dem::rayleigh_time(0.25e-3, v, 5e6, 0.45); }, sw::not_positive),
      sw::real_arg("dem.youngs_modulus", [](double v) { (void)dem::rayleigh_time(0.25e-3, 2500, v, 0.45); }, sw::not_positive),
      sw::real_arg("dem.poisson_ratio", [](double v) { (void)dem::rayleigh_time(0.25e-3, 2500, 5e6, v); }, kPoisson),
  });
  sw::calls("hertz_contact_time", {
      sw::real_arg("dem.m_eff", [](double v) { (void)dem::hertz_contact_time(v, 1e-4, 1e6, 1); }, sw::not_positive),
      sw::real_arg("dem.r_eff", [](double v) { (void)dem::hertz_contact_time(1e-6, v, 1e6, 1); }, sw::not_positive),
      sw::real_arg("dem.e_eff", [](double v) { (void)dem::hertz_contact_time(1e-6, 1e-4, v, 1); }, sw::not_positive),
      sw::real_arg("dem.impact_speed", [](double v) { (void)dem::hertz_contact_time(1e-6, 1e-4, 1e6, v); }, sw::not_positive),
  });
}
