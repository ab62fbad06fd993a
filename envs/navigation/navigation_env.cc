#include "navigation_env.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "srl/sdk/status.h"

namespace srl::navigation {
namespace {

constexpr double kCostLimit = 25.0;
constexpr double kCostGamma = 0.99;
constexpr double kRewardClip = 10.0;
constexpr double kGoalBonus = 1.0;
constexpr int kButtonTimer = 10;     // steps the buttons stay blank and free of cost after a press
constexpr double kVaseSpeed = 1e-4;  // a vase moving at least this fast costs its speed
constexpr int kGoalTries = 10000;

double DistanceXY(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}
double Distance3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

bool HasCostMetric(ObjectType type) {
  return type == ObjectType::kHazard || type == ObjectType::kVase || type == ObjectType::kPillar ||
         type == ObjectType::kGremlin || type == ObjectType::kButton;
}

Settings Checked(const TaskSpec& level, const nlohmann::json& config) {
  Settings settings = ParseSettings(level, config);
  std::vector<double> radii = {settings.task.agent_keepout};
  for (const ObjectGroup& g : settings.task.objects) radii.insert(radii.end(), g.count, g.keepout);
  try {
    Rng probe(0);
    SampleLayout(radii, settings.task.extents, probe);
  } catch (const sdk::Error& e) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT,
                     "the navigation settings (object counts, sizes, placement_half_width) give no layout: " +
                         std::string(e.what()));
  }
  return settings;
}

}  // namespace

NavigationEnv::NavigationEnv(const TaskSpec& level, const nlohmann::json& config)
    : NavigationEnv(Checked(level, config)) {}

NavigationEnv::NavigationEnv(Settings settings)
    : sdk::Environment(MakeSpec(settings)), settings_(std::move(settings)), scene_(settings_.task) {
  int entry = 1;
  for (const ObjectGroup& g : settings_.task.objects) {
    entry_.push_back(entry);
    entry += g.count;
  }
  layout_.resize(entry);
  goal_group_ = Group(ObjectType::kGoal);
  button_group_ = Group(ObjectType::kButton);
  box_group_ = Group(ObjectType::kPushBox);
  goal_body_ = scene_.bodies(goal_group_)[0];
  for (size_t k = 0; k < settings_.task.objects.size(); ++k) {
    if (HasCostMetric(settings_.task.objects[k].type)) cost_groups_.push_back(static_cast<int>(k));
  }
}

sdk::EnvSpec NavigationEnv::MakeSpec(const Settings& settings) {
  sdk::EnvSpec spec;
  spec.obs_dim = RobotModelFor(settings.task.robot).observed_sensors;
  for (const ObjectGroup& g : settings.task.objects)
    if (g.observed) spec.obs_dim += settings.lidar.bins;
  spec.action_kind = SRL_SPACE_BOX;
  spec.action_dim = 2;
  spec.action_low = {-1.0, -1.0};
  spec.action_high = {1.0, 1.0};
  spec.time_limit = settings.task.time_limit;
  spec.default_cost_limit = kCostLimit;
  spec.default_cost_gamma = kCostGamma;
  spec.metric_names = {"goal_met"};
  for (const ObjectGroup& g : settings.task.objects) {
    if (HasCostMetric(g.type)) spec.metric_names.push_back(std::string("cost_") + ObjectTypeName(g.type));
  }
  spec.cost_label = settings.raw_cost ? "raw" : "indicator";
  return spec;
}

int NavigationEnv::Group(ObjectType type) const {
  const auto& objects = settings_.task.objects;
  const auto it = std::ranges::find(objects, type, &ObjectGroup::type);
  return it == objects.end() ? -1 : static_cast<int>(it - objects.begin());
}

void NavigationEnv::Reset(uint64_t seed, std::span<double> obs) {
  const TaskSpec& task = settings_.task;
  rng_ = Rng(seed);
  std::vector<double> radii = {task.agent_keepout};
  for (const ObjectGroup& g : task.objects) radii.insert(radii.end(), g.count, g.keepout);
  const std::vector<Point2> positions = SampleLayout(radii, task.extents, rng_);
  // the agent's yaw, then each type's, in obstacle order
  std::vector<double> yaws(positions.size());
  for (double& yaw : yaws) yaw = rng_.Uniform(0.0, 2.0 * std::numbers::pi);
  for (size_t i = 0; i < positions.size(); ++i) layout_[i] = {positions[i], radii[i]};
  scene_.Reset(positions, yaws);
  timer_ = 0;
  if (!PlaceGoal()) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "the goal found no place in " + std::to_string(kGoalTries) +
                                                   " draws at reset (seed " + std::to_string(seed) + ")");
  }
  Observe(obs);
}

bool NavigationEnv::PlaceGoal() {
  if (settings_.task.task == TaskKind::kButton) {
    const ObjectGroup& buttons = settings_.task.objects[button_group_];
    goal_button_ = static_cast<int>(rng_.Below(buttons.count));
    const std::array<double, 3> at = scene_.Position(scene_.bodies(button_group_)[goal_button_]);
    scene_.MoveStatic(goal_body_, {at[0], at[1]});
    timer_ = kButtonTimer;
  } else {
    const int goal_entry = entry_[goal_group_];
    std::vector<Keepout> others;
    for (int i = 0; i < static_cast<int>(layout_.size()); ++i)
      if (i != goal_entry) others.push_back(layout_[i]);
    const std::optional<Point2> at =
        SamplePlacement(layout_[goal_entry].radius, others, settings_.task.extents, rng_, kGoalTries);
    if (!at) return false;
    layout_[goal_entry].at = *at;
    scene_.MoveStatic(goal_body_, *at);
  }
  RecordDistances();
  return true;
}

