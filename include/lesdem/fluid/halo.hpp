// SPDX-License-Identifier: MIT
// Explicit ghost-layer steps: periodic images in x and z, and wall ghosts in y (no-slip
// mirror for u and w, v = 0 on the walls, zero normal gradient for cell-centred scalars).
// Kernels read ghosts; only these functions write them (an MPI halo exchange later).
#pragma once
#include "lesdem/core/parallel.hpp"
#include "lesdem/fluid/detail/loops.hpp"
#include "lesdem/fluid/field.hpp"

namespace lesdem::fluid {

/// Copies the periodic images into the x ghost layers (all j and k of f, ghost rows included).
inline void exchange_periodic_x(Field& f) {
  const int nx = f.nx(), ny = f.ny(), nz = f.nz();
  detail::loop("lesdem::fluid::halo_x", nz, static_cast<std::ptrdiff_t>(nx) * ny * nz, [&](std::ptrdiff_t kk) {
    const int k = static_cast<int>(kk);
    for (int j = -1; j <= ny; ++j) {
      f(-1, j, k) = f(nx - 1, j, k);
      f(nx, j, k) = f(0, j, k);
    }
  });
}

/// Copies periodic images into the x and z ghost layers (all j, ghost rows included).
inline void exchange_periodic(Field& f) {
  const int nx = f.nx(), ny = f.ny(), nz = f.nz();
  exchange_periodic_x(f);
  detail::loop("lesdem::fluid::halo_z", ny + 2, static_cast<std::ptrdiff_t>(nx) * ny * nz, [&](std::ptrdiff_t jj) {
    const int j = static_cast<int>(jj) - 1;
    for (int i = -1; i <= nx; ++i) {
      f(i, j, -1) = f(i, j, nz - 1);
      f(i, j, nz) = f(i, j, 0);
    }
  });
}

/// Wall ghosts (interior i, k): face_x / face_z no-slip mirror (ghost = -interior, so the
/// value interpolated to the wall is 0); face_y: v = 0 on both walls, ghost = mirror;
/// centre: zero wall-normal gradient.
inline void apply_wall_ghosts(Field& f) {
  const int nx = f.nx(), ny = f.ny(), nz = f.nz();
  const Staggering s = f.staggering();
  detail::loop("lesdem::fluid::halo_wall", nz, static_cast<std::ptrdiff_t>(nx) * ny * nz, [&](std::ptrdiff_t kk) {
    const int k = static_cast<int>(kk);
    for (int i = 0; i < nx; ++i) {
      switch (s) {
        case Staggering::face_x:
        case Staggering::face_z:
          f(i, -1, k) = -f(i, 0, k);
          f(i, ny, k) = -f(i, ny - 1, k);
          break;
        case Staggering::face_y:
          f(i, 0, k) = 0.0;
          f(i, ny - 1, k) = 0.0;
          f(i, -1, k) = -f(i, 1, k);
          f(i, ny, k) = -f(i, ny - 2, k);
          break;
        case Staggering::centre:
          f(i, -1, k) = f(i, 0, k);
          f(i, ny, k) = f(i, ny - 1, k);
          break;
      }
    }
  });
}

/// Wall ghosts then periodic images: every ghost of f is valid afterwards.
inline void update_ghosts(Field& f) {
  apply_wall_ghosts(f);
  exchange_periodic(f);
}

}  // namespace lesdem::fluid
