// SPDX-License-Identifier: MIT
// Dune analysis on synthetic inputs with known answers: bed height of spheres, an analytic
// crescent (L, W, L_h, centroid, crest, across the periodic seam), a translating and
// growing dune (celerity, t_c, horn and stability times), exact plane-crossing counts,
// kernel densities of known distributions, the paper's polar convention.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include "lesdem/analysis.hpp"

using namespace lesdem::analysis;

namespace {

// Analytic crescent: h = H min(1 - |p - c1|^2 / R1^2, |p - c2|^2 / R2^2 - 1), clipped at 0,
// c2 = c1 + (a, 0). Above threshold tau H the footprint is the disc of radius
// R1' = R1 sqrt(1 - tau) minus the disc of radius R2' = R2 sqrt(1 + tau).
struct Crescent {
  double R1 = 0.02, R2 = 0.016, a = 0.012, H = 0.004;
  double xc = 0.0, zc = 0.04;
  double height(double x, double z, double period_z) const {
    double dz = z - zc;
    if (period_z > 0) dz -= period_z * std::round(dz / period_z);
    const double f1 = 1.0 - ((x - xc) * (x - xc) + dz * dz) / (R1 * R1);
    const double f2 = ((x - xc - a) * (x - xc - a) + dz * dz) / (R2 * R2) - 1.0;
    return std::max(0.0, H * std::min(f1, f2));
  }
  void fill(BedHeightMap& m) const {
    const BedGrid& g = m.grid();
    for (std::size_t k = 0; k < g.nz; ++k)
      for (std::size_t i = 0; i < g.nx; ++i) m(i, k) = height(g.x(i), g.z(k), g.periodic_z ? g.lz() : 0.0);
  }
  // Exact answers at threshold thr (relative to xc, zc).
  struct Exact {
    double r1, r2, xstar, zstar, x_min, x_lee, length, width, horn, centroid_x, area, crest_x;
    bool crescent;
  };
  Exact exact(double thr) const {
    Exact e{};
    const double tau = thr / H;
    e.r1 = R1 * std::sqrt(1 - tau), e.r2 = R2 * std::sqrt(1 + tau);
    e.crescent = a < e.r1 + e.r2 && a - e.r2 > -e.r1;
    e.x_min = -e.r1;
    e.width = 2 * e.r1;
    const double disc = std::numbers::pi * e.r1 * e.r1;
    if (!e.crescent) {  // disc 2 does not cut: a plain disc
      e.xstar = e.r1, e.zstar = 0, e.x_lee = e.r1, e.length = 2 * e.r1, e.horn = 0, e.centroid_x = 0, e.area = disc;
    } else {
      e.xstar = (e.r1 * e.r1 - e.r2 * e.r2 + a * a) / (2 * a);
      e.zstar = std::sqrt(e.r1 * e.r1 - e.xstar * e.xstar);
      e.x_lee = a - e.r2;
      e.length = e.xstar + e.r1;
      e.horn = e.xstar - e.x_lee;
      // Lens = segment of disc 1 beyond x = x* plus segment of disc 2 before it.
      auto segment = [](double R, double d, double& area, double& arm) {
        area = R * R * std::acos(d / R) - d * std::sqrt(R * R - d * d);
        arm = 2.0 / 3.0 * std::pow(R * R - d * d, 1.5) / area;
      };
      double A1, c1, A2, c2;
      segment(e.r1, e.xstar, A1, c1);
      segment(e.r2, a - e.xstar, A2, c2);
      e.area = disc - A1 - A2;
      e.centroid_x = -(A1 * c1 + A2 * (a - c2)) / e.area;
    }
    // Crest on the symmetry line: 1 - x^2/R1^2 = (x - a)^2/R2^2 - 1.
    const double qa = 1 / (R1 * R1) + 1 / (R2 * R2), qb = -2 * a / (R2 * R2), qc = a * a / (R2 * R2) - 2;
    e.crest_x = (-qb - std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
    if (e.crest_x < -R1 || e.crest_x > a - R2) e.crest_x = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
    return e;
  }
};

BedGrid crescent_grid(double d) {
  BedGrid g;
  g.x0 = -0.04, g.z0 = -0.05, g.dx = d, g.dz = d;
  g.nx = static_cast<std::size_t>(std::lround(0.1 / d));
  g.nz = static_cast<std::size_t>(std::lround(0.1 / d));
  return g;
}

}  // namespace

TEST_CASE("bed height map is the top of the spheres over each bin", "[analysis][bed]") {
  BedGrid g;
  g.x0 = 0.0, g.z0 = 0.0, g.dx = 2e-4, g.dz = 2e-4, g.nx = 50, g.nz = 20;
  BedHeightMap m(g);
  const double r = 5e-4, y = 1.5e-3;
  // One grain centred over bin (10, 5) at its centre, one near the z = 0 edge (periodic).
  const std::vector<double> pos{g.x(10), y, g.z(5), g.x(30), r, 0.5e-4};
  const std::vector<double> rad{r, r};
  m.build(pos, rad);
  CHECK(m(10, 5) == Approx(y + r).epsilon(1e-14));
  // Bin (12, 5): nearest point of its rectangle is 1.5 dx from the centre.
  CHECK(m(12, 5) == Approx(y + std::sqrt(r * r - std::pow(1.5 * g.dx, 2))).epsilon(1e-14));
  CHECK(m(13, 5) == 0.0);  // nearest point 2.5 dx = r away: not reached
  // Periodic wrap: bin k = nz - 1 (its upper edge is z = lz == 0) is 0.5e-4 m away in z.
  CHECK(m(30, g.nz - 1) == Approx(r + std::sqrt(r * r - 0.5e-4 * 0.5e-4)).epsilon(1e-14));
  CHECK(m(30, g.nz - 2) == Approx(r + std::sqrt(r * r - std::pow(2.5e-4, 2))).epsilon(1e-14));
  CHECK(m(30, 2) == Approx(r + std::sqrt(r * r - std::pow(3.5e-4, 2))).epsilon(1e-14));
  CHECK(m(30, 3) == 0.0);
  CHECK(m(30, g.nz - 3) == Approx(r + std::sqrt(r * r - std::pow(4.5e-4, 2))).epsilon(1e-14));
  CHECK(m(30, g.nz - 4) == 0.0);
  // Without periodicity the image bins stay empty.
  BedGrid g2 = g;
  g2.periodic_z = false;
  BedHeightMap m2(g2);
  m2.build(pos, rad);
  CHECK(m2(30, g.nz - 1) == 0.0);
  // Bins much larger than a grain: tallest top in the bin.
  BedGrid gc;
  gc.dx = gc.dz = 2e-3, gc.nx = 4, gc.nz = 4;
  BedHeightMap mc(gc);
  mc.build(std::vector<double>{1e-3, r, 1e-3, 1.2e-3, 3 * r, 0.8e-3}, std::vector<double>{r, r});
  CHECK(mc(0, 0) == Approx(4 * r));
  CHECK(mc.height_at(gc.x(0), gc.z(0)) == Approx(4 * r));
  CHECK_THROWS_AS(m.build(pos, std::vector<double>{r}), lesdem::Error);
  BedGrid bad = g;
  bad.dx = -1;
  CHECK_THROWS_AS(BedHeightMap(bad), lesdem::Error);
}

TEST_CASE("bed height smoothing conserves volume and flattens a bump", "[analysis][bed]") {
  BedGrid g;
  g.dx = g.dz = 1e-3, g.nx = 64, g.nz = 32;
  BedHeightMap m(g);
  m.set_smoothing(2e-3);
  // A grid of grains far from the x ends: the Gaussian conserves the volume there.
  std::vector<double> pos, rad;
  for (int q = 0; q < 5; ++q) pos.insert(pos.end(), {0.03 + 1e-3 * q, 5e-4, 0.01 + 3e-3 * q}), rad.push_back(5e-4);
  m.build(pos, rad);
  BedHeightMap raw(g);
  raw.build(pos, rad);
  CHECK(m.volume() == Approx(raw.volume()).epsilon(1e-10));
  const double peak_raw = *std::max_element(raw.heights().begin(), raw.heights().end());
  const double peak = *std::max_element(m.heights().begin(), m.heights().end());
  CHECK(peak < 0.5 * peak_raw);
}

TEST_CASE("analytic crescent across the periodic seam: L, W, L_h, centroid, crest", "[analysis][dune]") {
  const Crescent c;
  const double thr = 0.2e-3;
  const auto e = c.exact(thr);
  REQUIRE(e.crescent);
  for (double d : {0.5e-3, 0.25e-3}) {
    BedHeightMap m(crescent_grid(d));
    c.fill(m);
    DuneOptions opt;
    opt.threshold = thr;
    const DuneGeometry g = measure_dune(m, opt);
    INFO("bin size " << d);
    REQUIRE(g.found);
    CHECK_FALSE(g.spans_width);
    CHECK(g.centroid.x == Approx(c.xc + e.centroid_x).margin(0.25 * d));
    CHECK(g.centroid.z == Approx(c.zc).margin(1e-9));  // symmetric about the axis
    CHECK(g.area == Approx(e.area).epsilon(0.01));
    CHECK(g.x_min == Approx(c.xc + e.x_min).margin(0.1 * d));
    CHECK(g.width == Approx(e.width).margin(0.2 * d));
    // The horn tips are cusps: the part thinner than a bin is lost, an O(d) error.
    CHECK(g.length == Approx(e.length).margin(2 * d));
    CHECK(g.x_lee == Approx(c.xc + e.x_lee).margin(0.1 * d));
    CHECK(g.horn_length == Approx(e.horn).margin(2 * d));
    CHECK(g.horn_length_side[0] == Approx(g.horn_length_side[1]).margin(1e-12));
    CHECK(g.horns_detected);
    CHECK(g.horn_tip[0].z == Approx(c.zc - e.zstar).margin(d));
    CHECK(g.horn_tip[1].z == Approx(c.zc + e.zstar - 0.1).margin(d));  // wrapped across the seam
    CHECK(g.x_crest == Approx(c.xc + e.crest_x).margin(d));
    CHECK(g.horn_side(c.xc + e.xstar - 0.003, c.zc + e.zstar + 0.0005) == +1);
    CHECK(g.horn_side(c.xc + e.xstar - 0.003, c.zc - e.zstar - 0.0005) == -1);
    CHECK(g.horn_side(c.xc + e.xstar - 0.002, c.zc + e.zstar - 0.001) == 0);  // in the lee cut
    CHECK(g.horn_side(c.xc - 0.01, c.zc) == 0);  // stoss side of the body
  }
}

TEST_CASE("a cone has no horns; debris is ignored; bad thresholds are refused", "[analysis][dune]") {
  BedHeightMap m(crescent_grid(0.5e-3));
  const BedGrid& gr = m.grid();
  const double R = 0.02, H = 0.005;
  for (std::size_t k = 0; k < gr.nz; ++k)
    for (std::size_t i = 0; i < gr.nx; ++i)
      m(i, k) = std::max(0.0, H * (1 - std::hypot(gr.x(i) - 0.01, gr.z(k)) / R));
  m(190, 10) = 0.002;  // a lone grain cluster far downstream
  DuneOptions opt;
  opt.threshold = 0.5e-3;
  const DuneGeometry g = measure_dune(m, opt);
  const double Rt = R * (1 - opt.threshold / H);
  CHECK(g.length == Approx(2 * Rt).margin(0.5e-3));
  CHECK(g.width == Approx(2 * Rt).margin(0.5e-3));
  CHECK(g.centroid.x == Approx(0.01).margin(1e-9));
  CHECK(g.horn_length < 0.5e-3);
  CHECK_FALSE(g.horns_detected);
  CHECK(g.x_crest == Approx(0.01).margin(0.25e-3));
  CHECK(g.h_crest == Approx(H).epsilon(0.05));
  opt.largest_component_only = false;
  CHECK(measure_dune(m, opt).length > 0.06);  // the debris (x = 0.055) stretches L when kept
  opt.threshold = 0.0;
  CHECK_THROWS_AS(measure_dune(m, opt), lesdem::Error);
  BedHeightMap flat(crescent_grid(1e-3));
  CHECK_FALSE(measure_dune(flat).found);
}

TEST_CASE("dune tracker: celerity, t_c, horn appearance and stabilisation of a growing crescent",
          "[analysis][dune][tracker]") {
  // The crescent translates at C while its lee cut moves in from downstream until T_s,
  // then keeps its shape: horns grow, then stop.
  const double C = 1.2e-3, Ts = 12.0, thr = 0.2e-3, d = 0.5e-3;
  Crescent base;
  base.zc = 0.0;
  const double a_final = base.a;
  const auto ef = base.exact(thr);
  const double a_start = ef.r1 + ef.r2 + 0.004;  // no cut at first: a disc
  auto shape_at = [&](double t) {
    Crescent c = base;
    c.a = t < Ts ? a_final + (a_start - a_final) * (1 - t / Ts) : a_final;
    c.xc = -0.02 + C * t;
    return c;
  };
  BedGrid g = crescent_grid(d);
  g.nx = 360;  // x in [-0.04, 0.14)
  DuneTracker tracker;
  DuneOptions opt;
  opt.threshold = thr;
  std::vector<double> times, exact_L, exact_W, exact_H;
  for (int s = 0; s <= 60; ++s) {
    const double t = 1.0 * s;
    BedHeightMap m(g);
    shape_at(t).fill(m);
    tracker.add(t, measure_dune(m, opt));
    const auto e = shape_at(t).exact(thr);
    times.push_back(t), exact_L.push_back(e.length), exact_W.push_back(e.width), exact_H.push_back(e.horn);
  }
  const DuneTimescales ts = tracker.timescales();
  REQUIRE(ts.stable);
  // Expected stabilisation from the exact shapes with the tracker's own rule (10 % bands).
  const double Lf = exact_L.back(), Wf = exact_W.back(), Hf = exact_H.back();
  std::size_t j = times.size();
  while (j > 0 && std::abs(exact_L[j - 1] - Lf) <= 0.1 * Lf && std::abs(exact_W[j - 1] - Wf) <= 0.1 * Wf &&
         std::abs(exact_H[j - 1] - Hf) <= 0.1 * Hf)
    --j;
  CHECK(ts.t_stable == Approx(times[j]).margin(1.0));
  CHECK(ts.t_stable <= Ts);
  CHECK(ts.celerity == Approx(C).epsilon(0.01));
  CHECK(ts.length_eq == Approx(Lf).margin(2 * d));
  CHECK(ts.horn_length_eq == Approx(Hf).margin(2 * d));
  CHECK(ts.t_c == Approx(Lf / C).epsilon(0.03));
  // Horns appear when the exact horn length first exceeds the detection length.
  double t_h = -1;
  for (std::size_t s = 0; s < times.size() && t_h < 0; ++s)
    if (exact_H[s] > std::max(2 * d, 0.05 * exact_L[s])) t_h = times[s];
  CHECK(ts.t_horns == Approx(t_h).margin(1.0));
  CHECK(ts.t_horns > 0.0);
  CHECK(tracker.table().rows() == 61);
  CHECK_THROWS_AS(tracker.add(DuneSample{}), lesdem::Error);  // time must increase
}

namespace {
/// A tracker fed one synthetic sample per second for t = 0 ... 60 s, moving at 1 mm/s;
/// shape(i, sample) sets the geometry of sample i.
template <class Shape>
DuneTracker track_each_second(DuneTrackerOptions opt, Shape&& shape) {
  DuneTracker tr(opt);
  for (int i = 0; i <= 60; ++i) {
    DuneSample s;
    s.t = i, s.found = true, s.xc = 1e-3 * i;
    shape(i, s);
    tr.add(s);
  }
  return tr;
}
}  // namespace

TEST_CASE("dune tracker: stability band with a measurement margin and a running window",
          "[analysis][dune][tracker]") {
  // L, W grow until t = 20, L_h from t = 10 to 20, then all stay; one sample per second.
  // `noise`: L_h flips by +-1 mm (one 1 mm bed bin) each sample on the plateau; `flicker`:
  // horns undetected in every sixth plateau sample.
  auto series = [](DuneTrackerOptions opt, bool noise, bool flicker) {
    return track_each_second(opt, [&](int i, DuneSample& s) {
      const double t = i, g = std::min(t / 20.0, 1.0);
      s.length = 1e-3 * (20 + 11 * g), s.width = 1e-3 * (25 + 10 * g);
      s.horn_length = t < 10 ? 0.0 : 4e-3 * std::min((t - 10) / 10, 1.0);
      if (noise && t >= 20) s.horn_length += (i % 2 == 0 ? 1e-3 : -1e-3);
      s.horns = s.horn_length > 0.5e-3 && !(flicker && t >= 20 && i % 6 == 0);
    });
  };
  DuneTrackerOptions strict;
  // A 10 % band on a 4 mm horn is 0.4 mm: a one-bin flip never fits it.
  CHECK_FALSE(series(strict, true, false).timescales().stable);
  // With the bin as margin: final L_h = 4 + 1/13 mm (7 of the 13 final samples are +1), so
  // the band is 0.41 + 1 mm and the ramp enters it at L_h = 2.8 mm, t = 17; L (t >= 13) and
  // W (t >= 11) are in theirs before.
  DuneTrackerOptions margin;
  margin.stable_margin = 1e-3;
  const auto tm = series(margin, true, false).timescales();
  REQUIRE(tm.stable);
  CHECK(tm.t_stable == Approx(17.0));
  CHECK(tm.horn_length_eq == Approx(4e-3).margin(0.25e-3));
  CHECK(tm.celerity == Approx(1e-3).epsilon(1e-9));
  // Horns missing in one frame of six: the final window then "has no horns" and the horn
  // length is not tested at all, so the shape is called stable from t = 15 (L within 3.1 mm
  // of 31 mm from t = 14.4), before its horns have grown.
  const auto tf = series(strict, false, true).timescales();
  REQUIRE(tf.stable);
  CHECK(tf.t_stable == Approx(15.0));
  // A 5-sample window restores the horns (detected in >= 3 of 5) and tests their trailing
  // mean: it first reaches 3.6 mm (10 % of 4) at t = 22, (3.2 + 3.6 + 4 + 4 + 4) / 5 mm.
  DuneTrackerOptions window;
  window.stable_window = 5;
  const auto tw = series(window, false, true).timescales();
  REQUIRE(tw.stable);
  CHECK(tw.t_stable == Approx(22.0));
  // A stable stretch shorter than stable_min_tc of its own t_c does not count: stable from
  // t = 17 to 60 with C = 1 mm/s and L_eq ~ 31 mm (t_c ~ 31 s) lasts ~1.4 t_c.
  margin.stable_min_tc = 1.0;
  const auto t1 = series(margin, true, false).timescales();
  CHECK(t1.stable);
  CHECK(t1.t_stable == Approx(17.0));
  CHECK((60.0 - t1.t_stable) / t1.t_c == Approx(43.0 / 31.0).epsilon(0.01));
  margin.stable_min_tc = 2.0;
  const auto t2 = series(margin, true, false).timescales();
  CHECK_FALSE(t2.stable);
  CHECK(std::isnan(t2.t_stable));
  // then L_eq is the final window's (t >= 48) and C is fitted over every sample
  CHECK(t2.length_eq == Approx(31e-3).epsilon(1e-9));
  CHECK(t2.fit_from == Approx(0.0));
  // Bad options are refused with the parameter named.
  DuneTrackerOptions bad;
  bad.stable_window = 0;
  CHECK_THROWS_WITH(DuneTracker(bad), Catch::Contains("stable_window"));
  bad = {};
  bad.stable_margin = -1e-3;
  CHECK_THROWS_WITH(DuneTracker(bad), Catch::Contains("stable_margin"));
  bad = {};
  bad.stable_min_tc = -1.0;
  CHECK_THROWS_WITH(DuneTracker(bad), Catch::Contains("stable_min_tc"));
}

TEST_CASE("dune tracker: a dissolving sheet is not a stable barchan when horns and volume are required",
          "[analysis][dune][tracker]") {
  // L and W constant from t = 10 on; `horned`: horns from t = 5, 4 mm from t = 8;
  // the footprint volume falls from 10 to 2 (x 1e-7 m^3) linearly over t = 10 ... 60 when
  // `dissolving`, else it stays at 10. One sample per second, C = 1 mm/s.
  auto series = [](DuneTrackerOptions opt, bool horned, bool dissolving) {
    return track_each_second(opt, [&](int i, DuneSample& s) {
      const double t = i, g = std::min(t / 10.0, 1.0);
      s.length = 1e-3 * (20 + 10.5 * g), s.width = 1e-3 * (25 + 10 * g);
      s.horn_length = horned ? 4e-3 * std::min(t / 8.0, 1.0) : 0.0;  // in its band from t = 7.2
      s.horns = horned && t >= 5;
      s.volume = 1e-7 * (dissolving ? 10.0 - 8.0 * std::max(0.0, t - 10) / 50 : 10.0);
    });
  };
  DuneTrackerOptions plain;
  // The plain rule tests L, W (and L_h where the final window has horns) only: a hornless,
  // dissolving sheet of constant L and W is "stable" from t = 8 (L = 20 + 1.05 t mm enters
  // its 10 % band of 30.5 mm at t = 7.1, W = 25 + t at 6.5).
  const auto sheet = series(plain, false, true).timescales();
  REQUIRE(sheet.stable);
  CHECK(sheet.t_stable == Approx(8.0));
  DuneTrackerOptions horns = plain;
  horns.stable_requires_horns = true;
  CHECK_FALSE(series(horns, false, true).timescales().stable);
  CHECK_FALSE(series(horns, false, false).timescales().stable);  // no horns, whatever the volume
  CHECK(series(horns, true, true).timescales().stable);         // horns, volume not tested
  DuneTrackerOptions both = horns;
  both.stable_volume = true;
  // Final window t = 48 ... 60: mean volume 10 - 8 (44 / 50) = 2.96 but 2.0 at t = 60, outside
  // its 10 % band: a steadily dissolving dune never fits, however long it keeps L, W, L_h.
  CHECK_FALSE(series(both, true, true).timescales().stable);
  const auto kept = series(both, true, false).timescales();  // a barchan keeping its mass
  REQUIRE(kept.stable);
  CHECK(kept.t_stable == Approx(8.0));
}

TEST_CASE("plane flux counter counts crossings exactly, with removal at the outlet",
          "[analysis][flux]") {
  // Grains move at constant velocity (both directions); frames every 0.05 s; ids are
  // shuffled each frame; grains leave past x = 3; z wraps periodically (irrelevant).
  const std::vector<double> planes{1.0, 2.0, 2.95};
  const double interval = 0.13, dt = 0.05, outlet = 3.0, Lz = 0.16;
  const int frames = 61;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 2.9), uv(-2.0, 4.0), um(1e-7, 2e-7), uz(0.0, Lz);
  struct G {
    std::uint64_t id;
    double x0, v, m, z0;
    int first_frame;
  };
  std::vector<G> grains;
  for (int n = 0; n < 400; ++n) grains.push_back({1000u + static_cast<std::uint64_t>(n) * 7u, ux(rng), uv(rng), um(rng), uz(rng), n % 5 == 0 ? 20 : 0});
  PlaneFluxCounter fc(planes, interval);
  fc.set_outlet(outlet);
  // Expected counts per interval for planes 0 and 1 (exact crossing times); plane 2 is
  // next to the outlet and checked as a total.
  std::vector<std::vector<double>> exp_net(2);
  std::vector<double> exp_mass(2, 0.0);
  double exp_total_2 = 0;
  for (const auto& gr : grains) {
    const double t_first = gr.first_frame * dt;
    // Last frame at which the grain is present (x <= outlet).
    int last = frames - 1;
    for (int f = gr.first_frame; f < frames; ++f)
      if (gr.x0 + gr.v * f * dt > outlet) { last = f - 1; break; }
    for (std::size_t p = 0; p < planes.size(); ++p) {
      if (gr.v == 0) continue;
      const double tc = (planes[p] - gr.x0) / gr.v;
      const bool removed = last < frames - 1;
      const double t_end = removed ? (last + 1) * dt : last * dt;
      if (!(tc > t_first && tc <= t_end) || last < gr.first_frame) continue;
      const double dir = gr.v > 0 ? 1 : -1;
      if (p == 2) { exp_total_2 += dir; continue; }
      const auto m = static_cast<std::size_t>(std::floor(tc / interval));
      if (exp_net[p].size() <= m) exp_net[p].resize(m + 1, 0.0);
      exp_net[p][m] += dir;
      exp_mass[p] += dir * gr.m;
    }
  }
  std::size_t events = 0;
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    std::vector<std::uint64_t> ids;
    std::vector<double> pos, mass;
    for (const auto& gr : grains) {
      const double x = gr.x0 + gr.v * t;
      if (f < gr.first_frame || x > outlet) continue;
      bool gone = false;  // once past the outlet a grain never comes back
      for (int q = gr.first_frame; q <= f; ++q) gone = gone || gr.x0 + gr.v * q * dt > outlet;
      if (gone) continue;
      ids.push_back(gr.id);
      pos.insert(pos.end(), {x, 0.001, std::fmod(gr.z0 + 0.3 * t, Lz)});
      mass.push_back(gr.m);
    }
    std::shuffle(ids.begin(), ids.end(), rng);  // order must not matter...
    // ... so rebuild positions in the shuffled order.
    std::vector<double> p2, m2;
    for (auto id : ids)
      for (const auto& gr : grains)
        if (gr.id == id) p2.insert(p2.end(), {gr.x0 + gr.v * t, 0.001, std::fmod(gr.z0 + 0.3 * t, Lz)}), m2.push_back(gr.m);
    events += fc.update(t, ids, p2, m2).size();
  }
  double total = 0, got_mass0 = 0;
  for (std::size_t p = 0; p < 2; ++p) {
    for (std::size_t m = 0; m < std::max(exp_net[p].size(), fc.intervals()); ++m) {
      const double want = m < exp_net[p].size() ? exp_net[p][m] : 0.0;
      INFO("plane " << p << " interval " << m);
      CHECK(fc.net(p, m) == want);
      total += std::abs(want);
    }
  }
  for (std::size_t m = 0; m < fc.intervals(); ++m) got_mass0 += fc.net_mass(0, m);
  CHECK(got_mass0 == Approx(exp_mass[0]).epsilon(1e-12));
  CHECK(fc.total_net(2) == exp_total_2);
  CHECK(total > 50);  // the scenario really crosses planes
  CHECK(events > 0);
  CHECK(fc.table().rows() == fc.intervals());
  CHECK_THROWS_AS(PlaneFluxCounter({1.0}, 0.0), lesdem::Error);
  std::vector<std::uint64_t> dup{1, 1};
  CHECK_THROWS_AS(fc.update(100.0, dup, std::vector<double>(6, 0.0)), lesdem::Error);
}

