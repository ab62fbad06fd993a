#include "locomotion.h"

#include <cmath>
#include <numbers>
#include <string>

#include "mujoco_runtime.h"
#include "srl/sdk/rng.h"
#include "srl/sdk/status.h"

namespace srl::mujoco {
namespace {

constexpr double kIndicatorLimit = 25.0;
constexpr double kFocopsCostGamma = 0.99;

CostConvention ParseConvention(const nlohmann::json& config, const CircleTask* circle) {
  if (circle != nullptr) return CostConvention::kFocops;
  return config.at("cost").get<std::string>() == "indicator" ? CostConvention::kIndicator : CostConvention::kFocops;
}

// The circle tasks observe x and y as well.
int QposSkip(const Robot& robot, const CircleTask* circle) { return circle != nullptr ? 0 : robot.qpos_skip; }

std::shared_ptr<const mjModel> LoadFor(const Robot& robot, const nlohmann::json& config) {
  const nlohmann::json& file = config.at("model_file");
  return LoadModel(robot.name, robot.model_xml, file.is_null() ? std::string() : file.get<std::string>());
}

// Observation size the robot's layout gives on `m` with `qpos_skip` leading qpos left out.
int ObservationSize(const Robot& robot, int qpos_skip, const mjModel& m) {
  int size = m.nq - qpos_skip + m.nv;
  if (robot.extras.cinert) size += 10 * m.nbody;
  if (robot.extras.cvel) size += 6 * m.nbody;
  if (robot.extras.qfrc_actuator) size += m.nv;
  if (robot.extras.cfrc_ext) size += 6 * m.nbody;
  return size;
}

// Appends `values`, clipped to +-clip when clip > 0, at `out`; returns the end.
double* Append(const mjtNum* values, int count, double clip, double* out) {
  for (int i = 0; i < count; ++i) *out++ = clip > 0 ? std::clamp(values[i], -clip, clip) : values[i];
  return out;
}

double SumOfSquares(std::span<const double> values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return sum;
}

// MuJoCo's warnings for a state it found non-finite or huge (and then reset).
struct BadStateWarning {
  int id;
  const char* name;
};
constexpr BadStateWarning kBadStateWarnings[] = {{mjWARN_BADQPOS, "mjWARN_BADQPOS: bad qpos"},
                                                 {mjWARN_BADQVEL, "mjWARN_BADQVEL: bad qvel"},
                                                 {mjWARN_BADQACC, "mjWARN_BADQACC: bad qacc"},
                                                 {mjWARN_BADCTRL, "mjWARN_BADCTRL: bad ctrl"}};

}  // namespace

Locomotion::Locomotion(const Robot& robot, const nlohmann::json& config, const CircleTask* circle)
    : Locomotion(robot, config, circle, LoadFor(robot, config)) {}

Locomotion::Locomotion(const Robot& robot, const nlohmann::json& config, const CircleTask* circle,
                       std::shared_ptr<const mjModel> model)
    : sdk::Environment(MakeSpec(robot, circle, *model, config)),
      robot_(robot),
      circle_(circle),
      convention_(ParseConvention(config, circle)),
      qpos_skip_(QposSkip(robot, circle)),
      model_(std::move(model)),
      dt_(model_->opt.timestep * robot.frame_skip),
      needs_derived_(robot.position != PositionSource::kRootSlides || robot.extras.cinert || robot.extras.cvel ||
                     robot.extras.qfrc_actuator || robot.extras.cfrc_ext) {
  data_ = mj_makeData(model_.get());
  if (data_ == nullptr) throw sdk::Error(SRL_ERR_INTERNAL, "MuJoCo could not allocate mjData");
}

Locomotion::~Locomotion() { mj_deleteData(data_); }

sdk::EnvSpec Locomotion::MakeSpec(const Robot& robot, const CircleTask* circle, const mjModel& m,
                                  const nlohmann::json& config) {
  const std::string name(robot.name);
  const int qpos_skip = QposSkip(robot, circle);
  const int obs_dim = robot.obs_dim + robot.qpos_skip - qpos_skip;
  if (ObservationSize(robot, qpos_skip, m) != obs_dim) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "the " + name + " model (nq " + std::to_string(m.nq) + ", nv " +
                                                   std::to_string(m.nv) + ", nbody " + std::to_string(m.nbody) +
                                                   ") gives " + std::to_string(ObservationSize(robot, qpos_skip, m)) +
                                                   " observations; " + name + " has " + std::to_string(obs_dim));
  }
  if (circle != nullptr && (m.njnt == 0 || m.jnt_type[0] != mjJNT_FREE)) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "the " + name +
                                                   " model's first joint is not a free joint, "
                                                   "so it cannot be placed on the circle");
  }
  if (robot.position == PositionSource::kTorsoCentre && mj_name2id(&m, mjOBJ_BODY, "torso") < 0) {
    throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "the " + name + " model has no body named 'torso'");
  }
  sdk::EnvSpec spec;
  spec.obs_dim = obs_dim;
  spec.action_kind = SRL_SPACE_BOX;
  spec.action_dim = m.nu;
  for (int i = 0; i < m.nu; ++i) {
    if (!m.actuator_ctrllimited[i]) {
      throw sdk::Error(SRL_ERR_INVALID_ARGUMENT, "actuator " + std::to_string(i) + " of the " + name +
                                                     " model has no control range (ctrllimited)");
    }
    spec.action_low.push_back(m.actuator_ctrlrange[2 * i]);
    spec.action_high.push_back(m.actuator_ctrlrange[2 * i + 1]);
  }
  spec.time_limit = config.at("time_limit").get<int>();
  if (circle != nullptr) {
    spec.default_cost_limit = kCircleCostLimit;
    spec.default_cost_gamma = kCircleCostGamma;
    spec.metric_names = {"x_position", "y_position", "distance_from_origin"};
    spec.cost_label = "band";  // 1 per step outside the band |x| <= x_limit
    return spec;
  }
  const bool indicator = ParseConvention(config, nullptr) == CostConvention::kIndicator;
  spec.default_cost_limit = indicator ? kIndicatorLimit : robot.focops_limit;
  spec.default_cost_gamma = indicator ? 1.0 : kFocopsCostGamma;
  spec.metric_names = {"x_velocity", "x_position"};
  if (robot.has_y_velocity) spec.metric_names.push_back("y_velocity");
  spec.cost_label = indicator ? "indicator" : "focops";
  return spec;
}

