// SPDX-License-Identifier: MIT
// Time series of a dune's geometry and the time scales derived from it: celerity C from a
// least-squares fit of the centroid position, t_c = L_eq / C, the time at which horns
// appear and the time after which the shape stops changing (docs/analysis-notes.md).
#pragma once
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/statistics.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/csv.hpp"

namespace lesdem::analysis {

/// One sample of a dune's geometry (the scalar part of DuneGeometry), SI units.
struct DuneSample {
  double t = 0.0;       ///< simulated time, s
  bool found = false;   ///< DuneGeometry::found
  /// Area-weighted centroid, m.
  ///@{
  double xc = 0.0, zc = 0.0;
  ///@}
  /// Volume-weighted centroid, m.
  ///@{
  double xv = 0.0, zv = 0.0;
  ///@}
  /// L, W and L_h, m.
  ///@{
  double length = 0.0, width = 0.0, horn_length = 0.0;
  ///@}
  /// Horn length of the z < zc side (left) and z > zc side (right), m.
  ///@{
  double horn_left = 0.0, horn_right = 0.0;
  ///@}
  /// Crest x and height, stoss and lee toes on the symmetry line, m.
  ///@{
  double x_crest = 0.0, h_crest = 0.0, x_stoss = 0.0, x_lee = 0.0;
  ///@}
  /// Footprint area (m^2) and volume (m^3).
  ///@{
  double area = 0.0, volume = 0.0;
  ///@}
  bool horns = false;   ///< DuneGeometry::horns_detected
};

/// Options of DuneTracker's derived time scales.
struct DuneTrackerOptions {
  /// Horns "appear" at the first sample from which they are detected in this many
  /// consecutive samples (>= 1, default 3), so a single noisy frame does not count.
  int horn_persistence = 3;
  /// The shape is stable from the earliest sample after which L, W and L_h all stay within
  /// this relative band (default 0.1) of their final values (0 < tol < 1).
  double stable_tolerance = 0.1;
  /// Absolute allowance added to that band, m (>= 0, default 0): the resolution of the
  /// measurement (a bed-map bin), which a 10 % band on a horn a few bins long does not cover.
  double stable_margin = 0.0;
  /// The band is applied to trailing running means over this many samples (>= 1, default 1 =
  /// the samples themselves), and horns count as present where they are detected in at least
  /// half of them, so one noisy frame neither breaks nor makes a stable shape.
  int stable_window = 1;
  /// The stable stretch must last at least this many t_c (>= 0, default 0 = any length): a
  /// shrinking dune holds L, W and L_h for a while before it falls apart, and the paper's
  /// stable barchans keep their shape from 2.5 t_c to the end of the run.
  double stable_min_tc = 0.0;
  /// A final window without horns is not a stable shape (default false: any shape may be):
  /// a barchan's shape has horns, and a dissolving sheet can hold its L and W for a while.
  bool stable_requires_horns = false;
  /// The footprint volume must stay within the same relative band of its final mean too
  /// (default false): a dune that keeps L and W while it loses its mass is not stable.
  bool stable_volume = false;
  /// Final values: means over the last `final_fraction` of the samples (default 0.2), and
  /// at least `final_samples` (default 3) samples.
  double final_fraction = 0.2;
  int final_samples = 3;  ///< minimum samples of the final window, >= 1 (default 3)
  /// Fit the celerity to the volume-weighted centroid instead of the area-weighted one.
  bool volume_centroid = false;
};

/// Time scales of a tracked dune. NaN where undefined (too few samples, no horns, ...).
struct DuneTimescales {
  LinearFit celerity_fit;  ///< x-centroid vs t over [fit_from, fit_to]
  double celerity = std::numeric_limits<double>::quiet_NaN();  ///< C, m/s
  /// Time interval of the celerity fit, s (the stable part when it has >= 3 samples, else all).
  ///@{
  double fit_from = std::numeric_limits<double>::quiet_NaN(), fit_to = std::numeric_limits<double>::quiet_NaN();
  ///@}
  double length_eq = std::numeric_limits<double>::quiet_NaN();  ///< L_eq, m
  double width_eq = std::numeric_limits<double>::quiet_NaN();   ///< W_eq, m
  double horn_length_eq = std::numeric_limits<double>::quiet_NaN();  ///< L_h,eq, m
  double t_c = std::numeric_limits<double>::quiet_NaN();        ///< L_eq / C, s
  double t_horns = std::numeric_limits<double>::quiet_NaN();    ///< horns appear, s
  double t_stable = std::numeric_limits<double>::quiet_NaN();   ///< shape stops changing, s
  bool stable = false;  ///< the whole final window lies within stable_tolerance
};

/// Collects DuneSamples (add() after each measure_dune()) and derives the time scales.
class DuneTracker {
 public:
  /// Validates `opt` (throws lesdem::Error outside the ranges of DuneTrackerOptions).
  explicit DuneTracker(DuneTrackerOptions opt = {}) : opt_(opt) {
    require_at_least("dune tracker horn_persistence", opt.horn_persistence, 1);
    require_in_range("dune tracker stable_tolerance", opt.stable_tolerance, 0.0, 1.0, {false, false});
    require_non_negative("dune tracker stable_margin", opt.stable_margin);
    require_at_least("dune tracker stable_window", opt.stable_window, 1);
    require_non_negative("dune tracker stable_min_tc", opt.stable_min_tc);
    require_in_range("dune tracker final_fraction", opt.final_fraction, 0.0, 1.0, {false, true});
    require_at_least("dune tracker final_samples", opt.final_samples, 1);
  }

