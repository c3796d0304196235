// expect: HybridSpace<>: give at least one part
// SPDX-License-Identifier: Apache-2.0
#include <hympo/spaces/spaces.hpp>
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
using Space = hympo::HybridSpace<>;
#else
using Space = hympo::HybridSpace<hympo::Categorical<2> >;
#endif
int main() { return Space::discrete_dims; }
