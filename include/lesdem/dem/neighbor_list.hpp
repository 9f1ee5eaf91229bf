// SPDX-License-Identifier: MIT
// Verlet neighbour list built with linked cells: a half list (each pair once, j > i) in CSR
// form, every entry tagged with the periodic image it was found through (explicit shifts,
// no wrap-around arithmetic in the contact kernel). Rows come out in grain order whatever
// the thread count, so builds are deterministic. Also gives Morton keys of the cell grid
// for the space-filling-curve re-sort.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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
  /// builds on the calling thread only (same result).
  void build(const double* x, const double* r, std::size_t n, const Domain& dom, double skin, bool parallel = true) {
    double rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, r[i]);
    const double cut = 2.0 * rmax + skin;
    setup_grid(x, n, dom, cut);
    bin(x, n);

    const int nt = parallel ? std::max(1, max_threads()) : 1;
    std::vector<std::vector<std::uint32_t>> tn(static_cast<std::size_t>(nt));
    std::vector<std::vector<std::uint8_t>> ti(static_cast<std::size_t>(nt));
    std::vector<std::uint32_t> count(n, 0);
    auto rows = [&](int t, std::ptrdiff_t b, std::ptrdiff_t e) {
      auto& vn = tn[static_cast<std::size_t>(t)];
      auto& vi = ti[static_cast<std::size_t>(t)];
      vn.clear(), vi.clear();
      for (std::ptrdiff_t ii = b; ii < e; ++ii) {
        const std::size_t i = static_cast<std::size_t>(ii);
        const std::size_t before = vn.size();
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
              const std::uint8_t code = static_cast<std::uint8_t>((s[0] + 1) + 3 * (s[1] + 1) + 9 * (s[2] + 1));
              const Vec3& sh = shifts_[code];
              const std::size_t cell = static_cast<std::size_t>(cc[0] + nc_[0] * (cc[1] + nc_[1] * cc[2]));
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
      parallel_blocks("lesdem::dem::neighbor_build", 0, static_cast<std::ptrdiff_t>(n), rows);
    else
      rows(0, 0, static_cast<std::ptrdiff_t>(n));
    offsets_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + count[i];
    nbr_.resize(offsets_[n]);
    image_.resize(offsets_[n]);
    std::size_t pos = 0;
    for (int t = 0; t < nt; ++t) {  // blocks are contiguous and in thread order
      const auto& vn = tn[static_cast<std::size_t>(t)];
      const auto& vi = ti[static_cast<std::size_t>(t)];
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
    // Cap the number of cells (grains spread far apart): coarsen uniformly.
    double h = cut;
    const double cap = std::max(8.0 * static_cast<double>(n), 1.0e5);
    for (;;) {
      double cells = 1.0;
      for (int d = 0; d < 3; ++d) cells *= std::max(1.0, std::floor(ext[d] / h));
      if (cells <= cap) break;
      h *= 1.26;
    }
    for (int d = 0; d < 3; ++d) {
      nc_[d] = std::max(1, static_cast<int>(std::floor(ext[d] / h)));
      if (dom.periodic[d] && nc_[d] < 3 && h > cut) {
        // The grid was coarsened because the grains spread far along an open axis: a grain
        // has left the domain (a blown-up step), not a domain too short.
        int e = 0;
        for (int q = 1; q < 3; ++q) e = ext[q] > ext[e] ? q : e;
        throw Error("dem: grain positions along axis " + std::to_string(e),
                    "spread over " + lesdem::detail::to_text(ext[e]) + " m from " + lesdem::detail::to_text(lo[e]),
                    "within the domain (length " + lesdem::detail::to_text(len[e]) +
                        " m): a grain left it, i.e. a step was unstable (a smaller DEM step or fluid cfl, or a stabler coupling choice)");
      }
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

  void bin(const double* x, std::size_t n) {
    const std::size_t ncell = static_cast<std::size_t>(nc_[0]) * nc_[1] * nc_[2];
    cell_start_.assign(ncell + 1, 0);
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = static_cast<std::size_t>(cell_coord(x[3 * i], 0) +
                                                     nc_[0] * (cell_coord(x[3 * i + 1], 1) + nc_[1] * cell_coord(x[3 * i + 2], 2)));
      cell_of_[i] = static_cast<std::uint32_t>(c);
      ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_list_.resize(n);
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_list_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::vector<std::uint32_t> offsets_, nbr_;
  std::vector<std::uint8_t> image_;
  std::array<Vec3, 27> shifts_{};
  std::array<int, 3> nc_{1, 1, 1};
  double origin_[3] = {0, 0, 0}, inv_h_[3] = {0, 0, 0};
  std::vector<std::uint32_t> cell_start_, cell_of_, cell_list_;
};

}  // namespace lesdem::dem
