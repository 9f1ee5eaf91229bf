// SPDX-License-Identifier: MIT
// Granular flux through cross sections: counts grains (and mass) crossing chosen x-planes
// per time interval from successive snapshots matched by grain id, including grains
// removed at the outlet; the planes may move between frames (cross sections that go with a
// dune). The paper's Fig. 13 uses 0.13 s intervals.
#pragma once
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/csv.hpp"

namespace lesdem::analysis {

/// One crossing of a plane by a grain.
struct CrossingEvent {
  std::size_t plane = 0;       ///< index into planes()
  std::uint64_t id = 0;        ///< grain id
  double t = 0.0;              ///< crossing time, s (linear interpolation between frames)
  int direction = +1;          ///< +1 downstream (increasing x), -1 upstream
  std::ptrdiff_t index = -1;   ///< index of the grain in the current frame; -1 if removed
};

/// Counts crossings of planes x = x_p between successive frames.
///
/// A grain present in two successive frames with x_old < x_p <= x_new crosses downstream,
/// with x_new < x_p <= x_old upstream (half-open, so a grain resting exactly on a plane is
/// never counted twice). A grain present before and absent now was removed at the outlet:
/// when an outlet is set, it crossed every plane in (x_old, outlet]. Grains that appear
/// (inserted) are not counted. Crossing times are interpolated linearly between frames and
/// binned into intervals [t0 + m dt, t0 + (m+1) dt). Only x matters, so periodic wrapping
/// of z (or y) never creates a false crossing. With an x period set (grains that leave at
/// the outlet re-enter at the inlet), x displacements are taken by the minimum image, so a
/// wrapping grain crosses the planes it really passed, downstream. Frames must be close
/// enough that a grain does not cross the same plane twice between them (one DEM output per
/// fluid step is) and, with a period, moves less than half of it.
class PlaneFluxCounter {
 public:
  /// \param planes x positions, m (any order, distinct)
  /// \param interval counting interval, s, > 0 (the paper: 0.13 s)
  /// \param t0 start of the first interval, s
  PlaneFluxCounter(std::vector<double> planes, double interval, double t0 = 0.0)
      : planes_(std::move(planes)), positions_(planes_), previous_(planes_), interval_(interval), t0_(t0) {
    require_positive("flux counting interval", interval);
    require_finite("flux counter t0", t0);
    if (planes_.empty()) throw Error("flux planes", "(none)", "at least one x position");
    for (double x : planes_) require_finite("flux plane x", x);
  }

  /// Moves the planes to x (m, one per plane, in the order given) at the next frame: cross
  /// sections that go with a dune (the paper's Fig. 13). Between two frames a plane goes
  /// linearly from its old place to its new one, as the grains do, and a grain crosses it
  /// where it changes side of it *by its own motion*: downstream when it overtakes the
  /// plane moving downstream, upstream when it crosses it moving upstream. Grains at rest
  /// that a plane passes over, and grains moving more slowly than a plane that catches them
  /// up, are not counted, so a section that jitters with the measured dune counts only the
  /// moving grains it meets. For planes at rest this is the plain count.
  void move_planes(std::span<const double> x) {
    if (x.size() != planes_.size())
      throw Error("flux plane positions length", std::to_string(x.size()), "the plane count (" + std::to_string(planes_.size()) + ")");
    for (double v : x) require_finite("flux plane x", v);
    positions_.assign(x.begin(), x.end());
  }
  /// Where the planes are at the next frame, m (planes() until move_planes() is called).
  const std::vector<double>& positions() const { return positions_; }

  /// Grains that vanish crossed every plane up to this outlet position (m; +inf, the
  /// default, = none); throws lesdem::Error for NaN or -inf.
  void set_outlet(double x_outlet) {
    if (std::isnan(x_outlet) || x_outlet == -std::numeric_limits<double>::infinity())
      throw Error("flux counter outlet", lesdem::detail::to_text(x_outlet), "a position, m, or +inf (none)");
    outlet_ = x_outlet;
  }

