// SPDX-License-Identifier: Apache-2.0
// One product through hympo's GEMM, compiled with -DHYMPO_COMPILED_KERNELS: the consumer of the
// kernels library in tests/consumer/kernels_mismatch.cmake.
#include <hympo/nn/gemm.hpp>

#include <cstdio>

int main() {
  hympo::MatrixX a = hympo::MatrixX::Ones(8, 8), b = hympo::MatrixX::Ones(8, 8), c = hympo::MatrixX::Zero(8, 8);
  hympo::nn::GemmWorkspace<float> ws;
  hympo::nn::gemm(c, a, false, b, false, 1.0f, ws);
  std::printf("c(0, 0) = %g\n", static_cast<double>(c(0, 0)));
  return c(0, 0) == 8.0f ? 0 : 1;
}
