// SPDX-License-Identifier: MIT
// lesdem-pile: pure DEM. Presets `smoke` and `paper` pour grains from a small region above a
// point onto the floor in still water (buoyant weight g (1 - rho_f/rho_p), an implicit
// Schiller-Naumann drag towards the still fluid through the External hook, and a constant
// rolling-resistance torque) and settle the pile; `bench` builds LIGGGHTS' settled
// 40,000-grain periodic bed (../shared/peers/liggghts-bed) and times 10,000 steps.
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/progress.hpp"
#include "lesdem/core/timer.hpp"
#include "lesdem/dem.hpp"
#include "lesdem/io/command_line.hpp"
#include "lesdem/io/csv.hpp"
#include "lesdem/io/json.hpp"
#include "lesdem/parallel.hpp"
#include "example_support.hpp"
#include "mpi_main.hpp"
#if __has_include("lesdem/io/vtk.hpp")
#include "lesdem/io/vtk.hpp"
#define LESDEM_PILE_HAS_VTK 1
#endif

namespace dem = lesdem::dem;
namespace io = lesdem::io;
using lesdem::Vec3;
namespace fs = std::filesystem;

namespace {

/// Still water acting on grains: implicit Schiller-Naumann drag towards u = 0 (rate
/// k = 18 nu rho_f / (rho_p d^2) (1 + 0.15 Re^0.687), Re = |v| d / nu). Buoyancy is in gravity.
template <class Grains>
struct StillWater {
  static constexpr bool has_force = false, has_drag = true, has_added_mass = false;
  const Grains* g;
  double rho_f, nu, rho_p;
  double drag_rate(std::size_t i) const {
    const auto& p = g->particles();
    const double d = 2.0 * p.template get<dem::field::Radius>(i);
    const double re = std::min(1000.0, p.template get<dem::field::Velocity>(i).norm() * d / nu);
    return 18.0 * nu * rho_f / (rho_p * d * d) * (1.0 + 0.15 * std::pow(re, 0.687));
  }
  Vec3 drag_velocity(std::size_t) const { return Vec3::Zero(); }
  void add_drag_impulse(std::size_t, const Vec3&) {}
};

/// Terminal settling speed with the same drag law (fixed point on Re), m/s.
double terminal_speed(double d, double rho_p, double rho_f, double nu, double g) {
  const double gr = g * (1.0 - rho_f / rho_p);
  double v = gr * rho_p * d * d / (18.0 * nu * rho_f);
  for (int it = 0; it < 200; ++it) {
    const double re = std::min(1000.0, v * d / nu);
    v = 0.5 * v + 0.5 * gr / (18.0 * nu * rho_f / (rho_p * d * d) * (1.0 + 0.15 * std::pow(re, 0.687)));
  }
  return v;
}

void plot(const fs::path& out, bool quiet) {
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = py + " '" LESDEM_PILE_PLOT_SCRIPT "' '" + out.string() + "'" + (quiet ? " >/dev/null 2>&1" : "");
  if (std::system(cmd.c_str()) != 0 && !quiet) std::cerr << "plots skipped (matplotlib missing or plot failed): " << cmd << "\n";
}

template <class Grains>
void write_grains(const fs::path& out, const Grains& s, const std::string& stem, bool& wrote_vtk) {
  const auto& p = s.particles();
  io::CsvTable t({"x", "y", "z", "radius", "vx", "vy", "vz", "global_id"});
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 x = p.template get<dem::field::Position>(i), v = p.template get<dem::field::Velocity>(i);
    t.add_row({x.x(), x.y(), x.z(), p.template get<dem::field::Radius>(i), v.x(), v.y(), v.z(),
               static_cast<double>(p.template get<dem::field::GlobalId>(i))});
  }
  t.write(out / (stem + ".csv"));
#ifdef LESDEM_PILE_HAS_VTK
  io::write_vtp(out / (stem + ".vtp"), p.template column<dem::field::Position>(),
                {io::VtkArray("radius", p.template column<dem::field::Radius>()),
                 io::VtkArray("velocity", p.template column<dem::field::Velocity>(), 3),
                 io::VtkArray("global_id", p.template column<dem::field::GlobalId>())});
  wrote_vtk = true;
#else
  wrote_vtk = false;
#endif
}

