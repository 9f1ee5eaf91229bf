// SPDX-License-Identifier: MIT
// A small ordered JSON object writer for summary.json files: flat or nested key/value
// records of numbers, strings, booleans and number arrays. Output only; scripts read it.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace lesdem::io {

/// An ordered JSON object: set() adds a key or replaces its value in place; str() prints it.
class JsonObject {
 public:
  /// Sets a number (NaN and infinities are written as null). Returns *this.
  JsonObject& set(const std::string& key, double v) { return put(key, number(v)); }
  /// Sets an integer. Returns *this.
  JsonObject& set(const std::string& key, int v) { return put(key, std::to_string(v)); }
  /// Sets an integer. Returns *this.
  JsonObject& set(const std::string& key, long v) { return put(key, std::to_string(v)); }
  /// Sets an integer. Returns *this.
  JsonObject& set(const std::string& key, long long v) { return put(key, std::to_string(v)); }
  /// Sets an unsigned integer. Returns *this.
  JsonObject& set(const std::string& key, std::size_t v) { return put(key, std::to_string(v)); }
  /// Sets true or false. Returns *this.
  JsonObject& set(const std::string& key, bool v) { return put(key, v ? "true" : "false"); }
  /// Sets a string (quoted, `"` `\` and newlines escaped). Returns *this.
  JsonObject& set(const std::string& key, const char* v) { return put(key, quote(v)); }
  /// Sets a string (quoted, `"` `\` and newlines escaped). Returns *this.
  JsonObject& set(const std::string& key, const std::string& v) { return put(key, quote(v)); }
  /// Sets an array of numbers. Returns *this.
  JsonObject& set(const std::string& key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
    return put(key, s + "]");
  }
  /// Sets a nested object (copied as text now). Returns *this.
  JsonObject& set(const std::string& key, const JsonObject& o) { return put(key, o.str(1)); }

  /// True when `key` has been set.
  bool contains(const std::string& key) const {
    for (const auto& kv : items_)
      if (kv.first == key) return true;
    return false;
  }

  /// The object as JSON text, keys in insertion order; `indent` = nesting level (2 spaces each).
  std::string str(int indent = 0) const {
    const std::string pad(2 * (indent + 1), ' '), end(2 * indent, ' ');
    std::string s = "{\n";
    for (std::size_t i = 0; i < items_.size(); ++i) {
      s += pad + quote(items_[i].first) + ": " + items_[i].second;
      s += i + 1 < items_.size() ? ",\n" : "\n";
    }
    return s + end + "}";
  }

  /// A number as JSON text (`%.10g`; "null" when not finite).
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";  // JSON has no NaN/Inf
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
  }
  /// A string as a quoted JSON literal.
  static std::string quote(const std::string& v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') s += '\\', s += c;
      else if (c == '\n') s += "\\n";
      else s += c;
    }
    return s + "\"";
  }

 private:
  JsonObject& put(const std::string& key, std::string v) {
    for (auto& kv : items_)
      if (kv.first == key) {
        kv.second = std::move(v);
        return *this;
      }
    items_.emplace_back(key, std::move(v));
    return *this;
  }
  std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace lesdem::io
