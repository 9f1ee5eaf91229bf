// SPDX-License-Identifier: MIT
// Umbrella for lesdem/fluid: the channel-flow LES (fields, operators, pressure solver,
// SGS models, forcing, time scheme, statistics).
#pragma once
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/fluid/column_set.hpp"
#include "lesdem/fluid/equations/incompressible.hpp"
#include "lesdem/fluid/equations/volume_averaged.hpp"
#include "lesdem/fluid/field.hpp"
#include "lesdem/fluid/forcing/constant_flow_rate.hpp"
#include "lesdem/fluid/forcing/constant_pressure_gradient.hpp"
#include "lesdem/fluid/halo.hpp"
#include "lesdem/fluid/operators.hpp"
#include "lesdem/fluid/poisson/fft_tridiagonal.hpp"
#include "lesdem/fluid/slab_halo.hpp"
#include "lesdem/fluid/sgs/none.hpp"
#include "lesdem/fluid/sgs/smagorinsky.hpp"
#include "lesdem/fluid/sgs/wale.hpp"
#include "lesdem/fluid/statistics.hpp"
#include "lesdem/fluid/time/low_storage_rk3.hpp"
#include "lesdem/fluid/z_slab.hpp"
#include "lesdem/grid.hpp"
