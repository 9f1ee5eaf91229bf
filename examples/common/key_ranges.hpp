// SPDX-License-Identifier: MIT
// The ranges the bed examples' --set keys accept, named once so every program reads a length,
// a time step or a friction coefficient the same way. Beyond the physical bounds they refuse
// the absurd (a 1e-300 m bin, a 1e300 s phase, a 1e-300 s step) that would otherwise hang a
// run or allocate without bound. Where the library checks a value more narrowly (a CFL in
// (0, 1], a restitution in (0, 1]) the library's error names it.
#pragma once
#include <cmath>
#include <limits>

#include "lesdem/core/error.hpp"
#include "lesdem/io/command_line.hpp"

namespace lesdem::examples {

/// An interval of accepted values, closed at both ends unless `bounds` says otherwise.
struct KeyRange {
  double lo = 0.0, hi = std::numeric_limits<double>::max();
  Bounds bounds{};
};

namespace key_range {
inline constexpr double big = std::numeric_limits<double>::max();
inline constexpr KeyRange length{1e-4, 100.0};                   ///< m: a channel's side, a pile's radius
inline constexpr KeyRange bulk_velocity{0.0, 100.0};             ///< m/s
inline constexpr KeyRange friction_velocity{0.0, 10.0, {false, true}};  ///< m/s
inline constexpr KeyRange cfl{1e-3, big};                        ///< the fluid's own check: <= 1
inline constexpr KeyRange fluid_step{1e-9, big};                 ///< s: largest fluid step
inline constexpr KeyRange dem_step{1e-10, 1e-2};                 ///< s
inline constexpr KeyRange coefficient{0.0, 10.0};                ///< Coulomb and rolling coefficients
inline constexpr KeyRange youngs_modulus{1.0, 1e13};             ///< Pa
inline constexpr KeyRange positive{0.0, big, {false, true}};     ///< the library checks the rest
inline constexpr KeyRange non_negative{0.0, big};
inline constexpr KeyRange fill_packing{0.05, 0.5};               ///< solid fraction of a random fill
inline constexpr KeyRange duration{0.0, 1e5};                    ///< s of a phase (0: skipped)
inline constexpr KeyRange positive_duration{0.0, 1e5, {false, true}};  ///< s
inline constexpr KeyRange output_interval{1e-6, big};            ///< s between frames (huge: none)
}  // namespace key_range

/// Reads `key` into `v` (kept when absent), refused outside `r` with an error naming the key.
inline void read_key(const io::CommandLine& cl, const char* key, double& v, const KeyRange& r) {
  v = cl.get(key, v, r.lo, r.hi, r.bounds);
}
/// Reads the integer `key` into `v`, parsed whole and refused outside [lo, hi] before narrowing.
inline void read_key(const io::CommandLine& cl, const char* key, int& v, int lo, int hi) { v = cl.get_int(key, v, lo, hi); }
/// Reads a coefficient that is "not set" below 0 (a default applies): < 0 finite, or [0, hi].
inline void read_unset_or(const io::CommandLine& cl, const char* key, double& v, double hi) {
  v = cl.get(key, v);
  if (!(v < 0 && std::isfinite(v)) && !(v >= 0 && v <= hi))
    throw Error(key, detail::to_text(v), "< 0 (not set) or [0, " + detail::to_text(hi) + "]");
}

}  // namespace lesdem::examples
