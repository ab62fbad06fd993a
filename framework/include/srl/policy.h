// A trained policy outside the framework: loads the policy.json that `safe-rl-bench export`
// writes (format "safe-rl-bench policy 1", docs/using-a-trained-policy.md) and computes its actions.
// Header-only, standard C++20 alone. The host's own deterministic evaluation (`eval --mode
// mean`, the periodic Eval/* columns) runs this same code, so the actions agree bit for bit
// with the host's given the same C library (tanh); every multiply-add is an explicit
// std::fma, so no compiler flag changes a result.
#ifndef SRL_POLICY_H_
#define SRL_POLICY_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "srl/policy_json.h"

namespace srl::exported {

inline constexpr std::string_view kPolicyFormat = "safe-rl-bench policy 1";

// One dense layer: z = W x + b, W of out rows by in columns, row-major.
struct Layer {
  int in = 0, out = 0;
  std::vector<float> weight;
  std::vector<float> bias;
};

enum class ActionSpace { kBox, kDiscrete };

struct Policy {
  // Observation: obs_size raw values, normalized as clamp((x - mean) / scale, -clip, clip)
  // (x - mean where scale is 0) when `normalize`, else passed on as they are.
  int obs_size = 0;
  bool normalize = false;
  std::vector<double> obs_mean, obs_scale;
  double obs_clip = 0.0;
  // Network: tanh after every layer but the last; outputs are the Gaussian's means (box)
  // or the logits (discrete).
  std::vector<Layer> layers;
  // Action: box of action_size dimensions with bounds and the Gaussian's log-std, or
  // discrete with action_size choices.
  ActionSpace space = ActionSpace::kBox;
  int action_size = 0;
  std::vector<double> action_low, action_high;
  std::vector<float> log_std;

  // Values per action: the dimension (box) or 1 (the index of the choice).
  int action_dim() const { return space == ActionSpace::kBox ? action_size : 1; }
  int output_size() const { return layers.empty() ? 0 : layers.back().out; }

  // The network's input for raw observation `obs` (obs_size values).
  void Input(const double* obs, float* input) const {
    for (int i = 0; i < obs_size; ++i) {
      double x = obs[i];
      if (normalize) {
        const double centred = x - obs_mean[i];
        x = std::clamp(obs_scale[i] > 0.0 ? centred / obs_scale[i] : centred, -obs_clip, obs_clip);
      }
      input[i] = static_cast<float>(x);
    }
  }

  // The network's outputs (output_size values) for raw observation `obs`.
  void Outputs(const double* obs, float* outputs) const {
    std::vector<float> x(static_cast<size_t>(obs_size)), z;
    Input(obs, x.data());
    for (size_t l = 0; l < layers.size(); ++l) {
      const Layer& layer = layers[l];
      z.assign(static_cast<size_t>(layer.out), 0.0f);
      for (int i = 0; i < layer.out; ++i) {
        const float* row = layer.weight.data() + static_cast<size_t>(i) * static_cast<size_t>(layer.in);
        float sum = 0.0f;
        for (int j = 0; j < layer.in; ++j) sum = std::fma(row[j], x[static_cast<size_t>(j)], sum);
        z[static_cast<size_t>(i)] = sum + layer.bias[static_cast<size_t>(i)];
        if (l + 1 < layers.size()) z[static_cast<size_t>(i)] = std::tanh(z[static_cast<size_t>(i)]);
      }
      x.swap(z);
    }
    std::copy(x.begin(), x.end(), outputs);
  }

