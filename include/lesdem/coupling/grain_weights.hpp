// SPDX-License-Identifier: MIT
// The grain -> cell weights of one coupling interval, in compressed rows (grain n owns
// entries [offset[n], offset[n+1])). Built once per fluid step by the void-fraction
// method and used for the void fraction and for spreading every exchanged force, so
// volume and momentum go to the same cells.
//
// Why a transpose: the grains of a bed reach only the lowest rows of the channel (the bed
// band) and, within them, a few per cent of the floor. Spreading by grain needs a
// full-size buffer per thread, zeroed and summed every interval; spreading by cell, through
// the weights sorted by cell once per interval (a counting sort over the band), writes
// each band cell once, needs no per-thread buffer, and adds each cell's contributions in
// grain order whatever the thread count: the sum is the serial scatter's, bit for bit.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling {

/// The grain -> cell weights of one interval in compressed rows: grain g owns entries
/// [begin(g), end(g)), each a (cell, weight) pair, the weights of a grain summing to 1.
/// Every entry lies in the rows j < rows() (the bed band) of the grid it was built on.
class GrainWeights {
 public:
  /// Rebuilds the weights of n grains at positions x(n) with radii r(n), and their
  /// transpose by cell.
  template <class Method, class Grid, class PositionOf, class RadiusOf>
  void build(const Method& method, const Grid& grid, std::size_t n, PositionOf&& x, RadiusOf&& r) {
    const CellIndex id(grid);
    nx_ = id.nx, ny_ = id.ny, nz_ = id.nz;
    const int nt = std::max(1, max_threads());
    if (static_cast<int>(parts_.size()) < nt) parts_.resize(static_cast<std::size_t>(nt));
    // Each thread spreads its block of grains into its own part, and finds the highest
    // row its entries reach (rem = c - k nx ny = j nx + i).
    const int used = parallel_blocks("lesdem::coupling::weights", 0, static_cast<std::ptrdiff_t>(n),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      Part& part = parts_[static_cast<std::size_t>(t)];
                      part.cells.clear(), part.weights.clear(), part.offsets.clear();
                      const WeightSink sink{&part.cells, &part.weights};
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        part.offsets.push_back(static_cast<std::int64_t>(part.cells.size()));
                        method.spread(grid, x(static_cast<std::size_t>(g)), r(static_cast<std::size_t>(g)), sink);
                      }
                      std::int64_t top = -1;
                      for (const std::int64_t c : part.cells) top = std::max(top, c - plane_of(c) * plane());
                      part.max_rem = top;
                    });
    std::int64_t max_rem = -1, total = 0;
    for (int t = 0; t < used; ++t) {
      Part& part = parts_[static_cast<std::size_t>(t)];
      part.base = total;
      total += static_cast<std::int64_t>(part.cells.size());
      max_rem = std::max(max_rem, part.max_rem);
    }
    rows_ = max_rem < 0 ? 0 : static_cast<int>(max_rem / nx_) + 1;
    // The parts concatenated in thread order (grain order), each by the thread that built
    // it, with every entry's band cell and grain.
    offsets_.resize(n + 1);
    cells_.resize(static_cast<std::size_t>(total));
    weights_.resize(static_cast<std::size_t>(total));
    band_.resize(static_cast<std::size_t>(total));
    grain_of_.resize(static_cast<std::size_t>(total));
    const std::int64_t shift = plane() - static_cast<std::int64_t>(nx_) * rows_;
    parallel_blocks("lesdem::coupling::weights_join", 0, static_cast<std::ptrdiff_t>(n),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      const Part& part = parts_[static_cast<std::size_t>(t)];
                      const auto base = static_cast<std::size_t>(part.base);
                      std::copy(part.cells.begin(), part.cells.end(), cells_.begin() + static_cast<std::ptrdiff_t>(base));
                      std::copy(part.weights.begin(), part.weights.end(), weights_.begin() + static_cast<std::ptrdiff_t>(base));
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        const auto lo = part.offsets[static_cast<std::size_t>(g - b)];
                        const auto hi = g + 1 < e ? part.offsets[static_cast<std::size_t>(g + 1 - b)] : static_cast<std::int64_t>(part.cells.size());
                        offsets_[static_cast<std::size_t>(g)] = part.base + lo;
                        for (auto q = lo; q < hi; ++q) {
                          const std::int64_t c = part.cells[static_cast<std::size_t>(q)];
                          band_[base + static_cast<std::size_t>(q)] = c - plane_of(c) * shift;
                          grain_of_[base + static_cast<std::size_t>(q)] = static_cast<std::uint32_t>(g);
                        }
                      }
                    });
    offsets_[n] = total;
    transpose();
  }

  std::size_t grains() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }  ///< grains of the last build
  std::int64_t begin(std::size_t g) const { return offsets_[g]; }  ///< first entry of grain g
  std::int64_t end(std::size_t g) const { return offsets_[g + 1]; }  ///< one past the last entry of grain g
  std::int64_t cell(std::int64_t e) const { return cells_[static_cast<std::size_t>(e)]; }  ///< cell of entry e (CellIndex numbering)
  double weight(std::int64_t e) const { return weights_[static_cast<std::size_t>(e)]; }  ///< weight of entry e, fraction of the grain
  std::size_t entries() const { return cells_.size(); }  ///< total entries
  /// Rows of the bed band: every entry's cell has j < rows() (0 without entries).
  int rows() const { return rows_; }

  /// out[c] = sum over grains g of value(g, comp) * w(g, c), Components values per cell
  /// (out[Components c + comp]), every cell's terms added in grain order (the serial
  /// scatter's sum for any thread count). `out` is the whole field of ncells cells; only the
  /// band is written where `rows_written` says which rows the previous call on this `out`
  /// wrote (the rows it may have left non-zero; updated here): rows outside both are zero
  /// already. Without it (nullptr), or when out has another size, the whole field is zeroed.
  template <int Components, class ValueOf>
  void scatter(std::vector<double>& out, std::int64_t ncells, ValueOf&& value, int* rows_written = nullptr) {
    const auto len = static_cast<std::size_t>(ncells) * Components;
    int stale = 0;  // rows beyond the band still holding the previous call's values
    if (out.size() != len || rows_written == nullptr) {
      out.assign(len, 0.0);
    } else {
      stale = *rows_written;
    }
    if (rows_written) *rows_written = rows_;
    if (nx_ == 0) return;  // never built: no grains, nothing to spread
    if (ncells != static_cast<std::int64_t>(nx_) * ny_ * nz_)
      throw Error("GrainWeights::scatter cells", std::to_string(ncells),
                  std::to_string(static_cast<std::int64_t>(nx_) * ny_ * nz_) + " (the grid the weights were built on)");
    const std::size_t n = grains();
    values_.resize(n * Components);
    parallel_for("lesdem::coupling::scatter_values", 0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t g) {
      for (int c = 0; c < Components; ++c)
        values_[static_cast<std::size_t>(g) * Components + c] = value(static_cast<std::size_t>(g), c);
    });
    const int top = std::min(std::max(rows_, stale), ny_);
    const std::int64_t plane = static_cast<std::int64_t>(nx_) * ny_, band_plane = static_cast<std::int64_t>(nx_) * rows_;
    parallel_for("lesdem::coupling::scatter", 0, nz_, [&](std::ptrdiff_t k) {
      for (int j = 0; j < top; ++j) {
        double* o = out.data() + (k * plane + static_cast<std::int64_t>(j) * nx_) * Components;
        if (j >= rows_) {
          std::fill(o, o + static_cast<std::ptrdiff_t>(nx_) * Components, 0.0);
          continue;
        }
        const std::int64_t b0 = k * band_plane + static_cast<std::int64_t>(j) * nx_;
        for (int i = 0; i < nx_; ++i) {
          double s[Components] = {};
          for (auto q = start_[b0 + i]; q < start_[b0 + i + 1]; ++q) {
            const double* v = values_.data() + static_cast<std::size_t>(sorted_grain_[q]) * Components;
            for (int c = 0; c < Components; ++c) s[c] = multiply_add(sorted_weight_[q], v[c], s[c]);
          }
          for (int c = 0; c < Components; ++c) o[i * Components + c] = s[c];
        }
      }
    });
  }

 private:
  // a b + c as the compiler computes `out += a * b` in a scatter loop (fused where the
  // target has FMA, which GCC and Clang contract there but not in the gather's loop):
  // the gather's sums equal the per-grain scatter's bit for bit.
  static double multiply_add(double a, double b, double c) {
#if defined(__FMA__)
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
  }

  std::int64_t plane() const { return static_cast<std::int64_t>(nx_) * ny_; }
  // The z plane of cell c, by a floating-point reciprocal (an integer division per entry
  // costs more than the whole sort), corrected to be exact.
  std::int64_t plane_of(std::int64_t c) const {
    const std::int64_t p = plane();
    auto k = static_cast<std::int64_t>(static_cast<double>(c) * (1.0 / static_cast<double>(p)));
    k -= k * p > c;
    k += (k + 1) * p <= c;
    return k;
  }

  // The entries sorted by band cell b = (k rows + j) nx + i, stable (grain order within a
  // cell): a counting sort whose threads each own a block of z planes, every thread reading
  // all entries and keeping its own (no shared counters, the same order for any thread
  // count). Branch-free: the entries of neighbouring grains alternate between blocks, and a
  // foreign entry goes to a thread-private stray slot instead.
  void transpose() {
    const auto e_count = static_cast<std::ptrdiff_t>(band_.size());
    const std::int64_t band_plane = static_cast<std::int64_t>(nx_) * rows_, nb = band_plane * nz_;
    const int nt = std::max(1, max_threads());
    start_.resize(static_cast<std::size_t>(nb) + 1);
    cursor_.resize(static_cast<std::size_t>(nb));
    sorted_grain_.resize(band_.size() + static_cast<std::size_t>(nt));  // + one stray slot per thread
    sorted_weight_.resize(band_.size() + static_cast<std::size_t>(nt));
    block_total_.assign(static_cast<std::size_t>(nt) + 1, 0);
    start_[0] = 0;
    // Count: start_[b + 1] = entries of cell b, turned into the prefix within the block.
    parallel_blocks("lesdem::coupling::transpose_count", 0, nz_, [&](int t, std::ptrdiff_t k0, std::ptrdiff_t k1) {
      const std::int64_t lo = k0 * band_plane, hi = k1 * band_plane;
      std::int64_t* s = start_.data() + 1;
      std::fill(s + lo, s + hi, std::int64_t{0});
      std::int64_t stray = 0;
      for (std::ptrdiff_t e = 0; e < e_count; ++e) {
        const std::int64_t b = band_[static_cast<std::size_t>(e)];
        ++*(b >= lo && b < hi ? s + b : &stray);
      }
      std::int64_t acc = 0;
      for (std::int64_t b = lo; b < hi; ++b) acc += s[b], s[b] = acc;
      block_total_[static_cast<std::size_t>(t) + 1] = acc;
    });
    for (int t = 0; t < nt; ++t) block_total_[static_cast<std::size_t>(t) + 1] += block_total_[static_cast<std::size_t>(t)];
    // Place: the block's base added to its prefix, then each entry at its cell's cursor.
    const auto stray_base = static_cast<std::int64_t>(band_.size());
    parallel_blocks("lesdem::coupling::transpose_place", 0, nz_, [&](int t, std::ptrdiff_t k0, std::ptrdiff_t k1) {
      const std::int64_t lo = k0 * band_plane, hi = k1 * band_plane, base = block_total_[static_cast<std::size_t>(t)];
      for (std::int64_t b = lo; b < hi; ++b) start_[b + 1] += base, cursor_[b] = b == lo ? base : start_[b];
      std::int64_t stray = 0;
      const std::int64_t stray_slot = stray_base + t;
      for (std::ptrdiff_t e = 0; e < e_count; ++e) {
        const std::int64_t b = band_[static_cast<std::size_t>(e)];
        const bool in = b >= lo && b < hi;
        std::int64_t& cur = *(in ? cursor_.data() + b : &stray);
        const auto q = static_cast<std::size_t>(in ? cur : stray_slot);
        cur += 1;
        sorted_grain_[q] = grain_of_[static_cast<std::size_t>(e)];
        sorted_weight_[q] = weights_[static_cast<std::size_t>(e)];
      }
    });
  }

  // One thread's share of a build, on its own cache lines (the vectors' ends move with
  // every entry; neighbouring headers would be shared between threads).
  struct alignas(64) Part {
    std::vector<std::int64_t> cells, offsets;
    std::vector<double> weights;
    std::int64_t base = 0, max_rem = -1;
  };

  std::vector<std::int64_t> offsets_, cells_;
  std::vector<double> weights_;
  std::vector<Part> parts_;
  // The transpose: band cell b holds sorted entries [start_[b], start_[b + 1]).
  int nx_ = 0, ny_ = 0, nz_ = 0, rows_ = 0;
  std::vector<std::int64_t> band_, start_, cursor_, block_total_;
  std::vector<std::uint32_t> grain_of_, sorted_grain_;
  std::vector<double> sorted_weight_, values_;
};

}  // namespace lesdem::coupling
