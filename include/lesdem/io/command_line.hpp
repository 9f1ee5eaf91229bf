// SPDX-License-Identifier: MIT
// The command line every lesdem example shares:
//   --preset NAME  --out DIR  --threads N  --set key=value (repeatable)  --quiet  --check  --help
// Parameters given with --set are looked up by the preset code with typed getters; a key
// nobody asked for is an error (a typo must not silently run the default).
#pragma once
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"

namespace lesdem::io {

/// The shared example command line: `--preset NAME --out DIR --threads N --set key=value
/// --resume DIR --quiet --check --help`, with typed getters for the --set values and check_all_used().
class CommandLine {
 public:
  /// Parses argv; `default_preset` and `default_out` apply when --preset / --out are absent.
  /// Throws lesdem::Error on a malformed option.
  CommandLine(int argc, const char* const* argv, std::string default_preset,
              std::string default_out) : preset_(std::move(default_preset)), out_(std::move(default_out)) {
    program_ = argc > 0 ? argv[0] : "lesdem";
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&](const char* name) -> std::string {
        if (i + 1 >= argc) throw Error(name, "(missing)", "a value after the option");
        return argv[++i];
      };
      if (a == "--preset") preset_ = value("--preset");
      else if (a == "--out") out_ = value("--out");
      else if (a == "--threads") {
        const std::string v = value("--threads");
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (end == v.c_str() || *end != '\0' || n < 1 || n > 1024)
          throw Error("--threads", v, "an integer in [1, 1024]");
        threads_ = static_cast<int>(n);
      } else if (a == "--set") {
        const std::string kv = value("--set");
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) throw Error("--set", kv, "key=value");
        sets_[kv.substr(0, eq)] = kv.substr(eq + 1);
      } else if (a == "--resume") resume_ = value("--resume");
      else if (a == "--quiet") quiet_ = true;
      else if (a == "--check") check_ = true;
      else if (a == "--help" || a == "-h") help_ = true;
      else throw Error("command-line option", a,
                       "--preset NAME, --out DIR, --threads N, --set key=value, --resume DIR, --quiet, --check, --help");
    }
  }

  /// argv[0] ("lesdem" when argc is 0).
  const std::string& program() const { return program_; }
  /// --preset NAME, or the default preset.
  const std::string& preset() const { return preset_; }
  /// --out DIR, or the default output folder.
  const std::string& out() const { return out_; }
  /// --resume DIR (empty when not given).
  const std::string& resume() const { return resume_; }
  int threads() const { return threads_; }  ///< 0 = not given
  /// True with --quiet.
  bool quiet() const { return quiet_; }
  /// True with --help or -h.
  bool help() const { return help_; }
  /// True with --check: validate every parameter and build the scene, then stop before the
  /// first step, writing nothing (the bad-input sweep runs every key through this).
  bool check() const { return check_; }

  /// Typed lookup of a --set value, or fallback when absent. Throws on text that is not one
  /// whole number and on "nan" (no parameter takes NaN); "inf" is read, for the ranged
  /// getters below to refuse where it makes no sense.
  double get(const std::string& key, double fallback) const {
    used_.insert(key);
    auto it = sets_.find(key);
    if (it == sets_.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || std::isnan(v)) throw Error(key, it->second, "a number");
    return v;
  }
  /// get, refused unless the value (given or fallback) lies in lo..hi (closed ends unless
  /// `b` says otherwise); the error names the key, the text and the interval.
  double get(const std::string& key, double fallback, double lo, double hi, Bounds b = {}) const {
    const double v = get(key, fallback);
    require_in_range(key, v, lo, hi, b);
    return v;
  }
  /// get, refused unless the value is > 0 and finite (a length, a density, a time step).
  double get_positive(const std::string& key, double fallback) const {
    const double v = get(key, fallback);
    require_positive(key, v);
    return v;
  }
  /// get, refused unless the value is >= 0 and finite (a duration, a coefficient).
  double get_non_negative(const std::string& key, double fallback) const {
    const double v = get(key, fallback);
    require_non_negative(key, v);
    return v;
  }
  /// get, refused unless the value is finite (a velocity of either sign).
  double get_finite(const std::string& key, double fallback) const {
    const double v = get(key, fallback);
    require_finite(key, v);
    return v;
  }
  /// Integer lookup of a --set value, or fallback when absent, of the fallback's type. The
  /// text is parsed as the whole integer (std::from_chars: no trailing text, no silent
  /// saturation or wrap-around) and refused unless the value lies in [lo, hi], by default
  /// the range of Int, before anything is narrowed: grains=99999999999 for an int is an
  /// error, not 1215752191 grains.
  template <std::integral Int>
    requires(!std::same_as<Int, bool>)
  Int get_int(const std::string& key, Int fallback, std::type_identity_t<Int> lo = std::numeric_limits<Int>::min(),
              std::type_identity_t<Int> hi = std::numeric_limits<Int>::max()) const {
    used_.insert(key);
    auto it = sets_.find(key);
    auto refuse = [&](const std::string& text) {
      return Error(key, text, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    };
    if (it == sets_.end()) {
      if (fallback < lo || fallback > hi) throw refuse(std::to_string(fallback) + " (default)");
      return fallback;
    }
    const std::string& t = it->second;
    const char* first = t.data();
    const char* const last = t.data() + t.size();
    if (first != last && *first == '+' && first + 1 != last && first[1] != '-') ++first;  // "+5" as strtoll read it
    Int v{};
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc{} || ptr != last || v < lo || v > hi) throw refuse(t);
    return v;
  }
  /// Text of a --set value, or fallback when absent.
  std::string get_string(const std::string& key, const std::string& fallback) const {
    used_.insert(key);
    auto it = sets_.find(key);
    return it == sets_.end() ? fallback : it->second;
  }
  /// Throws if a --set key was never looked up (call after the preset is built).
  void check_all_used() const {
    for (const auto& kv : sets_)
      if (!used_.count(kv.first)) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        throw Error("--set key", kv.first, "one of: " + known);
      }
  }
  /// Every key a getter has looked up so far (given or not), sorted: after the preset is
  /// built, the program's whole --set vocabulary.
  const std::set<std::string>& keys_read() const { return used_; }
  /// Every --set key=value given, sorted by key.
  const std::map<std::string, std::string>& sets() const { return sets_; }

  /// The standard --help text; `presets` lists names with one-line descriptions.
  std::string help_text(std::string_view what,
                        const std::vector<std::pair<std::string, std::string>>& presets) const {
    std::string s = std::string(what) + "\n\nusage: " + program_ +
                    " [--preset NAME] [--out DIR] [--threads N] [--set key=value]... [--quiet]\n\npresets:\n";
    for (const auto& [n, d] : presets) s += "  " + n + std::string(n.size() < 14 ? 14 - n.size() : 1, ' ') + d + "\n";
    s += "\noptions:\n  --preset NAME    choose a preset (default " + preset_ + ")\n"
         "  --out DIR        output directory (summary.json, CSV, VTK, PNG)\n"
         "  --threads N      OpenMP threads\n"
         "  --set key=value  override any preset parameter (listed in summary.json)\n"
         "  --quiet          no progress output\n"
         "  --check          validate the parameters and build the scene, then stop (writes nothing)\n"
         "  --help           this text\n";
    return s;
  }

 private:
  std::string program_, preset_, out_, resume_;
  int threads_ = 0;
  bool quiet_ = false, help_ = false, check_ = false;
  std::map<std::string, std::string> sets_;
  mutable std::set<std::string> used_;
};

}  // namespace lesdem::io
