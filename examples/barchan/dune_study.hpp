// SPDX-License-Identifier: MIT
// The barchan example's measurements during the coupled run (the paper's Section IV): the
// bed map and dune tracker of every frame, the grain tracks, the flux planes fixed in the
// channel, the cross sections that go with the dune (the paper's Figs. 13 and 15), the
// resultant force on every grain (the tracked grain's series, the forces of grains crossing
// planes and sections) and the run's time series. The driver calls interval() after every coupling
// interval and frame() every frame_dt (both observers of lesdem::run); save()/load() carry
// what a resumed run needs.
#pragma once
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/dune_tracker.hpp"
#include "lesdem/analysis/grain_tracks.hpp"
#include "lesdem/analysis/plane_flux_counter.hpp"
#include "lesdem/analysis/resultant_forces.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/csv.hpp"
#include "bedform_output.hpp"

namespace lesdem::examples::barchan {

/// Where the study looks and how it judges a dune.
struct StudyOptions {
  analysis::BedGrid bed;            ///< bed map bins
  double threshold = 0.75e-3;       ///< dune footprint threshold, m
  double bed_bin = 1e-3;            ///< m: the stability band's floor
  std::vector<double> planes;       ///< flux plane positions x, m
  double flux_interval = 0.13;      ///< s, the paper's counting interval
  double lx = 0;                    ///< > 0: grains recirculate over this period; else the outlet is at lx_outlet
  double lx_outlet = 0;             ///< m, the open outlet (recirculating: 0)
  /// Cross sections that go with the dune, as fractions of the way from its stoss toe to its
  /// crest on the symmetry line (1: the crest).
  std::vector<double> sections{0.25, 0.5, 0.75, 1.0};
  double stoss0 = 0, crest0 = 0;    ///< m, the stoss toe and crest before the first frame (the pile's)
};

/// Every measurement state of the coupled run.
struct DuneStudy {
  analysis::BedHeightMap map;
  analysis::DuneOptions dune;
  analysis::DuneTracker tracker;
  analysis::PlaneFluxCounter flux;
  analysis::GrainTracks tracks;
  analysis::ResultantForces forces;
  std::vector<double> planes;
  std::uint64_t tracked_id = 0;  ///< the grain whose force series is written
  io::CsvTable force_series{{"t", "Fpx", "Fpy", "Fpz", "x", "y", "z"}};
  io::CsvTable series{{"t", "t_over_tc_est", "grains", "dt", "substeps", "u_bulk", "u_tau", "wall_s"}};
  std::vector<std::vector<double>> plane_fx, plane_fz;  ///< forces of grains crossing each plane downstream, N
  /// Grains crossing the cross sections that go with the dune, and the forces of those that
  /// overtake them (downstream), N.
  analysis::PlaneFluxCounter section_flux;
  double sections_from = 0.0;  ///< s: when the sections started counting (a resume of a state without them: then)
  std::vector<double> section_fractions;
  std::vector<std::vector<double>> section_fx, section_fz;

  /// \param initial_ids the poured grains (tracked at every frame)
  /// \param id_space one more than the largest grain id
  DuneStudy(const StudyOptions& o, std::span<const std::uint64_t> initial_ids, std::size_t id_space)
      : map(o.bed), dune(dune_options(o)), tracker(tracker_options(o)), flux(o.planes, o.flux_interval, 0.0),
        tracks(initial_ids), forces(id_space), planes(o.planes), plane_fx(o.planes.size()), plane_fz(o.planes.size()),
        section_flux(section_places(o.sections, o.stoss0, o.crest0), o.flux_interval, 0.0), section_fractions(o.sections),
        section_fx(o.sections.size()), section_fz(o.sections.size()), stoss_{o.stoss0, 0.0}, crest_{o.crest0, 0.0} {
    if (o.lx > 0) flux.set_period(o.lx), section_flux.set_period(o.lx);
    else flux.set_outlet(o.lx_outlet), section_flux.set_outlet(o.lx_outlet);
  }

  /// Where the cross sections are at t (s): the fractions of the way from the stoss toe to
  /// the crest, both from a straight line through the dune's last frames (so the sections
  /// move smoothly with the dune between frames rather than jump by a bed-map bin), m.
  std::vector<double> section_positions(double t) const {
    const double stoss = stoss_[0] + stoss_[1] * (t - fit_t_), crest = crest_[0] + crest_[1] * (t - fit_t_);
    return section_places(section_fractions, stoss, crest);
  }

