// SPDX-License-Identifier: MIT
// Staggered (MAC) scalar field with one ghost layer on every side, stored contiguously.
// Periodic images (x, z) and wall ghosts (y) are filled by explicit exchange steps
// (halo.hpp), never by wrap-around indexing inside kernels (DESIGN.md §8).
#pragma once
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace lesdem::fluid {

/// Where a field's values live on the MAC grid.
///  - centre : ((i+1/2) dx, yc(j), (k+1/2) dz), j in [0, ny)   (p, nu_t)
///  - face_x : (i dx,       yc(j), (k+1/2) dz), j in [0, ny)   (u; u(i) is the face left of cell i)
///  - face_y : ((i+1/2) dx, yf(j), (k+1/2) dz), j in [0, ny]   (v; v(.,0,.) = v(.,ny,.) = 0: walls)
///  - face_z : ((i+1/2) dx, yc(j), k dz),       j in [0, ny)   (w)
enum class Staggering { centre, face_x, face_y, face_z };

/// A scalar field on the channel grid.
///
/// Index conventions: interior i in [0, nx), j in [0, ny_points), k in [0, nz), where
/// ny_points = ny for centre/face_x/face_z and ny + 1 for face_y. One ghost layer on each
/// side (indices -1 and n): i = -1 and i = nx are periodic images of nx-1 and 0 (same for
/// k), j = -1 and j = ny_points are wall ghosts. Memory order: i fastest, then j, then k
/// (x-lines contiguous, k-slabs contiguous), offset = (i+1) + (j+1) sj + (k+1) sk with
/// sj = nx + 2 and sk = (nx + 2)(ny + 3) for every staggering, so that u, v, w, p of one
/// grid share one offset per (i, j, k) and kernels compute it once (u, w, p leave one
/// spare row).
class Field {
 public:
  static constexpr int ghost = 1;  ///< ghost width on every side

  Field() = default;
  /// \param nx, ny, nz grid cells; the field's own y extent follows from the staggering
  /// \param s where the values live (all zero, ghosts included)
  Field(int nx, int ny, int nz, Staggering s)
      : nx_(nx), ny_(s == Staggering::face_y ? ny + 1 : ny), nz_(nz), stag_(s),
        sj_(nx + 2), sk_(static_cast<std::ptrdiff_t>(nx + 2) * (ny + 3)),
        data_(static_cast<std::size_t>(sk_ * (nz + 2)), 0.0) {}

  int nx() const { return nx_; }  ///< interior points in x
  int ny() const { return ny_; }  ///< points in y (ny + 1 for face_y)
  int nz() const { return nz_; }  ///< interior points in z
  Staggering staggering() const { return stag_; }  ///< where the values live
  std::ptrdiff_t stride_j() const { return sj_; }  ///< offset between j and j + 1, nx + 2
  std::ptrdiff_t stride_k() const { return sk_; }  ///< offset between k and k + 1, (nx + 2)(ny + 3)

  /// Offset of (i, j, k), ghosts included (-1 <= i <= nx, ...).
  std::ptrdiff_t index(int i, int j, int k) const { return (i + 1) + (j + 1) * sj_ + (k + 1) * sk_; }
  /// Value at (i, j, k), ghosts included.
  double& operator()(int i, int j, int k) { return data_[static_cast<std::size_t>(index(i, j, k))]; }
  /// Value at (i, j, k), ghosts included.
  double operator()(int i, int j, int k) const { return data_[static_cast<std::size_t>(index(i, j, k))]; }

  double* data() { return data_.data(); }              ///< first value (ghost corner); offsets from index()
  const double* data() const { return data_.data(); }  ///< first value (ghost corner); offsets from index()
  std::size_t size() const { return data_.size(); }  ///< with ghosts
  std::span<double> span() { return data_; }              ///< all values, ghosts included
  std::span<const double> span() const { return data_; }  ///< all values, ghosts included
  /// Sets every value, ghosts included, to v.
  void fill(double v) { std::fill(data_.begin(), data_.end(), v); }

 private:
  int nx_ = 0, ny_ = 0, nz_ = 0;
  Staggering stag_ = Staggering::centre;
  std::ptrdiff_t sj_ = 0, sk_ = 0;
  std::vector<double> data_;
};

}  // namespace lesdem::fluid
