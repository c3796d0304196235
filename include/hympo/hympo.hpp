/// @file hympo.hpp
/// The whole hympo core. Include this, or one layer's header (e.g. <hympo/spaces/spaces.hpp>).
/// Everything in a `detail` namespace is private and may change without notice.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/agent/agent.hpp"
#include "hympo/core/error.hpp"
#include "hympo/core/file.hpp"
#include "hympo/core/rng.hpp"
#include "hympo/core/serialize.hpp"
#include "hympo/core/types.hpp"
#include "hympo/distributions/distributions.hpp"
#include "hympo/env/env.hpp"
#include "hympo/hw/hw.hpp"
#include "hympo/io/policy.hpp"
#include "hympo/meta/meta.hpp"
#include "hympo/mpo/mpo.hpp"
#include "hympo/networks/networks.hpp"
#include "hympo/nn/nn.hpp"
#include "hympo/replay/replay.hpp"
#include "hympo/spaces/spaces.hpp"
#include "hympo/version.hpp"
