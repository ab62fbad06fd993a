// A small host policy behind the real policy service, for testing update rules through
// exactly the calls a plugin makes.
#ifndef SRL_TESTS_ALGORITHMS_POLICY_FIXTURE_H_
#define SRL_TESTS_ALGORITHMS_POLICY_FIXTURE_H_

#include <vector>

#include "framework/host/policy_server.h"
#include "srl/sdk/policy_service.h"

namespace srl::testing {

class PolicyFixture {
 public:
  // A policy over 3-dimensional observations, `batch` samples drawn from it; the current
  // theta is then moved away from the sampling policy by `drift` so r != 1 and KL > 0.
  PolicyFixture(ActionKind kind, int batch, double drift)
      : policy_(kind, 3, kind == ActionKind::kGaussian ? 2 : 4, {8}, -0.5),
        optimizer_(policy_.num_params()),
        rng_(11),
        server_(policy_, optimizer_, rng_) {
    Rng init(3);
    policy_.Initialize(init);
    obs_ = Eigen::MatrixXd::Random(3, batch);
    std::vector<Rng> rngs;
    for (int i = 0; i < batch; ++i) rngs.emplace_back(500 + i);
    Eigen::VectorXd logp;
    policy_.Sample(obs_, rngs, actions_, logp, outputs_);
    old_logp_.assign(logp.data(), logp.data() + batch);
    server_.Bind(host::PolicyBatch<double>{&obs_, &actions_, &outputs_, policy_.log_std()}, 0.01);
    Rng noise(4);
    for (double& t : policy_.params()) t += drift * noise.Normal();
    table_ = server_.service();
  }

  sdk::PolicyService service() const { return sdk::PolicyService(table_); }
  const std::vector<double>& old_logp() const { return old_logp_; }
  Policy<double>& policy() { return policy_; }

 private:
  Policy<double> policy_;
  Adam<double> optimizer_;
  Rng rng_;
  host::PolicyServer<double> server_;
  Eigen::MatrixXd obs_, actions_, outputs_;
  std::vector<double> old_logp_;
  srl_policy_service table_;
};

}  // namespace srl::testing

#endif  // SRL_TESTS_ALGORITHMS_POLICY_FIXTURE_H_
