// SPDX-License-Identifier: MIT
// A table-driven bad-input sweep: for every parameter of a policy or option struct, a copy
// of a valid object gets each bad value of a fixed set (NaN, +-inf, -1, 0, 1e-300, 1e300 for
// reals; -1, 0, the type's largest value for integers; values outside the enum), and is
// handed to the entry point where the library validates it. The classes a row lists must be
// refused with a lesdem::Error naming the parameter; the others must be accepted, so each
// table reads as the accepted range. A drift check counts the aggregate's fields, so a
// parameter added without a row fails the sweep.
#pragma once
#include <catch2/catch.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <exception>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/vec3.hpp"

namespace lesdem::test::sweep {

/// The bad-value classes. Reals: nan .. huge; integers: negative, zero, huge; enumerations:
/// enum_7 (static_cast<E>(7)) and enum_negative (static_cast<E>(-1)).
enum Bad : unsigned {
  nan = 1u << 0,
  pos_inf = 1u << 1,
  neg_inf = 1u << 2,
  negative = 1u << 3,  ///< -1
  zero = 1u << 4,
  tiny = 1u << 5,  ///< 1e-300 (reals only)
  huge = 1u << 6,  ///< 1e300 for reals, the type's largest value for integers
  enum_7 = 1u << 7,
  enum_negative = 1u << 8,
};
using Classes = unsigned;  ///< a set of Bad values (bitwise or)

inline constexpr Classes non_finite = nan | pos_inf | neg_inf;
inline constexpr Classes reals = nan | pos_inf | neg_inf | negative | zero | tiny | huge;
inline constexpr Classes integers = negative | zero | huge;
inline constexpr Classes unsigned_integers = zero | huge;
inline constexpr Classes enums = enum_7 | enum_negative;
inline constexpr Classes none = 0;
/// Refused by require_positive: everything but tiny and huge.
inline constexpr Classes not_positive = nan | pos_inf | neg_inf | negative | zero;
/// Refused by require_non_negative.
inline constexpr Classes not_non_negative = nan | pos_inf | neg_inf | negative;

inline const char* label(Bad b) {
  switch (b) {
    case nan: return "NaN";
    case pos_inf: return "+inf";
    case neg_inf: return "-inf";
    case negative: return "-1";
    case zero: return "0";
    case tiny: return "1e-300";
    case huge: return "huge";
    case enum_7: return "enum 7";
    case enum_negative: return "enum -1";
  }
  return "?";
}

inline double real_value(Bad b) {
  switch (b) {
    case nan: return std::numeric_limits<double>::quiet_NaN();
    case pos_inf: return std::numeric_limits<double>::infinity();
    case neg_inf: return -std::numeric_limits<double>::infinity();
    case negative: return -1.0;
    case zero: return 0.0;
    case tiny: return 1e-300;
    case huge: return 1e300;
    default: return 0.0;
  }
}

template <class I>
I integer_value(Bad b) {
  switch (b) {
    case negative: return static_cast<I>(-1);
    case huge: return std::numeric_limits<I>::max();
    default: return I{0};
  }
}

/// One row: the name the error must contain ("a|b": either), how a bad value is applied to a copy, the
/// classes tried and the subset that must be refused.
template <class T>
struct Entry {
  std::string name;
  std::function<void(T&, Bad)> set;
  Classes tried = 0;
  Classes refused = 0;
};

/// A real member.
template <class T, class S>
Entry<T> real(std::string name, double S::*m, Classes refused) {
  return {std::move(name), [m](T& t, Bad b) { t.*m = real_value(b); }, reals, refused};
}
/// A Vec3 member: its x component gets the bad value, the others stay valid.
template <class T, class S>
Entry<T> vec3(std::string name, Vec3 S::*m, Classes refused) {
  return {std::move(name), [m](T& t, Bad b) { (t.*m).x() = real_value(b); }, reals, refused};
}
/// An integer member (signed: -1, 0, largest; unsigned: 0, largest).
template <class T, class S, std::integral I>
Entry<T> integer(std::string name, I S::*m, Classes refused) {
  return {std::move(name), [m](T& t, Bad b) { t.*m = integer_value<I>(b); },
          std::is_signed_v<I> ? integers : unsigned_integers, refused};
}
/// An enumeration member: values 7 and -1 are tried, and both must be refused.
template <class T, class S, class E>
  requires std::is_enum_v<E>
Entry<T> enumeration(std::string name, E S::*m) {
  return {std::move(name), [m](T& t, Bad b) { t.*m = static_cast<E>(b == enum_7 ? 7 : -1); }, enums, enums};
}
/// A flag (bool) member: no bad value exists; the row only counts the member (drift).
template <class T, class S>
Entry<T> flag(std::string name, bool S::*m) {
  return {std::move(name), [m](T&, Bad) { (void)m; }, none, none};
}
/// A member with its own setter (a policy nested in a struct, a container, ...).
template <class T>
Entry<T> custom(std::string name, std::function<void(T&, Bad)> set, Classes tried, Classes refused) {
  return {std::move(name), std::move(set), tried, refused};
}

/// Field count of an aggregate (brace initialisation with as many convertible-to-anything
/// arguments as it accepts).
struct Any {
  template <class U>
  constexpr operator U() const;  // never defined: used in unevaluated contexts only
};
template <class T, class... A>
constexpr std::size_t count_fields() {
  if constexpr (requires { T{A{}..., Any{}}; }) return count_fields<T, A..., Any>();
  else return sizeof...(A);
}

/// Applies `call` and reports how it ended: "" accepted, else the error's text (or a
/// non-lesdem exception's, prefixed "non-lesdem: ").
template <class Call>
std::pair<bool, std::string> outcome(Call&& call) {
  try {
    call();
    return {false, ""};
  } catch (const lesdem::Error& e) {
    return {true, e.what()};
  } catch (const std::exception& e) {
    return {true, std::string("non-lesdem: ") + e.what()};
  }
}

/// True when `what` contains `name` or, for a name "a|b", one of its alternatives (a value
/// refused by the check of a related parameter: d_min above d_max names d_max).
inline bool names(const std::string& what, const std::string& name) {
  for (std::size_t a = 0;;) {
    const std::size_t b = name.find('|', a);
    if (what.find(name.substr(a, b - a)) != std::string::npos) return true;
    if (b == std::string::npos) return false;
    a = b + 1;
  }
}

inline void check_one(const std::string& where, const std::string& name, Bad b, bool must_refuse, bool threw,
                      const std::string& what) {
  INFO(where << ": " << name << " = " << label(b) << (must_refuse ? " must be refused" : " must be accepted")
             << (threw ? "; got: " + what : "; accepted"));
  if (must_refuse) {
    CHECK(threw);
    if (threw) {
      CHECK(what.find("non-lesdem: ") == std::string::npos);
      CHECK(names(what, name));
    }
  } else {
    CHECK_FALSE(threw);
  }
}

/// Sweeps every row of `table` over a copy of `valid`, calling `validate(copy)` (the entry
/// point where the library checks the value). `valid` itself must be accepted.
template <class T, class Validate>
void run(const std::string& where, const T& valid, Validate&& validate, const std::vector<Entry<T>>& table) {
  {
    const auto [threw, what] = outcome([&] { T t = valid; validate(t); });
    INFO(where << ": the valid object must be accepted; got: " << what);
    REQUIRE_FALSE(threw);
  }
  for (const auto& e : table) {
    REQUIRE((e.refused & ~e.tried) == 0u);  // a refused class must be tried
    for (unsigned bit = 1; bit <= enum_negative; bit <<= 1) {
      if (!(e.tried & bit)) continue;
      const Bad b = static_cast<Bad>(bit);
      T t = valid;
      e.set(t, b);
      const auto [threw, what] = outcome([&] { validate(t); });
      check_one(where, e.name, b, (e.refused & bit) != 0, threw, what);
    }
  }
}

/// The drift check: the aggregate T has exactly one row per parameter plus `derived`
/// members that are not parameters (set by validation, state).
template <class T>
void check_covered(const std::string& where, std::size_t rows, std::size_t derived = 0) {
  constexpr std::size_t fields = count_fields<T>();
  INFO(where << " has " << fields << " fields; the sweep has " << rows << " rows and " << derived
             << " derived members: add a row for each new parameter");
  CHECK(fields == rows + derived);
}

/// Sweep + drift check of an aggregate in one call.
template <class T, class Validate>
void aggregate(const std::string& where, const T& valid, Validate&& validate, const std::vector<Entry<T>>& table,
               std::size_t derived = 0) {
  run(where, valid, std::forward<Validate>(validate), table);
  check_covered<T>(where, table.size(), derived);
}

/// A row of a function's or constructor's sweep: `call(value)` passes the bad value in the
/// row's argument position (the other arguments valid).
struct Call {
  std::string name;
  std::function<void(Bad)> call;
  Classes tried = reals;
  Classes refused = 0;
};

/// A real argument.
inline Call real_arg(std::string name, std::function<void(double)> f, Classes refused) {
  return {std::move(name), [f = std::move(f)](Bad b) { f(real_value(b)); }, reals, refused};
}
/// An integer argument of type I.
template <class I>
Call integer_arg(std::string name, std::function<void(I)> f, Classes refused) {
  return {std::move(name), [f = std::move(f)](Bad b) { f(integer_value<I>(b)); },
          std::is_signed_v<I> ? integers : unsigned_integers, refused};
}
/// A Vec3 argument: its x component gets the bad value, the others stay valid.
inline Call vec3_arg(std::string name, std::function<void(Vec3)> f, Vec3 valid, Classes refused) {
  return {std::move(name), [f = std::move(f), valid](Bad b) { Vec3 v = valid; v.x() = real_value(b); f(v); }, reals,
          refused};
}

/// Sweeps the rows of an entry point (constructor, setter, free function).
inline void calls(const std::string& where, const std::vector<Call>& table) {
  for (const auto& c : table) {
    REQUIRE((c.refused & ~c.tried) == 0u);
    for (unsigned bit = 1; bit <= enum_negative; bit <<= 1) {
      if (!(c.tried & bit)) continue;
      const Bad b = static_cast<Bad>(bit);
      const auto [threw, what] = outcome([&] { c.call(b); });
      check_one(where, c.name, b, (c.refused & bit) != 0, threw, what);
    }
  }
}

}  // namespace lesdem::test::sweep
