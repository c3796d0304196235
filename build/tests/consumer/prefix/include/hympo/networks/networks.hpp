/// @file networks.hpp
/// The policy and Q networks of Hybrid MPO.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/networks/policy_network.hpp"
#include "hympo/networks/q_network.hpp"
