#include "policy_export.h"

#include <algorithm>
#include <cmath>

namespace srl::host {

exported::Policy ExportPolicy(const Policy<NetScalar>& policy, const RunningNormalizer& normalizer,
                              const HostConfig& config, const srl_env_spec& spec) {
  exported::Policy p;
  p.obs_size = policy.obs_dim();
  p.normalize = config.normalize_obs;
  if (p.normalize) {
    // the divisor RunningNormalizer::Normalize uses, computed the same way
    const int64_t n = normalizer.count();
    const double denom = n > 1 ? static_cast<double>(n - 1) : 1.0;
    p.obs_mean = normalizer.mean();
    for (double m2 : normalizer.m2_state()) {
      p.obs_scale.push_back(std::max(n > 1 ? std::sqrt(m2 / denom) : 0.0, config.obs_std_floor));
    }
    p.obs_clip = config.obs_clip;
  }
  const std::vector<int>& sizes = policy.layer_sizes();
  const NetScalar* theta = policy.params().data();
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    exported::Layer layer;
    layer.in = sizes[l];
    layer.out = sizes[l + 1];
    // column-major W (out x in) to row-major
    for (int i = 0; i < layer.out; ++i) {
      for (int j = 0; j < layer.in; ++j) layer.weight.push_back(theta[static_cast<int64_t>(j) * layer.out + i]);
    }
    theta += static_cast<int64_t>(layer.in) * layer.out;
    layer.bias.assign(theta, theta + layer.out);
    theta += layer.out;
    p.layers.push_back(std::move(layer));
  }
  if (spec.action_kind == SRL_SPACE_BOX) {
    p.space = exported::ActionSpace::kBox;
    p.action_size = spec.action_dim;
    p.action_low.assign(spec.action_low, spec.action_low + spec.action_dim);
    p.action_high.assign(spec.action_high, spec.action_high + spec.action_dim);
    const NetVector log_std = policy.log_std();
    p.log_std.assign(log_std.data(), log_std.data() + log_std.size());
  } else {
    p.space = exported::ActionSpace::kDiscrete;
    p.action_size = spec.num_actions;
  }
  return p;
}

nlohmann::ordered_json PolicyDocument(const exported::Policy& p, const nlohmann::ordered_json& source) {
  nlohmann::ordered_json doc;
  doc["format"] = exported::kPolicyFormat;
  doc["source"] = source;
  nlohmann::ordered_json& obs = doc["observation"];
  obs["size"] = p.obs_size;
  obs["normalize"] = p.normalize;
  if (p.normalize) {
    obs["mean"] = p.obs_mean;
    obs["scale"] = p.obs_scale;
    obs["clip"] = p.obs_clip;
  }
  nlohmann::ordered_json& action = doc["action"];
  action["space"] = p.space == exported::ActionSpace::kBox ? "box" : "discrete";
  action["size"] = p.action_size;
  if (p.space == exported::ActionSpace::kBox) {
    action["low"] = p.action_low;
    action["high"] = p.action_high;
    action["log_std"] = p.log_std;
  }
  nlohmann::ordered_json& network = doc["network"];
  network["activation"] = "tanh";
  network["layers"] = nlohmann::ordered_json::array();
  for (const exported::Layer& layer : p.layers) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int i = 0; i < layer.out; ++i) {
      const auto row = layer.weight.begin() + static_cast<int64_t>(i) * layer.in;
      rows.push_back(std::vector<float>(row, row + layer.in));
    }
    network["layers"].push_back({{"weight", rows}, {"bias", layer.bias}});
  }
  return doc;
}

}  // namespace srl::host
