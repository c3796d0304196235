/// @file mpo.hpp
/// The MPO layer (namespace hympo::mpo; Learner, UpdateStats, MpoConfig and retrace_targets are
/// also hympo::): config, duals, E-step, M-step, Retrace, Learner.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/mpo/config.hpp"
#include "hympo/mpo/duals.hpp"
#include "hympo/mpo/estep.hpp"
#include "hympo/mpo/learner.hpp"
#include "hympo/mpo/mstep.hpp"
#include "hympo/mpo/retrace.hpp"
#include "hympo/mpo/stats.hpp"
#include "hympo/mpo/synthetic.hpp"