/// Pile shape from grain tops: height profile h(r) in radial bins (max of y + R), radius
/// where h falls below one diameter, angle from a straight-line fit of h(r) on 20-80% of it.
struct Shape {
  double height = 0, radius = 0, angle_fit_deg = 0, angle_hr_deg = 0;
  std::vector<double> r, h;
};
template <class Grains>
Shape pile_shape(const Grains& s, double d) {
  Shape sh;
  const auto& p = s.particles();
  const double dr = d;
  std::vector<double> h(400, 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 x = p.template get<dem::field::Position>(i);
    const double rr = std::hypot(x.x(), x.z()), top = x.y() + p.template get<dem::field::Radius>(i);
    const auto b = static_cast<std::size_t>(rr / dr);
    if (b < h.size()) h[b] = std::max(h[b], top);
  }
  sh.height = std::max(h[0], h[1]);
  std::size_t nb = 0;
  while (nb < h.size() && h[nb] >= d) ++nb;
  sh.radius = nb * dr;
  for (std::size_t b = 0; b < nb + 3 && b < h.size(); ++b) sh.r.push_back((b + 0.5) * dr), sh.h.push_back(h[b]);
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const double rr = (b + 0.5) * dr;
    if (rr < 0.2 * sh.radius || rr > 0.8 * sh.radius) continue;
    sx += rr, sy += h[b], sxx += rr * rr, sxy += rr * h[b], m += 1;
  }
  if (m >= 2) sh.angle_fit_deg = std::atan(-(m * sxy - sx * sy) / (m * sxx - sx * sx)) * 180.0 / std::numbers::pi;
  if (sh.radius > 0) sh.angle_hr_deg = std::atan(sh.height / sh.radius) * 180.0 / std::numbers::pi;
  return sh;
}

// The pile's box (m): x and z in [-0.1, 0.1], the floor at y = 0, open up to y = 0.05.
constexpr double box_half_width = 0.1, box_height = 0.05;

