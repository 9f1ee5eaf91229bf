// SPDX-License-Identifier: MIT
// A set of the grid's (i, k) cell columns, held as x segments per z plane, for operators
// that need their result in some columns only: the coupling's derived fields are read only
// where grains sit, a quarter of a dune's floor, so computing them on every column of the
// bed band does three times the work. Marking is cheap (one byte per column); the segments
// keep each operator's inner loop over contiguous i.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace lesdem::fluid {

/// The x segments of one z plane an operator visits: those of a ColumnSet, or the whole row.
/// A plain loop over them (no callback) keeps an operator's inner loop as the compiler
/// vectorises it without the set.
struct RowSegments {
  const int* begins = nullptr;  ///< first column of each segment (null: the whole row)
  const int* ends = nullptr;    ///< one past the last column of each segment
  int count = 1;                ///< segments
  int nx = 0;                   ///< the row's columns (the one segment when begins is null)
  int begin(int s) const { return begins ? begins[s] : 0; }  ///< first column of segment s
  int end(int s) const { return begins ? ends[s] : nx; }     ///< one past the last column of segment s
};

/// Columns of an nx x nz grid: mark some, finish(), then visit each z plane's segments.
class ColumnSet {
 public:
  /// Clears the set for an nx x nz grid (the storage is kept between uses).
  void reset(int nx, int nz) {
    nx_ = nx, nz_ = nz;
    mask_.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz), 0);
  }
  /// Adds column (i, k); i in [0, nx), k in [0, nz).
  void mark(int i, int k) { mask_[at(i, k)] = 1; }
  /// Adds the columns i0 - 1 .. i0 + 1 x k0 - 1 .. k0 + 1, wrapped periodically: every column
  /// a trilinear stencil around a point of cell (i0, k0) reads, face- or centre-located.
  void mark_neighbourhood(int i0, int k0) {
    for (int dk = -1; dk <= 1; ++dk) {
      const int k = wrap(k0 + dk, nz_);
      for (int di = -1; di <= 1; ++di) mark(wrap(i0 + di, nx_), k);
    }
  }
  /// Adds the columns a trilinear stencil at the point (x, z) reads, face- or centre-located:
  /// those round the cell of spacing dx x dz that holds it (mark_neighbourhood), the cell
  /// found as the coupling's interpolation finds it (periodic).
  void mark_around(double x, double z, double dx, double dz) {
    mark_neighbourhood(cell_of(x, dx, nx_), cell_of(z, dz, nz_));
  }
  /// Turns the marks into segments; call after the last mark() and before the visits.
  void finish() {
    first_.assign(static_cast<std::size_t>(nz_) + 1, 0);
    begin_.clear(), end_.clear();
    count_ = 0;
    for (int k = 0; k < nz_; ++k) {
      const unsigned char* marks = mask_.data() + at(0, k);
      for (int i = 0; i < nx_;) {
        if (!marks[i]) { ++i; continue; }
        const int b = i;
        while (i < nx_ && marks[i]) ++i;
        begin_.push_back(b), end_.push_back(i);
        count_ += static_cast<std::size_t>(i - b);
      }
      first_[static_cast<std::size_t>(k) + 1] = static_cast<int>(begin_.size());
    }
  }
  /// Plane k's segments, in increasing i (after finish()).
  RowSegments row(int k) const {
    const int first = first_[static_cast<std::size_t>(k)];
    return RowSegments{begin_.data() + first, end_.data() + first, first_[static_cast<std::size_t>(k) + 1] - first, nx_};
  }
  /// Whether column (i, k) is in the set.
  bool contains(int i, int k) const { return mask_[at(i, k)] != 0; }
  /// Columns in the set (after finish()).
  std::size_t size() const { return count_; }

 private:
  std::size_t at(int i, int k) const {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
  }
  static int wrap(int i, int n) { return i < 0 ? i + n : (i >= n ? i - n : i); }
  static int cell_of(double x, double h, int n) {
    const int c = static_cast<int>(std::floor(x / h)) % n;
    return c < 0 ? c + n : c;
  }
  int nx_ = 0, nz_ = 0;
  std::size_t count_ = 0;
  std::vector<unsigned char> mask_;
  std::vector<int> first_, begin_, end_;  // plane k's segments: [first_[k], first_[k + 1])
};

/// Plane k's segments of `columns`, or the whole row of nx columns when `columns` is null.
inline RowSegments row_segments(const ColumnSet* columns, int k, int nx) {
  if (!columns) return RowSegments{nullptr, nullptr, 1, nx};
  return columns->row(k);
}

}  // namespace lesdem::fluid