  /// Grains are periodic in x with this period (m, > 0): x moves by the minimum image and a
  /// plane x_p is also crossed at x_p +- period. Default none (x bounded).
  void set_period(double period_x) {
    require_positive("flux counter x period", period_x);
    period_ = period_x;
  }

  /// Feeds a frame: ids (N, stable global ids), positions interleaved x y z (3N), masses
  /// (N, kg; may be empty: counts only). The first frame only initialises. Returns the
  /// crossings found since the previous frame (valid until the next call).
  template <std::integral Id>
  const std::vector<CrossingEvent>& update(double t, std::span<const Id> ids, std::span<const double> positions,
                                           std::span<const double> masses = {}) {
    if (positions.size() != 3 * ids.size())
      throw Error("flux counter positions length", std::to_string(positions.size()),
                  "3 x ids length (" + std::to_string(3 * ids.size()) + ")");
    if (!masses.empty() && masses.size() != ids.size())
      throw Error("flux counter masses length", std::to_string(masses.size()),
                  "0 or ids length (" + std::to_string(ids.size()) + ")");
    if (has_frame_ && !(t > t_prev_))
      throw Error("flux counter frame time", std::to_string(t), "> previous frame time " + std::to_string(t_prev_));
    cur_.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
      cur_[i] = {static_cast<std::uint64_t>(ids[i]), positions[3 * i], masses.empty() ? 0.0 : masses[i],
                 static_cast<std::ptrdiff_t>(i)};
    std::sort(cur_.begin(), cur_.end(), [](const Grain& a, const Grain& b) { return a.id < b.id; });
    for (std::size_t i = 1; i < cur_.size(); ++i)
      if (cur_[i].id == cur_[i - 1].id) throw Error("flux counter grain id", std::to_string(cur_[i].id), "unique ids");
    events_.clear();
    if (has_frame_) {
      std::size_t a = 0, b = 0;
      while (a < prev_.size()) {
        while (b < cur_.size() && cur_[b].id < prev_[a].id) ++b;  // new grains: not counted
        if (b < cur_.size() && cur_[b].id == prev_[a].id) {
          crossings(prev_[a], cur_[b].x, cur_[b].index, t);
        } else if (std::isfinite(outlet_)) {
          crossings(prev_[a], std::max(outlet_, prev_[a].x), -1, t);
        }
        ++a;
      }
    }
    std::swap(prev_, cur_);
    previous_ = positions_;
    t_prev_ = t;
    has_frame_ = true;
    return events_;
  }

  /// update() from a vector of ids.
  template <std::integral Id>
  const std::vector<CrossingEvent>& update(double t, const std::vector<Id>& ids, std::span<const double> positions,
                                           std::span<const double> masses = {}) {
    return update(t, std::span<const Id>(ids), positions, masses);
  }

  /// Plane x positions given at construction, m, in the order given.
  const std::vector<double>& planes() const { return planes_; }
  /// Counting interval, s.
  double interval() const { return interval_; }
  /// Number of intervals with storage (the last one may still be filling).
  std::size_t intervals() const { return down_.size(); }
  /// Start time of interval m, t0 + m interval, s.
  double interval_start(std::size_t m) const { return t0_ + static_cast<double>(m) * interval_; }
  /// Grains crossing plane p downstream (+x) in interval m.
  double down(std::size_t p, std::size_t m) const { return at(down_, p, m); }
  /// Grains crossing plane p upstream (-x) in interval m.
  double up(std::size_t p, std::size_t m) const { return at(up_, p, m); }
  /// Net count down - up of plane p in interval m.
  double net(std::size_t p, std::size_t m) const { return down(p, m) - up(p, m); }
  /// Net mass (kg) crossing plane p in interval m.
  double net_mass(std::size_t p, std::size_t m) const { return at(mass_, p, m); }
  /// Totals over all intervals.
  double total_net(std::size_t p) const {
    double s = 0;
    for (std::size_t m = 0; m < intervals(); ++m) s += net(p, m);
    return s;
  }