int run_pile(const io::CommandLine& cl, bool paper) {
  // Parameters (the paper's grains and water; smoke is a small fast pour), each read with the
  // range it accepts: the bounds beyond the physical ones refuse the absurd (a 1e-300 s step,
  // a 1e300 s pour, a modulus of 1e300 Pa).
  const auto n = static_cast<std::size_t>(cl.get_int("grains", paper ? 40000 : 300, 1, 1'000'000));
  const double d = cl.get("diameter", 0.5e-3, 1e-5, 1e-2);  // m
  const double rho_f = cl.get("rho_f", 1000.0, 0.1, 2e4);   // kg/m^3: air to the densest liquids
  const double rho_p = cl.get("rho_p", 2500.0, 1.0, 2e4);   // kg/m^3
  if (!(rho_p > rho_f))  // grains that do not sink make no pile
    throw lesdem::Error("rho_p", lesdem::detail::to_text(rho_p), "> rho_f = " + lesdem::detail::to_text(rho_f) + " (grains that sink)");
  const double nu = cl.get("nu", 1e-6, 1e-8, 1.0);          // m^2/s
  const double g = cl.get("g", 9.81, 1e-2, 100.0);          // m/s^2
  const double dt = cl.get("dt", 5e-6, 1e-9, 1e-3);         // s
  const double mu_r = cl.get("rolling", 0.2, 0.0, 10.0);
  // The pour region: a cylinder at least one diameter wide and thick, its base two diameters
  // above the floor (grains fallen below it clear it for the next batch), inside the box.
  const double pour_r = cl.get("pour_radius", paper ? 6e-3 : 1.5e-3, d, box_half_width);
  const double pour_y = cl.get("pour_height", paper ? 12e-3 : 3e-3, 2 * d, box_height - d);
  const double pour_h = cl.get("pour_thickness", paper ? 4e-3 : 2e-3, d, box_height - pour_y);
  const double t_max = cl.get("t_max", paper ? 12.0 : 0.4, 0.0, 1e5, {false, true});  // s
  const double ke_grain = cl.get("settle_ke_per_grain", 1e-15, 0.0, 1.0);  // J (0: run to t_max)
  const auto seed = static_cast<std::uint64_t>(cl.get_int("seed", 20200101LL));  // any 64-bit integer
  dem::contact::HertzMindlin law;
  law.youngs_modulus = cl.get("E", 5e6, 1.0, 1e13);  // Pa
  law.poisson_ratio = cl.get("poisson", 0.45, -1.0, 0.5, {false, true});
  law.restitution = cl.get("restitution", 0.1, 0.0, 1.0, {false, true});
  law.friction = cl.get("friction", 0.6, 0.0, 10.0);
  cl.check_all_used();

  using Grains = dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque>;
  dem::SystemConfig cfg;
  cfg.domain.lo = Vec3(-box_half_width, 0, -box_half_width);
  cfg.domain.hi = Vec3(box_half_width, box_height, box_half_width);
  cfg.walls = {dem::PlaneWall::floor(0.0)};
  cfg.gravity = Vec3(0, -g * (1.0 - rho_f / rho_p), 0);  // buoyant weight
  Grains s(law, cfg, dem::rolling::ConstantTorque{mu_r});
  StillWater<Grains> water{&s, rho_f, nu, rho_p};
  const double vt = terminal_speed(d, rho_p, rho_f, nu, g);
  const dem::insertion::Cylinder region{Vec3::Zero(), pour_r, pour_y, pour_y + pour_h};
  const dem::insertion::Diameters dist{d, d};
  if (cl.check()) {  // --check: the system built and the first batch of the pour placed; nothing run or written
    for (const auto& q : dem::insertion::random_fill(region, n, dist, seed, {}, 2000)) s.add_grain(q.centre, q.radius, rho_p, Vec3(0, -vt, 0));
    return lesdem::examples::parameters_checked(cl);
  }

  lesdem::ProgressReporter prog(std::cerr, 0.0, t_max, "pile", {cl.quiet() ? lesdem::ProgressMode::quiet : lesdem::ProgressMode::automatic});
  const double t0 = lesdem::wall_seconds();
  long long particle_steps = 0, batch = 0;
  bool settled = false;
  double t_poured = -1;
  const long long check = 400;
  while (s.time() < t_max) {
    if (s.size() < n && s.steps() % check == 0) {
      // Insert a batch when the pour region is clear of grains.
      std::vector<dem::insertion::Sphere> near;
      const auto& p = s.particles();
      bool clear = true;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec3 x = p.get<dem::field::Position>(i);
        if (x.y() > pour_y - d) { clear = false; break; }
      }
      if (clear) {
        const auto add = dem::insertion::random_fill(region, n - s.size(), dist, seed + static_cast<std::uint64_t>(batch++), near, 2000);
        for (const auto& q : add) s.add_grain(q.centre, q.radius, rho_p, Vec3(0, -vt, 0));
        if (s.size() == n) t_poured = s.time();
      }
    }
    s.step(dt, water);
    particle_steps += static_cast<long long>(s.size());
    if (t_poured >= 0 && s.steps() % 2000 == 0 && s.kinetic_energy() < ke_grain * static_cast<double>(n)) {
      settled = true;
      break;
    }
    prog.update(s.time(), s.steps(), "grains " + std::to_string(s.size()));
  }
  const double wall = lesdem::wall_seconds() - t0;
  prog.finish(s.time(), s.steps());
  const fs::path out = cl.out();
  fs::create_directories(out);
  bool vtk = false;
  write_grains(out, s, "pile", vtk);
#ifdef LESDEM_PILE_HAS_VTK
  io::PvdCollection pvd(out / "pile.pvd");
  pvd.add(s.time(), "pile.vtp");
  pvd.write();