TEST_CASE("plane flux counter with an x period counts recirculating grains downstream", "[analysis][flux]") {
  // Period 1: grains move +0.07 per frame and wrap at x = 1; planes at 0.05, 0.5, 0.97.
  const double L = 1.0, v = 0.07;
  PlaneFluxCounter fc({0.05, 0.5, 0.97}, 1.0);
  fc.set_period(L);
  const std::vector<std::uint64_t> ids{3, 8};
  const double x0[2] = {0.013, 0.615};  // no frame lands exactly on a plane
  const int frames = 60;  // 60 x 0.07 = 4.2 periods travelled by each grain
  for (int f = 0; f < frames; ++f) {
    std::vector<double> pos;
    for (int g = 0; g < 2; ++g) pos.insert(pos.end(), {std::fmod(x0[g] + v * f, L), 0.0, 0.0});
    fc.update(0.1 * f, ids, pos);
  }
  // Each plane crossed once per period by each grain, never upstream.
  for (std::size_t p = 0; p < 3; ++p) {
    double want = 0;
    const double xp = fc.planes()[p];
    for (int g = 0; g < 2; ++g) want += std::floor(x0[g] + v * (frames - 1) - xp + 1.0) - std::floor(x0[g] - xp + 1.0);
    double up = 0;
    for (std::size_t m = 0; m < fc.intervals(); ++m) up += fc.up(p, m);
    INFO("plane " << p);
    CHECK(fc.total_net(p) == want);
    CHECK(up == 0.0);
  }
  // Without the period the wraps read as upstream crossings.
  PlaneFluxCounter bounded({0.5}, 1.0);
  for (int f = 0; f < frames; ++f) {
    const std::vector<double> pos{std::fmod(x0[0] + v * f, L), 0.0, 0.0};
    bounded.update(0.1 * f, std::vector<std::uint64_t>{3}, pos);
  }
  CHECK(bounded.total_net(0) == 0.0);  // each of the 4 wraps cancels one of the 4 real crossings
  CHECK_THROWS_AS(fc.set_period(0.0), lesdem::Error);
  // The period survives a checkpoint.
  lesdem::io::CheckpointWriter w;
  fc.save(w, "f/");
  const auto file = std::filesystem::temp_directory_path() / "lesdem_flux_period.bin";
  w.write(file);
  PlaneFluxCounter back({0.05, 0.5, 0.97}, 1.0);
  back.load(lesdem::io::CheckpointReader(file), "f/");
  std::filesystem::remove(file);
  const std::vector<double> a{0.95, 0.0, 0.0, 0.5, 0.0, 0.0}, b{0.03, 0.0, 0.0, 0.56, 0.0, 0.0};
  back.update(100.0, ids, a);
  CHECK(back.update(100.1, ids, b).size() == 1);  // grain 3 wraps past 0.97 only; 8 crosses nothing
}

