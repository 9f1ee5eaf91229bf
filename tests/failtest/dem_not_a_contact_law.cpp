// dem::System with a type that is not a contact law: the library's message, not a template dump.
#include "lesdem/dem/system.hpp"
struct NotALaw {};
lesdem::dem::System<NotALaw> s{NotALaw{}};
