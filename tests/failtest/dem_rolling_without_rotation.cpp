// Rolling resistance on grains that cannot rotate is a contradiction caught at compile time.
#include "lesdem/dem/contact/hertz_mindlin.hpp"
#include "lesdem/dem/rolling/constant_torque.hpp"
#include "lesdem/dem/system.hpp"
namespace dem = lesdem::dem;
dem::System<dem::contact::HertzMindlin, dem::rolling::ConstantTorque, dem::rotation::None> s{dem::contact::HertzMindlin{}};
