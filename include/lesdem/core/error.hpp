// SPDX-License-Identifier: MIT
// lesdem::Error: the one exception type for bad input. Its message always names the
// parameter, the value given and the accepted range, so a user can fix input without
// reading the source.
#pragma once
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lesdem {

/// Thrown for invalid input: names the parameter, its value and the accepted range.
class Error : public std::runtime_error {
 public:
  /// \param parameter name of the offending parameter (e.g. "dem.restitution")
  /// \param value the value that was given, already formatted
  /// \param accepted the accepted range or set, in words (e.g. "(0, 1]")
  Error(std::string_view parameter, std::string_view value, std::string_view accepted)
      : std::runtime_error(format(parameter, value, accepted)),
        parameter_(parameter), value_(value), accepted_(accepted) {}

  /// A free-form error (files, checkpoints) that still names what it is about.
  explicit Error(std::string_view message) : std::runtime_error(std::string(message)) {}

  /// Name of the offending parameter (empty for a free-form error).
  const std::string& parameter() const noexcept { return parameter_; }
  /// The value given, as text (empty for a free-form error).
  const std::string& value() const noexcept { return value_; }
  /// The accepted range or set, in words (empty for a free-form error).
  const std::string& accepted() const noexcept { return accepted_; }

 private:
  static std::string format(std::string_view p, std::string_view v, std::string_view a) {
    std::string s = "lesdem: invalid ";
    s.append(p).append(" = ").append(v).append(" (accepted: ").append(a).append(")");
    return s;
  }
  std::string parameter_, value_, accepted_;
};

namespace detail {
/// The shortest text that reads back as the same value (0.03, not 0.029999999999999999).
inline std::string to_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
template <class T>
std::string to_text(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace detail

/// Throws unless value > 0 (and finite).
inline void require_positive(std::string_view parameter, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw Error(parameter, detail::to_text(value), "> 0, finite");
}

/// Throws unless value is finite (not NaN, not infinite); any sign.
inline void require_finite(std::string_view parameter, double value) {
  if (!std::isfinite(value)) throw Error(parameter, detail::to_text(value), "a finite number");
}

/// Throws unless value >= 0 (and finite).
inline void require_non_negative(std::string_view parameter, double value) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw Error(parameter, detail::to_text(value), ">= 0, finite");
}

/// Throws unless value < 0 (the "not set" of an optional coefficient) or value >= 0 and
/// finite: NaN and +inf are refused.
inline void require_unset_or_non_negative(std::string_view parameter, double value) {
  if (!(value < 0.0) && !(value >= 0.0 && std::isfinite(value)))
    throw Error(parameter, detail::to_text(value), "< 0 (not set) or >= 0, finite");
}

/// Interval bounds: true = closed at that end.
struct Bounds {
  bool lower_closed = true;  ///< lower end included (`[`); default true
  bool upper_closed = true;  ///< upper end included (`]`); default true
};

/// Throws unless value lies in the interval lo..hi with the given closedness.
inline void require_in_range(std::string_view parameter, double value, double lo, double hi,
                             Bounds b = {}) {
  const bool ok_lo = b.lower_closed ? value >= lo : value > lo;
  const bool ok_hi = b.upper_closed ? value <= hi : value < hi;
  if (!(ok_lo && ok_hi) || std::isnan(value)) {
    std::string range;
    range += b.lower_closed ? "[" : "(";
    range += detail::to_text(lo) + ", " + detail::to_text(hi);
    range += b.upper_closed ? "]" : ")";
    throw Error(parameter, detail::to_text(value), range);
  }
}

/// Integer counts: throws unless value >= minimum.
inline void require_at_least(std::string_view parameter, long long value, long long minimum) {
  if (value < minimum)
    throw Error(parameter, std::to_string(value), ">= " + std::to_string(minimum));
}

}  // namespace lesdem
