// srl/policy.h against the host's own networks: the exported input is the host's
// normalized observation to the bit, the exported outputs are the host network's within
// float rounding, policy.json round-trips every weight exactly, and a bad document is
// refused by name. Also the small JSON reader the header parses policy.json with.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "framework/core/normalizer.h"
#include "framework/core/policy.h"
#include "framework/host/host_config.h"
#include "framework/host/policy_export.h"
#include "srl/policy.h"
#include "srl/policy_json.h"

namespace srl::host {
namespace {

constexpr int kObs = 5;
constexpr int kActions = 3;
const std::array<double, kActions> kLow = {-1.0, -0.5, -2.0};
const std::array<double, kActions> kHigh = {1.0, 0.5, 2.0};

// The host's default settings, observations normalized or not.
HostConfig Config(bool normalize) {
  nlohmann::json defaults;
  for (const auto& [key, spec] : HostSchema().items()) defaults[key] = spec["default"];
  HostConfig c = HostConfig::FromJson(defaults, 10.0, 0.99);
  c.normalize_obs = normalize;
  return c;
}

srl_env_spec Spec(bool box) {
  srl_env_spec s{};
  s.obs_dim = kObs;
  s.action_kind = box ? SRL_SPACE_BOX : SRL_SPACE_DISCRETE;
  s.action_dim = box ? kActions : 1;
  s.num_actions = box ? 0 : kActions;
  s.action_low = box ? kLow.data() : nullptr;
  s.action_high = box ? kHigh.data() : nullptr;
  return s;
}

// A trained-looking policy: random weights, and a normalizer that has seen 200 observations.
struct Fixture {
  explicit Fixture(bool box)
      : policy(box ? ActionKind::kGaussian : ActionKind::kCategorical, kObs, kActions, {16, 12}, -0.3f),
        normalizer(kObs, 1e-2, 5.0),
        rng(Rng::Stream(7, "exported_policy_test")) {
    policy.Initialize(rng);
    for (NetScalar& w : policy.params()) w += static_cast<NetScalar>(0.5 * rng.Normal());  // not tiny outputs
    for (int i = 0; i < 200; ++i) normalizer.Update(Observation());
  }
  std::vector<double> Observation() {
    std::vector<double> x(kObs);
    for (int i = 0; i < kObs; ++i) x[i] = 3.0 * rng.Normal() + i;
    return x;
  }
  Policy<NetScalar> policy;
  RunningNormalizer normalizer;
  Rng rng;
};

TEST(ExportedPolicy, InputIsTheHostsNormalizedObservationBitForBit) {
  Fixture f(true);
  const HostConfig config = Config(true);
  const exported::Policy p = ExportPolicy(f.policy, f.normalizer, config, Spec(true));
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> x = f.Observation();
    if (trial == 0) x[2] = 1e6;  // clipped
    std::vector<double> host(kObs);
    f.normalizer.Normalize(x, host);
    std::array<float, kObs> input{};
    p.Input(x.data(), input.data());
    for (int i = 0; i < kObs; ++i)
      EXPECT_EQ(std::bit_cast<uint32_t>(input[i]), std::bit_cast<uint32_t>(float(host[i])));
  }
  EXPECT_FLOAT_EQ(p.obs_clip, 5.0);
}

TEST(ExportedPolicy, OutputsAgreeWithTheHostNetworkWithinFloatRounding) {
  for (bool box : {true, false}) {
    Fixture f(box);
    const HostConfig config = Config(true);
    const exported::Policy p = ExportPolicy(f.policy, f.normalizer, config, Spec(box));
    double worst = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
      const std::vector<double> x = f.Observation();
      std::vector<double> normalized(kObs);
      f.normalizer.Normalize(x, normalized);
      const NetMatrix input = Eigen::Map<const Eigen::VectorXd>(normalized.data(), kObs).cast<NetScalar>();
      const NetMatrix host = f.policy.Distribution(input).outputs;
      std::array<float, kActions> out{};
      p.Outputs(x.data(), out.data());
      for (int k = 0; k < kActions; ++k) {
        worst = std::max(worst,
                         std::abs(double(out[k]) - double(host(k, 0))) / std::max(1.0, std::abs(double(host(k, 0)))));
      }
    }
    // a wrong layout (transposed W, a missing bias or tanh) is off by order one
    EXPECT_LT(worst, 1e-5) << (box ? "box" : "discrete");
  }
}

TEST(ExportedPolicy, ActIsTheClippedMeanOrTheLikeliestChoice) {
  for (bool box : {true, false}) {
    Fixture f(box);
    const exported::Policy p = ExportPolicy(f.policy, f.normalizer, Config(true), Spec(box));
    int clipped = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const std::vector<double> x = f.Observation();
      std::array<float, kActions> out{};
      p.Outputs(x.data(), out.data());
      std::array<double, kActions> action{};
      p.Act(x.data(), action.data());
      if (box) {
        for (int d = 0; d < kActions; ++d) {
          EXPECT_EQ(action[d], std::clamp(double(out[d]), kLow[d], kHigh[d]));
          clipped += out[d] < kLow[d] || out[d] > kHigh[d];
        }
      } else {
        EXPECT_EQ(action[0], double(std::max_element(out.begin(), out.end()) - out.begin()));
      }
    }
    if (box) {
      EXPECT_GT(clipped, 0) << "no output fell outside the bounds: the clipping is untested";
    }
  }
}