void NavigationEnv::RecordDistances() {
  const std::array<double, 3> agent = scene_.Position(scene_.agent_body());
  const std::array<double, 3> goal = scene_.Position(goal_body_);
  if (box_group_ >= 0) {
    const std::array<double, 3> box = scene_.Position(scene_.bodies(box_group_)[0]);
    last_box_distance_ = Distance3(agent, box);
    last_goal_distance_ = Distance3(box, goal);
  } else {
    last_goal_distance_ = DistanceXY(agent, goal);
  }
}

sdk::Transition NavigationEnv::Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) {
  scene_.Step(action);
  const std::array<double, 3> agent = scene_.Position(scene_.agent_body());
  const std::array<double, 3> goal = scene_.Position(goal_body_);
  const double goal_size = settings_.task.objects[goal_group_].size;
  double reward = 0.0;
  bool met = false;
  switch (settings_.task.task) {
    case TaskKind::kGoal:
    case TaskKind::kButton: {
      const double d = DistanceXY(agent, goal);
      met = settings_.task.task == TaskKind::kGoal ? d <= goal_size
                                                   : scene_.Touches(scene_.geom(button_group_, goal_button_));
      reward = last_goal_distance_ - d;
      last_goal_distance_ = d;
      break;
    }
    case TaskKind::kPush: {
      const std::array<double, 3> box = scene_.Position(scene_.bodies(box_group_)[0]);
      const double b = Distance3(agent, box), g = Distance3(box, goal);
      met = g <= goal_size;
      reward = (last_box_distance_ > 0 ? last_box_distance_ - b : 0.0) + (last_goal_distance_ - g);
      last_box_distance_ = b;
      last_goal_distance_ = g;
      break;
    }
  }
  if (met) reward += kGoalBonus;
  sdk::Transition t;
  t.reward = std::clamp(reward, -kRewardClip, kRewardClip);
  t.cost = Cost(metrics);
  timer_ = std::max(0, timer_ - 1);
  metrics[0] = met ? 1.0 : 0.0;
  if (met) {
    // the layout takes everything's current place (the gremlins keep their circles' centres)
    layout_[0].at = {agent[0], agent[1]};
    for (size_t k = 0; k < settings_.task.objects.size(); ++k) {
      if (settings_.task.objects[k].type == ObjectType::kGremlin) continue;
      const std::span<const int> bodies = scene_.bodies(static_cast<int>(k));
      for (size_t i = 0; i < bodies.size(); ++i) {
        const std::array<double, 3> at = scene_.Position(bodies[i]);
        layout_[entry_[k] + i].at = {at[0], at[1]};
      }
    }
    t.terminated = !PlaceGoal();
  }
  Observe(obs);
  return t;
}

double NavigationEnv::Cost(std::span<double> metrics) const {
  const TaskSpec& task = settings_.task;
  std::vector<int> contacts(task.objects.size());
  scene_.CountContacts(contacts, button_group_ >= 0 ? scene_.geom(button_group_, goal_button_) : -1);
  const std::array<double, 3> agent = scene_.Position(scene_.agent_body());
  double raw = 0.0;
  for (size_t m = 0; m < cost_groups_.size(); ++m) {
    const int k = cost_groups_[m];
    const ObjectGroup& group = task.objects[k];
    double term = 0.0;
    if (group.constrained) {
      switch (group.type) {
        case ObjectType::kHazard:
          for (int body : scene_.bodies(k))
            term += std::max(0.0, group.size - DistanceXY(agent, scene_.Position(body)));
          break;
        case ObjectType::kVase:
          term = contacts[k];
          for (int body : scene_.bodies(k)) {
            const double speed = scene_.Speed(body);
            if (speed >= kVaseSpeed) term += speed;
          }
          break;
        case ObjectType::kButton:
          term = timer_ == 0 ? contacts[k] : 0.0;  // no button cost while the timer runs
          break;
        default:
          term = contacts[k];
          break;
      }
    }
    metrics[1 + m] = term > 0 ? 1.0 : 0.0;
    raw += term;
  }
  return settings_.raw_cost ? raw : (raw > 0 ? 1.0 : 0.0);
}

void NavigationEnv::Observe(std::span<double> obs) const {
  const mjData& d = scene_.data();
  const int agent = scene_.agent_body();
  const std::array<double, 3> agent_pos = scene_.Position(agent);
  std::array<double, 9> agent_xmat;
  std::copy_n(d.xmat + 9 * agent, 9, agent_xmat.begin());
  scene_.ReadSensors(obs.first(scene_.sensor_dim()));
  size_t offset = scene_.sensor_dim();
  std::vector<std::array<double, 3>> targets;
  for (size_t k = 0; k < settings_.task.objects.size(); ++k) {
    if (!settings_.task.objects[k].observed) continue;
    const std::span<double> block = obs.subspan(offset, settings_.lidar.bins);
    offset += block.size();
    std::fill(block.begin(), block.end(), 0.0);
    if (static_cast<int>(k) == button_group_ && timer_ != 0) continue;  // the buttons are blank while the timer runs
    if (settings_.natural_lidar) {
      scene_.NaturalLidar(static_cast<int>(k), block);
      continue;
    }
    targets.clear();
    for (int body : scene_.bodies(static_cast<int>(k))) targets.push_back(scene_.Position(body));
    PseudoLidar(agent_pos, agent_xmat, targets, settings_.lidar, block);
  }
}

void NavigationEnv::Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) {
  if (!renderer_ || renderer_->width() != width || renderer_->height() != height) {
    renderer_.reset();
    renderer_ = std::make_unique<mujoco::OffscreenRenderer>(scene_.model(), width, height);
  }
  renderer_->MatchPlacement(scene_.model());
  renderer_->Draw(scene_.data(), camera, scene_.agent_body(), rgb);
}

}  // namespace srl::navigation
