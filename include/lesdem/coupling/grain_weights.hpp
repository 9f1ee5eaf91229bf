// SPDX-License-Identifier: MIT
// The grain -> cell weights of one coupling interval, in compressed rows (grain n owns
// entries [offset[n], offset[n+1])). Built once per fluid step by the void-fraction
// method and used for the void fraction and for spreading every exchanged force, so
// volume and momentum go to the same cells. Built and scattered deterministically:
// per-thread rows concatenated in thread order, per-thread cell buffers summed in order.
#pragma once
#include <cstdint>
#include <vector>

#include "lesdem/core/parallel.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/coupling/voidfraction/void_fraction_method.hpp"

namespace lesdem::coupling {

/// The grain -> cell weights of one interval in compressed rows: grain g owns entries
/// [begin(g), end(g)), each a (cell, weight) pair, the weights of a grain summing to 1.
class GrainWeights {
 public:
  /// Rebuilds the weights of n grains at positions x(n) with radii r(n).
  template <class Method, class Grid, class PositionOf, class RadiusOf>
  void build(const Method& method, const Grid& grid, std::size_t n, PositionOf&& x, RadiusOf&& r) {
    const int nt = std::max(1, max_threads());
    if (static_cast<int>(part_cells_.size()) < nt) {
      part_cells_.resize(static_cast<std::size_t>(nt));
      part_weights_.resize(static_cast<std::size_t>(nt));
      part_offsets_.resize(static_cast<std::size_t>(nt));
    }
    std::vector<std::ptrdiff_t> begin_of(static_cast<std::size_t>(nt) + 1, 0);
    const int used = parallel_blocks("lesdem::coupling::weights", 0, static_cast<std::ptrdiff_t>(n),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      auto& cells = part_cells_[t];
                      auto& w = part_weights_[t];
                      auto& off = part_offsets_[t];
                      cells.clear(), w.clear(), off.clear();
                      const WeightSink sink{&cells, &w};
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        off.push_back(static_cast<std::int64_t>(cells.size()));
                        method.spread(grid, x(static_cast<std::size_t>(g)), r(static_cast<std::size_t>(g)), sink);
                      }
                      begin_of[static_cast<std::size_t>(t)] = b;
                    });
    offsets_.assign(n + 1, 0);
    cells_.clear();
    weights_.clear();
    for (int t = 0; t < used; ++t) {
      const auto base = static_cast<std::int64_t>(cells_.size());
      const auto b = static_cast<std::size_t>(begin_of[static_cast<std::size_t>(t)]);
      for (std::size_t q = 0; q < part_offsets_[t].size(); ++q) offsets_[b + q] = base + part_offsets_[t][q];
      cells_.insert(cells_.end(), part_cells_[t].begin(), part_cells_[t].end());
      weights_.insert(weights_.end(), part_weights_[t].begin(), part_weights_[t].end());
    }
    offsets_[n] = static_cast<std::int64_t>(cells_.size());
  }

  std::size_t grains() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }  ///< grains of the last build
  std::int64_t begin(std::size_t g) const { return offsets_[g]; }  ///< first entry of grain g
  std::int64_t end(std::size_t g) const { return offsets_[g + 1]; }  ///< one past the last entry of grain g
  std::int64_t cell(std::int64_t e) const { return cells_[static_cast<std::size_t>(e)]; }  ///< cell of entry e (CellIndex numbering)
  double weight(std::int64_t e) const { return weights_[static_cast<std::size_t>(e)]; }  ///< weight of entry e, fraction of the grain
  std::size_t entries() const { return cells_.size(); }  ///< total entries

  /// out[c] += sum over grains g of value(g) * w(g, c), for Components values per grain
  /// (value(g, comp)). Deterministic: per-thread buffers summed in thread order.
  template <int Components, class ValueOf>
  void scatter(std::vector<double>& out, std::int64_t ncells, ValueOf&& value) {
    const int nt = std::max(1, max_threads());
    const auto len = static_cast<std::size_t>(ncells) * Components;
    if (static_cast<int>(buffers_.size()) < nt) buffers_.resize(static_cast<std::size_t>(nt));
    const int used = parallel_blocks("lesdem::coupling::scatter", 0, static_cast<std::ptrdiff_t>(grains()),
                    [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
                      auto& buf = buffers_[t];
                      buf.assign(len, 0.0);
                      for (std::ptrdiff_t g = b; g < e; ++g) {
                        double v[Components];
                        for (int c = 0; c < Components; ++c) v[c] = value(static_cast<std::size_t>(g), c);
                        for (auto q = offsets_[g]; q < offsets_[g + 1]; ++q) {
                          const auto base = static_cast<std::size_t>(cells_[q]) * Components;
                          for (int c = 0; c < Components; ++c) buf[base + c] += weights_[q] * v[c];
                        }
                      }
                    });
    out.assign(len, 0.0);
    parallel_for("lesdem::coupling::scatter_sum", 0, static_cast<std::ptrdiff_t>(len), [&](std::ptrdiff_t q) {
      double s = 0.0;
      for (int t = 0; t < used; ++t) s += buffers_[t][static_cast<std::size_t>(q)];
      out[static_cast<std::size_t>(q)] = s;
    });
  }

 private:
  std::vector<std::int64_t> offsets_, cells_;
  std::vector<double> weights_;
  std::vector<std::vector<std::int64_t>> part_cells_, part_offsets_;
  std::vector<std::vector<double>> part_weights_;
  std::vector<std::vector<double>> buffers_;
};

}  // namespace lesdem::coupling
