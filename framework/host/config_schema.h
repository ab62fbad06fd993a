// Validation of a user's configuration against a plugin's or the host's JSON schema:
// unknown keys, wrong types and out-of-range values are refused with a message that
// names the key; the result is complete (every key, defaults filled in).
#ifndef SRL_HOST_CONFIG_SCHEMA_H_
#define SRL_HOST_CONFIG_SCHEMA_H_

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace srl::host {

// Parses a schema string (see srl_component); `owner` names it in errors.
nlohmann::json ParseSchema(const char* schema, std::string_view owner);

// Returns `user` (an object, possibly empty) merged over the schema's defaults, after
// checking every user key. `owner` (e.g. "algorithm 'ppo'") prefixes every error.
nlohmann::json ResolveConfig(const nlohmann::json& schema, const nlohmann::json& user, std::string_view owner);

// A --set value: JSON if it parses (numbers, true, [1,2]), else the literal string. Throws
// Error for a value that is not valid UTF-8 (naming the byte), or that is JSON the strict
// parse refuses (nested too deep, a key repeated).
nlohmann::json ParseSetValue(std::string_view text);

}  // namespace srl::host

#endif  // SRL_HOST_CONFIG_SCHEMA_H_
