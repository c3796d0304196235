/// @file distributions.hpp
/// Batched Gaussian, categorical and hybrid policy distributions.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/distributions/categorical.hpp"
#include "hympo/distributions/gaussian.hpp"
#include "hympo/distributions/hybrid.hpp"