TEST_CASE("plane flux counter with moving planes counts crossings of the moving sections", "[analysis][flux]") {
  // Plane 0 moves at c = 0.02 per unit time from x = 0.1, plane 1 stays at 0.5. Grains 0..39
  // rest at x = 0.0125 + 0.025 n; grains 100..139 move at v = 0.11 from the same places;
  // grains 200..209 creep at 0.005 (slower than plane 0, which catches them up); grain 300
  // moves upstream at -0.05 from 0.46. Both the planes and the grains move linearly, so
  // every crossing is exact: a moving grain overtakes plane 0 once, at
  // t = (0.1 - x0) / (v - c) where x0 < 0.1; the resting and creeping grains that plane 0
  // passes over are not counted; grain 300 crosses plane 0 upstream once.
  const double c = 0.02, v = 0.11, dt = 0.1, interval = 1.0;
  const int frames = 101;  // t = 0 ... 10: plane 0 goes from 0.1 to 0.3
  PlaneFluxCounter fc({0.1, 0.5}, interval);
  std::vector<std::uint64_t> ids;
  for (std::uint64_t n = 0; n < 40; ++n) ids.push_back(n), ids.push_back(100 + n);
  for (std::uint64_t n = 0; n < 10; ++n) ids.push_back(200 + n);
  ids.push_back(300);
  auto x0 = [](std::uint64_t id) { return id == 300 ? 0.46 : 0.0125 + 0.025 * static_cast<double>(id % 100); };
  auto speed = [&](std::uint64_t id) { return id == 300 ? -0.05 : id >= 200 ? 0.005 : id >= 100 ? v : 0.0; };
  std::vector<double> want_down(11, 0.0), want_up(11, 0.0);
  double want_down1 = 0, want_up_total = 0;
  for (std::uint64_t n = 0; n < 40; ++n) {
    const double x = x0(n), t_moving = (0.1 - x) / (v - c);
    if (x < 0.1 && t_moving > 0 && t_moving <= 10) want_down[static_cast<std::size_t>(std::floor(t_moving / interval))] += 1;
    if (x < 0.5 && x + v * 10 >= 0.5) want_down1 += 1;
  }
  // Grain 300 meets plane 0 where 0.46 - 0.05 t = 0.1 + 0.02 t: t = 5.14 (upstream of plane 1, it never meets that).
  want_up[5] = 1, want_up_total = 1;
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    std::vector<double> pos;
    for (auto id : ids) pos.insert(pos.end(), {x0(id) + speed(id) * t, 0.0, 0.0});
    const std::vector<double> planes{0.1 + c * t, 0.5};
    fc.move_planes(planes);
    for (const auto& e : fc.update(t, ids, pos)) {
      INFO("grain " << e.id << " plane " << e.plane << " t " << e.t);
      if (e.direction > 0) CHECK((e.id >= 100 && e.id < 140));  // neither resting nor creeping grains
      if (e.direction < 0) CHECK(e.id == 300);
    }
  }
  double down0 = 0, up0 = 0;
  for (std::size_t m = 0; m < fc.intervals(); ++m) {
    INFO("interval " << m);
    CHECK(fc.down(0, m) == (m < want_down.size() ? want_down[m] : 0.0));
    CHECK(fc.up(0, m) == (m < want_up.size() ? want_up[m] : 0.0));
    down0 += fc.down(0, m), up0 += fc.up(0, m);
  }
  CHECK(down0 == 4.0);   // the grains at 0.0125 ... 0.0875 start behind the section; none crosses twice
  CHECK(up0 == want_up_total);
  CHECK(fc.total_net(1) == want_down1);  // the plane at rest counts as before

  // A section that jumps back and forth over resting grains counts none of them.
  PlaneFluxCounter jitter({0.2}, interval);
  for (int f = 0; f < 40; ++f) {
    std::vector<double> pos;
    for (std::uint64_t n = 0; n < 40; ++n) pos.insert(pos.end(), {x0(n), 0.0, 0.0});
    jitter.move_planes(std::vector<double>{f % 2 ? 0.35 : 0.05});
    std::vector<std::uint64_t> resting;
    for (std::uint64_t n = 0; n < 40; ++n) resting.push_back(n);
    CHECK(jitter.update(f * dt, resting, pos).empty());
  }
  CHECK(fc.positions()[0] == Approx(0.3));
  CHECK(fc.planes()[0] == 0.1);
  CHECK_THROWS_AS(fc.move_planes(std::vector<double>{0.2}), lesdem::Error);
  CHECK_THROWS_AS(fc.move_planes(std::vector<double>{0.2, NAN}), lesdem::Error);

  // A counter saved with moved planes continues as the uninterrupted one.
  PlaneFluxCounter a({0.1}, interval), b({0.1}, interval);
  auto feed = [&](PlaneFluxCounter& k, int f) {
    const double t = f * dt;
    std::vector<double> pos;
    for (auto id : ids) pos.insert(pos.end(), {x0(id) + speed(id) * t, 0.0, 0.0});
    k.move_planes(std::vector<double>{0.1 + c * t});
    k.update(t, ids, pos);
  };
  for (int f = 0; f < 50; ++f) feed(a, f), feed(b, f);
  lesdem::io::CheckpointWriter w;
  b.save(w, "s/");
  const auto file = std::filesystem::temp_directory_path() / "lesdem_flux_moving.bin";
  w.write(file);
  PlaneFluxCounter back({0.1}, interval);
  back.load(lesdem::io::CheckpointReader(file), "s/");
  std::filesystem::remove(file);
  for (int f = 50; f < frames; ++f) feed(a, f), feed(back, f);
  for (std::size_t m = 0; m < a.intervals(); ++m) CHECK((back.down(0, m) == a.down(0, m) && back.up(0, m) == a.up(0, m)));
  CHECK(back.intervals() == a.intervals());
}

