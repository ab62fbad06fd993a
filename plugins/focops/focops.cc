// FOCOPS: first-order constrained optimization in policy space. Once per iteration nu is
// moved by J_C - b and projected to [0, nu_max]; then minibatch epochs of the FOCOPS loss
// with early stopping when the batch-mean KL exceeds delta. Works for Gaussian and
// Categorical policies alike, since the loss only needs per-sample log-probs and KLs.
#include <memory>

#include "focops_loss.h"
#include "srl/sdk/algorithm.h"
#include "srl/sdk/lagrange_multiplier.h"
#include "srl/sdk/schema.h"

namespace srl::focops {
namespace {

constexpr const char* kFocopsSchema = R"json({
  "lambda": {"type": "number", "default": 1.5, "min": 1e-6, "doc": "temperature lambda of the optimal update"},
  "eta": {"type": "number", "default": 0.02, "min": 0, "doc": "samples with KL above eta are left out of the loss"},
  "delta": {"type": "number", "default": 0.02, "min": 0, "doc": "stop the epochs once the batch-mean KL exceeds delta"},
  "nu_init": {"type": "number", "default": 0, "min": 0, "doc": "initial cost multiplier nu"},
  "nu_lr": {"type": "number", "default": 0.01, "min": 0, "doc": "step size alpha_nu of the nu update"},
  "nu_max": {"type": "number", "default": 2, "min": 0, "doc": "nu is projected to [0, nu_max]"},
  "nu_rule": {"type": "string", "default": "sgd", "choices": ["sgd", "adam"],
              "doc": "sgd: nu += nu_lr (J_C - b) (paper); adam: Adam on nu (OmniSafe, with nu_init 0.001, nu_lr 0.035)"},
  "advantage": {"type": "string", "default": "focops", "choices": ["focops", "omnisafe"],
                "doc": "focops: A - nu Ac; omnisafe: (A - nu Ac) / (1 + nu)"}
})json";

const std::string kSchema = sdk::JoinSchemas({kFocopsSchema, sdk::kEpochSchema});

class Focops : public sdk::Algorithm {
 public:
  explicit Focops(const nlohmann::json& c)
      : lambda_(c.at("lambda")),
        eta_(c.at("eta")),
        omnisafe_(c.at("advantage") == "omnisafe"),
        epochs_(sdk::EpochSettingsFrom(c, "delta")),
        nu_(c.at("nu_rule"), c.at("nu_init"), c.at("nu_lr"), c.at("nu_max")) {}

  nlohmann::json Update(const srl_batch& batch, const sdk::PolicyService& policy) override {
    const double violation = batch.cost_return - batch.cost_limit;
    nu_.Update(violation);
    const FocopsLossSettings settings{lambda_, nu_.value(), eta_, omnisafe_};
    const sdk::EpochResult r =
        sdk::RunMinibatchEpochs(policy, batch.num_samples, epochs_,
                                FocopsLoss(batch.advantages, batch.cost_advantages, batch.old_logp, settings));
    return {{"nu", settings.nu},
            {"violation", violation},
            {"epochs", r.epochs_run},
            {"loss", r.mean_loss},
            {"grad_norm", r.mean_grad_norm}};
  }

  nlohmann::json SaveState() const override { return {{"nu", nu_.Save()}}; }
  void LoadState(const nlohmann::json& s) override { nu_.Load(s.at("nu")); }

 private:
  double lambda_, eta_;
  bool omnisafe_;
  sdk::EpochSettings epochs_;
  sdk::LagrangeMultiplier nu_;
};

}  // namespace
}  // namespace srl::focops

SRL_ALGORITHM_PLUGIN(srl::focops::Focops, "focops", "1.0.0", "First Order Constrained Optimization in Policy Space",
                     "FOCOPS (continuous and discrete actions): first-order update in policy space",
                     srl::focops::kSchema)
