#include "framework/host/config_schema.h"

#include <gtest/gtest.h>

#include "framework/host/error.h"
#include "framework/host/host_config.h"

namespace srl::host {
namespace {

using nlohmann::json;

const json kSchema = ParseSchema(R"json({
  "rate": {"type": "number", "default": 0.5, "min": 0, "max": 1, "doc": "a rate"},
  "count": {"type": "integer", "default": 3, "min": 1, "doc": "a count"},
  "flag": {"type": "boolean", "default": false, "doc": "a flag"},
  "mode": {"type": "string", "default": "a", "choices": ["a", "b"], "doc": "a mode"},
  "sizes": {"type": "integer_array", "default": [64, 64], "min": 1, "doc": "widths"},
  "limit": {"type": "number", "default": null, "nullable": true, "doc": "optional"}
})json",
                                 "test");

std::string ErrorOf(const json& user) {
  try {
    ResolveConfig(kSchema, user, "plugin 'x'");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigSchema, FillsDefaults) {
  const json c = ResolveConfig(kSchema, json::object(), "x");
  EXPECT_EQ(c["rate"], 0.5);
  EXPECT_EQ(c["count"], 3);
  EXPECT_EQ(c["flag"], false);
  EXPECT_EQ(c["mode"], "a");
  EXPECT_EQ(c["sizes"], json::array({64, 64}));
  EXPECT_TRUE(c["limit"].is_null());
}

TEST(ConfigSchema, AcceptsAndCanonicalizesValidValues) {
  const json c = ResolveConfig(kSchema, {{"rate", 1}, {"count", 4.0}, {"mode", "b"}, {"limit", 2.5}}, "x");
  EXPECT_TRUE(c["rate"].is_number_float());
  EXPECT_EQ(c["rate"], 1.0);
  EXPECT_TRUE(c["count"].is_number_integer());
  EXPECT_EQ(c["count"], 4);
  EXPECT_EQ(c["limit"], 2.5);
}

TEST(ConfigSchema, RefusesBadValuesNamingTheKey) {
  EXPECT_EQ(ErrorOf({{"rat", 0.1}}), "plugin 'x' has no configuration key 'rat' (did you mean 'rate'?)");
  EXPECT_EQ(ErrorOf({{"rate", "high"}}), "plugin 'x': 'rate' must be a number, got string \"high\"");
  EXPECT_EQ(ErrorOf({{"rate", 1.5}}), "plugin 'x': 'rate' = 1.5 is above its maximum 1");
  EXPECT_EQ(ErrorOf({{"count", 0}}), "plugin 'x': 'count' = 0 is below its minimum 1");
  EXPECT_EQ(ErrorOf({{"count", 2.5}}), "plugin 'x': 'count' must be an integer, got number 2.5");
  EXPECT_EQ(ErrorOf({{"flag", 1}}), "plugin 'x': 'flag' must be a boolean, got integer 1");
  EXPECT_EQ(ErrorOf({{"mode", "c"}}), "plugin 'x': 'mode' = \"c\" is not one of [\"a\",\"b\"]");
  EXPECT_EQ(ErrorOf({{"sizes", json::array({64, 0})}}), "plugin 'x': 'sizes'[1] = 0 is below its minimum 1");
  EXPECT_EQ(ErrorOf({{"sizes", json::array()}}), "plugin 'x': 'sizes' must be an array of integers, got array []");
  EXPECT_EQ(ErrorOf({{"rate", nullptr}}), "plugin 'x': 'rate' must be a number, got null");
  EXPECT_EQ(ErrorOf(json::array({1})), "plugin 'x': configuration must be a JSON object, got [1]");
}

TEST(ConfigSchema, IntegersAreExactAndFitWhatReadsThem) {
  const json schema = ParseSchema(R"json({
    "n": {"type": "integer", "default": 1, "min": 0, "doc": "no max: must fit an int"},
    "big": {"type": "integer", "default": 0, "min": 0, "max": 18446744073709551615, "doc": "a uint64"},
    "list": {"type": "integer_array", "default": [1], "min": 1, "doc": "ints"}
  })json",
                                  "test");
  const auto error = [&](const json& user) {
    try {
      ResolveConfig(schema, user, "p");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error({{"n", 2147483648LL}}), "p: 'n' = 2147483648 is above its maximum 2147483647");
  EXPECT_EQ(error({{"n", 2147483647}}), "");
  EXPECT_EQ(error({{"list", {1, 4294967296LL}}}), "p: 'list'[1] = 4294967296 is above its maximum 2147483647");
  // a double integer beyond every 64-bit integer is out of range; within, it must be exact
  EXPECT_EQ(error({{"n", 1e300}}), "p: 'n' = 1e+300 is above its maximum 2147483647");
  EXPECT_NE(error({{"big", 18446744073709551616.0}}).find("is above its maximum"), std::string::npos);  // 2^64
  EXPECT_NE(error({{"n", -1e300}}).find("is below its minimum"), std::string::npos);
  EXPECT_NE(error({{"big", 9007199254740994.0}}).find("is not an exact integer"), std::string::npos);  // 2^53 + 2
  // exact through int64 and uint64, never through a double
  EXPECT_EQ(ResolveConfig(schema, {{"big", 9007199254740993LL}}, "p")["big"].get<uint64_t>(), 9007199254740993ULL);
  EXPECT_EQ(ResolveConfig(schema, {{"big", 18446744073709551615ULL}}, "p")["big"].get<uint64_t>(),
            18446744073709551615ULL);
  EXPECT_EQ(ResolveConfig(schema, {{"n", 7.0}}, "p")["n"], 7);
  EXPECT_EQ(error({{"big", -1}}), "p: 'big' = -1 is below its minimum 0");
}