TEST_CASE("kernel density of a Gaussian sample matches the normal density", "[analysis][stats]") {
  std::mt19937 rng(42);
  std::normal_distribution<double> nd(1.0, 0.5);
  std::vector<double> s(20000);
  for (auto& v : s) v = nd(rng);
  const auto at = linspace(-2.0, 4.0, 601);
  const auto f = gaussian_kde(s, at);
  double integral = 0, max_err = 0;
  for (std::size_t i = 0; i < at.size(); ++i) {
    const double exact = std::exp(-0.5 * std::pow((at[i] - 1.0) / 0.5, 2)) / (0.5 * std::sqrt(2 * std::numbers::pi));
    max_err = std::max(max_err, std::abs(f[i] - exact));
    if (i) integral += 0.5 * (f[i] + f[i - 1]) * (at[i] - at[i - 1]);
  }
  CHECK(integral == Approx(1.0).margin(1e-3));
  CHECK(max_err < 0.05 * 0.798);  // within 5 % of the peak
  CHECK(mode_of(at, f) == Approx(1.0).margin(0.1));
  CHECK(normal_reference_bandwidth(s) == Approx(0.5 * std::pow(4.0 / (3.0 * 20000), 0.2)).epsilon(0.05));
  // Reflection at a hard lower bound: exponential(1) density is 1 at 0, not 1/2.
  std::exponential_distribution<double> ed(1.0);
  std::vector<double> e(4000);
  for (auto& v : e) v = ed(rng);
  KdeOptions ko;
  ko.lower_bound = 0.0;
  const auto f0 = gaussian_kde(e, std::vector<double>{0.0}, ko);
  const auto f0n = gaussian_kde(e, std::vector<double>{0.0});
  // At a boundary where f' = -1 the reflected estimate has an O(h) bias:
  // E f(0) = 1 - h sqrt(2/pi); without reflection it is about half of that.
  const double he = normal_reference_bandwidth(e);
  CHECK(f0[0] == Approx(1.0 - he * std::sqrt(2.0 / std::numbers::pi)).margin(0.04));
  CHECK(f0n[0] == Approx(0.5 - he / std::sqrt(2.0 * std::numbers::pi)).margin(0.04));
  CHECK(gaussian_kde(e, std::vector<double>{2.0}, ko)[0] == Approx(std::exp(-2.0)).margin(0.02));
  const auto h = histogram(s, -1.0, 3.0, 40);
  double hs = 0;
  for (double v : h.frequency) hs += v;
  CHECK(hs + static_cast<double>(h.outside) / 20000.0 == Approx(1.0));
}

