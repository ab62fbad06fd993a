// libFuzzer target for the settings a user writes: the text parsed strictly as a --config
// or spec file, resolved against the host's schema and typed, expanded as a grid spec and
// parsed as a tune spec, and read as a plugin's configuration schema; and read as an
// exported policy.json by srl/policy.h, whose own JSON reader faces downloaded files. Every
// input must end in a value or an srl::host::Error (std::runtime_error from srl/policy.h)
// naming the problem, never in a crash, undefined behaviour or another exception.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/experiment/grid_spec.h"
#include "framework/experiment/tune_spec.h"
#include "framework/host/config_schema.h"
#include "framework/host/error.h"
#include "framework/host/host_config.h"
#include "framework/host/json_file.h"
#include "srl/policy.h"

using srl::host::Error;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    srl::host::ParseSchema(text.c_str(), "plugin 'fuzz'");
  } catch (const Error&) {
  }
  try {
    const srl::exported::Policy policy = srl::exported::FromJson(text);
    std::vector<double> obs(static_cast<size_t>(policy.obs_size), 0.5),
        action(static_cast<size_t>(policy.action_dim()));
    policy.Act(obs.data(), action.data());
  } catch (const std::runtime_error&) {
  }
  nlohmann::json doc;
  try {
    doc = srl::host::ParseJsonStrictly(text, "fuzz input");
  } catch (const Error&) {
    return 0;
  }
  try {
    const nlohmann::json host = srl::host::ResolveConfig(srl::host::HostSchema(), doc, "host");
    srl::host::HostConfig::FromJson(host, 25.0, 0.99);
  } catch (const Error&) {
  }
  try {
    for (const srl::experiment::GridRun& run : srl::experiment::ExpandGrid(doc, "/fuzz"))
      srl::experiment::GridRunUserConfig(run);
  } catch (const Error&) {
  }
  try {
    const srl::experiment::TuneSpec spec = srl::experiment::ParseTuneSpec(doc, "/fuzz");
    std::vector<double> point;
    for (const srl::experiment::TuneParameter& p : spec.parameters) point.push_back(p.init);
    srl::experiment::TunePointRuns(spec, point);
  } catch (const Error&) {
  }
  return 0;
}