  /// Table: t_start, t_end, then per plane p: down_p, up_p, net_p, mass_p (kg); the intervals
  /// that start at or after `from` (s; default all).
  io::CsvTable table(double from = -std::numeric_limits<double>::infinity()) const {
    std::vector<std::string> cols{"t_start", "t_end"};
    for (std::size_t p = 0; p < planes_.size(); ++p)
      for (const char* c : {"down_", "up_", "net_", "mass_"}) cols.push_back(c + std::to_string(p));
    io::CsvTable tab(cols);
    for (std::size_t m = 0; m < intervals(); ++m) {
      if (interval_start(m) < from) continue;
      std::vector<double> row{interval_start(m), interval_start(m + 1)};
      for (std::size_t p = 0; p < planes_.size(); ++p) {
        row.push_back(down(p, m));
        row.push_back(up(p, m));
        row.push_back(net(p, m));
        row.push_back(net_mass(p, m));
      }
      tab.add_row(row);
    }
    return tab;
  }

  /// Saves the counter's state (last frame, counts) under `prefix`, for --resume: a
  /// restored counter continues exactly as the uninterrupted one.
  void save(io::CheckpointWriter& w, const std::string& prefix) const {
    w.put(prefix + "planes", planes_);
    w.put(prefix + "positions", positions_);
    w.put(prefix + "previous_positions", previous_);
    w.put(prefix + "interval", interval_);
    w.put(prefix + "t0", t0_);
    w.put(prefix + "outlet", outlet_);
    w.put(prefix + "period", period_);
    w.put(prefix + "t_prev", t_prev_);
    w.put(prefix + "has_frame", static_cast<std::int64_t>(has_frame_));
    std::vector<std::uint64_t> ids(prev_.size());
    std::vector<double> x(prev_.size()), mass(prev_.size());
    std::vector<std::int64_t> index(prev_.size());
    for (std::size_t i = 0; i < prev_.size(); ++i)
      ids[i] = prev_[i].id, x[i] = prev_[i].x, mass[i] = prev_[i].mass, index[i] = prev_[i].index;
    w.put(prefix + "prev_id", ids);
    w.put(prefix + "prev_x", x);
    w.put(prefix + "prev_mass", mass);
    w.put(prefix + "prev_index", index);
    std::vector<double> d, u, m;
    for (std::size_t k = 0; k < down_.size(); ++k) {
      d.insert(d.end(), down_[k].begin(), down_[k].end());
      u.insert(u.end(), up_[k].begin(), up_[k].end());
      m.insert(m.end(), mass_[k].begin(), mass_[k].end());
    }
    w.put(prefix + "down", d);
    w.put(prefix + "up", u);
    w.put(prefix + "mass", m);
  }
  /// Restores a state saved by save(); the planes and interval must match this counter's.
  void load(const io::CheckpointReader& r, const std::string& prefix) {
    if (r.get_vector<double>(prefix + "planes") != planes_ || r.get_double(prefix + "interval") != interval_ ||
        r.get_double(prefix + "t0") != t0_)
      throw Error("checkpoint flux counter '" + prefix + "' in " + r.path(), "other planes or interval",
                  "the planes, interval and t0 of the counter being restored");
    positions_ = r.contains(prefix + "positions") ? r.get_vector<double>(prefix + "positions") : planes_;
    previous_ = r.contains(prefix + "previous_positions") ? r.get_vector<double>(prefix + "previous_positions") : positions_;
    if (positions_.size() != planes_.size() || previous_.size() != planes_.size())
      throw Error("checkpoint flux counter '" + prefix + "' in " + r.path(), "plane positions of another count",
                  "one position per plane");
    outlet_ = r.get_double(prefix + "outlet");
    period_ = r.contains(prefix + "period") ? r.get_double(prefix + "period") : 0.0;
    t_prev_ = r.get_double(prefix + "t_prev");
    has_frame_ = r.get_int64(prefix + "has_frame") != 0;
    const auto ids = r.get_vector<std::uint64_t>(prefix + "prev_id");
    const auto x = r.get_vector<double>(prefix + "prev_x");
    const auto mass = r.get_vector<double>(prefix + "prev_mass");
    const auto index = r.get_vector<std::int64_t>(prefix + "prev_index");
    if (x.size() != ids.size() || mass.size() != ids.size() || index.size() != ids.size())
      throw Error("checkpoint flux counter '" + prefix + "' in " + r.path(), "inconsistent frame arrays",
                  "prev_id, prev_x, prev_mass and prev_index of one length");
    prev_.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) prev_[i] = {ids[i], x[i], mass[i], static_cast<std::ptrdiff_t>(index[i])};
    const auto d = r.get_vector<double>(prefix + "down"), u = r.get_vector<double>(prefix + "up"),
               m = r.get_vector<double>(prefix + "mass");
    const std::size_t np = planes_.size();
    if (d.size() % np != 0 || u.size() != d.size() || m.size() != d.size())
      throw Error("checkpoint flux counter '" + prefix + "' in " + r.path(), "inconsistent count arrays",
                  "down, up and mass of equal length, a multiple of the plane count");
    down_.assign(d.size() / np, std::vector<double>(np));
    up_ = down_;
    mass_ = down_;
    for (std::size_t k = 0; k < down_.size(); ++k)
      for (std::size_t p = 0; p < np; ++p)
        down_[k][p] = d[k * np + p], up_[k][p] = u[k * np + p], mass_[k][p] = m[k * np + p];
    events_.clear();
  }

