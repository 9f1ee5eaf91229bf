// SPDX-License-Identifier: MIT
// type_name<T>(): the compiler's fully qualified spelling of a type (GCC / Clang), so that
// describe() can show which policies a scene composed and a whole-scene checkpoint can name
// the scene it holds, without any boilerplate in the policies.
#pragma once
#include <string>
#include <string_view>

// In the global namespace: GCC spells T relative to the enclosing namespace of the probe.
template <class T>
constexpr std::string_view lesdem_type_name_probe() { return __PRETTY_FUNCTION__; }

namespace lesdem {

/// The compiler's spelling of T, fully qualified (GCC / Clang).
template <class T>
std::string type_name() {
  std::string_view p = lesdem_type_name_probe<T>();
  const auto b = p.find("T = ");
  if (b == std::string_view::npos) return std::string(p);
  p.remove_prefix(b + 4);
  const auto e = p.find_first_of(";]");
  return std::string(p.substr(0, e));
}

}  // namespace lesdem