TEST_CASE("polar positions follow the paper's convention; fits and travel distances", "[analysis][stats]") {
  CHECK(polar_about(1.0, 0.0, 0.0, 0.0, 0.5).phi_deg == Approx(270.0));  // downstream = flow direction
  CHECK(polar_about(-1.0, 0.0, 0.0, 0.0, 0.5).phi_deg == Approx(90.0));  // upstream
  CHECK(polar_about(0.0, 1.0, 0.0, 0.0, 0.5).phi_deg == Approx(0.0).margin(1e-12));
  CHECK(polar_about(0.0, -1.0, 0.0, 0.0, 0.5).phi_deg == Approx(180.0));
  CHECK(polar_about(0.0, -1.0, 0.0, 0.0, 0.5).radius == Approx(2.0));
  // Horn tips of a barchan (downstream, +-30 deg off the flow) at 240 and 300 deg.
  CHECK(polar_about(std::cos(std::numbers::pi / 6), -0.5, 0, 0, 1).phi_deg == Approx(240.0));
  CHECK(polar_about(std::cos(std::numbers::pi / 6), 0.5, 0, 0, 1).phi_deg == Approx(300.0));
  const std::vector<double> angles{10, 20, 95, 99, 359.9};
  const auto h = histogram(angles, 0.0, 360.0, 36);
  CHECK(h.counts[1] == 1.0);
  CHECK(h.counts[2] == 1.0);
  CHECK(h.counts[9] == 2.0);
  CHECK(h.counts[35] == 1.0);
  const std::vector<double> t{0, 1, 2, 3, 4}, x{1, 3, 5, 7, 9};
  const LinearFit fit = fit_line(t, x);
  CHECK(fit.slope == Approx(2.0));
  CHECK(fit.intercept == Approx(1.0));
  CHECK(fit.r2 == Approx(1.0));
  CHECK(fit.slope_stderr == Approx(0.0).margin(1e-12));
  CHECK(std::isnan(fit_line(std::vector<double>{1}, std::vector<double>{1}).slope));
  // A trajectory crossing the z seam (period 0.16): minimum image increments.
  const std::vector<double> tx{0.0, 0.01, 0.02, 0.01}, tz{0.155, 0.159, 0.003, 0.005};
  const TravelDistances td = travel_distances(tx, tz, 0.16);
  CHECK(td.net_dz == Approx(0.01));
  CHECK(td.path_dz == Approx(0.01));
  CHECK(td.net_dx == Approx(0.01));
  CHECK(td.path_dx == Approx(0.03));
  // A grain recirculating in x (period 0.14): leaves at the outlet, re-enters at the inlet.
  const std::vector<double> rx{0.13, 0.138, 0.004, 0.01}, rz{0.02, 0.02, 0.021, 0.021};
  const TravelDistances trc = travel_distances(rx, rz, 0.06, 0.14);
  CHECK(trc.net_dx == Approx(0.02));
  CHECK(trc.path_dx == Approx(0.02));
  CHECK(travel_distances(rx, rz, 0.06).path_dx == Approx(0.008 + 0.134 + 0.006));  // without the period
  // Force components of selected grains (interleaved 3-vectors).
  const std::vector<double> F{1, 2, 3, 4, 5, 6, 7, 8, 9};
  CHECK(vector_component(F, 2) == std::vector<double>{3, 6, 9});
  CHECK(vector_component(F, 0, std::vector<std::ptrdiff_t>{2, 0}) == std::vector<double>{7, 1});
  CHECK_THROWS_AS(vector_component(F, 0, std::vector<std::ptrdiff_t>{3}), lesdem::Error);
  CHECK_THROWS_AS(vector_component(F, 3), lesdem::Error);
  // Grain tracks: removal at the outlet stops a track.
  const std::vector<std::uint64_t> follow{5, 9};
  GrainTracks tr(follow);
  tr.record(0.0, std::vector<std::uint64_t>{9, 5, 1}, std::vector<double>{1, 0, 0, 2, 0, 0, 3, 0, 0});
  tr.record(1.0, std::vector<std::uint64_t>{5}, std::vector<double>{2.5, 0, 0});
  tr.record(2.0, std::vector<std::uint64_t>{5, 9}, std::vector<double>{3, 0, 0, 9, 0, 0});
  CHECK(tr.track(5).x == std::vector<double>{2, 2.5, 3});
  CHECK(tr.track(9).removed);
  CHECK(tr.track(9).x.size() == 1);
  CHECK(tr.distances(5).net_dx == Approx(1.0));
  CHECK_THROWS_AS(tr.track(77), lesdem::Error);
}

