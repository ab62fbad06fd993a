// libFuzzer target for what a plugin hands the host: a descriptor (versions, kind, names,
// components, the function table), each component's configuration schema, and an
// environment's spec, built from the input bytes field by field and passed through the
// host's checks. Enumerations get arbitrary integers, as a C plugin can return them. Array
// lengths agree with their counts (up to kMaxArray), as the ABI demands of a plugin. Every
// input must be accepted or refused with an srl::host::Error, never crash or invoke
// undefined behaviour.
#include <fuzzer/FuzzedDataProvider.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "framework/host/config_schema.h"
#include "framework/host/env_instance.h"
#include "framework/host/error.h"
#include "framework/host/plugin_registry.h"

namespace {

using srl::host::Error;

constexpr int kMaxArray = 16;

// Fills a field of enumeration type with any 32-bit value.
template <typename Enum>
void SetRaw(Enum& field, uint32_t value) {
  static_assert(sizeof(Enum) == sizeof(uint32_t));
  std::memcpy(&field, &value, sizeof(value));
}

// A string that is absent (NULL) or holds whatever the input gives.
std::optional<std::string> MaybeString(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return std::nullopt;
  return in.ConsumeRandomLengthString(80);
}

const char* Pointer(const std::optional<std::string>& s) { return s ? s->c_str() : nullptr; }

srl_status EnvCreate(const char*, const char*, srl_env**, srl_error*) { return SRL_OK; }
void EnvDestroy(srl_env*) {}
srl_status EnvSpec(const srl_env*, srl_env_spec*, srl_error*) { return SRL_OK; }
srl_status EnvReset(srl_env*, uint64_t, double*, srl_error*) { return SRL_OK; }
srl_status EnvStep(srl_env*, const double*, int32_t, srl_step_result*, srl_error*) { return SRL_OK; }
srl_status AlgoCreate(const char*, const char*, srl_algo**, srl_error*) { return SRL_OK; }
void AlgoDestroy(srl_algo*) {}
srl_status AlgoUpdate(srl_algo*, const srl_batch*, const srl_policy_service*, srl_buffer*, srl_error*) {
  return SRL_OK;
}
srl_status AlgoSave(const srl_algo*, srl_buffer*, srl_error*) { return SRL_OK; }
srl_status AlgoLoad(srl_algo*, const char*, size_t, srl_error*) { return SRL_OK; }

template <typename Function>
Function Maybe(FuzzedDataProvider& in, Function f) {
  return in.ConsumeBool() ? f : nullptr;
}

void FuzzDescriptor(FuzzedDataProvider& in) {
  srl_env_api env_api{in.ConsumeIntegral<uint32_t>(), Maybe(in, &EnvCreate),
                      Maybe(in, &EnvDestroy),         Maybe(in, &EnvSpec),
                      Maybe(in, &EnvReset),           Maybe(in, &EnvStep)};
  srl_algo_api algo_api{in.ConsumeIntegral<uint32_t>(), Maybe(in, &AlgoCreate), Maybe(in, &AlgoDestroy),
                        Maybe(in, &AlgoUpdate),         Maybe(in, &AlgoSave),   Maybe(in, &AlgoLoad)};
  const auto name = MaybeString(in), version = MaybeString(in), description = MaybeString(in);
  const int count = in.ConsumeIntegralInRange<int>(0, kMaxArray);
  std::vector<std::array<std::optional<std::string>, 3>> texts(count);
  std::vector<srl_component> components(count);
  for (int i = 0; i < count; ++i) {
    for (auto& t : texts[i]) t = MaybeString(in);
    components[i] = srl_component{Pointer(texts[i][0]), Pointer(texts[i][1]), Pointer(texts[i][2])};
  }
  srl_plugin_info info{};
  info.abi_major = in.ConsumeIntegral<uint32_t>();
  info.abi_minor = in.ConsumeIntegral<uint32_t>();
  info.struct_size = in.ConsumeIntegral<uint32_t>();
  SetRaw(info.kind, in.ConsumeIntegral<uint32_t>());
  info.name = Pointer(name);
  info.version = Pointer(version);
  info.description = Pointer(description);
  info.num_components = in.ConsumeBool() ? count : in.ConsumeIntegralInRange<uint32_t>(0, count);
  info.components = in.ConsumeBool() ? components.data() : nullptr;
  const int api = in.ConsumeIntegralInRange<int>(0, 2);
  info.api = api == 0 ? nullptr : api == 1 ? static_cast<const void*>(&env_api) : &algo_api;
  try {
    srl::host::CheckDescriptor(&info, "fuzz.so");
  } catch (const Error&) {
    return;
  }
  for (uint32_t i = 0; i < info.num_components; ++i) {
    try {
      srl::host::ParseSchema(info.components[i].config_schema, "plugin 'fuzz'");
    } catch (const Error&) {
    }
  }
}

void FuzzEnvSpec(FuzzedDataProvider& in) {
  std::array<double, kMaxArray> low{}, high{};
  for (int i = 0; i < kMaxArray; ++i)
    low[i] = in.ConsumeFloatingPoint<double>(), high[i] = in.ConsumeFloatingPoint<double>();
  std::array<std::optional<std::string>, kMaxArray> names;
  std::array<const char*, kMaxArray> name_pointers{};
  for (int i = 0; i < kMaxArray; ++i) names[i] = MaybeString(in), name_pointers[i] = Pointer(names[i]);
  srl_env_spec spec{};
  spec.struct_size = sizeof(spec);
  spec.obs_dim = in.ConsumeIntegral<int32_t>();
  SetRaw(spec.action_kind, in.ConsumeIntegral<uint32_t>());
  spec.action_dim = in.ConsumeIntegralInRange<int32_t>(-2, kMaxArray);
  spec.num_actions = in.ConsumeIntegral<int32_t>();
  spec.action_low = in.ConsumeBool() ? low.data() : nullptr;
  spec.action_high = in.ConsumeBool() ? high.data() : nullptr;
  spec.time_limit = in.ConsumeIntegral<int32_t>();
  spec.default_cost_limit = in.ConsumeFloatingPoint<double>();
  spec.default_cost_gamma = in.ConsumeFloatingPoint<double>();
  spec.num_metrics = in.ConsumeIntegralInRange<int32_t>(-2, kMaxArray);
  spec.metric_names = in.ConsumeBool() ? name_pointers.data() : nullptr;
  const auto cost_label = MaybeString(in);
  spec.cost_label = Pointer(cost_label);
  try {
    srl::host::CheckEnvSpec(spec, "fuzz");
  } catch (const Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  if (in.ConsumeBool()) {
    FuzzDescriptor(in);
  } else {
    FuzzEnvSpec(in);
  }
  return 0;
}
