// expect: every part must be Continuous<N>, Categorical<K> or a HybridSpace
// SPDX-License-Identifier: Apache-2.0
#include <hympo/spaces/spaces.hpp>
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
using Space = hympo::HybridSpace<hympo::Continuous<2>, int>;
#else
using Space = hympo::HybridSpace<hympo::Continuous<2>, hympo::HybridSpace<hympo::Categorical<3> > >;
#endif
int main() { return Space::continuous_dims + Space::discrete_dims; }
