/// @file mpo.hpp
/// The MPO layer: config, duals, E-step, Retrace, Learner.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/mpo/config.hpp"
#include "hympo/mpo/duals.hpp"
#include "hympo/mpo/estep.hpp"
#include "hympo/mpo/learner.hpp"
#include "hympo/mpo/retrace.hpp"
