// An algorithm whose step size grows with a counter it does not save: after SaveState and
// LoadState it continues differently, which the conformance check must report.
#include <numeric>
#include <vector>

#include "srl/sdk/algorithm.h"

namespace {

class ForgetfulAlgo : public srl::sdk::Algorithm {
 public:
  explicit ForgetfulAlgo(const nlohmann::json&) {}

  nlohmann::json Update(const srl_batch& batch, const srl::sdk::PolicyService& policy) override {
    const int64_t n = batch.num_samples;
    std::vector<int64_t> all(n);
    std::iota(all.begin(), all.end(), int64_t{0});
    ++updates_;
    std::vector<double> dlogp(n);
    for (int64_t i = 0; i < n; ++i) dlogp[i] = -batch.advantages[i] * static_cast<double>(updates_) / double(n);
    policy.OptimizerStep(policy.Backward(all, dlogp, {}));
    return {{"updates", updates_}};
  }
  nlohmann::json SaveState() const override { return nlohmann::json::object(); }  // the defect: no counter
  void LoadState(const nlohmann::json& s) override {
    if (!s.is_object()) throw srl::sdk::Error(SRL_ERR_INVALID_ARGUMENT, "not a state");
  }

 private:
  int64_t updates_ = 0;
};

}  // namespace

SRL_ALGORITHM_PLUGIN(ForgetfulAlgo, "forgetful_algo", "1.0.0", "test: an algorithm that does not save its state",
                     "a policy-gradient step that grows with an unsaved counter", "{}")