#endif
  const Shape sh = pile_shape(s, d);
  io::CsvTable prof({"r", "height"});
  for (std::size_t b = 0; b < sh.r.size(); ++b) prof.add_row({sh.r[b], sh.h[b]});
  prof.write(out / "profile.csv");
  io::JsonObject j;
  j.set("preset", cl.preset()).set("grains", s.size()).set("steps", static_cast<long long>(s.steps()))
      .set("threads", lesdem::max_threads()).set("wall_seconds", wall)
      .set("particle_steps_per_second", static_cast<double>(particle_steps) / wall)
      .set("simulated_time_s", s.time()).set("poured_at_s", t_poured).set("settled", settled)
      .set("kinetic_energy_J", s.kinetic_energy()).set("pile_radius_m", sh.radius).set("pile_height_m", sh.height)
      .set("angle_of_repose_deg", sh.angle_fit_deg).set("angle_atan_height_over_radius_deg", sh.angle_hr_deg)
      .set("terminal_speed_m_s", vt).set("vtk", vtk ? "pile.vtp, pile.pvd" : "not written (no lesdem/io/vtk.hpp); see pile.csv");
  io::JsonObject par;
  par.set("diameter", d).set("rho_p", rho_p).set("rho_f", rho_f).set("nu", nu).set("g", g).set("dt", dt)
      .set("rolling", mu_r).set("E", law.youngs_modulus).set("poisson", law.poisson_ratio)
      .set("restitution", law.restitution).set("friction", law.friction).set("pour_radius", pour_r)
      .set("pour_height", pour_y).set("pour_thickness", pour_h).set("t_max", t_max)
      .set("settle_ke_per_grain", ke_grain).set("seed", static_cast<long long>(seed));
  j.set("parameters", par);
  io::write_text_atomically(out / "summary.json", j.str() + "\n");
  if (!cl.quiet())
    std::printf("pile: %zu grains, R = %.2f mm, H = %.2f mm, angle of repose %.1f deg (atan H/R %.1f deg), %.3g particle-steps/s\n",
                s.size(), 1e3 * sh.radius, 1e3 * sh.height, sh.angle_fit_deg, sh.angle_hr_deg,
                static_cast<double>(particle_steps) / wall);
  plot(out, cl.quiet());
  return 0;
}

