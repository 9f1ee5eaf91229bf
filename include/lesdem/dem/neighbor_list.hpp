// SPDX-License-Identifier: MIT
// Verlet neighbour list built with linked cells: a half list (each pair once, j > i) in CSR
// form, every entry tagged with the periodic image it was found through (explicit shifts,
// no wrap-around arithmetic in the contact kernel). Rows come out in grain order whatever
// the thread count, so builds are deterministic. Also gives Morton keys of the cell grid
// for the space-filling-curve re-sort.
//
// The cells are always one cut-off wide and only the occupied ones are stored (found by a
// hash of the cell's index): grains that stream away along an open axis stretch the grid's
// box, not its memory, and never coarsen it (a capped dense grid coarsened 1.6 x per axis
// on the paper's floor: ~4 x the candidates per grain, a build twice as long).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/core/parallel.hpp"
#include "lesdem/core/vec3.hpp"
#include "lesdem/dem/domain.hpp"

namespace lesdem::dem {

struct half_list_tag {};

/// Half neighbour list: pairs (i, j > i) with |x_i - x_j + shift| < r_i + r_j + skin.
class NeighborList {
 public:
  using category = half_list_tag;

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }  ///< grains (rows)
  std::size_t num_pairs() const { return nbr_.size(); }  ///< pairs stored
  std::size_t num_neighbors(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }  ///< entries of row i
  std::size_t neighbor(std::size_t i, std::size_t k) const { return nbr_[offsets_[i] + k]; }  ///< j of entry k of row i
  /// Displacement to add to x_i - x_j for entry k of row i (periodic image), m.
  const Vec3& shift(std::size_t i, std::size_t k) const { return shifts_[image_[offsets_[i] + k]]; }

  const std::uint32_t* offsets() const { return offsets_.data(); }  ///< row starts (size() + 1 values), for kernels
  const std::uint32_t* neighbors() const { return nbr_.data(); }  ///< j of every entry, row by row
  const std::uint8_t* images() const { return image_.data(); }    ///< image code of every entry (see shifts())
  /// The 27 image shifts (code = (sx+1) + 3 (sy+1) + 9 (sz+1), shift = (sx Lx, sy Ly, sz Lz)).
  const std::array<Vec3, 27>& shifts() const { return shifts_; }

  /// Cell grid of the last build (for Morton keys).
  const std::array<int, 3>& cells() const { return nc_; }

  /// Builds the list. x: 3n positions (inside [lo, hi) on periodic axes), r: n radii.
  /// Throws lesdem::Error if a periodic length is shorter than 3 cut-offs. parallel = false
  /// builds on the calling thread only (same result). rows < n: only grains [0, rows) get
  /// rows (their pairs with every j > i, the grains from rows up included); the others' rows
  /// are empty (a rank's ghost grains: pairs of two ghosts are another rank's).
  void build(const double* x, const double* r, std::size_t n, const Domain& dom, double skin, bool parallel = true,
             std::size_t rows = std::numeric_limits<std::size_t>::max()) {
    rows = std::min(rows, n);
    double rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, r[i]);
    const double cut = 2.0 * rmax + skin;
    setup_grid(x, n, dom, cut);
    bin(x, n);