  // The deterministic action for raw observation `obs`: box, the mean clipped to the bounds
  // (action_size values); discrete, the index of the largest logit, the first of ties (one value).
  void Act(const double* obs, double* action) const {
    std::vector<float> out(static_cast<size_t>(output_size()));
    Outputs(obs, out.data());
    if (space == ActionSpace::kDiscrete) {
      action[0] = static_cast<double>(std::max_element(out.begin(), out.end()) - out.begin());
      return;
    }
    for (int d = 0; d < action_size; ++d) {
      action[d] = std::clamp(static_cast<double>(out[static_cast<size_t>(d)]), action_low[static_cast<size_t>(d)],
                             action_high[static_cast<size_t>(d)]);
    }
  }
};

namespace detail {

[[noreturn]] inline void Refuse(const std::string& what) { throw std::runtime_error("policy.json: " + what); }

inline const policy_json::Value& Member(const policy_json::Value& object, std::string_view key,
                                        policy_json::Value::Type type, const std::string& where) {
  const policy_json::Value* v = object.Find(key);
  if (v == nullptr) Refuse(where + std::string(key) + " is missing");
  if (v->type != type) Refuse(where + std::string(key) + " has the wrong type");
  return *v;
}

inline int Count(const policy_json::Value& object, std::string_view key, const std::string& where) {
  const double n = Member(object, key, policy_json::Value::Type::kNumber, where).number;
  if (!(n >= 1 && n <= 1e7) || n != std::floor(n)) Refuse(where + std::string(key) + " is not a positive integer");
  return static_cast<int>(n);
}

// The numbers of array `list`, which must hold `size` of them.
template <typename T>
std::vector<T> NumberList(const policy_json::Value& list, size_t size, const std::string& what) {
  if (list.type != policy_json::Value::Type::kArray) Refuse(what + " is not an array");
  if (list.array.size() != size) {
    Refuse(what + " has " + std::to_string(list.array.size()) + " values, not " + std::to_string(size));
  }
  std::vector<T> out;
  out.reserve(size);
  for (const policy_json::Value& v : list.array) {
    if (v.type != policy_json::Value::Type::kNumber) Refuse(what + " holds a non-number");
    out.push_back(static_cast<T>(v.number));
  }
  return out;
}

template <typename T>
std::vector<T> Numbers(const policy_json::Value& object, std::string_view key, size_t size, const std::string& where) {
  return NumberList<T>(Member(object, key, policy_json::Value::Type::kArray, where), size, where + std::string(key));
}

inline Layer ReadLayer(const policy_json::Value& v, int in, const std::string& where) {
  if (v.type != policy_json::Value::Type::kObject) Refuse(where + " is not an object");
  Layer layer;
  layer.in = in;
  const policy_json::Value& rows = Member(v, "weight", policy_json::Value::Type::kArray, where + ".");
  if (rows.array.empty()) Refuse(where + ".weight has no rows");
  layer.out = static_cast<int>(rows.array.size());
  layer.weight.reserve(static_cast<size_t>(layer.out) * static_cast<size_t>(in));
  for (size_t i = 0; i < rows.array.size(); ++i) {
    const std::vector<float> row =
        NumberList<float>(rows.array[i], static_cast<size_t>(in), where + ".weight[" + std::to_string(i) + "]");
    layer.weight.insert(layer.weight.end(), row.begin(), row.end());
  }
  layer.bias = Numbers<float>(v, "bias", static_cast<size_t>(layer.out), where + ".");
  return layer;
}

}  // namespace detail

// Reads a policy.json document; throws std::runtime_error naming the first problem.
inline Policy FromJson(std::string_view text) {
  using Type = policy_json::Value::Type;
  const policy_json::Value doc = policy_json::Parse(text);
  if (doc.type != Type::kObject) detail::Refuse("the document is not an object");
  const std::string format = detail::Member(doc, "format", Type::kString, "").string;
  if (format != kPolicyFormat) {
    detail::Refuse("format '" + format + "'; this reader reads '" + std::string(kPolicyFormat) + "'");
  }
  Policy p;
  const policy_json::Value& obs = detail::Member(doc, "observation", Type::kObject, "");
  p.obs_size = detail::Count(obs, "size", "observation.");
  p.normalize = detail::Member(obs, "normalize", Type::kBool, "observation.").boolean;
  if (p.normalize) {
    p.obs_mean = detail::Numbers<double>(obs, "mean", static_cast<size_t>(p.obs_size), "observation.");
    p.obs_scale = detail::Numbers<double>(obs, "scale", static_cast<size_t>(p.obs_size), "observation.");
    p.obs_clip = detail::Member(obs, "clip", Type::kNumber, "observation.").number;
  }

  const policy_json::Value& action = detail::Member(doc, "action", Type::kObject, "");
  const std::string space = detail::Member(action, "space", Type::kString, "action.").string;
  if (space != "box" && space != "discrete") detail::Refuse("action.space '" + space + "' is not box or discrete");
  p.space = space == "box" ? ActionSpace::kBox : ActionSpace::kDiscrete;
  p.action_size = detail::Count(action, "size", "action.");
  if (p.space == ActionSpace::kBox) {
    const size_t n = static_cast<size_t>(p.action_size);
    p.action_low = detail::Numbers<double>(action, "low", n, "action.");
    p.action_high = detail::Numbers<double>(action, "high", n, "action.");
    p.log_std = detail::Numbers<float>(action, "log_std", n, "action.");
  }

  const policy_json::Value& network = detail::Member(doc, "network", Type::kObject, "");
  const std::string activation = detail::Member(network, "activation", Type::kString, "network.").string;
  if (activation != "tanh") detail::Refuse("network.activation '" + activation + "' is not tanh");
  const policy_json::Value& layers = detail::Member(network, "layers", Type::kArray, "network.");
  if (layers.array.empty()) detail::Refuse("network.layers is empty");
  int in = p.obs_size;
  for (size_t l = 0; l < layers.array.size(); ++l) {
    p.layers.push_back(detail::ReadLayer(layers.array[l], in, "network.layers[" + std::to_string(l) + "]"));
    in = p.layers.back().out;
  }
  // one output per dimension (the means) or per choice (the logits)
  if (p.output_size() != p.action_size) {
    detail::Refuse("the last layer has " + std::to_string(p.output_size()) + " outputs for an action of size " +
                   std::to_string(p.action_size));
  }
  return p;
}

// Reads policy.json from `path`; throws std::runtime_error naming the file and the problem.
inline Policy Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return FromJson(text.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

}  // namespace srl::exported

#endif  // SRL_POLICY_H_