/// LIGGGHTS' bench (in.settle + in.time): 40,000 grains in 0.03 x 0.05 x 0.03 m, periodic
/// x and z, floor and lid, inserted at random in 0.3 mm < y < 12.3 mm with v = (0, -0.05, 0),
/// 2000 timed "fall" steps, settled in chunks of 5000 steps until KE < 2e-9 J, then 10,000
/// timed steps of the settled bed. Comm: parallel::Serial, or parallel::Mpi under mpirun with
/// more than one rank (an MPI build): the bed in equal z slabs, as LIGGGHTS runs it over
/// ranks; the rates count every rank's grains against the slowest rank's time, rank 0
/// writes the summary, and the bed's VTK is not written (a split bed).
template <class Comm = lesdem::parallel::Serial>
int run_bench(const io::CommandLine& cl, Comm comm = {}) {
  constexpr bool distributed = !std::is_same_v<Comm, lesdem::parallel::Serial>;
  const bool root = comm.rank() == 0;
  // 1,000 grains (a 4.7 mm square bed) to a million.
  const auto n = static_cast<std::size_t>(cl.get_int("grains", 40000, 1000, 1'000'000));
  const auto nsteps = cl.get_int("steps", 10000LL, 1LL, 1'000'000'000LL);
  const auto nfall = cl.get_int("fall_steps", 2000LL, 0LL, 1'000'000'000LL);
  const double dt = cl.get("dt", 5e-6, 1e-9, 1e-3);  // s
  const double scale = std::sqrt(static_cast<double>(n) / 40000.0);  // footprint for other N
  const double lx = 0.03 * scale, lz = 0.03 * scale, ly = 0.05;
  // Thread counts to time the settled bed with, in one run (e.g. "1,2"); default: --threads.
  const std::string timing = cl.get_string("timing_threads", std::to_string(lesdem::max_threads()));
  std::vector<int> thread_list;
  for (std::size_t a = 0; a <= timing.size();) {  // each item one whole integer in [1, 1024]
    const std::size_t b = std::min(timing.find(',', a), timing.size());
    int t = 0;
    const auto [ptr, ec] = std::from_chars(timing.data() + a, timing.data() + b, t);
    if (ec != std::errc{} || ptr != timing.data() + b || t < 1 || t > 1024)
      throw lesdem::Error("timing_threads", timing, "comma-separated thread counts in [1, 1024]");
    thread_list.push_back(t);
    a = b + 1;
  }
  cl.check_all_used();
  dem::contact::HertzMindlin law;  // E 5 MPa, nu 0.45, e 0.1, mu 0.6 (in.common)
  law.restitution_model = dem::RestitutionModel::liggghts;  // the same damping and attraction as LIGGGHTS
  using Grains = dem::System<dem::contact::HertzMindlin, dem::rolling::None, dem::rotation::Free, Comm>;
  dem::SystemConfig cfg;
  cfg.domain.hi = Vec3(lx, ly, lz);
  cfg.domain.periodic = {true, false, true};
  cfg.walls = {dem::PlaneWall::floor(0.0), dem::PlaneWall::lid(ly)};
  cfg.skin = 1e-4;  // neighbor 0.0001 bin
  Grains s(law, cfg, {}, comm);
  // Every rank's grains, and the slowest rank's seconds (a rate over ranks).
  auto all_grains = [&] { return static_cast<double>(comm.sum(static_cast<std::int64_t>(s.size()))); };
  auto slowest = [&](double seconds) { return comm.max(seconds); };
  const auto g = dem::insertion::random_fill(dem::insertion::Box{Vec3(0, 0.0003, 0), Vec3(lx, 0.0123, lz)}, n,
                                             dem::insertion::Diameters{0.5e-3, 0.5e-3}, 32452867, {}, 100000);
  for (const auto& q : g) s.add_grain(q.centre, q.radius, 2500.0, Vec3(0, -0.05, 0));
  if (cl.check()) return lesdem::examples::parameters_checked(cl);  // --check: the bed filled; nothing run or written
  s.step(dt);  // LIGGGHTS: run 1 (insertion)
  double t = lesdem::wall_seconds();
  for (long long k = 0; k < nfall; ++k) s.step(dt);
  const double fall_rate = static_cast<double>(nfall) * all_grains() / slowest(lesdem::wall_seconds() - t);
  long long settle_steps = 0;
  for (int chunk = 1; chunk <= 12; ++chunk) {
    for (int k = 0; k < 5000; ++k) s.step(dt);
    settle_steps += 5000;
    const double ke = s.kinetic_energy();  // every rank's (collective)
    if (!cl.quiet() && root) std::fprintf(stderr, "SETTLE chunk %d ke = %.3g\n", chunk, ke);
    if (ke < 2e-9 * static_cast<double>(n) / 40000.0) break;
  }
  auto bed_stats = [&]() {
    const auto& p = s.particles();
    double ytop = 0;
    std::size_t slab = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double y = p.template get<dem::field::Position>(i).y();
      ytop = std::max(ytop, y);
      slab += y > 0.001 && y < 0.003;
    }
    ytop = comm.max(ytop);
    const auto in_slab = static_cast<double>(comm.sum(static_cast<std::int64_t>(slab)));
    return std::pair{ytop, in_slab * (std::numbers::pi / 6 * 0.5e-3 * 0.5e-3 * 0.5e-3) / (lx * lz * 0.002)};
  };
  const auto [ytop, phi] = bed_stats();
  io::JsonObject per_threads;
  double rate = 0, secs = 0, cpu = 0;
  int threads_used = lesdem::max_threads();
  for (int nt : thread_list) {
    lesdem::set_threads(nt);
    t = lesdem::wall_seconds();
    const std::clock_t c0 = std::clock();
    for (long long k = 0; k < nsteps; ++k) s.step(dt);
    secs = slowest(lesdem::wall_seconds() - t);
    cpu = comm.sum(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);  // all threads of all ranks
    rate = static_cast<double>(nsteps) * all_grains() / secs;
    threads_used = nt;
    per_threads.set(std::to_string(nt), rate);
    if (!cl.quiet() && root) std::fprintf(stderr, "dense phase, %d thread(s): %.4g particle-steps/s (wall %.3g s, cpu %.3g s)\n", nt, rate, secs, cpu);
  }
  const double grains_total = all_grains(), contacts = static_cast<double>(comm.sum(static_cast<std::int64_t>(s.contact_count())));
  const double ke_end = s.kinetic_energy();
  if (!root) return 0;
  const fs::path out = cl.out();
  fs::create_directories(out);
  bool vtk = false;
  if constexpr (!distributed) write_grains(out, s, "bed", vtk);
  io::JsonObject j;
  j.set("preset", "bench").set("grains", static_cast<long long>(grains_total)).set("ranks", comm.size()).set("steps", static_cast<long long>(nsteps))
      .set("threads", threads_used).set("wall_seconds", secs).set("particle_steps_per_second", rate)
      .set("particle_steps_per_second_by_threads", per_threads).set("cpu_seconds", cpu).set("particle_steps_per_cpu_second", static_cast<double>(nsteps) * grains_total / cpu)
      .set("fall_steps", static_cast<long long>(nfall)).set("fall_particle_steps_per_second", fall_rate)
      .set("settle_steps", settle_steps).set("bed_ytop_m", ytop).set("solid_fraction_1_3mm", phi)
      .set("contacts_per_grain", contacts / grains_total)  // over ranks a pair across a slab face counts twice
      .set("neighbour_rebuilds", static_cast<long long>(s.rebuild_count())).set("kinetic_energy_J", ke_end)
      .set("dt", dt).set("box_m", std::vector<double>{lx, ly, lz});
  io::write_text_atomically(out / "summary.json", j.str() + "\n");
  if (!cl.quiet())
    std::printf("bench: %.0f grains, %lld steps on %d rank(s) x %d threads: %.4g particle-steps/s (fall phase %.4g); bed top %.4g m, phi %.3f\n",
                grains_total, static_cast<long long>(nsteps), comm.size(), threads_used, rate, fall_rate, ytop, phi);
  return 0;
}

}  // namespace

