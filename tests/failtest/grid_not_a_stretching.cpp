// ChannelGrid with a stretching slot that is not a stretching.
#include "lesdem/grid/channel_grid.hpp"
struct NotAStretching {};
template class lesdem::grid::ChannelGrid<NotAStretching>;
