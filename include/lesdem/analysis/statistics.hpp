// SPDX-License-Identifier: MIT
// Small statistics used by the dune analysis: least-squares lines (celerity), Gaussian
// kernel density estimates (Bowman & Azzalini, as the paper's PDFs), histograms,
// polar positions about a centroid (the paper's angle convention) and grain displacements.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"

namespace lesdem::analysis {

/// y = slope * x + intercept fitted by least squares.
struct LinearFit {
  double slope = std::numeric_limits<double>::quiet_NaN();      ///< NaN with < 2 points or equal x
  double intercept = std::numeric_limits<double>::quiet_NaN();  ///< y at x = 0
  double slope_stderr = std::numeric_limits<double>::quiet_NaN();  ///< NaN with < 3 points
  double r2 = std::numeric_limits<double>::quiet_NaN();  ///< coefficient of determination
  std::size_t points = 0;  ///< number of pairs given
};

/// Ordinary least squares over the pairs (x[i], y[i]). Needs >= 2 points with distinct x;
/// otherwise returns a fit of NaNs with `points` set.
inline LinearFit fit_line(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw Error("fit_line y length", std::to_string(y.size()), "x length (" + std::to_string(x.size()) + ")");
  LinearFit f;
  f.points = x.size();
  if (x.size() < 2) return f;
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  const double sse = std::max(0.0, syy - f.slope * sxy);
  f.r2 = syy > 0.0 ? 1.0 - sse / syy : 1.0;
  if (x.size() > 2) f.slope_stderr = std::sqrt(sse / (n - 2.0) / sxx);
  return f;
}

/// Mean and (sample, n - 1) standard deviation.
struct MeanStd {
  double mean = std::numeric_limits<double>::quiet_NaN();  ///< arithmetic mean
  double std = std::numeric_limits<double>::quiet_NaN();   ///< sample standard deviation (n - 1)
  std::size_t n = 0;  ///< number of values
};
inline MeanStd mean_std(std::span<const double> v) {
  MeanStd m;
  m.n = v.size();
  if (v.empty()) return m;
  double s = 0;
  for (double a : v) s += a;
  m.mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double q = 0;
  for (double a : v) q += (a - m.mean) * (a - m.mean);
  m.std = std::sqrt(q / static_cast<double>(v.size() - 1));
  return m;
}

/// Standard error of the mean of a correlated series by block averaging: the series is cut
/// into `blocks` consecutive blocks of equal length (a remainder at the end is dropped) and the
/// error is the blocks' means' standard deviation over sqrt(blocks). Blocks longer than the
/// correlation time make it honest; NaN when a block would hold fewer than 2 values.
inline double block_standard_error(std::span<const double> v, std::size_t blocks = 8) {
  if (blocks < 2) throw Error("block_standard_error blocks", std::to_string(blocks), ">= 2");
  const std::size_t len = v.size() / blocks;
  if (len < 2) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> means(blocks);
  for (std::size_t b = 0; b < blocks; ++b) means[b] = mean_std(v.subspan(b * len, len)).mean;
  return mean_std(means).std / std::sqrt(static_cast<double>(blocks));
}

/// Normal-reference ("optimal for a normal density") bandwidth of Bowman & Azzalini
/// (1997): h = sigma (4 / (3 n))^(1/5), sigma the sample standard deviation.
inline double normal_reference_bandwidth(std::span<const double> samples) {
  const MeanStd m = mean_std(samples);
  if (m.n < 2 || !(m.std > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return m.std * std::pow(4.0 / (3.0 * static_cast<double>(m.n)), 0.2);
}

/// Options of gaussian_kde().
struct KdeOptions {
  /// Kernel standard deviation h (units of the samples); <= 0 (default) = normal reference.
  double bandwidth = 0.0;
  /// Reflect the kernels at this lower bound (e.g. 0 for radii), so the density is not
  /// underestimated at a hard boundary; -inf (default) = none.
  double lower_bound = -std::numeric_limits<double>::infinity();
};

/// Density estimate f(x) = 1/(n h) sum K((x - x_i)/h), K the standard normal, evaluated at
/// `at`. Integrates to 1 over the real line (over [lower_bound, inf) when reflected).
inline std::vector<double> gaussian_kde(std::span<const double> samples, std::span<const double> at,
                                        const KdeOptions& opt = {}) {
  require_unset_or_non_negative("kde bandwidth", opt.bandwidth);  // <= 0: normal reference
  if (std::isnan(opt.lower_bound) || opt.lower_bound == std::numeric_limits<double>::infinity())
    throw Error("kde lower_bound", lesdem::detail::to_text(opt.lower_bound), "a bound, or -inf (none)");
  std::vector<double> f(at.size(), 0.0);
  if (samples.empty()) return f;
  double h = opt.bandwidth > 0.0 ? opt.bandwidth : normal_reference_bandwidth(samples);
  if (!(h > 0.0)) h = 1e-12 + 1e-3 * std::abs(samples[0]);  // all samples equal
  const double norm = 1.0 / (static_cast<double>(samples.size()) * h * std::sqrt(2.0 * std::numbers::pi));
  const bool reflect = std::isfinite(opt.lower_bound);
  // Each evaluation point is independent: parallel and deterministic for any thread count.
  parallel_for("lesdem::analysis::gaussian_kde", 0, static_cast<std::ptrdiff_t>(at.size()), [&](std::ptrdiff_t jj) {
    const auto j = static_cast<std::size_t>(jj);
    if (reflect && at[j] < opt.lower_bound) return;
    double s = 0.0;
    for (double xi : samples) {
      const double u = (at[j] - xi) / h;
      s += std::exp(-0.5 * u * u);
      if (reflect) {
        const double v = (at[j] - (2.0 * opt.lower_bound - xi)) / h;
        s += std::exp(-0.5 * v * v);
      }
    }
    f[j] = norm * s;
  });
  return f;
}

/// `n` equally spaced points from lo to hi inclusive.
inline std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = n > 1 ? lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1) : lo;
  return v;
}

/// Location of the maximum of a density sampled on `at` (the "most probable value").
inline double mode_of(std::span<const double> at, std::span<const double> density) {
  if (at.empty() || at.size() != density.size()) return std::numeric_limits<double>::quiet_NaN();
  return at[static_cast<std::size_t>(std::max_element(density.begin(), density.end()) - density.begin())];
}

/// Histogram over [lo, hi) with `bins` equal bins. counts: raw; frequency: counts / n
/// (n = all samples, including those outside the range); density: frequency / bin width.
struct Histogram {
  /// Range [lo, hi).
  ///@{
  double lo = 0.0, hi = 1.0;
  ///@}
  /// Per bin: centre, raw count, count / total, frequency / bin width.
  ///@{
  std::vector<double> centres, counts, frequency, density;
  ///@}
  /// Number of samples: all, and those outside [lo, hi).
  ///@{
  std::size_t total = 0, outside = 0;
  ///@}
};
inline Histogram histogram(std::span<const double> samples, double lo, double hi, std::size_t bins) {
  if (!(hi > lo)) throw Error("histogram range", std::to_string(lo) + " .. " + std::to_string(hi), "hi > lo");
  require_finite("histogram range", lo);
  require_finite("histogram range", hi);
  require_at_least("histogram bins", static_cast<long long>(bins), 1);
  if (bins > 100000000) throw Error("histogram bins", std::to_string(bins), "[1, 1e8]");
  Histogram hg;
  hg.lo = lo, hg.hi = hi;
  const double w = (hi - lo) / static_cast<double>(bins);
  hg.centres.resize(bins);
  hg.counts.assign(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) hg.centres[b] = lo + (static_cast<double>(b) + 0.5) * w;
  for (double s : samples) {
    if (!(s >= lo && s < hi)) {
      ++hg.outside;
      continue;
    }
    const auto b = std::min(bins - 1, static_cast<std::size_t>((s - lo) / w));
    hg.counts[b] += 1.0;
  }
  hg.total = samples.size();
  hg.frequency.resize(bins);
  hg.density.resize(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    hg.frequency[b] = hg.total ? hg.counts[b] / static_cast<double>(hg.total) : 0.0;
    hg.density[b] = hg.frequency[b] / w;
  }
  return hg;
}

/// Component c (0 = x, 1 = y, 2 = z) of interleaved 3-vectors (forces, velocities: 3N
/// values) for the grains at `indices` (all grains when empty): the sample whose PDF the
/// paper plots for F_px and F_pz of the grains crossing a plane (Fig. 15). Pass the
/// CrossingEvent::index values of PlaneFluxCounter::update as `indices`.
inline std::vector<double> vector_component(std::span<const double> vectors, int c,
                                            std::span<const std::ptrdiff_t> indices = {}) {
  if (c < 0 || c > 2) throw Error("vector component", std::to_string(c), "0 (x), 1 (y) or 2 (z)");
  if (vectors.size() % 3 != 0)
    throw Error("vector array length", std::to_string(vectors.size()), "a multiple of 3");
  const std::size_t n = vectors.size() / 3;
  std::vector<double> out;
  if (indices.empty()) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = vectors[3 * i + static_cast<std::size_t>(c)];
    return out;
  }
  out.reserve(indices.size());
  for (std::ptrdiff_t i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      throw Error("grain index", std::to_string(i), "[0, " + std::to_string(n) + ")");
    out.push_back(vectors[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)]);
  }
  return out;
}

