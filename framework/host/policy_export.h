// A run's policy in the self-contained form srl/policy.h runs (the host's deterministic
// evaluation, `export`), and the policy.json document that form is written as.
#ifndef SRL_HOST_POLICY_EXPORT_H_
#define SRL_HOST_POLICY_EXPORT_H_

#include <nlohmann/json.hpp>

#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "host_config.h"
#include "network_precision.h"
#include "srl/abi/srl_env.h"
#include "srl/policy.h"

namespace srl::host {

// The policy `policy` with the frozen observation statistics of `normalizer`, normalized as
// the run's settings `config` say, acting in the spaces of `spec`.
exported::Policy ExportPolicy(const Policy<NetScalar>& policy, const RunningNormalizer& normalizer,
                              const HostConfig& config, const srl_env_spec& spec);

// policy.json of `policy` (format exported::kPolicyFormat); `source` says where it came from
// and is written as it is.
nlohmann::ordered_json PolicyDocument(const exported::Policy& policy, const nlohmann::ordered_json& source);

}  // namespace srl::host

#endif  // SRL_HOST_POLICY_EXPORT_H_
