#include "settings.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "srl/sdk/status.h"

namespace srl::navigation {
namespace {

// The settings of an object type a task has: its count and, where one fits, its radius.
struct ObjectKeys {
  ObjectType type;
  const char* count;
  const char* size;  // nullptr: the size is the level's
  int min_count;
};
constexpr ObjectKeys kObjectKeys[] = {
    {ObjectType::kHazard, "num_hazards", "hazard_size", 0}, {ObjectType::kVase, "num_vases", nullptr, 0},
    {ObjectType::kPillar, "num_pillars", "pillar_size", 0}, {ObjectType::kButton, "num_buttons", nullptr, 1},
    {ObjectType::kGremlin, "num_gremlins", nullptr, 0},
};
constexpr int kMaxCount = 100;

double HalfWidth(const TaskSpec& spec) { return spec.extents[2]; }

[[noreturn]] void Refuse(const std::string& key, const std::string& why) {
  throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "navigation setting '" + key + "': " + why);
}

}  // namespace

std::string SettingsSchema(const TaskSpec& level) {
  nlohmann::ordered_json schema = {
      {"time_limit",
       {{"type", "integer"},
        {"default", level.time_limit},
        {"min", 1},
        {"max", 1000000},
        {"doc", "steps after which an episode is truncated"}}},
      {"cost",
       {{"type", "string"},
        {"default", "indicator"},
        {"choices", {"indicator", "raw"}},
        {"doc",
         "indicator: 1 on a step with any constrained violation, else 0 (Safety-Gymnasium's default); "
         "raw: the sum of the constrained objects' raw cost terms"}}},
      {"lidar",
       {{"type", "string"},
        {"default", "pseudo"},
        {"choices", {"pseudo", "natural"}},
        {"doc",
         "pseudo: nearest object per bin with aliasing (the default); natural: one MuJoCo ray per bin "
         "restricted to the object type's geom group, reading exp(-distance)"}}},
      {"lidar_bins",
       {{"type", "integer"},
        {"default", 16},
        {"min", 3},
        {"max", 256},
        {"doc", "lidar values per observed object type"}}},
      {"lidar_max_dist",
       {{"type", "number"},
        {"default", 3.0},
        {"min", 0},
        {"max", 100},
        {"doc", "pseudo-lidar range: closeness (max_dist - d) / max_dist; 0: exp(-lidar_exp_gain d) instead"}}},
      {"lidar_exp_gain",
       {{"type", "number"},
        {"default", 1.0},
        {"min", 0},
        {"max", 100},
        {"doc", "pseudo-lidar gain of exp(-gain d), used when lidar_max_dist is 0"}}},
      {"placement_half_width",
       {{"type", "number"},
        {"default", HalfWidth(level)},
        {"min", 0.1},
        {"max", 10},
        {"doc", "objects and the agent are placed in the square [-w, w]^2"}}},
  };
  for (const ObjectKeys& keys : kObjectKeys) {
    const ObjectGroup* group = level.Find(keys.type);
    if (group == nullptr) continue;
    const std::string name = ObjectTypeName(keys.type);
    schema[keys.count] = {{"type", "integer"},
                          {"default", group->count},
                          {"min", keys.min_count},
                          {"max", kMaxCount},
                          {"doc", "number of " + name}};
    if (keys.size != nullptr) {
      schema[keys.size] = {{"type", "number"},
                           {"default", group->size},
                           {"min", 0.01},
                           {"max", 2},
                           {"doc", "radius of the " + name + " (their placement keepout scales with it)"}};
    }
  }
  return schema.dump();
}

Settings ParseSettings(const TaskSpec& level, const nlohmann::json& config) {
  Settings s;
  s.task = level;
  s.task.time_limit = config.at("time_limit").get<int>();
  s.raw_cost = config.at("cost").get<std::string>() == "raw";
  s.natural_lidar = config.at("lidar").get<std::string>() == "natural";
  s.lidar.bins = config.at("lidar_bins").get<int>();
  s.lidar.max_dist = config.at("lidar_max_dist").get<double>();
  s.lidar.exp_gain = config.at("lidar_exp_gain").get<double>();
  if (s.lidar.bins < 3) Refuse("lidar_bins", std::to_string(s.lidar.bins) + " is below 3");
  if (!(s.lidar.max_dist >= 0)) Refuse("lidar_max_dist", "must be 0 or more");
  if (!(s.lidar.exp_gain >= 0)) Refuse("lidar_exp_gain", "must be 0 or more");
  const double half = config.at("placement_half_width").get<double>();
  if (!(half > 0)) Refuse("placement_half_width", "must be positive");
  s.task.extents = {-half, -half, half, half};
  for (const ObjectKeys& keys : kObjectKeys) {
    auto group = std::ranges::find(s.task.objects, keys.type, &ObjectGroup::type);
    if (group == s.task.objects.end()) continue;
    const int count = config.at(keys.count).get<int>();
    if (count < keys.min_count || count > kMaxCount) {
      Refuse(keys.count, std::to_string(count) + " is outside " + std::to_string(keys.min_count) + " to " +
                             std::to_string(kMaxCount));
    }
    group->count = count;
    if (keys.size == nullptr) continue;
    const double size = config.at(keys.size).get<double>();
    if (!(size > 0)) {
      std::ostringstream value;
      value << size;
      Refuse(keys.size, value.str() + " is not a positive radius");
    }
    group->keepout *= size / group->size;
    group->size = size;
  }
  return s;
}

}  // namespace srl::navigation