TEST_CASE("tracker, flux counter and grain tracks resume from a checkpoint exactly", "[analysis][checkpoint]") {
  // Two identical runs of synthetic frames; the second is saved halfway, restored into
  // fresh objects and continued. Every count, sample and track must be identical.
  auto frame = [](int f, std::vector<std::uint64_t>& ids, std::vector<double>& pos, std::vector<double>& mass) {
    ids.clear(), pos.clear(), mass.clear();
    for (std::uint64_t n = 0; n < 50; ++n) {
      const double x = 0.01 * static_cast<double>(n) + 0.003 * (1.0 + static_cast<double>(n % 3)) * f;
      if (x > 0.6) continue;  // removed at the outlet
      ids.push_back(n), pos.insert(pos.end(), {x, 0.0, 0.001 * static_cast<double>(n)}), mass.push_back(1e-7);
    }
  };
  const std::vector<double> planes{0.2, 0.4};
  const std::vector<std::uint64_t> follow{3, 17, 42};
  auto run = [&](int from, int to, PlaneFluxCounter& fc, DuneTracker& tr, GrainTracks& gt) {
    std::vector<std::uint64_t> ids;
    std::vector<double> pos, mass;
    for (int f = from; f < to; ++f) {
      frame(f, ids, pos, mass);
      const double t = 0.05 * f;
      fc.update(t, ids, pos, mass);
      gt.record(t, ids, pos);
      DuneSample s;
      s.t = t, s.found = true, s.xc = 0.01 + 1e-3 * t, s.length = 0.03, s.width = 0.04, s.horn_length = 0.01;
      s.horns = f > 10;
      tr.add(s);
    }
  };
  PlaneFluxCounter fa(planes, 0.13), fb(planes, 0.13);
  fa.set_outlet(0.6), fb.set_outlet(0.6);
  DuneTracker ta, tb;
  GrainTracks ga(follow), gb(follow);
  run(0, 80, fa, ta, ga);
  run(0, 37, fb, tb, gb);
  const auto file = std::filesystem::temp_directory_path() / ("lesdem_resume_" + std::to_string(::getpid()) + ".ckpt");
  lesdem::io::CheckpointWriter w;
  fb.save(w, "flux/");
  tb.save(w, "dune/");
  gb.save(w, "tracks/");
  w.write(file);
  const lesdem::io::CheckpointReader r(file);
  PlaneFluxCounter fc(planes, 0.13);
  DuneTracker tc;
  GrainTracks gc(follow);
  fc.load(r, "flux/");
  tc.load(r, "dune/");
  gc.load(r, "tracks/");
  run(37, 80, fc, tc, gc);
  REQUIRE(fc.intervals() == fa.intervals());
  for (std::size_t p = 0; p < planes.size(); ++p) {
    CHECK(fa.total_net(p) > 5);
    for (std::size_t m = 0; m < fa.intervals(); ++m) {
      CHECK(fc.down(p, m) == fa.down(p, m));
      CHECK(fc.up(p, m) == fa.up(p, m));
      CHECK(fc.net_mass(p, m) == fa.net_mass(p, m));
    }
  }
  REQUIRE(tc.samples().size() == ta.samples().size());
  CHECK(tc.timescales().celerity == ta.timescales().celerity);
  CHECK(tc.timescales().t_horns == ta.timescales().t_horns);
  for (auto id : follow) {
    CHECK(gc.track(id).x == ga.track(id).x);
    CHECK(gc.track(id).removed == ga.track(id).removed);
  }
  CHECK(ga.track(42).removed);
  PlaneFluxCounter other({0.1}, 0.13);
  CHECK_THROWS_WITH(other.load(r, "flux/"), Catch::Contains("planes"));
  GrainTracks wrong(std::vector<std::uint64_t>{1, 2});
  CHECK_THROWS_AS(wrong.load(r, "tracks/"), lesdem::Error);
  std::filesystem::remove(file);
}

