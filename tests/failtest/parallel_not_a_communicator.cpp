// SPDX-License-Identifier: MIT
// Must not compile: a slab is asked of an int, not a communicator.
#include "lesdem/fluid/z_slab.hpp"

int main() { return lesdem::fluid::z_slab(8, 3).nz; }
