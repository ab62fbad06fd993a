#include "config_schema.h"

#include <cmath>
#include <vector>

#include "error.h"
#include "suggest.h"

namespace srl::host {
namespace {

std::string TypeName(const nlohmann::json& v) {
  if (v.is_number_integer()) return "integer";
  if (v.is_number()) return "number";
  return v.type_name();
}

void CheckRange(const nlohmann::json& spec, const nlohmann::json& value, const std::string& where) {
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw Error(where + " must be finite");
  if (spec.contains("min") && x < spec["min"].get<double>()) {
    throw Error(where + " = " + value.dump() + " is below its minimum " +
                spec["min"].dump());
  }
  if (spec.contains("max") && x > spec["max"].get<double>()) {
    throw Error(where + " = " + value.dump() + " is above its maximum " +
                spec["max"].dump());
  }
}

// Checks one value against its key's spec; returns it in canonical form.
nlohmann::json CheckValue(const nlohmann::json& spec, const nlohmann::json& value,
                          const std::string& where) {
  if (value.is_null() && spec.value("nullable", false)) return value;
  const std::string type = spec.at("type").get<std::string>();
  const auto wrong = [&] {
    const std::string expected = type == "integer_array" ? "an array of integers"
                                 : type == "integer"     ? "an integer"
                                                         : "a " + type;
    return Error(where + " must be " + expected + ", got " + TypeName(value) + " " + value.dump());
  };
  nlohmann::json out = value;
  if (type == "number") {
    if (!value.is_number()) throw wrong();
    out = value.get<double>();
    CheckRange(spec, value, where);
  } else if (type == "integer") {
    const bool integral = value.is_number_integer() ||
                          (value.is_number_float() && std::isfinite(value.get<double>()) &&
                           value.get<double>() == std::floor(value.get<double>()));
    if (!integral) throw wrong();
    out = value.is_number_unsigned() ? nlohmann::json(value.get<uint64_t>())
                                     : nlohmann::json(static_cast<int64_t>(value.get<double>()));
    CheckRange(spec, value, where);
  } else if (type == "boolean") {
    if (!value.is_boolean()) throw wrong();
  } else if (type == "string") {
    if (!value.is_string()) throw wrong();
  } else if (type == "integer_array") {
    if (!value.is_array() || (value.empty() && !spec.value("allow_empty", false))) throw wrong();
    for (size_t i = 0; i < value.size(); ++i) {
      if (!value[i].is_number_integer()) throw wrong();
      CheckRange(spec, value[i], where + "[" + std::to_string(i) + "]");
    }
  } else {
    throw Error(where + " has unknown schema type '" + type + "'");
  }
  if (spec.contains("choices")) {
    bool found = false;
    for (const auto& c : spec["choices"]) found = found || c == out;
    if (!found) throw Error(where + " = " + out.dump() + " is not one of " + spec["choices"].dump());
  }
  return out;
}

}  // namespace

nlohmann::json ParseSchema(const char* schema, std::string_view owner) {
  try {
    nlohmann::json parsed = nlohmann::json::parse(schema ? schema : "{}");
    if (!parsed.is_object()) throw Error("not an object");
    for (auto& [key, spec] : parsed.items()) {
      if (!spec.is_object() || !spec.contains("type") || !spec.contains("default")) {
        throw Error("key '" + key + "' needs \"type\" and \"default\"");
      }
      CheckValue(spec, spec["default"], "the default of '" + key + "'");
    }
    return parsed;
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string(owner) + " has a malformed configuration schema: " + e.what());
  } catch (const Error& e) {
    throw Error(std::string(owner) + " has a malformed configuration schema: " + e.what());
  }
}

nlohmann::json ResolveConfig(const nlohmann::json& schema, const nlohmann::json& user,
                             std::string_view owner) {
  if (!user.is_null() && !user.is_object()) {
    throw Error(std::string(owner) + ": configuration must be a JSON object, got " + user.dump());
  }
  std::vector<std::string> known;
  for (const auto& [key, spec] : schema.items()) known.push_back(key);
  nlohmann::json resolved = nlohmann::json::object();
  for (const auto& [key, spec] : schema.items()) resolved[key] = spec["default"];
  if (user.is_object()) {
    for (const auto& [key, value] : user.items()) {
      if (!schema.contains(key)) {
        throw Error(std::string(owner) + " has no configuration key '" + key + "'" +
                    SuggestName(key, known));
      }
      resolved[key] = CheckValue(schema[key], value, std::string(owner) + ": '" + key + "'");
    }
  }
  return resolved;
}

nlohmann::json ParseSetValue(std::string_view text) {
  nlohmann::json parsed = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) return std::string(text);
  return parsed;
}

}  // namespace srl::host