TEST(ConfigSchema, RefusesMalformedSchemas) {
  EXPECT_THROW(ParseSchema("{not json", "p"), Error);
  EXPECT_THROW(ParseSchema(R"({"k": {"type": "number"}})", "p"), Error);  // no default
  EXPECT_THROW(ParseSchema("[1]", "p"), Error);
  // a flag read only for a null or an empty value must be a boolean up front, or a null
  // user value would meet it unchecked in ResolveConfig
  EXPECT_THROW(ParseSchema(R"({"k": {"type": "number", "default": 1, "nullable": "yes"}})", "p"), Error);
  EXPECT_THROW(ParseSchema(R"({"k": {"type": "integer_array", "default": [1], "allow_empty": 0}})", "p"), Error);
}

TEST(ConfigSchema, ParsesSetValues) {
  EXPECT_EQ(ParseSetValue("3"), 3);
  EXPECT_EQ(ParseSetValue("0.25"), 0.25);
  EXPECT_EQ(ParseSetValue("true"), true);
  EXPECT_EQ(ParseSetValue("[32,32]"), json::array({32, 32}));
  EXPECT_EQ(ParseSetValue("terminal"), "terminal");
  EXPECT_TRUE(ParseSetValue("null").is_null());
  // a number too large for a double is refused as such, not passed on as the string "1e400"
  try {
    ParseSetValue("-1e400");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "'-1e400' is beyond the range of a double");
  }
  EXPECT_EQ(ParseSetValue("inf"), "inf");  // not a JSON number: the schema refuses the string
}

TEST(HostConfig, NullCostSettingsTakeTheEnvironmentDefaults) {
  const json resolved = ResolveConfig(HostSchema(), json::object(), "host");
  const HostConfig c = HostConfig::FromJson(resolved, 15.0, 0.97);
  EXPECT_EQ(c.cost_limit, 15.0);
  EXPECT_EQ(c.cost_gamma, 0.97);
  EXPECT_EQ(c.steps_per_iteration, 2048);
  EXPECT_EQ(c.hidden_sizes, (std::vector<int>{64, 64}));
  const HostConfig set = HostConfig::FromJson(ResolveConfig(HostSchema(), {{"cost_limit", 25.0}}, "host"), 15.0, 0.97);
  EXPECT_EQ(set.cost_limit, 25.0);
}

}  // namespace
}  // namespace srl::host
