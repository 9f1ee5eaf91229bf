// A scene rebound with a force it already has: the Forces list names the duplicate.
#include "lesdem/presets.hpp"
namespace cp = lesdem::coupling;
lesdem::presets::PaperCoupling::with_force<cp::force::AddedMass> coupling;