TEST(ExportedPolicy, PolicyJsonRoundTripsEveryValueExactly) {
  for (bool box : {true, false}) {
    for (bool normalize : {true, false}) {
      Fixture f(box);
      const exported::Policy p = ExportPolicy(f.policy, f.normalizer, Config(normalize), Spec(box));
      const exported::Policy q = exported::FromJson(PolicyDocument(p, {{"note", "test"}}).dump());
      ASSERT_EQ(q.layers.size(), 3u);
      for (size_t l = 0; l < p.layers.size(); ++l) {
        EXPECT_EQ(q.layers[l].weight, p.layers[l].weight);
        EXPECT_EQ(q.layers[l].bias, p.layers[l].bias);
      }
      EXPECT_EQ(q.obs_mean, p.obs_mean);
      EXPECT_EQ(q.obs_scale, p.obs_scale);
      EXPECT_EQ(q.log_std, p.log_std);
      EXPECT_EQ(q.action_low, p.action_low);
      EXPECT_EQ(q.normalize, normalize);
      for (int trial = 0; trial < 50; ++trial) {
        const std::vector<double> x = f.Observation();
        std::array<double, kActions> a{}, b{};
        p.Act(x.data(), a.data());
        q.Act(x.data(), b.data());
        EXPECT_EQ(a, b);
      }
    }
  }
}

// policy.json of the box fixture with `edit` applied.
std::string Edited(const std::function<void(nlohmann::ordered_json&)>& edit) {
  Fixture f(true);
  nlohmann::ordered_json doc = PolicyDocument(ExportPolicy(f.policy, f.normalizer, Config(true), Spec(true)), {});
  edit(doc);
  return doc.dump();
}

void ExpectRefused(const std::string& text, const std::string& part) {
  try {
    exported::FromJson(text);
    ADD_FAILURE() << "accepted; expected: " << part;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ExportedPolicy, RefusesABadDocumentByName) {
  ExpectRefused(Edited([](auto& d) { d["format"] = "safe-rl-bench policy 2"; }), "format 'safe-rl-bench policy 2'");
  ExpectRefused(Edited([](auto& d) { d.erase("network"); }), "network is missing");
  ExpectRefused(Edited([](auto& d) { d["observation"]["mean"].erase(0); }), "observation.mean has 4 values, not 5");
  ExpectRefused(Edited([](auto& d) { d["network"]["layers"][1]["weight"][3].push_back(1.0); }),
                "network.layers[1].weight[3] has 17 values, not 16");
  ExpectRefused(Edited([](auto& d) { d["network"]["layers"][2]["bias"][0] = "x"; }), "holds a non-number");
  ExpectRefused(Edited([](auto& d) { d["action"]["size"] = 4; }), "action.low has 3 values, not 4");
  ExpectRefused(Edited([](auto& d) {
                  d["network"]["layers"][2]["weight"].erase(0);
                  d["network"]["layers"][2]["bias"].erase(0);
                }),
                "the last layer has 2 outputs for an action of size 3");
  ExpectRefused(Edited([](auto& d) { d["action"]["space"] = "multi"; }), "action.space 'multi'");
  ExpectRefused(Edited([](auto& d) { d["network"]["activation"] = "relu"; }), "not tanh");
  ExpectRefused(Edited([](auto& d) { d["observation"]["size"] = 2.5; }), "not a positive integer");
  ExpectRefused("[1, 2", "JSON: ");
}

TEST(PolicyJson, ReadsNumbersExactly) {
  Rng rng = Rng::Stream(3, "policy_json_test");
  nlohmann::json list = nlohmann::json::array();
  std::vector<double> values = {0.0, -0.0, 1e-308, 5e-324, 1.7976931348623157e308, 0.1, -123456.789e-10};
  for (int i = 0; i < 500; ++i) values.push_back(std::ldexp(rng.Normal(), static_cast<int>(rng.NextU64() % 200) - 100));
  for (double v : values) list.push_back(v);
  const policy_json::Value parsed = policy_json::Parse(list.dump());
  ASSERT_EQ(parsed.array.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(parsed.array[i].number), std::bit_cast<uint64_t>(values[i])) << values[i];
  }
}

TEST(PolicyJson, ReadsStringsLiteralsAndNesting) {
  const policy_json::Value v =
      policy_json::Parse(R"( {"a": [true, false, null, {"b": "x\"\\\/\n\u00e9\ud83d\ude00"}], "c": {}, "d": []} )");
  ASSERT_EQ(v.type, policy_json::Value::Type::kObject);
  const policy_json::Value& a = *v.Find("a");
  ASSERT_EQ(a.array.size(), 4u);
  EXPECT_TRUE(a.array[0].boolean);
  EXPECT_EQ(a.array[1].type, policy_json::Value::Type::kBool);
  EXPECT_FALSE(a.array[1].boolean);
  EXPECT_EQ(a.array[2].type, policy_json::Value::Type::kNull);
  EXPECT_EQ(a.array[3].Find("b")->string, "x\"\\/\n\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_TRUE(v.Find("c")->object.empty());
  EXPECT_EQ(v.Find("e"), nullptr);
}

TEST(PolicyJson, RefusesMalformedTextWithItsOffset) {
  const auto refused = [](const std::string& text, const std::string& part) {
    try {
      policy_json::Parse(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << text << ": " << e.what();
    }
  };
  refused("{\"a\": 1} x", "unexpected text after the document at byte 9");
  refused("[1,]", "invalid number");
  refused("{\"a\" 1}", "expected ':'");
  refused("\"abc", "unterminated string");
  refused("tru", "invalid literal");
  refused("+1", "invalid number");
  refused("\"\\ud800\"", "unpaired surrogate");
  refused(std::string(65, '[') + std::string(65, ']'), "nesting deeper than 64");
  EXPECT_NO_THROW(policy_json::Parse(std::string(64, '[') + std::string(64, ']')));
}

}  // namespace
}  // namespace srl::host
