// expect: Continuous<N>: N must be at least 1
// SPDX-License-Identifier: Apache-2.0
#include <hympo/spaces/spaces.hpp>
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
constexpr int n = 0;
#else
constexpr int n = 3;
#endif
int main() { return hympo::Continuous<n>::continuous_dims == n ? 0 : 1; }
