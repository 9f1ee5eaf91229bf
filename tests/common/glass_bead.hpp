// SPDX-License-Identifier: MIT
// The paper's glass bead (d = 0.5 mm, 2500 kg/m3), shared by the DEM tests: one definition,
// so that the area's test files also compile together as one unity translation unit.
#pragma once

namespace lesdem::test {
inline constexpr double kRadius = 0.25e-3;  ///< m
inline constexpr double kDensity = 2500.0;  ///< kg/m3
}  // namespace lesdem::test
