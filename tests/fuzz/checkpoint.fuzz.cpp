// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: Agent::load_bytes on arbitrary bytes must either load or throw a
// hympo::Error; anything else (a crash, a sanitizer report, another exception) is a finding.
// Checkpoints whose configuration asks for a large replay are skipped: that memory is a
// legitimate request of the file (a 2e6-transition replay), not a parsing bug.
#include "../support/toy_envs.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = fuzz::file_of(data, size, hympo::io::Kind::checkpoint);
  using Agent = hympo::Agent<toy::PointMass>;
  try {
    // Peek at the configuration's replay size (the loader reads the same fields again).
    hympo::io::Reader r(hympo::io::unseal(file, hympo::io::Kind::checkpoint, "fuzz"), "fuzz");
    r.str("signature", 4096);
    r.get<std::uint32_t>("scalar");
    const hympo::EnvSpec spec = hympo::io::get_env_spec(r);
    const hympo::AgentConfig cfg = hympo::io::get_config(r);
    if (static_cast<double>(cfg.replay.capacity) * static_cast<double>(spec.observation_dims + 8) > 2e6) return 0;
  } catch (const hympo::Error&) {
    // not a loadable checkpoint: the loader must say so too
  }
  try {
    Agent a = Agent::load_bytes(file, "fuzz");
    (void)a.total_env_steps();
  } catch (const hympo::Error&) {
  }
  return 0;
}
