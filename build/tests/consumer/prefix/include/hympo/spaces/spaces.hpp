/// @file spaces.hpp
/// Compile-time action spaces: Continuous<N>, Categorical<K>, HybridSpace<Parts...>, Action, ActionBatch.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/spaces/action.hpp"
#include "hympo/spaces/categorical.hpp"
#include "hympo/spaces/concepts.hpp"
#include "hympo/spaces/continuous.hpp"
#include "hympo/spaces/hybrid.hpp"
