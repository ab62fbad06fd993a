// The `classic` environment family: cartsafe and gridnav.
#include <memory>
#include <string>

#include "cartsafe.h"
#include "gridnav.h"
#include "srl/sdk/plugin.h"

namespace srl::classic {
namespace {

std::unique_ptr<sdk::Environment> Make(std::string_view name, const nlohmann::json& config) {
  if (name == "cartsafe") return std::make_unique<CartSafe>(config);
  if (name == "gridnav") return std::make_unique<GridNav>(config);
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "classic has no environment '" + std::string(name) + "'");
}

const srl_component kComponents[] = {
    {"cartsafe", "cart-pole swing-up; cost 1 while |x| > 1 (discrete, 2 actions)", CartSafe::kSchema},
    {"gridnav", "seeded grid navigation with obstacles; cost 1 on an obstacle (discrete, 4 actions)", GridNav::kSchema},
};

}  // namespace
}  // namespace srl::classic

SRL_PLUGIN(SRL_KIND_ENVIRONMENT, "classic", "1.1.0", "CartSafe and GridNav from the FOCOPS review",
           srl::classic::kComponents, &srl::sdk::EnvAdapter<&srl::classic::Make>::kApi)
