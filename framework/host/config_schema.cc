#include "config_schema.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <vector>

#include "error.h"
#include "json_file.h"
#include "suggest.h"

namespace srl::host {
namespace {

std::string TypeName(const nlohmann::json& v) {
  if (v.is_number_integer()) return "integer";
  if (v.is_number()) return "number";
  return v.type_name();
}

// Integers are exact in a double up to 2^53; an integral number beyond that is refused.
constexpr double kExactDoubleInteger = 9007199254740992.0;
// The maximum of an integer key whose schema gives none: the value must fit an int.
constexpr int64_t kImplicitIntegerMax = 2147483647;

void CheckRange(const nlohmann::json& spec, const nlohmann::json& value, const std::string& where) {
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw Error(where + " must be finite");
  if (spec.contains("min") && x < spec["min"].get<double>()) {
    throw Error(where + " = " + AbbreviatedJson(value) + " is below its minimum " + spec["min"].dump());
  }
  if (spec.contains("max") && x > spec["max"].get<double>()) {
    throw Error(where + " = " + AbbreviatedJson(value) + " is above its maximum " + spec["max"].dump());
  }
}

// The exact value of an integer setting (a JSON integer, or an integral number that a
// double holds exactly), range-checked in integer arithmetic against the spec's bounds
// (an integer key without "max" must fit an int). Returns it as int64 or, above
// INT64_MAX, as uint64.
nlohmann::json CheckInteger(const nlohmann::json& spec, const nlohmann::json& value, const std::string& where,
                            const std::function<Error()>& wrong) {
  // a bound of the schema, as an exact integer
  const auto bound = [&](const char* key, int64_t otherwise) -> nlohmann::json {
    if (!spec.contains(key)) return otherwise;
    const nlohmann::json& b = spec[key];
    if (b.is_number_integer()) return b;
    return static_cast<int64_t>(std::floor(b.get<double>()));
  };
  const nlohmann::json max = bound("max", kImplicitIntegerMax);
  const nlohmann::json min = bound("min", std::numeric_limits<int64_t>::min());
  nlohmann::json exact;
  if (value.is_number_integer()) {
    exact = value;
  } else if (value.is_number_float() && std::isfinite(value.get<double>()) &&
             value.get<double>() == std::floor(value.get<double>())) {
    const double x = value.get<double>();
    if (std::abs(x) > kExactDoubleInteger) {
      // out of range when beyond a bound as a double (a double above the rounded bound is
      // above the bound itself) or beyond every 64-bit integer; else only inexact
      constexpr double kTwo64 = 18446744073709551616.0, kTwo63 = 9223372036854775808.0;
      if (x >= kTwo64 || x > max.get<double>()) {
        throw Error(where + " = " + AbbreviatedJson(value) + " is above its maximum " + max.dump());
      }
      if (x < -kTwo63 || x < min.get<double>()) {
        throw Error(where + " = " + AbbreviatedJson(value) + " is below its minimum " + min.dump());
      }
      throw Error(where + " = " + AbbreviatedJson(value) +
                  " is not an exact integer (write it without a fraction or exponent)");
    }
    exact = static_cast<int64_t>(x);
  } else {
    throw wrong();
  }
  // compare as unsigned when either side is beyond int64, else as int64
  const auto less = [](const nlohmann::json& a, const nlohmann::json& b) {
    const bool a_neg = !a.is_number_unsigned() && a.get<int64_t>() < 0;
    const bool b_neg = !b.is_number_unsigned() && b.get<int64_t>() < 0;
    if (a_neg != b_neg) return a_neg;
    if (a_neg) return a.get<int64_t>() < b.get<int64_t>();
    return a.get<uint64_t>() < b.get<uint64_t>();
  };
  if (less(exact, min)) throw Error(where + " = " + exact.dump() + " is below its minimum " + min.dump());
  if (less(max, exact)) throw Error(where + " = " + exact.dump() + " is above its maximum " + max.dump());
  return exact;
}

// Checks one value against its key's spec; returns it in canonical form.
nlohmann::json CheckValue(const nlohmann::json& spec, const nlohmann::json& value, const std::string& where) {
  if (value.is_null() && spec.value("nullable", false)) return value;
  const std::string type = spec.at("type").get<std::string>();
  const auto wrong = [&] {
    const std::string expected = type == "integer_array" ? "an array of integers"
                                 : type == "integer"     ? "an integer"
                                                         : "a " + type;
    return Error(where + " must be " + expected + ", got " +
                 (value.is_null() ? "null" : TypeName(value) + " " + AbbreviatedJson(value)));
  };
  nlohmann::json out = value;
  if (type == "number") {
    if (!value.is_number()) throw wrong();
    out = value.get<double>();
    CheckRange(spec, value, where);
  } else if (type == "integer") {
    out = CheckInteger(spec, value, where, wrong);
  } else if (type == "boolean") {
    if (!value.is_boolean()) throw wrong();
  } else if (type == "string") {
    if (!value.is_string()) throw wrong();
  } else if (type == "integer_array") {
    if (!value.is_array() || (value.empty() && !spec.value("allow_empty", false))) throw wrong();
    for (size_t i = 0; i < value.size(); ++i) {
      if (!value[i].is_number_integer()) throw wrong();
      out[i] = CheckInteger(spec, value[i], where + "[" + std::to_string(i) + "]", wrong);
    }
  } else {
    throw Error(where + " has unknown schema type '" + type + "'");
  }
  if (spec.contains("choices")) {
    bool found = false;
    for (const auto& c : spec["choices"]) found = found || c == out;
    if (!found) throw Error(where + " = " + AbbreviatedJson(out) + " is not one of " + spec["choices"].dump());
  }
  return out;
}

}  // namespace

nlohmann::json ParseSchema(const char* schema, std::string_view owner) {
  try {
    nlohmann::json parsed;
    const std::string problem = StrictJsonProblem(schema ? schema : "{}", parsed);
    if (!problem.empty()) throw Error(problem);
    if (!parsed.is_object()) throw Error("not an object");
    for (auto& [key, spec] : parsed.items()) {
      if (!spec.is_object() || !spec.contains("type") || !spec.contains("default")) {
        throw Error("key '" + key + "' needs \"type\" and \"default\"");
      }
      // read only for some values (a null, an empty array), so checked here for every key
      for (const char* flag : {"nullable", "allow_empty"}) {
        if (spec.contains(flag) && !spec[flag].is_boolean()) {
          throw Error("key '" + key + "': \"" + flag + "\" must be true or false");
        }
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

nlohmann::json ResolveConfig(const nlohmann::json& schema, const nlohmann::json& user, std::string_view owner) {
  if (!user.is_null() && !user.is_object()) {
    throw Error(std::string(owner) + ": configuration must be a JSON object, got " + AbbreviatedJson(user));
  }
  std::vector<std::string> known;
  for (const auto& [key, spec] : schema.items()) known.push_back(key);
  nlohmann::json resolved = nlohmann::json::object();
  for (const auto& [key, spec] : schema.items()) resolved[key] = spec["default"];
  if (user.is_object()) {
    for (const auto& [key, value] : user.items()) {
      if (!schema.contains(key)) {
        throw Error(std::string(owner) + " has no configuration key '" + Abbreviated(key) + "'" +
                    SuggestName(key, known));
      }
      resolved[key] = CheckValue(schema[key], value, std::string(owner) + ": '" + key + "'");
    }
  }
  return resolved;
}

nlohmann::json ParseSetValue(std::string_view text) {
  if (const std::optional<size_t> bad = InvalidUtf8Offset(text)) {
    throw Error("the value is not valid UTF-8 (byte " + std::to_string(*bad) + ")");
  }
  nlohmann::json parsed;
  bool syntax = false;
  const std::string problem = StrictJsonProblem(text, parsed, &syntax);
  if (problem.empty()) return parsed;
  if (!syntax) throw Error("the value is refused as JSON: " + problem);
  // a number JSON refuses only for its size would otherwise pass on as a string
  const std::string copy(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (!copy.empty() && end == copy.c_str() + copy.size() && errno == ERANGE && std::isinf(value)) {
    throw Error("'" + Abbreviated(copy) + "' is beyond the range of a double");
  }
  return copy;
}

}  // namespace srl::host
