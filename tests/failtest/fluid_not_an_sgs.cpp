// ChannelFlow with a subgrid slot that is not a subgrid model.
#include "lesdem/fluid/channel_flow.hpp"
#include "lesdem/grid/channel_grid.hpp"
using Grid = lesdem::grid::ChannelGrid<lesdem::grid::UniformStretching>;
template class lesdem::fluid::ChannelFlow<Grid, double>;
