// Building configuration schemas from shared fragments, so plugins that share settings
// (epochs, trust region, multiplier) declare them once.
#ifndef SRL_SDK_SCHEMA_H_
#define SRL_SDK_SCHEMA_H_

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace srl::sdk {

// Merges JSON-object schema texts (later keys win) into one schema string.
inline std::string JoinSchemas(std::initializer_list<const char*> parts) {
  nlohmann::ordered_json merged = nlohmann::ordered_json::object();
  for (const char* part : parts) merged.update(nlohmann::ordered_json::parse(part));
  return merged.dump();
}

}  // namespace srl::sdk

#endif  // SRL_SDK_SCHEMA_H_