// Hidden ([.]): run by the ctest "analysis.export" as the fixture of the plot_lib
// selftest, which reads these files back with scripts/plot_lib.py.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "lesdem/io/json.hpp"
#include "lesdem/io/vtk.hpp"

TEST_CASE("export a crescent height map and grains for the Python reader", "[.][export]") {
  const char* env = std::getenv("LESDEM_EXPORT_DIR");
  REQUIRE(env != nullptr);
  const std::filesystem::path dir(env);
  const Crescent c;
  BedHeightMap m(crescent_grid(0.5e-3));
  c.fill(m);
  const BedGrid& g = m.grid();
  write_vti(dir / "crescent.vti", m);
  const std::vector<double> pos{0.01, 0.002, 0.03, 0.02, 0.001, -0.01};
  const std::vector<double> rad{2.5e-4, 2.5e-4};
  lesdem::io::write_vtp(dir / "grains.vtp", pos, {{"radius", rad}});
  const std::size_t pi = 60, pk = 180;  // (x, z) = (-9.75, 40.25) mm: the crescent body
  lesdem::io::JsonObject j;
  j.set("nx", g.nx).set("nz", g.nz).set("grains", std::size_t{2});
  j.set("x_first", g.x(0)).set("z_first", g.z(0));
  j.set("h_max", *std::max_element(m.heights().begin(), m.heights().end()));
  j.set("probe_i", pi).set("probe_k", pk).set("probe_h", m(pi, pk));
  REQUIRE(m(pi, pk) > 0.0);
  lesdem::io::write_text_atomically(dir / "expected.json", j.str());
  CHECK(std::filesystem::exists(dir / "crescent.vti"));
}
