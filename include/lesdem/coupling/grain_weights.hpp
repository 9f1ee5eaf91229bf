// SPDX-License-Identifier: MIT
// The grain -> cell weights of one coupling interval, in compressed rows (grain n owns
// entries [offset[n], offset[n+1])). Built once per fluid step by the void-fraction
// method and used for the void fraction and for spreading every exchanged force, so
// volume and momentum go to the same cells.
//
// Why spreading by z plane: the grains of a bed reach only the lowest rows of the channel
// (the bed band) and, within them, a few per cent of the floor. Spreading by grain on many
// threads needs a full-size buffer per thread, zeroed and summed every interval. Here each
// thread owns a block of z planes: it walks every grain in grain order, skips those whose
// cells lie outside its planes (a range test on the grain's lowest and highest cell), and
// adds the others' shares to its own cells. Every cell is written by one thread, with its
// terms added in grain order whatever the thread count: the serial scatter's sum, bit for
// bit, without per-thread buffers and without sorting the entries by cell.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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
  /// Rebuilds the weights of n grains at positions x(n) with radii r(n).
  template <class Method, class Grid, class PositionOf, class RadiusOf>
  void build(const Method& method, const Grid& grid, std::size_t n, PositionOf&& x, RadiusOf&& r) {
    const CellIndex id(grid);
    nx_ = id.nx, ny_ = id.ny, nz_ = id.nz;
    const int nt = std::max(1, max_threads());
    if (static_cast<int>(parts_.size()) < nt) parts_.resize(static_cast<std::size_t>(nt));
    // Each thread spreads its block of grains into its own part.
    const int used = parallel_blocks("lesdem::coupling::weights", 0, static_cast<std::ptrdiff_t>(n),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      Part& part = parts_[static_cast<std::size_t>(t)];
                      part.cells.clear(), part.weights.clear(), part.offsets.clear();
                      const WeightSink sink{&part.cells, &part.weights};
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        part.offsets.push_back(static_cast<std::int64_t>(part.cells.size()));
                        method.spread(grid, x(static_cast<std::size_t>(g)), r(static_cast<std::size_t>(g)), sink);
                      }
                    });
    std::int64_t total = 0;
    for (int t = 0; t < used; ++t) {
      Part& part = parts_[static_cast<std::size_t>(t)];
      part.base = total;
      total += static_cast<std::int64_t>(part.cells.size());
    }
    // The parts concatenated in thread order (grain order), each by the thread that built
    // it, with every grain's lowest and highest cell and the highest row its entries reach
    // (rem = c - k nx ny = j nx + i).
    offsets_.resize(n + 1);
    cells_.resize(static_cast<std::size_t>(total));
    weights_.resize(static_cast<std::size_t>(total));
    spans_.resize(n);
    parallel_blocks("lesdem::coupling::weights_join", 0, static_cast<std::ptrdiff_t>(n),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      Part& part = parts_[static_cast<std::size_t>(t)];
                      const auto base = static_cast<std::size_t>(part.base);
                      std::copy(part.cells.begin(), part.cells.end(), cells_.begin() + static_cast<std::ptrdiff_t>(base));
                      std::copy(part.weights.begin(), part.weights.end(), weights_.begin() + static_cast<std::ptrdiff_t>(base));
                      std::int64_t top = -1;
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        const auto lo = part.offsets[static_cast<std::size_t>(g - b)];
                        const auto hi = g + 1 < e ? part.offsets[static_cast<std::size_t>(g + 1 - b)] : static_cast<std::int64_t>(part.cells.size());
                        offsets_[static_cast<std::size_t>(g)] = part.base + lo;
                        CellSpan span{std::numeric_limits<std::int64_t>::max(), -1};
                        for (auto q = lo; q < hi; ++q) {
                          const std::int64_t c = part.cells[static_cast<std::size_t>(q)];
                          span.first = std::min(span.first, c), span.last = std::max(span.last, c);
                          top = std::max(top, c - plane_of(c) * plane());
                        }
                        spans_[static_cast<std::size_t>(g)] = span;
                      }
                      part.max_rem = top;
                    });
    offsets_[n] = total;
    std::int64_t max_rem = -1;
    for (int t = 0; t < used; ++t) max_rem = std::max(max_rem, parts_[static_cast<std::size_t>(t)].max_rem);
    rows_ = max_rem < 0 ? 0 : static_cast<int>(max_rem / nx_) + 1;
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
    const int top = std::min(std::max(rows_, stale), ny_);
    parallel_blocks("lesdem::coupling::scatter", 0, nz_, [&](int, std::ptrdiff_t k0, std::ptrdiff_t k1) {
      // The block's band (and the rows the previous call wrote) back to zero, then every
      // grain's terms in grain order into the block's cells.
      for (std::ptrdiff_t k = k0; k < k1; ++k) {
        double* o = out.data() + k * plane() * Components;
        std::fill(o, o + static_cast<std::ptrdiff_t>(nx_) * top * Components, 0.0);
      }
      if (rows_ == 0) return;
      const std::int64_t lo = k0 * plane(), hi = k1 * plane();
      double* o = out.data();
      for (std::size_t g = 0; g < n; ++g) {
        const CellSpan span = spans_[g];
        if (span.last < lo || span.first >= hi) continue;
        double v[Components];  // the grain's values, taken by each thread whose planes it reaches
        for (int d = 0; d < Components; ++d) v[d] = value(g, d);
        for (auto q = offsets_[g], e = offsets_[g + 1]; q < e; ++q) {
          const std::int64_t c = cells_[static_cast<std::size_t>(q)];
          if (c < lo || c >= hi) continue;
          const double w = weights_[static_cast<std::size_t>(q)];
          for (int d = 0; d < Components; ++d) o[c * Components + d] = multiply_add(w, v[d], o[c * Components + d]);
        }
      }
    });
  }

 private:
  // a b + c as the compiler computes `out += a * b` in a per-grain scatter loop (fused
  // where the target has FMA, which GCC and Clang contract there): written out, so that
  // the sums equal that loop's bit for bit however this one is compiled.
  static double multiply_add(double a, double b, double c) {
#if defined(__FMA__)
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
  }

  std::int64_t plane() const { return static_cast<std::int64_t>(nx_) * ny_; }
  // The z plane of cell c, by a floating-point reciprocal (an integer division per entry
  // cost as much as the rest of the join), corrected to be exact.
  std::int64_t plane_of(std::int64_t c) const {
    const std::int64_t p = plane();
    auto k = static_cast<std::int64_t>(static_cast<double>(c) * (1.0 / static_cast<double>(p)));
    k -= k * p > c;
    k += (k + 1) * p <= c;
    return k;
  }

  // One thread's share of a build, on its own cache lines (the vectors' ends move with
  // every entry; neighbouring headers would be shared between threads).
  struct alignas(64) Part {
    std::vector<std::int64_t> cells, offsets;
    std::vector<double> weights;
    std::int64_t base = 0, max_rem = -1;
  };

  // The lowest and highest cell a grain's entries reach (a thread skips the grains
  // outside its planes with one test; a grain across the periodic z seam spans them all).
  struct CellSpan {
    std::int64_t first, last;
  };

  std::vector<std::int64_t> offsets_, cells_;
  std::vector<double> weights_;
  std::vector<CellSpan> spans_;
  std::vector<Part> parts_;
  int nx_ = 0, ny_ = 0, nz_ = 0, rows_ = 0;
};

}  // namespace lesdem::coupling