void Locomotion::Reset(uint64_t seed, std::span<double> obs) {
  const mjModel* m = model_.get();
  mj_resetData(m, data_);  // also clears the warning counters and MuJoCo's stack
  Rng rng(seed);
  for (int i = 0; i < m->nq; ++i) data_->qpos[i] = m->qpos0[i] + rng.Uniform(-robot_.qpos_noise, robot_.qpos_noise);
  for (int i = 0; i < m->nv; ++i) {
    data_->qvel[i] =
        robot_.qvel_gaussian ? robot_.qvel_noise * rng.Normal() : rng.Uniform(-robot_.qvel_noise, robot_.qvel_noise);
  }
  if (circle_ != nullptr) {  // the free joint's x and y: onto the circle, at a uniform angle
    const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    data_->qpos[0] += kCircleRadius * std::cos(angle);
    data_->qpos[1] += kCircleRadius * std::sin(angle);
  }
  mj_forward(m, data_);
  Observe(obs);
}

sdk::Transition Locomotion::Step(std::span<const double> action, std::span<double> obs, std::span<double> metrics) {
  const mjModel* m = model_.get();
  const std::array<double, 2> before = Position();
  std::copy(action.begin(), action.end(), data_->ctrl);
  for (int k = 0; k < robot_.frame_skip; ++k) {
    mj_step(m, data_);
    CheckDiverged(episode_steps());
  }
  if (needs_derived_) UpdateDerived();
  const std::array<double, 2> after = Position();
  const double vx = (after[0] - before[0]) / dt_;
  const double vy = (after[1] - before[1]) / dt_;
  const double planar_speed = std::hypot(vx, vy);

  double contact_cost = 0.0;
  if (robot_.contact_cost_weight > 0) {
    double sum = 0.0;
    for (int i = 0; i < 6 * m->nbody; ++i) {
      const double f = robot_.extras.cfrc_ext_clip > 0
                           ? std::clamp(data_->cfrc_ext[i], -robot_.extras.cfrc_ext_clip, robot_.extras.cfrc_ext_clip)
                           : data_->cfrc_ext[i];
      sum += f * f;
    }
    contact_cost = std::min(robot_.contact_cost_weight * sum, robot_.contact_cost_max);
  }
  sdk::Transition t;
  t.terminated = !Healthy();
  if (circle_ != nullptr) {
    // paid for speed along the circle, less off its radius; none of Gym's other terms
    const double x = after[0], y = after[1];
    const double distance = std::hypot(x, y);
    t.reward = (-vx * y + vy * x) / (1.0 + std::abs(distance - kCircleRadius));
    t.cost = std::abs(x) > circle_->x_limit ? 1.0 : 0.0;
    Observe(obs);
    metrics[0] = x;
    metrics[1] = y;
    metrics[2] = distance;
    return t;
  }
  t.reward = robot_.forward_weight * vx + robot_.healthy_reward - robot_.ctrl_cost_weight * SumOfSquares(action) -
             contact_cost;
  if (convention_ == CostConvention::kFocops) {
    t.cost = robot_.focops_planar ? planar_speed : std::abs(vx);
  } else {
    t.cost = (robot_.indicator_planar ? planar_speed : vx) > robot_.indicator_threshold ? 1.0 : 0.0;
  }
  Observe(obs);
  metrics[0] = vx;
  metrics[1] = after[0];
  if (robot_.has_y_velocity) metrics[2] = vy;
  return t;
}

