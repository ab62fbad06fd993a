// The memory a run's settings would need, checked before anything is allocated or written.
#ifndef SRL_HOST_MEMORY_ESTIMATE_H_
#define SRL_HOST_MEMORY_ESTIMATE_H_

#include "host_config.h"
#include "srl/abi/srl_env.h"

namespace srl::host {

// Throws Error when a batch of `config` on an environment of `spec`, and the networks,
// would need more than the 16 GiB a run may plan for (a rough upper estimate: every
// per-step array of the batch, and each network's parameters, gradient and two Adam
// moments, in both precisions).
void CheckMemoryNeeds(const HostConfig& config, const srl_env_spec& spec);

}  // namespace srl::host

#endif  // SRL_HOST_MEMORY_ESTIMATE_H_
