/// @file nn.hpp
/// Neural-network building blocks: Linear, LayerNorm, Tanh, Elu, Mlp, Adam, flat parameters, gemm.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "hympo/nn/activations.hpp"
#include "hympo/nn/adam.hpp"
#include "hympo/nn/gemm.hpp"
#include "hympo/nn/layer_norm.hpp"
#include "hympo/nn/linear.hpp"
#include "hympo/nn/mlp.hpp"
#include "hympo/nn/parameters.hpp"