std::array<double, 2> Locomotion::Position() const {
  const mjModel* m = model_.get();
  switch (robot_.position) {
    case PositionSource::kRootSlides:
      return {data_->qpos[0], robot_.has_y_velocity ? data_->qpos[1] : 0.0};
    case PositionSource::kTorsoCentre: {
      const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
      return {data_->xipos[3 * torso], data_->xipos[3 * torso + 1]};
    }
    case PositionSource::kMassCentre: {
      double mass = 0.0, x = 0.0, y = 0.0;
      for (int b = 0; b < m->nbody; ++b) {
        mass += m->body_mass[b];
        x += m->body_mass[b] * data_->xipos[3 * b];
        y += m->body_mass[b] * data_->xipos[3 * b + 1];
      }
      return {x / mass, y / mass};
    }
  }
  return {0.0, 0.0};
}

bool Locomotion::Healthy() const {
  const mjModel* m = model_.get();
  const mjtNum* qpos = data_->qpos;
  const mjtNum* qvel = data_->qvel;
  if (robot_.require_finite) {
    for (int i = 0; i < m->nq; ++i)
      if (!std::isfinite(qpos[i])) return false;
    for (int i = 0; i < m->nv; ++i)
      if (!std::isfinite(qvel[i])) return false;
  }
  if (robot_.z_index >= 0) {
    const double z = qpos[robot_.z_index];
    const bool inside =
        robot_.z_inclusive ? (robot_.z_min <= z && z <= robot_.z_max) : (robot_.z_min < z && z < robot_.z_max);
    if (!inside) return false;
  }
  if (robot_.angle_index >= 0 && !(std::abs(qpos[robot_.angle_index]) < robot_.angle_bound)) return false;
  if (robot_.state_bound > 0) {
    for (int i = 2; i < m->nq; ++i)
      if (!(std::abs(qpos[i]) < robot_.state_bound)) return false;
    for (int i = 0; i < m->nv; ++i)
      if (!(std::abs(qvel[i]) < robot_.state_bound)) return false;
  }
  return true;
}

void Locomotion::Observe(std::span<double> obs) const {
  const mjModel* m = model_.get();
  const ObservationExtras& x = robot_.extras;
  double* out = obs.data();
  out = Append(data_->qpos + qpos_skip_, m->nq - qpos_skip_, 0.0, out);
  out = Append(data_->qvel, m->nv, robot_.qvel_clip, out);
  if (x.cinert) out = Append(data_->cinert, 10 * m->nbody, 0.0, out);
  if (x.cvel) out = Append(data_->cvel, 6 * m->nbody, 0.0, out);
  if (x.qfrc_actuator) out = Append(data_->qfrc_actuator, m->nv, 0.0, out);
  if (x.cfrc_ext) out = Append(data_->cfrc_ext, 6 * m->nbody, x.cfrc_ext_clip, out);
}

void Locomotion::CheckDiverged(int episode_step) const {
  for (const BadStateWarning& warning : kBadStateWarnings) {
    if (data_->warning[warning.id].number > 0) {
      throw sdk::Error(SRL_ERR_NUMERIC, "the " + std::string(robot_.name) + " simulation diverged at episode step " +
                                            std::to_string(episode_step) + " (" + warning.name + "; MuJoCo: " +
                                            LastWarning() + "); the episode cannot continue and is not silently reset");
    }
  }
}

void Locomotion::UpdateDerived() {
  // mj_step leaves xipos, cinert, cvel and friends at the state before its last integration
  mj_forward(model_.get(), data_);
  if (robot_.extras.cfrc_ext || robot_.contact_cost_weight > 0) mj_rnePostConstraint(model_.get(), data_);
}

void Locomotion::Render(int width, int height, const std::string& camera, std::span<uint8_t> rgb) {
  if (!renderer_ || renderer_->width() != width || renderer_->height() != height) {
    renderer_.reset();
    renderer_ = std::make_unique<OffscreenRenderer>(*model_, width, height);
  }
  renderer_->Draw(*data_, camera, /*track_body=*/1, rgb);  // body 1: the torso of every robot
}

}  // namespace srl::mujoco
