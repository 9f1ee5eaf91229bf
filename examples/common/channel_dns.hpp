// SPDX-License-Identifier: MIT
// Channel-flow statistics against DNS, shared by lesdem-channel and the fluid accuracy-cost
// study (bench/fluid/study_fluid_accuracy.cpp): reading the Moser-Kim-Mansour / Lee-Moser
// profiles in data/channel_dns, the averaged profile in wall units, and the error measures.
#pragma once
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lesdem/fluid/statistics.hpp"

namespace lesdem::examples {

/// A DNS reference profile in wall units (lower half, y+ increasing).
struct ChannelDns {
  std::string file;   ///< the mean-profile file name inside the DNS folder ("" when not found)
  double re_tau = 0;  ///< the DNS's Re_tau
  std::vector<double> yp, up, uu, vv, ww, uv;  ///< y+, U+, <u'u'>+, <v'v'>+, <w'w'>+, <u'v'>+
};

/// Whitespace-separated numeric table; lines that are empty or start with '#' are skipped.
inline std::vector<std::vector<double>> read_numeric_table(const std::filesystem::path& path) {
  std::ifstream is(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> r;
    double x;
    while (ss >> x) r.push_back(x);
    if (!r.empty()) rows.push_back(r);
  }
  return rows;
}

/// The DNS profile in `dir` whose Re_tau is nearest `re_tau` (MKM 180/395/590, LM 550);
/// an empty ChannelDns (file "") when its files are missing, inconsistent or have rows with
/// fewer columns than are read.
inline ChannelDns load_channel_dns(const std::filesystem::path& dir, double re_tau) {
  struct C { double re; const char* mean; const char* fluc; };
  const C cases[] = {{178.12, "chan180.means", "chan180.reystress"},
                     {392.24, "chan395.means", "chan395.reystress"},
                     {543.50, "LM_Channel_0550_mean_prof.dat", "LM_Channel_0550_vel_fluc_prof.dat"},
                     {587.19, "chan590.means", "chan590.reystress"}};
  const C* best = &cases[1];
  for (const auto& c : cases)
    if (std::abs(std::log(c.re / std::max(re_tau, 1.0))) < std::abs(std::log(best->re / std::max(re_tau, 1.0)))) best = &c;
  ChannelDns d;
  d.file = best->mean;
  d.re_tau = best->re;
  const auto m = read_numeric_table(dir / best->mean), f = read_numeric_table(dir / best->fluc);
  if (m.empty() || f.size() != m.size()) return ChannelDns{};
  // Columns read below: y+ and U+ (1, 2) of the means, the four stresses (2-5) of the
  // fluctuations; a shorter row makes the file malformed, not a read past the row's end.
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i].size() < 3 || f[i].size() < 6) return ChannelDns{};
  for (std::size_t i = 0; i < m.size(); ++i) {
    d.yp.push_back(m[i][1]);
    d.up.push_back(m[i][2]);
    d.uu.push_back(f[i][2]);
    d.vv.push_back(f[i][3]);
    d.ww.push_back(f[i][4]);
    d.uv.push_back(f[i][5]);
  }
  return d;
}

/// Linear interpolation of y(x) at xi (x increasing), constant beyond the ends.
inline double interp_linear(const std::vector<double>& x, const std::vector<double>& y, double xi) {
  if (xi <= x.front()) return y.front();
  if (xi >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xi);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double t = (xi - x[i - 1]) / (x[i] - x[i - 1]);
  return (1 - t) * y[i - 1] + t * y[i];
}

/// The median of v (the upper median for an even size); 0 for an empty v.
inline double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// An averaged profile in wall units (scaled with its own u_tau).
struct WallUnitProfile {
  std::vector<double> y, yp, up, urms, vrms, wrms, uv, k;  ///< y in m; the rest in wall units
};

/// `prof` (Statistics::Profile, SI) in wall units with kinematic viscosity nu (m^2/s).
inline WallUnitProfile wall_units(const fluid::Statistics::Profile& prof, double nu) {
  WallUnitProfile w;
  const double ut = prof.u_tau;
  for (std::size_t j = 0; j < prof.y.size(); ++j) {
    w.y.push_back(prof.y[j]);
    w.yp.push_back(prof.y[j] * ut / nu);
    w.up.push_back(prof.u[j] / ut);
    w.urms.push_back(std::sqrt(std::max(prof.uu[j], 0.0)) / ut);
    w.vrms.push_back(std::sqrt(std::max(prof.vv[j], 0.0)) / ut);
    w.wrms.push_back(std::sqrt(std::max(prof.ww[j], 0.0)) / ut);
    w.uv.push_back(prof.uv[j] / (ut * ut));
    w.k.push_back(prof.k[j] / (ut * ut));
  }
  return w;
}

/// Errors of an LES profile against DNS.
struct DnsErrors {
  double u_plus_rel_l2 = -1;  ///< relative L2 of U+ over 1 < y+ < Re_tau (trapezoid on the DNS points)
  double urms_peak_rel = -1;  ///< |peak u_rms+ (LES) - peak (DNS)| / peak (DNS)
  double uv_peak_rel = -1;    ///< the same for the peak of -<u'v'>+
  double urms_peak_les = 0, urms_peak_dns = 0, uv_peak_les = 0, uv_peak_dns = 0;
};

/// Compares `w` (wall units, Re_tau re_tau) with `dns`; all errors -1 when either is empty.
inline DnsErrors compare_with_dns(const WallUnitProfile& w, double re_tau, const ChannelDns& dns) {
  DnsErrors e;
  if (w.yp.empty() || dns.yp.empty()) return e;
  double num = 0, den = 0;
  for (std::size_t i = 1; i < dns.yp.size(); ++i) {
    const double a = dns.yp[i - 1], b = dns.yp[i];
    if (a < 1.0 || b > std::min(re_tau, w.yp.back())) continue;
    const double ea = interp_linear(w.yp, w.up, a) - dns.up[i - 1], eb = interp_linear(w.yp, w.up, b) - dns.up[i];
    num += 0.5 * (b - a) * (ea * ea + eb * eb);
    den += 0.5 * (b - a) * (dns.up[i - 1] * dns.up[i - 1] + dns.up[i] * dns.up[i]);
  }
  for (std::size_t i = 0; i < dns.yp.size(); ++i)
    e.urms_peak_dns = std::max(e.urms_peak_dns, std::sqrt(dns.uu[i])), e.uv_peak_dns = std::max(e.uv_peak_dns, -dns.uv[i]);
  for (std::size_t j = 0; j < w.yp.size(); ++j)
    e.urms_peak_les = std::max(e.urms_peak_les, w.urms[j]), e.uv_peak_les = std::max(e.uv_peak_les, -w.uv[j]);
  e.u_plus_rel_l2 = den > 0 ? std::sqrt(num / den) : -1.0;
  e.urms_peak_rel = std::abs(e.urms_peak_les - e.urms_peak_dns) / e.urms_peak_dns;
  e.uv_peak_rel = std::abs(e.uv_peak_les - e.uv_peak_dns) / e.uv_peak_dns;
  return e;
}

}  // namespace lesdem::examples