    const int nt = parallel ? std::max(1, max_threads()) : 1;
    // Per-thread rows kept between builds (no allocation once grown) and on their own
    // cache lines (every push_back moves a vector's end: neighbouring headers would be
    // shared between threads).
    if (static_cast<int>(parts_.size()) < nt) parts_.resize(static_cast<std::size_t>(nt));
    count_.assign(n, 0);
    std::uint32_t* count = count_.data();
    auto build_rows = [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      auto& vn = parts_[static_cast<std::size_t>(t)].nbr;
      auto& vi = parts_[static_cast<std::size_t>(t)].image;
      vn.clear(), vi.clear();
      // The neighbour cells of the grain's cell (found once per run of grains in the same
      // cell: the grains are in Morton order), in the order the grid's offsets give.
      std::uint32_t near_cell[27];
      std::uint8_t near_code[27];
      int nnear = 0;
      std::uint32_t near_of = no_cell;
      for (std::ptrdiff_t ii = b; ii < e; ++ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        const std::size_t before = vn.size();
        if (cell_of_[i] != near_of) {
          near_of = cell_of_[i];
          nnear = 0;
          const int c[3] = {cell_coord(x[3 * i], 0), cell_coord(x[3 * i + 1], 1), cell_coord(x[3 * i + 2], 2)};
          for (int oz = -1; oz <= 1; ++oz)
            for (int oy = -1; oy <= 1; ++oy)
              for (int ox = -1; ox <= 1; ++ox) {
                int cc[3] = {c[0] + ox, c[1] + oy, c[2] + oz};
                int s[3] = {0, 0, 0};
                bool skip = false;
                for (int d = 0; d < 3; ++d) {
                  if (cc[d] < 0 || cc[d] >= nc_[d]) {
                    if (!dom.periodic[d]) { skip = true; break; }
                    s[d] = cc[d] < 0 ? 1 : -1;  // j seen through its image at x_j -/+ L
                    cc[d] += cc[d] < 0 ? nc_[d] : -nc_[d];
                  }
                }
                if (skip) continue;
                const std::uint32_t cell = find_cell(cell_key(cc[0], cc[1], cc[2]));
                if (cell == no_cell) continue;
                near_cell[nnear] = cell;
                near_code[nnear++] = static_cast<std::uint8_t>((s[0] + 1) + 3 * (s[1] + 1) + 9 * (s[2] + 1));
              }
        }
        for (int m = 0; m < nnear; ++m) {
          const std::uint8_t code = near_code[m];
          const Vec3& sh = shifts_[code];
          const std::uint32_t cell = near_cell[m];
          for (std::uint32_t q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
            const std::size_t j = cell_list_[q];
            if (j <= i) continue;
            const double dx = x[3 * i] - x[3 * j] + sh[0];
            const double dy = x[3 * i + 1] - x[3 * j + 1] + sh[1];
            const double dz = x[3 * i + 2] - x[3 * j + 2] + sh[2];
            const double rc = r[i] + r[j] + skin;
            if (dx * dx + dy * dy + dz * dz < rc * rc) {
              vn.push_back(static_cast<std::uint32_t>(j));
              vi.push_back(code);
            }
          }
        }
        count[i] = static_cast<std::uint32_t>(vn.size() - before);
      }
    };
    if (nt > 1)
      parallel_blocks("lesdem::dem::neighbor_build", 0, static_cast<std::ptrdiff_t>(rows), build_rows);
    else
      build_rows(0, 0, static_cast<std::ptrdiff_t>(rows));
    offsets_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + count[i];
    nbr_.resize(offsets_[n]);
    image_.resize(offsets_[n]);
    std::size_t pos = 0;
    for (int t = 0; t < nt; ++t) {  // blocks are contiguous and in thread order
      const auto& vn = parts_[static_cast<std::size_t>(t)].nbr;
      const auto& vi = parts_[static_cast<std::size_t>(t)].image;
      std::copy(vn.begin(), vn.end(), nbr_.begin() + static_cast<std::ptrdiff_t>(pos));
      std::copy(vi.begin(), vi.end(), image_.begin() + static_cast<std::ptrdiff_t>(pos));
      pos += vn.size();
    }
  }

  /// Morton (Z-order) key of a position on the last build's cell grid.
  std::uint64_t morton_key(const double* xi) const {
    auto spread = [](std::uint64_t v) {
      v &= 0x1fffff;
      v = (v | v << 32) & 0x1f00000000ffffULL;
      v = (v | v << 16) & 0x1f0000ff0000ffULL;
      v = (v | v << 8) & 0x100f00f00f00f00fULL;
      v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
      v = (v | v << 2) & 0x1249249249249249ULL;
      return v;
    };
    const auto cx = static_cast<std::uint64_t>(cell_coord(xi[0], 0));
    const auto cy = static_cast<std::uint64_t>(cell_coord(xi[1], 1));
    const auto cz = static_cast<std::uint64_t>(cell_coord(xi[2], 2));
    return spread(cx) | spread(cy) << 1 | spread(cz) << 2;
  }

  /// Saves / restores the list exactly (entries, image codes, shifts and the cell grid the
  /// Morton keys use), so a restarted run sums contact forces in the same order.
  template <class Writer>
  void save(Writer& w, const std::string& prefix) const {
    w.put(prefix + "offsets", std::vector<std::int64_t>(offsets_.begin(), offsets_.end()));
    w.put(prefix + "neighbors", std::vector<std::int64_t>(nbr_.begin(), nbr_.end()));
    w.put(prefix + "images", image_);
    std::vector<double> geo;
    for (const auto& v : shifts_) geo.insert(geo.end(), {v.x(), v.y(), v.z()});
    geo.insert(geo.end(), {origin_[0], origin_[1], origin_[2], inv_h_[0], inv_h_[1], inv_h_[2]});
    w.put(prefix + "geometry", geo);
    w.put(prefix + "cells", std::vector<std::int64_t>{nc_[0], nc_[1], nc_[2]});
  }
  /// Restores what save() wrote under `prefix`.
  template <class Reader>
  void load(const Reader& r, const std::string& prefix) {
    const auto off = r.template get_vector<std::int64_t>(prefix + "offsets");
    const auto nb = r.template get_vector<std::int64_t>(prefix + "neighbors");
    offsets_.assign(off.begin(), off.end());
    nbr_.assign(nb.begin(), nb.end());
    image_ = r.template get_vector<std::uint8_t>(prefix + "images");
    const auto geo = r.template get_vector<double>(prefix + "geometry");
    if (geo.size() != 27 * 3 + 6) throw Error("checkpoint record " + prefix + "geometry size", std::to_string(geo.size()), "87");
    for (std::size_t c = 0; c < 27; ++c) shifts_[c] = Vec3(geo[3 * c], geo[3 * c + 1], geo[3 * c + 2]);
    for (int d = 0; d < 3; ++d) origin_[d] = geo[81 + d], inv_h_[d] = geo[84 + d];
    const auto nc = r.template get_vector<std::int64_t>(prefix + "cells");
    for (int d = 0; d < 3; ++d) nc_[static_cast<std::size_t>(d)] = static_cast<int>(nc.at(static_cast<std::size_t>(d)));
  }

 private:
  int cell_coord(double x, int d) const {
    const int c = static_cast<int>(std::floor((x - origin_[d]) * inv_h_[d]));
    return std::clamp(c, 0, nc_[d] - 1);
  }

  // Cells per axis at most: cell indices fit 60 bits, Morton keys 21 bits per axis.
  static constexpr double max_cells_per_axis = 1 << 20;
  static constexpr std::uint32_t no_cell = 0xffffffffu;

  void setup_grid(const double* x, std::size_t n, const Domain& dom, double cut) {
    const Vec3 len = dom.length();
    double lo[3], ext[3];
    for (int d = 0; d < 3; ++d) {
      if (dom.periodic[d]) {
        lo[d] = dom.lo[d], ext[d] = len[d];
      } else {
        double a = n ? x[d] : 0.0, b = a;
        for (std::size_t i = 0; i < n; ++i) a = std::min(a, x[3 * i + d]), b = std::max(b, x[3 * i + d]);
        lo[d] = a, ext[d] = b - a;
      }
    }
    for (int d = 0; d < 3; ++d) {
      if (!(ext[d] / cut < max_cells_per_axis)) {
        // Over a million cut-offs along an axis (or not finite): a grain has left the domain
        // (a blown-up step), not a domain too long.
        throw Error("dem: grain positions along axis " + std::to_string(d),
                    "spread over " + lesdem::detail::to_text(ext[d]) + " m from " + lesdem::detail::to_text(lo[d]),
                    "within the domain (length " + lesdem::detail::to_text(len[d]) +
                        " m): a grain left it, i.e. a step was unstable (a smaller DEM step or fluid cfl, or a stabler coupling choice)");
      }
      nc_[d] = std::max(1, static_cast<int>(std::floor(ext[d] / cut)));
      if (dom.periodic[d] && nc_[d] < 3)
        throw Error("dem.domain length along periodic axis " + std::to_string(d), lesdem::detail::to_text(len[d]),
                    ">= 3 x (2 r_max + skin) = " + lesdem::detail::to_text(3 * cut) + " m");
      origin_[d] = lo[d];
      inv_h_[d] = ext[d] > 0.0 ? nc_[d] / ext[d] : 0.0;
    }
    for (int code = 0; code < 27; ++code) {
      const int s[3] = {code % 3 - 1, (code / 3) % 3 - 1, code / 9 - 1};
      for (int d = 0; d < 3; ++d) shifts_[static_cast<std::size_t>(code)][d] = dom.periodic[d] ? s[d] * len[d] : 0.0;
    }
  }

  std::uint64_t cell_key(int cx, int cy, int cz) const {
    return static_cast<std::uint64_t>(cx) +
           static_cast<std::uint64_t>(nc_[0]) * (static_cast<std::uint64_t>(cy) + static_cast<std::uint64_t>(nc_[1]) * static_cast<std::uint64_t>(cz));
  }
  // Open addressing with linear probing; Fibonacci hashing spreads neighbouring keys.
  std::size_t slot_of(std::uint64_t key) const { return static_cast<std::size_t>((key * 11400714819323198485ull) >> hash_shift_); }
  std::uint32_t find_cell(std::uint64_t key) const {
    for (std::size_t h = slot_of(key);; h = (h + 1) & hash_mask_) {
      if (hash_cell_[h] == no_cell) return no_cell;
      if (hash_key_[h] == key) return hash_cell_[h];
    }
  }

  // Occupied cells numbered in the order of their first grain, each cell's grains in
  // ascending index (the order the dense grid gave, so a grid that never coarsened builds
  // the same list).
  void bin(const double* x, std::size_t n) {
    int bits = 4;
    while ((std::size_t{1} << bits) < 2 * n) ++bits;
    hash_key_.resize(std::size_t{1} << bits);
    hash_cell_.assign(std::size_t{1} << bits, no_cell);
    hash_mask_ = (std::size_t{1} << bits) - 1;
    hash_shift_ = 64 - bits;
    cell_of_.resize(n);
    cell_start_.assign(1, 0);
    std::uint32_t cells = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t key = cell_key(cell_coord(x[3 * i], 0), cell_coord(x[3 * i + 1], 1), cell_coord(x[3 * i + 2], 2));
      std::size_t h = slot_of(key);
      while (hash_cell_[h] != no_cell && hash_key_[h] != key) h = (h + 1) & hash_mask_;
      if (hash_cell_[h] == no_cell) {
        hash_key_[h] = key, hash_cell_[h] = cells++;
        cell_start_.push_back(0);
      }
      cell_of_[i] = hash_cell_[h];
      ++cell_start_[hash_cell_[h] + 1];
    }
    for (std::uint32_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_list_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_list_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::vector<std::uint32_t> offsets_, nbr_;
  std::vector<std::uint8_t> image_;
  struct alignas(64) ThreadRows {
    std::vector<std::uint32_t> nbr;
    std::vector<std::uint8_t> image;
  };
  std::vector<ThreadRows> parts_;  // build scratch, one per thread
  std::vector<std::uint32_t> count_;
  std::array<Vec3, 27> shifts_{};
  std::array<int, 3> nc_{1, 1, 1};
  double origin_[3] = {0, 0, 0}, inv_h_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_, cell_of_, cell_list_, fill_;  // occupied cells and their grains
  std::vector<std::uint64_t> hash_key_;  // cell index -> occupied cell number
  std::vector<std::uint32_t> hash_cell_;
  std::size_t hash_mask_ = 0;
  int hash_shift_ = 60;
};

}  // namespace lesdem::dem
