// SPDX-License-Identifier: MIT
// libFuzzer harness: the examples' command line. The input is split at NUL and newline
// bytes into argv; the parser and every getter the examples use must either accept a value
// or throw lesdem::Error (a crash, a sanitizer report or another exception is a bug).
#include <cstdint>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/io/command_line.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"lesdem-fuzz"};
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) args.push_back(cur);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    const lesdem::io::CommandLine cl(static_cast<int>(argv.size()), argv.data(), "smoke", "out/fuzz");
    for (const auto& [key, value] : cl.sets()) {
      try { (void)cl.get(key, 1.0); } catch (const lesdem::Error&) {}
      try { (void)cl.get_int(key, 1LL); } catch (const lesdem::Error&) {}
      try { (void)cl.get_int<int>(key, 1, 0, 1000); } catch (const lesdem::Error&) {}
      try { (void)cl.get_string(key, "x"); } catch (const lesdem::Error&) {}
    }
    (void)cl.preset(), (void)cl.out(), (void)cl.threads(), (void)cl.quiet();
    try { cl.check_all_used(); } catch (const lesdem::Error&) {}
  } catch (const lesdem::Error&) {
  }
  return 0;
}