  /// Adds the scalar part of `g` measured at time t (s); t must exceed the previous sample's.
  void add(double t, const DuneGeometry& g) {
    DuneSample s;
    s.t = t;
    s.found = g.found;
    s.xc = g.centroid.x, s.zc = g.centroid.z;
    s.xv = g.volume_centroid.x, s.zv = g.volume_centroid.z;
    s.length = g.length, s.width = g.width, s.horn_length = g.horn_length;
    s.horn_left = g.horn_length_side[0], s.horn_right = g.horn_length_side[1];
    s.x_crest = g.x_crest, s.h_crest = g.h_crest, s.x_stoss = g.x_stoss, s.x_lee = g.x_lee;
    s.area = g.area, s.volume = g.volume;
    s.horns = g.horns_detected;
    add(s);
  }
  /// Adds a sample; throws lesdem::Error unless s.t exceeds the previous sample's time.
  void add(const DuneSample& s) {
    if (!samples_.empty() && !(s.t > samples_.back().t))
      throw Error("dune tracker sample time", std::to_string(s.t),
                  "> previous sample time " + std::to_string(samples_.back().t));
    samples_.push_back(s);
  }
  /// For restarts: drops samples later than t.
  void truncate_after(double t) {
    while (!samples_.empty() && samples_.back().t > t) samples_.pop_back();
  }

  /// The samples, in time order.
  const std::vector<DuneSample>& samples() const { return samples_; }

  /// Celerity fit of the centroid x position against t over samples with t in [t0, t1].
  LinearFit celerity_fit(double t0 = -std::numeric_limits<double>::infinity(),
                         double t1 = std::numeric_limits<double>::infinity()) const {
    std::vector<double> t, x;
    for (const auto& s : samples_)
      if (s.found && s.t >= t0 && s.t <= t1) t.push_back(s.t), x.push_back(opt_.volume_centroid ? s.xv : s.xc);
    return fit_line(t, x);
  }

  /// First time from which horns are detected in horn_persistence consecutive samples.
  double horns_appear_time() const {
    int run = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      run = samples_[i].found && samples_[i].horns ? run + 1 : 0;
      if (run >= opt_.horn_persistence) return samples_[i + 1 - static_cast<std::size_t>(run)].t;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// All derived time scales (see DuneTimescales and docs/analysis-notes.md).
  DuneTimescales timescales() const {
    DuneTimescales r;
    r.t_horns = horns_appear_time();
    const std::size_t n = samples_.size();
    if (n < 2) return r;
    const std::size_t nf = std::min(
        n, std::max(static_cast<std::size_t>(opt_.final_samples),
                    static_cast<std::size_t>(std::ceil(opt_.final_fraction * static_cast<double>(n)))));
    const std::size_t f0 = n - nf;  // first sample of the final window
    const std::vector<DuneSample> sm = smoothed();
    double lf = 0, wf = 0, hf = 0, vf = 0;
    bool horns_final = true;
    for (std::size_t i = f0; i < n; ++i) {
      lf += samples_[i].length, wf += samples_[i].width, hf += samples_[i].horn_length, vf += samples_[i].volume;
      horns_final = horns_final && sm[i].horns;
    }
    lf /= static_cast<double>(nf), wf /= static_cast<double>(nf), hf /= static_cast<double>(nf), vf /= static_cast<double>(nf);
    const double tol = opt_.stable_tolerance, margin = opt_.stable_margin;
    auto near = [&](double v, double ref) { return std::abs(v - ref) <= tol * ref + margin; };
    auto within = [&](const DuneSample& s) {
      bool ok = s.found && near(s.length, lf) && near(s.width, wf);
      if (horns_final) ok = ok && s.horns && near(s.horn_length, hf);
      if (opt_.stable_volume) ok = ok && std::abs(s.volume - vf) <= tol * vf;
      return ok;
    };
    // Earliest j such that every (smoothed) sample from j on is within the band; the whole
    // final window must be, else the shape is still changing.
    std::size_t j = n;
    if (horns_final || !opt_.stable_requires_horns)
      while (j > 0 && within(sm[j - 1])) --j;
    r = derive(r, j <= f0 ? j : n, f0);
    // Too short a stretch (in its own t_c) is not a stable shape: derived again without it.
    if (r.stable && opt_.stable_min_tc > 0 && !(samples_.back().t - r.t_stable >= opt_.stable_min_tc * r.t_c))
      r = derive(r, n, f0);
    return r;
  }

  /// The samples with L, W and L_h replaced by trailing means over stable_window samples
  /// (fewer at the start), horns by "detected in at least half of them" and found by "found
  /// in all of them": what the stability band is applied to.
  std::vector<DuneSample> smoothed() const {
    std::vector<DuneSample> out = samples_;
    const std::size_t w = static_cast<std::size_t>(opt_.stable_window);
    if (w <= 1) return out;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const std::size_t i0 = i + 1 >= w ? i + 1 - w : 0;
      double l = 0, wd = 0, h = 0;
      std::size_t horns = 0;
      bool found = true;
      for (std::size_t k = i0; k <= i; ++k) {
        l += samples_[k].length, wd += samples_[k].width, h += samples_[k].horn_length;
        horns += samples_[k].horns ? 1 : 0;
        found = found && samples_[k].found;
      }
      const double m = static_cast<double>(i + 1 - i0);
      out[i].length = l / m, out[i].width = wd / m, out[i].horn_length = h / m;
      out[i].horns = 2 * horns >= i + 1 - i0;
      out[i].found = found;
    }
    return out;
  }

