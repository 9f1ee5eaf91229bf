// SPDX-License-Identifier: MIT
// Small helpers the example programs share: their main() (the common command line and
// error handling), freezing and releasing a grain bed, running a plot script with Debian's matplotlib (skipped with a message
// when it is missing) and the summary.json write.
#pragma once
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/dem/field.hpp"
#include "lesdem/io/command_line.hpp"

#include "lesdem/io/atomic_file.hpp"
#include "lesdem/io/json.hpp"

namespace lesdem::examples {

#ifndef LESDEM_SCRIPTS_DIR
#define LESDEM_SCRIPTS_DIR "scripts"
#endif

/// Runs `/usr/bin/python3 '<script_path>' <args>` (Debian's matplotlib); when Python or
/// matplotlib is missing, says so (unless quiet) and returns false. Plots never fail a run.
inline bool run_python_plot(const std::string& program, const std::string& script_path, const std::string& args,
                            bool quiet) {
  namespace fs = std::filesystem;
  if (!fs::exists("/usr/bin/python3") || std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    if (!quiet) std::cerr << program << ": /usr/bin/python3 with matplotlib not found: PNG plots skipped\n";
    return false;
  }
  const std::string cmd = "/usr/bin/python3 '" + script_path + "' " + args + (quiet ? " >/dev/null 2>&1" : "");
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << program << ": plotting failed (results are written)\n";
    return false;
  }
  return true;
}

/// run_python_plot for a script of the project's scripts/ folder (e.g. plot_lib.py).
inline bool run_plot_script(const std::string& script, const std::string& args, bool quiet) {
  const std::string path = std::string(LESDEM_SCRIPTS_DIR) + "/" + script;
  if (!std::filesystem::exists(path)) {
    if (!quiet) std::cerr << "plots skipped: " << path << " not found\n";
    return false;
  }
  return run_python_plot("lesdem", path, args, quiet);
}

/// The examples' main(): parses the common command line (--preset, --out, --threads, --set,
/// --quiet, --help), answers --help with the title, the presets and extra_help (the --set
/// keys), sets the thread count, and returns body(cl). A lesdem::Error (bad input) is printed
/// and exits with status 2, any other exception with 1.
template <class Body>
int example_main(int argc, char** argv, const char* default_preset, const char* default_out, const std::string& title,
                 const std::vector<std::pair<std::string, std::string>>& presets, const std::string& extra_help,
                 Body&& body) {
  try {
    io::CommandLine cl(argc, argv, default_preset, default_out);
    if (cl.help()) {
      std::cout << cl.help_text(title, presets) << extra_help;
      return 0;
    }
    if (cl.threads() > 0) set_threads(cl.threads());
    return body(cl);
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}

/// The end of a --check run, once the parameters are validated and the scene is built:
/// prints `keys: ...` (every --set key the program reads, for the bad-input sweep) and
/// returns exit status 0. Nothing has been written.
inline int parameters_checked(const io::CommandLine& cl) {
  cl.check_all_used();
  std::cout << "parameters valid; keys:";
  for (const auto& k : cl.keys_read()) std::cout << " " << k;
  std::cout << "\n";
  return 0;
}

/// Multiplies every grain's mass and inertia by `factor` and stops it: a large factor (with
/// gravity off) freezes a bed (the barchan's fixed-bed mode and hold, the bed-load study's
/// hold), its inverse releases it.
template <class Grains>
void scale_grain_inertia(Grains& grains, double factor) {
  auto& pa = grains.particles();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    pa.template get<dem::field::Mass>(i) *= factor;
    pa.template get<dem::field::Inertia>(i) *= factor;
    pa.template get<dem::field::Velocity>(i).setZero();
    pa.template get<dem::field::Omega>(i).setZero();
  }
}

/// The median of v (the upper one for an even count; 0 for none).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Writes `j` as DIR/summary.json, atomically.
inline void write_summary(const std::filesystem::path& dir, const io::JsonObject& j) {
  io::write_text_atomically(dir / "summary.json", j.str() + "\n");
}

}  // namespace lesdem::examples