/// Polar position of a point about a centre, in the paper's convention (Alvarez & Franklin
/// 2018, 2020): radius normalised by R, angle phi in degrees in [0, 360) measured from the
/// transverse direction +z, counter-clockwise in a top view drawn with z to the right and
/// the flow (+x) pointing down, so that the flow direction is phi = 270 deg, upstream is
/// 90 deg and the horns' tips of a barchan point to about 240 and 300 deg.
struct PolarPosition {
  double radius = 0.0;  ///< |r1 - rc| / R
  double phi_deg = 0.0;  ///< angle phi, degrees in [0, 360)
};
inline PolarPosition polar_about(double x, double z, double xc, double zc, double R) {
  require_positive("polar normalising radius R", R);
  const double ex = x - xc, ez = z - zc;
  double phi = std::atan2(-ex, ez) * 180.0 / std::numbers::pi;
  if (phi < 0.0) phi += 360.0;
  if (phi >= 360.0) phi -= 360.0;
  return {std::hypot(ex, ez) / R, phi};
}

/// Distances travelled by a grain in x and z along a sampled trajectory.
/// net: |end - start| per component; path: sum of |increments| per component. z (x)
/// increments use the minimum image when period_z (period_x) > 0: grains crossing a
/// periodic boundary.
struct TravelDistances {
  /// |end - start| in x and z, m.
  ///@{
  double net_dx = 0.0, net_dz = 0.0;
  ///@}
  /// Sum of |increments| in x and z, m.
  ///@{
  double path_dx = 0.0, path_dz = 0.0;
  ///@}
};
inline TravelDistances travel_distances(std::span<const double> x, std::span<const double> z,
                                        double period_z = 0.0, double period_x = 0.0) {
  if (x.size() != z.size())
    throw Error("trajectory z length", std::to_string(z.size()), "x length (" + std::to_string(x.size()) + ")");
  TravelDistances t;
  double sx = 0.0, sz = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    double ddx = x[i] - x[i - 1];
    double ddz = z[i] - z[i - 1];
    if (period_x > 0.0) ddx -= period_x * std::round(ddx / period_x);
    if (period_z > 0.0) ddz -= period_z * std::round(ddz / period_z);
    sx += ddx, sz += ddz;
    t.path_dx += std::abs(ddx), t.path_dz += std::abs(ddz);
  }
  t.net_dx = std::abs(sx), t.net_dz = std::abs(sz);
  return t;
}

}  // namespace lesdem::analysis