  /// The series as a table (SI units; horns and found as 0/1).
  io::CsvTable table() const {
    io::CsvTable t({"t", "found", "xc", "zc", "xv", "zv", "L", "W", "Lh", "Lh_left", "Lh_right",
                    "x_crest", "h_crest", "x_stoss", "x_lee", "area", "volume", "horns"});
    for (const auto& s : samples_)
      t.add_row({s.t, s.found ? 1.0 : 0.0, s.xc, s.zc, s.xv, s.zv, s.length, s.width, s.horn_length,
                 s.horn_left, s.horn_right, s.x_crest, s.h_crest, s.x_stoss, s.x_lee, s.area, s.volume,
                 s.horns ? 1.0 : 0.0});
    return t;
  }
  /// Writes table() to `path` atomically.
  void write_csv(const std::filesystem::path& path) const { table().write(path); }

  /// Saves the samples into a checkpoint under `prefix` (e.g. "dune/"), for --resume.
  void save(io::CheckpointWriter& w, const std::string& prefix) const {
    std::vector<double> flat;
    flat.reserve(samples_.size() * fields);
    for (const auto& s : samples_) {
      const double row[fields] = {s.t, s.found ? 1.0 : 0.0, s.xc, s.zc, s.xv, s.zv, s.length, s.width,
                                  s.horn_length, s.horn_left, s.horn_right, s.x_crest, s.h_crest,
                                  s.x_stoss, s.x_lee, s.area, s.volume, s.horns ? 1.0 : 0.0};
      flat.insert(flat.end(), row, row + fields);
    }
    w.put(prefix + "samples", flat);
  }
  /// Restores the samples saved by save() (replacing the current ones).
  void load(const io::CheckpointReader& r, const std::string& prefix) {
    const auto flat = r.get_vector<double>(prefix + "samples");
    if (flat.size() % fields != 0)
      throw Error("checkpoint record '" + prefix + "samples' in " + r.path(), std::to_string(flat.size()) + " values",
                  "a multiple of " + std::to_string(fields) + " (one dune sample each)");
    samples_.clear();
    for (std::size_t o = 0; o < flat.size(); o += fields) {
      const double* v = flat.data() + o;
      DuneSample s;
      s.t = v[0], s.found = v[1] != 0.0, s.xc = v[2], s.zc = v[3], s.xv = v[4], s.zv = v[5];
      s.length = v[6], s.width = v[7], s.horn_length = v[8], s.horn_left = v[9], s.horn_right = v[10];
      s.x_crest = v[11], s.h_crest = v[12], s.x_stoss = v[13], s.x_lee = v[14], s.area = v[15];
      s.volume = v[16], s.horns = v[17] != 0.0;
      samples_.push_back(s);
    }
  }

 private:
  /// Equilibrium values, celerity and t_c from stable sample j (j = n: not stable, final
  /// window from f0 and the celerity over all samples).
  DuneTimescales derive(DuneTimescales r, std::size_t j, std::size_t f0) const {
    const std::size_t n = samples_.size();
    r.stable = j < n;
    r.t_stable = r.stable ? samples_[j].t : std::numeric_limits<double>::quiet_NaN();
    const std::size_t eq0 = r.stable ? j : f0;
    double l = 0, w = 0, h = 0;
    for (std::size_t i = eq0; i < n; ++i) l += samples_[i].length, w += samples_[i].width, h += samples_[i].horn_length;
    const double ne = static_cast<double>(n - eq0);
    r.length_eq = l / ne, r.width_eq = w / ne, r.horn_length_eq = h / ne;
    // Celerity over the stable part when it has >= 3 samples, otherwise over all samples.
    r.fit_from = (r.stable && n - j >= 3) ? samples_[j].t : samples_.front().t;
    r.fit_to = samples_.back().t;
    r.celerity_fit = celerity_fit(r.fit_from, r.fit_to);
    r.celerity = r.celerity_fit.slope;
    r.t_c = r.celerity > 0.0 ? r.length_eq / r.celerity : std::numeric_limits<double>::quiet_NaN();
    return r;
  }

  static constexpr std::size_t fields = 18;
  DuneTrackerOptions opt_;
  std::vector<DuneSample> samples_;
};

}  // namespace lesdem::analysis
