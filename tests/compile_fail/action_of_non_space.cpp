// expect: ActionSpace
// SPDX-License-Identifier: Apache-2.0
#include <hympo/spaces/spaces.hpp>
struct NotASpace {};
#ifdef HYMPO_SHOULD_FAIL_TO_BUILD
using A = hympo::Action<NotASpace>;
#else
using A = hympo::Action<hympo::Continuous<1> >;
#endif
int main() { return A::continuous_dims; }
