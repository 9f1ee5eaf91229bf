// SPDX-License-Identifier: MIT
// Progress reporting for long runs: simulated time, steps/s and ETA. On a terminal a
// single line updated in place; otherwise (logs, CI) a plain line every few seconds;
// nothing at all when quiet.
#pragma once
#include <cstdio>
#include <iostream>
#include <string>
#include <unistd.h>

#include "lesdem/core/error.hpp"
#include "lesdem/core/timer.hpp"

namespace lesdem {

/// How progress is shown.
enum class ProgressMode { automatic, terminal, plain, quiet };

/// Options of a ProgressReporter (outside the class: GCC cannot use a nested class with
/// member initialisers as a default argument of its enclosing class).
struct ProgressOptions {
  /// automatic (default): terminal when `out` is `std::cerr` or `std::cout` on a tty, else plain
  ProgressMode mode = ProgressMode::automatic;
  double terminal_interval_s = 0.25;  ///< refresh period of the in-place line, s
  double plain_interval_s = 10.0;     ///< period of plain lines in logs, s
};

/// Prints simulated time, steps, steps/s and ETA of a run (in place on a terminal, a line
/// every `plain_interval_s` in logs, nothing when quiet).
class ProgressReporter {
 public:
  /// The options type (ProgressOptions).
  using Options = ProgressOptions;

  /// \param out stream written to (usually std::cerr)
  /// \param t_start simulated start time in s
  /// \param t_end simulated end time in s (> t_start), used for the ETA
  /// \param phase label printed first (e.g. "spin-up", "coupled")
  /// \param opt mode and refresh periods (ProgressOptions)
  ProgressReporter(std::ostream& out, double t_start, double t_end, std::string phase,
                   Options opt = {})
      : out_(&out), t0_(t_start), t1_(t_end), phase_(std::move(phase)), opt_(opt) {
    if (opt_.mode != ProgressMode::automatic && opt_.mode != ProgressMode::terminal && opt_.mode != ProgressMode::plain &&
        opt_.mode != ProgressMode::quiet)
      throw Error("progress.mode", std::to_string(static_cast<int>(opt_.mode)), "automatic (0), terminal (1), plain (2), quiet (3)");
    require_non_negative("progress.terminal_interval_s", opt_.terminal_interval_s);  // 0 = every update
    require_non_negative("progress.plain_interval_s", opt_.plain_interval_s);
    if (opt_.mode == ProgressMode::automatic)
      opt_.mode = (&out == &std::cerr && ::isatty(2)) || (&out == &std::cout && ::isatty(1))
                      ? ProgressMode::terminal
                      : ProgressMode::plain;
    wall0_ = last_ = wall_seconds();
  }

  /// The mode in use (automatic already resolved to terminal or plain).
  ProgressMode mode() const { return opt_.mode; }

  /// Reports at simulated time t after `steps` steps in total. `extra` is appended
  /// (e.g. "t/t_c = 0.8"). `now` is the wall time (injectable for tests).
  void update(double t, long long steps, const std::string& extra = {}, double now = -1.0) {
    if (opt_.mode == ProgressMode::quiet) return;
    if (now < 0) now = wall_seconds();
    const double interval =
        opt_.mode == ProgressMode::terminal ? opt_.terminal_interval_s : opt_.plain_interval_s;
    if (now - last_ < interval) return;
    last_ = now;
    emit(line(t, steps, now, extra), false);
  }

  /// Final line (always printed unless quiet).
  void finish(double t, long long steps, const std::string& extra = {}, double now = -1.0) {
    if (opt_.mode == ProgressMode::quiet) return;
    if (now < 0) now = wall_seconds();
    emit(line(t, steps, now, extra), true);
  }

  /// The text of a progress line (public for tests and custom observers).
  std::string line(double t, long long steps, double now, const std::string& extra) const {
    const double el = now - wall0_;
    const double frac = t1_ > t0_ ? (t - t0_) / (t1_ - t0_) : 1.0;
    const double rate = el > 0 ? static_cast<double>(steps) / el : 0.0;
    const double eta = frac > 0 ? el * (1.0 - frac) / frac : -1.0;
    char buf[256];
    std::snprintf(buf, sizeof buf, "[%s] t = %.4g s / %.4g s (%5.1f%%)  %lld steps  %.3g steps/s  ETA %s",
                  phase_.c_str(), t, t1_, 100.0 * frac, steps, rate, format_eta(eta).c_str());
    std::string s = buf;
    if (!extra.empty()) s += "  " + extra;
    return s;
  }

  /// Formats a duration of s seconds as "42s", "3m05s" or "2h07m"; "--" when s < 0.
  static std::string format_eta(double s) {
    if (s < 0) return "--";
    char buf[64];
    const long long x = static_cast<long long>(s + 0.5);
    if (x >= 3600)
      std::snprintf(buf, sizeof buf, "%lldh%02lldm", x / 3600, (x % 3600) / 60);
    else if (x >= 60)
      std::snprintf(buf, sizeof buf, "%lldm%02llds", x / 60, x % 60);
    else
      std::snprintf(buf, sizeof buf, "%llds", x);
    return buf;
  }

 private:
  void emit(const std::string& s, bool final_line) {
    if (opt_.mode == ProgressMode::terminal) {
      *out_ << '\r' << s << "\033[K";
      if (final_line) *out_ << '\n';
    } else {
      *out_ << s << '\n';
    }
    out_->flush();
  }

  std::ostream* out_;
  double t0_, t1_;
  std::string phase_;
  Options opt_;
  double wall0_ = 0, last_ = 0;
};

}  // namespace lesdem
