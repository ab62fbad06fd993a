#include "export_command.h"

#include <cstdio>

#include "framework/host/checkpoint.h"
#include "framework/host/policy_export.h"
#include "framework/host/run_directory.h"
#include "framework/host/trained_run.h"

#include "srl_commit.h"

namespace srl::app {

int RunExport(const std::string& run_dir, const std::string& checkpoint, const std::string& out,
              const host::PluginRegistry& registry) {
  host::RefuseRunFileAsOutput(out, run_dir, "--out");
  const host::TrainedRun run = host::OpenTrainedRun(registry, run_dir, checkpoint);
  const nlohmann::ordered_json source = {{"algo", run.recorded.algo.name},
                                         {"env", run.recorded.env.name},
                                         {"env_config", run.setup.env_config},
                                         {"seed", run.setup.config.seed},
                                         {"checkpoint", run.checkpoint_label},
                                         {"iteration", run.trainer->iteration()},
                                         {"run_host_commit", run.recorded.host_commit},
                                         {"exported_by", SRL_HOST_COMMIT}};
  const exported::Policy policy =
      host::ExportPolicy(run.trainer->policy(), run.trainer->normalizer(), run.setup.config, run.trainer->spec());
  host::WriteFileAtomically(out, host::PolicyDocument(policy, source).dump() + "\n");
  std::fprintf(stderr, "wrote %s: %s on %s, %s (iteration %lld)\n", out.c_str(), run.recorded.algo.name.c_str(),
               run.recorded.env.name.c_str(), run.checkpoint_label.c_str(),
               static_cast<long long>(run.trainer->iteration()));
  return 0;
}

}  // namespace srl::app
