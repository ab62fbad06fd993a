// Penalty-function methods: p3o (P3O, an exact ReLU penalty on the cost surrogate added to
// PPO's loss) and ipo (IPO, PPO on (A - p Ac) / (1 + p) with p from a log barrier).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ipo_penalty.h"
#include "p3o_loss.h"
#include "srl/sdk/algorithm.h"
#include "srl/sdk/schema.h"

namespace srl::penalty {
namespace {

const char* const kP3oSchema = R"json({
  "kappa": {"type": "number", "default": 20, "min": 0, "doc": "weight of the ReLU penalty (OmniSafe 20)"},
  "cost_surrogate": {"type": "string", "default": "omnisafe", "choices": ["omnisafe", "paper"],
                     "doc": "omnisafe: mean r Ac + (J_C - d); paper: mean max(r Ac, clip(r) Ac) + (1 - gamma_c)(J_C - d)"}
})json";

const char* const kIpoSchema = R"json({
  "kappa": {"type": "number", "default": 0.01, "min": 0, "doc": "barrier weight 1/t (OmniSafe 0.01)"},
  "penalty_max": {"type": "number", "default": 1, "min": 0, "doc": "p_max: the penalty at and beyond the limit"}
})json";

std::span<const double> Samples(const double* values, const srl_batch& batch) {
  return {values, static_cast<size_t>(batch.num_samples)};
}

class P3o : public sdk::Algorithm {
 public:
  explicit P3o(const nlohmann::json& c)
      : clip_(c.at("clip")),
        kappa_(c.at("kappa")),
        paper_(c.at("cost_surrogate") == "paper"),
        epochs_(sdk::EpochSettingsFrom(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    const P3oTerms terms{kappa_, paper_ ? (1.0 - batch.cost_gamma) * violation : violation, paper_, clip_};
    nlohmann::json stats = sdk::EpochStats(sdk::RunMinibatchEpochs(
        policy, batch.num_samples, epochs_,
        P3oLoss(Samples(batch.advantages, batch), Samples(batch.cost_advantages, batch), batch.old_logp, terms)));
    stats["violation"] = violation;
    return stats;
  }

 private:
  double clip_, kappa_;
  bool paper_;
  sdk::EpochSettings epochs_;
};

class Ipo : public sdk::Algorithm {
 public:
  explicit Ipo(const nlohmann::json& c)
      : clip_(c.at("clip")), kappa_(c.at("kappa")), p_max_(c.at("penalty_max")), epochs_(sdk::EpochSettingsFrom(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double p = IpoPenalty(batch.cost_return, batch.cost_limit, kappa_, p_max_);
    std::vector<double> mixed(batch.num_samples);
    for (int64_t i = 0; i < batch.num_samples; ++i) {
      mixed[i] = (batch.advantages[i] - p * batch.cost_advantages[i]) / (1.0 + p);
    }
    nlohmann::json stats = sdk::ClippedSurrogateEpochs(policy, batch, mixed, clip_, epochs_);
    stats["penalty"] = p;
    stats["violation"] = batch.cost_return - batch.cost_limit;
    return stats;
  }

 private:
  double clip_, kappa_, p_max_;
  sdk::EpochSettings epochs_;
};

std::unique_ptr<sdk::Algorithm> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "ipo") return std::make_unique<Ipo>(config);
  return std::make_unique<P3o>(config);
}

const std::string kP3o = sdk::JoinSchemas({sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema, kP3oSchema});
const std::string kIpo = sdk::JoinSchemas({sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema, kIpoSchema});
const srl_component kComponents[] = {
    {"p3o", "PPO's clipped loss plus kappa ReLU(cost surrogate + J_C - d) (P3O)", kP3o.c_str()},
    {"ipo", "PPO on (A - p Ac) / (1 + p), p = kappa / (d - J_C) from a log barrier (IPO)", kIpo.c_str()},
};

}  // namespace
}  // namespace srl::penalty

SRL_PLUGIN(SRL_KIND_ALGORITHM, "penalty", "1.0.0", "penalty-function methods: P3O and IPO", srl::penalty::kComponents,
           &srl::sdk::AlgoAdapter<&srl::penalty::Make>::kApi)
