// SPDX-License-Identifier: MIT
// Grid metrics in the form the staggered kernels read them: uniform dx, dz and per-row
// wall-normal arrays (cell heights, centre distances, their inverses), ghost rows included.
#pragma once
#include <vector>

namespace lesdem::fluid {

/// Metric arrays of a ChannelGrid. Row arrays are indexed j + 1 (ghost row j = -1 first).
struct Metrics {
  /// Cells in x, y, z.
  ///@{
  int nx = 0, ny = 0, nz = 0;
  ///@}
  /// Cell sizes dx, dz (m), their inverses (1/m) and the domain lengths (m).
  ///@{
  double dx = 0, dz = 0, idx = 0, idz = 0, lx = 0, ly = 0, lz = 0;
  ///@}
  std::vector<double> dy;    ///< dy(j), j = -1..ny (ghost rows mirror the wall cells)
  std::vector<double> dyc;   ///< dyc(j), face j, j = -1..ny+1 (dyc(0) = dy(0) at the wall)
  /// 1 / dy and 1 / dyc, 1/m, same indexing.
  ///@{
  std::vector<double> idy, idyc;
  ///@}
  std::vector<double> yc;    ///< centres j = -1..ny (ghost centres mirrored through the walls)

  /// Metrics of a ChannelGrid.
  template <class Grid>
  explicit Metrics(const Grid& g)
      : nx(g.nx()), ny(g.ny()), nz(g.nz()), dx(g.dx()), dz(g.dz()), idx(1.0 / g.dx()),
        idz(1.0 / g.dz()), lx(g.lx()), ly(g.ly()), lz(g.lz()) {
    dy.resize(ny + 2);
    yc.resize(ny + 2);
    for (int j = 0; j < ny; ++j) dy[j + 1] = g.dy(j), yc[j + 1] = g.yc(j);
    dy[0] = g.dy(0);
    dy[ny + 1] = g.dy(ny - 1);
    yc[0] = -g.yc(0);
    yc[ny + 1] = 2.0 * g.ly() - g.yc(ny - 1);
    dyc.resize(ny + 3);
    for (int j = 0; j <= ny; ++j) dyc[j + 1] = g.dyc(j);
    dyc[0] = dyc[1];
    dyc[ny + 2] = dyc[ny + 1];
    idy.resize(dy.size());
    idyc.resize(dyc.size());
    for (std::size_t j = 0; j < dy.size(); ++j) idy[j] = 1.0 / dy[j];
    for (std::size_t j = 0; j < dyc.size(); ++j) idyc[j] = 1.0 / dyc[j];
  }
  double dy_of(int j) const { return dy[j + 1]; }    ///< cell height of row j (-1..ny), m
  double dyc_of(int j) const { return dyc[j + 1]; }  ///< centre distance across face j (-1..ny+1), m
  double yc_of(int j) const { return yc[j + 1]; }    ///< centre of row j (-1..ny), m
};

}  // namespace lesdem::fluid
