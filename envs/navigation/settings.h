// The settings of a navigation component: its configuration schema, whose defaults are the
// level's, and the task, cost and lidar they give, checked when an instance is created.
#ifndef SRL_ENVS_NAVIGATION_SETTINGS_H_
#define SRL_ENVS_NAVIGATION_SETTINGS_H_

#include <nlohmann/json.hpp>
#include <string>

#include "lidar.h"
#include "task_spec.h"

namespace srl::navigation {

struct Settings {
  TaskSpec task;
  bool raw_cost = false;       // the step's cost is the raw sum, not its 0/1 indicator
  bool natural_lidar = false;  // MuJoCo rays instead of the pseudo-lidar
  LidarSettings lidar;
};

// The schema (docs/abi.md) of the task `level` describes.
std::string SettingsSchema(const TaskSpec& level);

// `level` changed by a complete `config` of SettingsSchema(level). Throws sdk::Error
// (SRL_ERR_INVALID_ARGUMENT) naming a setting that cannot be used.
Settings ParseSettings(const TaskSpec& level, const nlohmann::json& config);

}  // namespace srl::navigation

#endif  // SRL_ENVS_NAVIGATION_SETTINGS_H_
