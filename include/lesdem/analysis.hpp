// SPDX-License-Identifier: MIT
// Umbrella for lesdem/analysis: bed height maps and radial profiles, bed-load flux and laws, dune geometry and
// tracking, plane fluxes, grain tracks, resultant forces by grain id, the displacement of a frozen bed, Reynolds
// stresses at stations, and the statistics (fits, kernel densities, histograms) they use.
#pragma once
#include "lesdem/analysis/bed_height_map.hpp"
#include "lesdem/analysis/bed_load.hpp"
#include "lesdem/analysis/dune_geometry.hpp"
#include "lesdem/analysis/dune_tracker.hpp"
#include "lesdem/analysis/grain_displacement.hpp"
#include "lesdem/analysis/grain_tracks.hpp"
#include "lesdem/analysis/plane_flux_counter.hpp"
#include "lesdem/analysis/radial_profile.hpp"
#include "lesdem/analysis/resultant_forces.hpp"
#include "lesdem/analysis/station_stresses.hpp"
#include "lesdem/analysis/statistics.hpp"