  /// After every coupling interval of dt s ending at t (time of the coupled run): the
  /// resultant forces, the tracked grain's row, the plane crossings and their forces.
  template <class Particles>
  void interval(const Particles& pa, double t, double dt) {
    const std::size_t n = pa.size();
    forces.update(pa, dt);
    for (std::size_t i = 0; i < n; ++i)
      if (pa.template get<dem::field::GlobalId>(i) == tracked_id) {
        const auto x = pa.template get<dem::field::Position>(i);
        force_series.add_row({t, forces.force(tracked_id, 0), forces.force(tracked_id, 1), forces.force(tracked_id, 2),
                              x[0], x[1], x[2]});
      }
    keep_forces(pa, section_flux_update(pa, t), section_fx, section_fz);
    const auto& events = flux.update(t, std::span<const std::uint64_t>(pa.template data<dem::field::GlobalId>(), n),
                                     std::span<const double>(pa.template data<dem::field::Position>(), 3 * n),
                                     std::span<const double>(pa.template data<dem::field::Mass>(), n));
    keep_forces(pa, events, plane_fx, plane_fz);
  }

  /// One analysis frame at t: bed map, dune geometry, grain tracks.
  template <class Grains>
  void frame(const Grains& grains, double t) {
    const auto& pa = grains.particles();
    build_bed(map, grains);
    tracker.add(t, analysis::measure_dune(map, dune));
    fit_sections();
    tracks.record(t, std::span<const std::uint64_t>(pa.template data<dem::field::GlobalId>(), pa.size()),
                  std::span<const double>(pa.template data<dem::field::Position>(), 3 * pa.size()));
  }

  /// t_c from the frames so far, or `expected` until one is measured, s.
  double tc_estimate(double expected) const {
    const double tc = tracker.timescales().t_c;
    return std::isfinite(tc) && tc > 0 ? tc : expected;
  }

  /// The state a resumed run continues from (the per-session series are not in it).
  void save(io::CheckpointWriter& w) const {
    tracker.save(w, "tracker");
    flux.save(w, "flux");
    section_flux.save(w, "sections");
    w.put("run/sections_from", sections_from);
    tracks.save(w, "tracks");
    w.put("run/tracked_id", tracked_id);
  }
  /// Restores what save() wrote.
  void load(const io::CheckpointReader& r) {
    tracker.load(r, "tracker");
    flux.load(r, "flux");
    tracks.load(r, "tracks");
    tracked_id = r.get_uint64("run/tracked_id");
    fit_sections();
    if (r.contains("sectionsplanes")) {
      section_flux.load(r, "sections");
      sections_from = r.contains("run/sections_from") ? r.get_double("run/sections_from") : 0.0;
    } else if (!tracker.samples().empty()) {  // a state from before the sections: they count from here
      sections_from = tracker.samples().back().t;
      section_flux.move_planes(section_positions(sections_from));
    }
  }

 private:
  // Intercept (m) and slope (m/s) at fit_t_ of the stoss toe's and the crest's lines.
  double stoss_[2], crest_[2];
  double fit_t_ = 0.0;

  // The resultant forces of the grains that crossed downstream, per plane.
  template <class Particles>
  void keep_forces(const Particles& pa, const std::vector<analysis::CrossingEvent>& events, std::vector<std::vector<double>>& fx,
                   std::vector<std::vector<double>>& fz) const {
    for (const auto& e : events)
      if (e.index >= 0 && e.direction > 0) {
        const auto id = pa.template get<dem::field::GlobalId>(static_cast<std::size_t>(e.index));
        if (forces.follows(id)) fx[e.plane].push_back(forces.force(id, 0)), fz[e.plane].push_back(forces.force(id, 2));
      }
  }

  static std::vector<double> section_places(const std::vector<double>& fractions, double stoss, double crest) {
    std::vector<double> x;
    for (double f : fractions) x.push_back(stoss + f * (crest - stoss));
    return x;
  }

