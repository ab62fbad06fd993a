// PPO: the clipped surrogate on the reward advantage only (the unconstrained baseline),
// minibatch epochs with early stopping on the batch-mean KL.
#include <memory>

#include "srl/sdk/algorithm.h"
#include "srl/sdk/clipped_surrogate.h"
#include "srl/sdk/schema.h"

namespace srl::ppo {
namespace {

const std::string kSchema = sdk::JoinSchemas({sdk::kClipSchema, sdk::kEpochSchema, sdk::kTargetKlSchema});

class Ppo : public sdk::Algorithm {
 public:
  explicit Ppo(const nlohmann::json& c) : clip_(c.at("clip")), epochs_(sdk::EpochSettingsFrom(c)) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    return sdk::ClippedSurrogateEpochs(policy, batch, {batch.advantages, size_t(batch.num_samples)}, clip_, epochs_);
  }

 private:
  double clip_;
  sdk::EpochSettings epochs_;
};

}  // namespace
}  // namespace srl::ppo

SRL_ALGORITHM_PLUGIN(srl::ppo::Ppo, "ppo", "1.0.0", "Proximal Policy Optimization (clipped)",
                     "PPO with the clipped surrogate; ignores cost (unconstrained baseline)", srl::ppo::kSchema)
