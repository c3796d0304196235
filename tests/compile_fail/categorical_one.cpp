// expect: Categorical<K>: K must be at least 2
// SPDX-License-Identifier: Apache-2.0
#include <hympo/spaces/spaces.hpp>
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
constexpr int k = 1;
#else
constexpr int k = 2;
#endif
int main() { return hympo::Categorical<k>::logits_dims == k ? 0 : 1; }