  template <class Particles>
  const std::vector<analysis::CrossingEvent>& section_flux_update(const Particles& pa, double t) {
    const std::size_t n = pa.size();
    const auto x = section_positions(t);
    section_flux.move_planes(x);
    return section_flux.update(t, std::span<const std::uint64_t>(pa.template data<dem::field::GlobalId>(), n),
                               std::span<const double>(pa.template data<dem::field::Position>(), 3 * n),
                               std::span<const double>(pa.template data<dem::field::Mass>(), n));
  }

  // The stoss toe and the crest of the last (up to) 20 frames with a dune, each fitted by a
  // straight line in t (the crest of a small dune jumps by millimetres from frame to frame;
  // 20 of the paper presets' 0.05 s frames are 0.13 t_c); with one such frame, its places at
  // rest; with none, unchanged.
  void fit_sections() {
    const auto& smp = tracker.samples();
    std::vector<double> t, xs, xc;
    for (std::size_t q = smp.size(); q-- > 0 && t.size() < 20;)
      if (smp[q].found) t.push_back(smp[q].t), xs.push_back(smp[q].x_stoss), xc.push_back(smp[q].x_crest);
    if (t.empty()) return;
    fit_t_ = t.front();
    auto line = [&](const std::vector<double>& x, double (&out)[2]) {
      double mt = 0, mx = 0;
      for (std::size_t q = 0; q < t.size(); ++q) mt += t[q], mx += x[q];
      mt /= static_cast<double>(t.size()), mx /= static_cast<double>(t.size());
      double stt = 0, stx = 0;
      for (std::size_t q = 0; q < t.size(); ++q) stt += (t[q] - mt) * (t[q] - mt), stx += (t[q] - mt) * (x[q] - mx);
      out[1] = stt > 0 ? stx / stt : 0.0;
      out[0] = mx + out[1] * (fit_t_ - mt);
    };
    line(xs, stoss_);
    line(xc, crest_);
  }

  static analysis::DuneOptions dune_options(const StudyOptions& o) {
    analysis::DuneOptions d;
    d.threshold = o.threshold;
    return d;
  }
  // Stability measured to the bed map's resolution: a band of 10 % plus one bin, on trailing
  // means over 5 frames (a horn of a few bins flickers by one bin from frame to frame), held
  // for at least half a t_c.
  static analysis::DuneTrackerOptions tracker_options(const StudyOptions& o) {
    analysis::DuneTrackerOptions t;
    t.stable_margin = o.bed_bin;
    t.stable_window = 5;
    t.stable_min_tc = 0.5;              // a shape held for less than half its t_c is not called stable
    t.stable_requires_horns = true;     // a hornless sheet is not a stable barchan
    t.stable_volume = true;             // nor a dune that keeps L and W while it loses its mass
    return t;
  }
};

/// A dune that loses more than half its first frame's volume (it dissolves into streaks and
/// leaves at the outlet) is not a dune any more: drops the frames from the first such one
/// (or the first without a dune) and returns its time, s (NaN when it kept its volume).
inline double truncate_at_dissolution(analysis::DuneTracker& tracker) {
  const auto& smp = tracker.samples();
  const double v0 = smp.empty() ? 0.0 : smp.front().volume;
  for (const auto& sm : smp)
    if (!sm.found || sm.volume < 0.5 * v0) {
      const double t = sm.t;
      tracker.truncate_after(t - 1e-9);
      return t;
    }
  return std::numeric_limits<double>::quiet_NaN();
}

/// dune.csv (the tracker's table) and dune_normalised.csv (t / t_c, lengths / L_drag).
inline void write_dune_tables(const analysis::DuneTracker& tracker, double tc, double l_drag, const std::filesystem::path& out) {
  tracker.table().write(out / "dune.csv");
  io::CsvTable norm({"t", "t_over_tc", "L_over_Ldrag", "W_over_Ldrag", "Lh_over_Ldrag", "xc", "zc", "horns"});
  for (const auto& s : tracker.samples())
    norm.add_row({s.t, std::isfinite(tc) ? s.t / tc : std::numeric_limits<double>::quiet_NaN(), s.length / l_drag,
                  s.width / l_drag, s.horn_length / l_drag, s.xc, s.zc, s.horns ? 1.0 : 0.0});
  norm.write(out / "dune_normalised.csv");
}

}  // namespace lesdem::examples::barchan