static int run_main(int argc, char** argv) {
  return lesdem::examples::example_main(
      argc, argv, "smoke", "out/pile", "lesdem-pile: pour a pile of grains in still water, or time LIGGGHTS' settled bed",
      {{"smoke", "300 grains poured in still water (seconds; run by the tests)"},
       {"paper", "the paper's 40,000-grain pile (R ~ 25 mm), buoyant weight + drag + rolling resistance"},
       {"bench", "LIGGGHTS' 40,000-grain settled periodic bed, 10,000 timed steps"}},
      "", [](const io::CommandLine& cl) {
#if defined(LESDEM_HAS_MPI)
        const lesdem::parallel::Mpi world;
        if (world.size() > 1) {
          if (cl.preset() == "bench") return run_bench(cl, world);
          throw lesdem::Error("--preset under mpirun (" + std::to_string(world.size()) + " ranks)", cl.preset(), "bench (the pour runs on one rank)");
        }
#endif
        if (cl.preset() == "smoke") return run_pile(cl, false);
        if (cl.preset() == "paper") return run_pile(cl, true);
        if (cl.preset() == "bench") return run_bench(cl);
        throw lesdem::Error("--preset", cl.preset(), "smoke, paper or bench");
      });
}


// An MPI build starts MPI around the run (examples/common/mpi_main.hpp).
int main(int argc, char** argv) { return lesdem::examples::mpi_main(argc, argv, run_main); }