 private:
  struct Grain {
    std::uint64_t id;
    double x, mass;
    std::ptrdiff_t index;
  };

  static double at(const std::vector<std::vector<double>>& v, std::size_t p, std::size_t m) {
    return m < v.size() ? v[m][p] : 0.0;
  }

  void crossings(const Grain& g, double x_new, std::ptrdiff_t index, double t) {
    const double x_old = g.x;
    if (period_ > 0.0) x_new = x_old + (x_new - x_old - period_ * std::round((x_new - x_old) / period_));
    const int images = period_ > 0.0 ? 1 : 0;
    for (std::size_t p = 0; p < planes_.size(); ++p)
      for (int k = -images; k <= images; ++k) {
        // How far the plane moved since the last frame (by the minimum image with a period,
        // so a section that wraps at the period moves by its step, not by the period).
        double moved = positions_[p] - previous_[p];
        if (period_ > 0.0) moved -= period_ * std::round(moved / period_);
        const double xp = positions_[p] + k * period_, xp_old = xp - moved;
        // The grain's place relative to the plane before and now (half-open, as for a plane at
        // rest), and the grain's own step in the direction of the change (for a plane at rest
        // a change of side implies it).
        const double side_old = x_old - xp_old, side_new = x_new - xp;
        int dir = 0;
        if (side_old < 0.0 && side_new >= 0.0 && x_new > x_old) dir = +1;
        else if (side_new < 0.0 && side_old >= 0.0 && x_new < x_old) dir = -1;
        if (!dir) continue;
        // A plane at rest keeps the fixed planes' formula, so their crossing times (and bins) stay bit for bit.
        const double f = xp_old == xp ? (xp - x_old) / (x_new - x_old) : side_old / (side_old - side_new);
        const double tc = t_prev_ + f * (t - t_prev_);
        const double fm = std::floor((tc - t0_) / interval_);
        if (fm < 0.0) continue;  // before the first interval
        const auto m = static_cast<std::size_t>(fm);
        while (down_.size() <= m) {
          down_.emplace_back(planes_.size(), 0.0);
          up_.emplace_back(planes_.size(), 0.0);
          mass_.emplace_back(planes_.size(), 0.0);
        }
        (dir > 0 ? down_ : up_)[m][p] += 1.0;
        mass_[m][p] += dir * g.mass;
        events_.push_back({p, g.id, tc, dir, index});
      }
  }

  std::vector<double> planes_, positions_, previous_;  // as constructed; at the next frame; at the last one
  double interval_, t0_;
  double outlet_ = std::numeric_limits<double>::infinity();
  double period_ = 0.0;  // x period, m (0: bounded)
  std::vector<Grain> prev_, cur_;
  double t_prev_ = 0.0;
  bool has_frame_ = false;
  std::vector<std::vector<double>> down_, up_, mass_;  // [interval][plane]
  std::vector<CrossingEvent> events_;
};

}  // namespace lesdem::analysis
