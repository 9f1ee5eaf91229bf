// SPDX-License-Identifier: MIT
// Where the grains of a barchan's horns come from (the paper's Figs. 9-10): the grains in a
// horn at the horn-measurement frame (the last frame with horns while the dune exists, the
// final frame if it never had any), their initial positions in polar coordinates about that
// frame's centroid, their paths and travel distances up to it, and the PDFs of those; and the
// PDFs of the forces on the grains crossing the flux planes (Figs. 12-13). Writes the CSVs.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/dune_tracker.hpp"
#include "lesdem/analysis/grain_tracks.hpp"
#include "lesdem/analysis/statistics.hpp"
#include "lesdem/io/csv.hpp"

namespace lesdem::examples::barchan {

/// What the horn-grain analysis found.
struct HornGrains {
  std::vector<std::uint64_t> ids;     ///< grains in a horn at the horn frame
  double t_frame = std::numeric_limits<double>::quiet_NaN();  ///< the horn-measurement frame, s
  analysis::DuneGeometry geometry;    ///< the dune at that frame (rebuilt from the tracks)
  double mode_dz = NAN, mode_dx = NAN, mode_ratio = NAN;  ///< modes of the path PDFs (/ L_drag; dz/dx)
  double upstream_periphery_fraction = NAN;  ///< of the horn grains from r/R > 1, 0-180 deg
};

/// Scales of the analysis.
struct HornOptions {
  double grain_radius = 2.5e-4;   ///< m, of the bed rebuilt from the tracks
  double pile_radius = 0.025;     ///< R, m: polar radii are r / R
  double drag_length = 1.25e-3;   ///< L_drag, m: distances are / L_drag
  double lz = 0.16;               ///< spanwise period, m
  double lx = 0.0;                ///< streamwise period of recirculating grains, m (0: none)
};

namespace detail {
// A PDF of s on [lo, hi] (200 points, reflected at `lower`) into `file`; its mode into `mode`
// (unchanged with fewer than 3 samples).
inline void write_kde(const std::vector<double>& s, double lo, double hi, const std::filesystem::path& file, double lower,
                      double& mode) {
  io::CsvTable tb({"x", "pdf"});
  if (s.size() >= 3) {
    const auto at = analysis::linspace(lo, hi, 200);
    analysis::KdeOptions ko;
    ko.lower_bound = lower;
    const auto f = analysis::gaussian_kde(s, at, ko);
    for (std::size_t q = 0; q < at.size(); ++q) tb.add_row({at[q], f[q]});
    mode = analysis::mode_of(at, f);
  }
  tb.write(file);
}
}  // namespace detail

/// The horn-grain analysis; writes horn_grains.csv, horn_radius_pdf.csv, horn_dz_pdf.csv,
/// horn_dx_pdf.csv, horn_ratio_pdf.csv, horn_angle_hist.csv, horn_trajectories.csv and (when
/// a bed was rebuilt) bed_horn_frame.vti into `out`.
inline HornGrains analyse_horn_grains(const analysis::DuneTracker& tracker, const analysis::GrainTracks& tracks,
                                      const std::vector<std::uint64_t>& initial_ids, const std::vector<double>& initial_xyz,
                                      const analysis::BedGrid& bed, const analysis::DuneOptions& dopt, const HornOptions& o,
                                      const std::filesystem::path& out) {
  HornGrains h;
  std::vector<double> horn_r, horn_phi, dz_path, dx_path, dz_net, dx_net, ratio;
  const auto& smp = tracker.samples();
  for (const auto& sm : smp)
    if (sm.horns) h.t_frame = sm.t;
  if (!std::isfinite(h.t_frame) && !smp.empty()) h.t_frame = smp.back().t;
  std::vector<double> xyz, rad;
  const auto& trs = tracks.tracks();
  std::vector<std::size_t> track_at(trs.size(), static_cast<std::size_t>(-1));  // index into the track at t_frame (npos: gone)
  for (std::size_t q = 0; q < trs.size(); ++q) {
    const auto& tr = trs[q];
    for (std::size_t m = 0; m < tr.t.size(); ++m)
      if (std::abs(tr.t[m] - h.t_frame) < 1e-9) {
        track_at[q] = m;
        xyz.insert(xyz.end(), {tr.x[m], tr.y[m], tr.z[m]});
        rad.push_back(o.grain_radius);
        break;
      }
  }
  analysis::BedHeightMap hmap(bed);
  if (!rad.empty()) {
    hmap.build(xyz, rad);
    h.geometry = analysis::measure_dune(hmap, dopt);
    analysis::write_vti(out / "bed_horn_frame.vti", hmap);
  }
  std::map<std::uint64_t, std::size_t> init_index;
  for (std::size_t i = 0; i < initial_ids.size(); ++i) init_index[initial_ids[i]] = i;
  for (std::size_t q = 0; q < trs.size() && h.geometry.found; ++q) {
    if (track_at[q] == static_cast<std::size_t>(-1)) continue;
    const auto& tr = trs[q];
    const std::size_t m = track_at[q];
    if (h.geometry.horn_side(tr.x[m], tr.z[m]) == 0) continue;
    const auto it = init_index.find(tr.id);
    if (it == init_index.end()) continue;
    const double x1 = initial_xyz[3 * it->second], z1 = initial_xyz[3 * it->second + 2];
    const auto pol = analysis::polar_about(x1, z1, h.geometry.centroid.x, h.geometry.centroid.z, o.pile_radius);
    h.ids.push_back(tr.id);
    horn_r.push_back(pol.radius);
    horn_phi.push_back(pol.phi_deg);
    const auto td = analysis::travel_distances(std::span<const double>(tr.x.data(), m + 1),
                                               std::span<const double>(tr.z.data(), m + 1), o.lz, o.lx);
    dz_path.push_back(td.path_dz / o.drag_length), dx_path.push_back(td.path_dx / o.drag_length);
    dz_net.push_back(td.net_dz / o.drag_length), dx_net.push_back(td.net_dx / o.drag_length);
    if (td.path_dx > 0) ratio.push_back(td.path_dz / td.path_dx);
  }
  io::CsvTable horn_tab({"id", "r_over_R", "phi_deg", "dz_path_over_Ldrag", "dx_path_over_Ldrag", "dz_net_over_Ldrag",
                         "dx_net_over_Ldrag"});
  for (std::size_t q = 0; q < h.ids.size(); ++q)
    horn_tab.add_row({static_cast<double>(h.ids[q]), horn_r[q], horn_phi[q], dz_path[q], dx_path[q], dz_net[q], dx_net[q]});
  horn_tab.write(out / "horn_grains.csv");
  double unused = 0;
  detail::write_kde(horn_r, 0.0, 3.0, out / "horn_radius_pdf.csv", 0.0, unused);
  detail::write_kde(dz_path, 0.0, 60.0, out / "horn_dz_pdf.csv", 0.0, h.mode_dz);
  detail::write_kde(dx_path, 0.0, 120.0, out / "horn_dx_pdf.csv", 0.0, h.mode_dx);
  detail::write_kde(ratio, 0.0, 3.0, out / "horn_ratio_pdf.csv", 0.0, h.mode_ratio);
  {
    const auto hg = analysis::histogram(horn_phi, 0.0, 360.0, 24);
    io::CsvTable tb({"phi_deg", "frequency", "count"});
    for (std::size_t b = 0; b < hg.centres.size(); ++b) tb.add_row({hg.centres[b], hg.frequency[b], hg.counts[b]});
    tb.write(out / "horn_angle_hist.csv");
    if (!horn_phi.empty()) {
      std::size_t c = 0;
      for (std::size_t q = 0; q < horn_phi.size(); ++q) c += horn_r[q] > 1.0 && horn_phi[q] < 180.0;
      h.upstream_periphery_fraction = static_cast<double>(c) / static_cast<double>(horn_phi.size());
    }
  }
  {
    io::CsvTable tb({"id", "t", "x", "y", "z"});
    const std::size_t shown = std::min<std::size_t>(h.ids.size(), 40);
    for (std::size_t q = 0; q < shown; ++q) {
      const auto& tr = tracks.track(h.ids[q * h.ids.size() / shown]);
      for (std::size_t s = 0; s < tr.t.size() && tr.t[s] <= h.t_frame + 1e-9; ++s)
        tb.add_row({static_cast<double>(tr.id), tr.t[s], tr.x[s], tr.y[s], tr.z[s]});
    }
    tb.write(out / "horn_trajectories.csv");
  }
  return h;
}

/// Median of a sample (NaN when empty).
inline double median_of(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// PDFs of the streamwise and spanwise forces on the grains crossing each plane downstream
/// (`name`_x.csv, `name`_z.csv: one column per plane over a common symmetric range).
inline void write_plane_force_pdfs(const std::vector<std::vector<double>>& fx, const std::vector<std::vector<double>>& fz,
                                   const std::filesystem::path& out, const std::string& name = "force_pdf") {
  const std::size_t np = fx.size();
  std::vector<std::string> cols{"F"};
  for (std::size_t q = 0; q < np; ++q) cols.push_back("x" + std::to_string(q));
  // The range: twice the 99th percentile of |F| over every plane and both components, so
  // the few collisions of 10-100 times the typical force do not squeeze the PDFs' cores
  // into a few points (the densities are of the whole sample; only the drawn range is cut).
  std::vector<double> mag;
  for (std::size_t q = 0; q < np; ++q) {
    for (double v : fx[q]) mag.push_back(std::abs(v));
    for (double v : fz[q]) mag.push_back(std::abs(v));
  }
  double fmax = 1e-12;
  if (!mag.empty()) {
    const auto at99 = mag.begin() + static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(mag.size() - 1));
    std::nth_element(mag.begin(), at99, mag.end());
    fmax = std::max(fmax, 2.0 * *at99);
  }
  const auto at = analysis::linspace(-fmax, fmax, 201);
  io::CsvTable tx(cols), tz(cols);
  std::vector<std::vector<double>> px(np), pz(np);
  for (std::size_t q = 0; q < np; ++q) {
    px[q] = fx[q].size() >= 3 ? analysis::gaussian_kde(fx[q], at) : std::vector<double>(at.size(), 0.0);
    pz[q] = fz[q].size() >= 3 ? analysis::gaussian_kde(fz[q], at) : std::vector<double>(at.size(), 0.0);
  }
  for (std::size_t a = 0; a < at.size(); ++a) {
    std::vector<double> rx{at[a]}, rz{at[a]};
    for (std::size_t q = 0; q < np; ++q) rx.push_back(px[q][a]), rz.push_back(pz[q][a]);
    tx.add_row(rx), tz.add_row(rz);
  }
  tx.write(out / (name + "_x.csv"));
  tz.write(out / (name + "_z.csv"));
}

}  // namespace lesdem::examples::barchan
