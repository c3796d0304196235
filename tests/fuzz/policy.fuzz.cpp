// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: PolicyRunner::from_bytes on arbitrary bytes must either load (and then
// act) or throw a hympo::Error.
#include "../support/toy_envs.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = fuzz::file_of(data, size, hympo::io::Kind::policy);
  try {
    auto runner = hympo::PolicyRunner<toy::PointMass::action_space>::from_bytes(file, "fuzz");
    const hympo::VectorX obs = hympo::VectorX::Zero(runner.observation_dims());
    (void)runner.act(obs);
  } catch (const hympo::Error&) {
  }
  return 0;
}
