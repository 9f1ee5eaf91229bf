// SPDX-License-Identifier: MIT
// An independent discrete div(w grad p) at cell centres with zero wall flux, periodic in x
// and z, written out point by point (no solver code): the reference the pressure solvers'
// tests, serial and distributed, check their solutions against.
#pragma once
#include <vector>

#include "lesdem/fluid/field.hpp"

namespace lesdem::testing {

/// div(w grad p) at centre (i, j, k) of a whole-grid field p: w = wc[j] in x and z, wf[j]
/// across y-face j (both null: the Laplacian).
template <class Grid>
double reference_laplacian(const Grid& g, const fluid::Field& p, int i, int j, int k, const std::vector<double>* wc = nullptr,
                           const std::vector<double>* wf = nullptr) {
  const int nx = g.nx(), nz = g.nz(), ny = g.ny();
  auto P = [&](int a, int b, int c) { return p(((a % nx) + nx) % nx, b, ((c % nz) + nz) % nz); };
  const double w = wc ? (*wc)[j] : 1.0, wn = wf ? (*wf)[j + 1] : 1.0, ws = wf ? (*wf)[j] : 1.0;
  const double r = w * ((P(i + 1, j, k) - 2 * P(i, j, k) + P(i - 1, j, k)) / (g.dx() * g.dx()) +
                        (P(i, j, k + 1) - 2 * P(i, j, k) + P(i, j, k - 1)) / (g.dz() * g.dz()));
  const double fn = j < ny - 1 ? wn * (P(i, j + 1, k) - P(i, j, k)) / (g.yc(j + 1) - g.yc(j)) : 0.0;
  const double fs = j > 0 ? ws * (P(i, j, k) - P(i, j - 1, k)) / (g.yc(j) - g.yc(j - 1)) : 0.0;
  return r + (fn - fs) / g.dy(j);
}

}  // namespace lesdem::testing
