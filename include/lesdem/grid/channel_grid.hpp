// SPDX-License-Identifier: MIT
// The channel mesh: x and z uniform and periodic, y stretched between walls at y = 0 and
// y = ly by a GridStretching policy. Holds face/centre coordinates and the metric arrays
// the staggered operators need (cell heights dy, centre-to-centre distances dyc).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "lesdem/core/error.hpp"
#include "lesdem/grid/stretching/grid_stretching.hpp"
#include "lesdem/grid/stretching/uniform_stretching.hpp"

namespace lesdem::grid {

namespace detail {
template <class T>
struct not_a_grid_stretching;
}

/// Channel grid. Cell (i, j, k) spans [i dx, (i+1) dx] x [yf(j), yf(j+1)] x [k dz, (k+1) dz],
/// i in [0, nx), j in [0, ny), k in [0, nz). Walls at y = 0 and y = ly.
/// \tparam Stretching wall-normal law, a GridStretching (UniformStretching,
///         GeometricStretching, TanhStretching).
template <class Stretching = UniformStretching>
class ChannelGrid {
  static_assert(GridStretching<Stretching>,
                "lesdem::grid::ChannelGrid<Stretching>: Stretching must model GridStretching "
                "(see lesdem/grid/stretching/grid_stretching.hpp)");

 public:
  using stretching_type = Stretching;  ///< the wall-normal stretching policy
  static constexpr double min_length = 1e-6;  ///< smallest lx, ly, lz accepted, m
  static constexpr double max_length = 1e6;   ///< largest lx, ly, lz accepted, m

  /// \param lx, ly, lz domain lengths in m, in [min_length, max_length]; ly = 2 delta, the
  ///        wall distance
  /// \param nx, nz cells in the periodic directions (>= 1)
  /// \param ny cells between the walls (>= 4); (nx + 2) (ny + 3) (nz + 2) <= 2^31 - 1
  /// \param s wall-normal stretching (default-constructed by default)
  ChannelGrid(double lx, double ly, double lz, int nx, int ny, int nz, Stretching s = {})
      : lx_(lx), ly_(ly), lz_(lz), nx_(nx), ny_(ny), nz_(nz), stretching_(s) {
    // A micrometre to a thousand kilometres: cell volumes and the bulk average (products of
    // three lengths) stay far from underflow and overflow.
    require_in_range("ChannelGrid.lx", lx, min_length, max_length);
    require_in_range("ChannelGrid.ly", ly, min_length, max_length);
    require_in_range("ChannelGrid.lz", lz, min_length, max_length);
    require_at_least("ChannelGrid.nx", nx, 1);
    require_at_least("ChannelGrid.ny", ny, 4);
    require_at_least("ChannelGrid.nz", nz, 1);
    // The fields index their points, ghosts included, with int: the count is bounded before
    // anything is allocated (the largest of nx, ny, nz is named).
    const double points = (nx + 2.0) * (ny + 3.0) * (nz + 2.0);
    if (points > static_cast<double>(std::numeric_limits<int>::max())) {
      const char* axis = nx >= ny && nx >= nz ? "ChannelGrid.nx" : (ny >= nz ? "ChannelGrid.ny" : "ChannelGrid.nz");
      throw Error(axis, std::to_string(std::max({nx, ny, nz})),
                  "(nx + 2) (ny + 3) (nz + 2) <= 2^31 - 1 points (int indexing of the fields), given " +
                      std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz));
    }
    yf_ = stretching_.faces(ny, ly);
    if (static_cast<int>(yf_.size()) != ny + 1)
      throw Error("ChannelGrid stretching face count", std::to_string(yf_.size()), "ny + 1");
    detail::require_monotone_faces(yf_, "ChannelGrid");
    yc_.resize(static_cast<std::size_t>(ny));
    dy_.resize(static_cast<std::size_t>(ny));
    for (int j = 0; j < ny; ++j) {
      yc_[j] = 0.5 * (yf_[j] + yf_[j + 1]);
      dy_[j] = yf_[j + 1] - yf_[j];
    }
    dyc_.resize(static_cast<std::size_t>(ny) + 1);
    dyc_[0] = dy_[0];  // wall: distance to the mirror ghost centre at -yc(0)
    for (int j = 1; j < ny; ++j) dyc_[j] = yc_[j] - yc_[j - 1];
    dyc_[ny] = dy_[ny - 1];
  }

  double lx() const { return lx_; }  ///< streamwise length, m
  double ly() const { return ly_; }  ///< wall distance 2 delta, m
  double lz() const { return lz_; }  ///< spanwise length, m
  double half_height() const { return 0.5 * ly_; }  ///< delta, m
  int nx() const { return nx_; }  ///< streamwise cells
  int ny() const { return ny_; }  ///< wall-normal cells
  int nz() const { return nz_; }  ///< spanwise cells
  long long cells() const { return static_cast<long long>(nx_) * ny_ * nz_; }  ///< nx ny nz
  double dx() const { return lx_ / nx_; }  ///< streamwise cell size, m
  double dz() const { return lz_ / nz_; }  ///< spanwise cell size, m
  /// Face coordinate, j = 0..ny; yf(0) = 0, yf(ny) = ly.
  double yf(int j) const { return yf_[static_cast<std::size_t>(j)]; }
  /// Cell-centre coordinate, j = 0..ny-1.
  double yc(int j) const { return yc_[static_cast<std::size_t>(j)]; }
  /// Cell height yf(j+1) - yf(j), j = 0..ny-1.
  double dy(int j) const { return dy_[static_cast<std::size_t>(j)]; }
  /// Distance between the centres either side of face j, j = 0..ny; at the walls
  /// (j = 0, ny) the distance to the mirrored ghost centre, i.e. dy of the wall cell.
  double dyc(int j) const { return dyc_[static_cast<std::size_t>(j)]; }
  /// Distance from the centre of cell j to the nearest wall, m.
  double wall_distance(int j) const { return std::min(yc(j), ly_ - yc(j)); }
  /// Index of the cell containing y (clamped to [0, ny-1] outside the walls).
  int locate_y(double y) const {
    if (!(y > 0.0)) return 0;
    if (y >= ly_) return ny_ - 1;
    const auto it = std::upper_bound(yf_.begin(), yf_.end(), y);
    return std::clamp(static_cast<int>(it - yf_.begin()) - 1, 0, ny_ - 1);
  }
  const std::vector<double>& y_faces() const { return yf_; }    ///< all yf(j), j = 0..ny, m
  const std::vector<double>& y_centres() const { return yc_; }  ///< all yc(j), j = 0..ny-1, m
  const Stretching& stretching() const { return stretching_; }  ///< the stretching policy

 private:
  double lx_, ly_, lz_;
  int nx_, ny_, nz_;
  Stretching stretching_;
  std::vector<double> yf_, yc_, dy_, dyc_;
};

}  // namespace lesdem::grid
