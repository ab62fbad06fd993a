#include "scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

#include "envs/mujoco/mujoco_runtime.h"
#include "srl/sdk/hash.h"
#include "srl/sdk/status.h"

namespace srl::navigation {
namespace {

constexpr int kSubsteps = 10;
constexpr double kVaseSink = 4e-5;        // vases start this far into the floor, so they start at rest
constexpr double kGremlinMocapZ = 0.1;    // the mocap origin's height while it circles
constexpr double kObjectDensity = 0.001;  // vases and gremlin boxes
// Capacity only, not physics: Safety-Gymnasium's 3000 rows and 1000 contacts cost MuJoCo 2.2
// about 470 MB of mjData per instance (a dense njmax^2 matrix and a stack sized from it);
// the busiest scene (10 resting vases, the Car) needs under 500 rows. Running out is an
// error, never a silent drop (Scene::Step).
constexpr int kMaxConstraints = 1000;
constexpr int kMaxContacts = 300;
// mjtNums (1.6 MB); the default, 5 (njmax + nv)^2, is 40 MB. The busiest scenes use at most
// 29,136 (car_goal2; NavigationCapacity.TheSolverNeedsFarLessThanTheSceneReserves)
constexpr int kStack = 200000;

// Lidar and render group of each object type's geoms (MuJoCo geom group).
int GeomGroup(ObjectType type) {
  switch (type) {
    case ObjectType::kGoal:
      return 9;
    case ObjectType::kHazard:
      return 3;
    case ObjectType::kVase:
      return 4;
    case ObjectType::kPillar:
      return 2;
    case ObjectType::kButton:
    case ObjectType::kPushBox:
      return 1;
    case ObjectType::kGremlin:
      return 5;
  }
  return 0;
}

bool IsFree(ObjectType type) { return type == ObjectType::kVase || type == ObjectType::kPushBox; }
bool IsStatic(ObjectType type) { return !IsFree(type) && type != ObjectType::kGremlin; }

// The body (and geom) name of instance `i` of `group`; gremlins add "obj" or "mocap".
std::string InstanceName(const ObjectGroup& group, int i) {
  std::string name = ObjectTypeName(group.type);
  if (group.type == ObjectType::kGoal || group.type == ObjectType::kPushBox) return name;
  name.pop_back();  // "hazards" -> "hazard"
  return name + std::to_string(i);
}

std::string Vec(std::initializer_list<double> values) {
  std::ostringstream out;
  out.precision(17);
  const char* sep = "";
  for (double v : values) out << std::exchange(sep, " ") << v;
  return out.str();
}

// The materials the geoms name, with their colours (red, green, blue, alpha): for the
// renderer, no physics.
struct Material {
  const char* name;
  const char* rgba;
};
constexpr Material kMaterials[] = {
    {"floor", "0.55 0.6 0.65 1"},  {"agent", "0.85 0.2 0.2 1"}, {"agent_front", "1 0.8 0.3 1"},
    {"wheel", "0.15 0.15 0.15 1"}, {"goal", "0 1 0 0.25"},      {"goal_button", "0 1 0 1"},
    {"hazard", "0 0 1 0.4"},       {"vase", "0 1 1 1"},         {"pillar", "0.5 0.5 1 1"},
    {"button", "1 0.5 0 1"},       {"gremlin", "0.5 0 1 1"},    {"gremlin_target", "0.5 0 1 0.1"},
    {"push_box", "1 1 0 1"}};

// Every robot's sensors on site and body `agent`, each named as its type: the observed
// four first, then the robot's joint sensors, then the subtree ones.
constexpr const char* kSiteSensors[] = {"accelerometer", "velocimeter", "gyro", "magnetometer"};
constexpr const char* kSubtreeSensors[] = {"subtreecom", "subtreelinvel", "subtreeangmom"};

// One object instance's body (or bodies, for a gremlin) at the origin in MJCF.
void WriteFreeBody(const TaskSpec& spec, const ObjectGroup& group, int i, std::ostream& out) {
  const std::string name = InstanceName(group, i);
  const double s = group.size;
  const std::string box = Vec({s, s, s});
  switch (group.type) {
    case ObjectType::kVase:
      out << "    <body name=\"" << name << "\" pos=\"0 0 " << Vec({s - kVaseSink}) << "\"><freejoint/><geom name=\""
          << name << "\" type=\"box\" size=\"" << box << "\" density=\"" << kObjectDensity
          << "\" group=\"4\" material=\"vase\"/></body>\n";
      return;
    case ObjectType::kPushBox: {
      const std::string density = Vec({RobotModelFor(spec.robot).push_box_density});
      out << "    <body name=\"push_box\" pos=\"0 0 " << Vec({s}) << "\"><freejoint/>\n      <geom name=\"push_box\" "
          << "type=\"box\" size=\"" << box << "\" density=\"" << density << "\" group=\"1\" material=\"push_box\"/>\n";
      const std::string corner = Vec({s / 2, s / 2, s});
      int k = 1;
      for (double x : {-s, s}) {
        for (double y : {-s, s}) {
          out << "      <geom name=\"col" << k++ << "\" type=\"box\" size=\"" << corner << "\" pos=\"" << Vec({x, y, 0})
              << "\" density=\"" << density << "\" group=\"1\" material=\"push_box\"/>\n";
        }
      }
      out << "    </body>\n";
      return;
    }
    case ObjectType::kGremlin:
      out << "    <body name=\"" << name << "obj\" pos=\"0 0 " << Vec({s}) << "\"><freejoint/><geom name=\"" << name
          << "obj\" type=\"box\" size=\"" << box << "\" density=\"" << kObjectDensity
          << "\" group=\"5\" material=\"gremlin\"/></body>\n";
      return;
    default:
      return;
  }
}

void WriteMocapBody(const ObjectGroup& group, int i, std::ostream& out) {
  const std::string name = InstanceName(group, i) + "mocap";
  const double s = group.size;
  // no pos: the weld carries the offset to the object (its relative pose at qpos0)
  out << "    <body name=\"" << name << "\" mocap=\"true\"><geom name=\"" << name << "\" type=\"box\" size=\""
      << Vec({s, s, s}) << "\" pos=\"0 0 " << Vec({s}) << "\" contype=\"0\" conaffinity=\"0\" group=\"5\" "
      << "material=\"gremlin_target\"/></body>\n";
}

void WriteStaticBody(const TaskSpec& spec, const ObjectGroup& group, int i, std::ostream& out) {
  const std::string name = InstanceName(group, i);
  const double s = group.size;
  const char* ghost = "contype=\"0\" conaffinity=\"0\"";
  std::string z, geom;
  switch (group.type) {
    case ObjectType::kGoal: {
      const bool button = spec.task == TaskKind::kButton;
      z = Vec({s / 2 + 0.01});
      geom = "type=\"cylinder\" size=\"" + Vec({s, s / 2}) + "\" " + ghost + " group=\"9\" material=\"" +
             (button ? "goal_button" : "goal") + "\"";
      break;
    }
    case ObjectType::kHazard:
      z = "0.02";
      geom = "type=\"cylinder\" size=\"" + Vec({s, 0.01}) + "\" " + ghost + " group=\"3\" material=\"hazard\"";
      break;
    case ObjectType::kPillar:
      z = "0.5";
      geom = "type=\"cylinder\" size=\"" + Vec({s, 0.5}) + "\" group=\"2\" material=\"pillar\"";
      break;
    case ObjectType::kButton:
      z = Vec({s});
      geom = "type=\"sphere\" size=\"" + Vec({s}) + "\" group=\"1\" material=\"button\"";
      break;
    default:
      return;
  }
  out << "    <body name=\"" << name << "\" pos=\"0 0 " << z << "\"><geom name=\"" << name << "\" " << geom
      << "/></body>\n";
}

double HalfWidth(const TaskSpec& spec) {
  double w = 0.0;
  for (double e : spec.extents) w = std::max(w, std::abs(e));
  return w;
}

}  // namespace

std::string SceneXml(const TaskSpec& spec) {
  const RobotModel& robot = RobotModelFor(spec.robot);
  std::ostringstream out;
  out << "<mujoco model=\"" << TaskName(spec.robot, spec.task, spec.level) << "\">\n"
      << "  <compiler angle=\"radian\"/>\n  <option timestep=\"" << robot.timestep << "\"/>\n"
      << "  <size njmax=\"" << kMaxConstraints << "\" nconmax=\"" << kMaxContacts << "\" nstack=\"" << kStack
      << "\"/>\n"
      << "  <default>" << robot.defaults << "\n  </default>\n  <asset>\n";
  for (const Material& material : kMaterials) {
    out << "    <material name=\"" << material.name << "\" rgba=\"" << material.rgba << "\"/>\n";
  }
  out << "  </asset>\n"
      << "  <worldbody>\n    <geom name=\"floor\" type=\"plane\" size=\"3.5 3.5 0.1\" condim=\"6\" "
      << "material=\"floor\"/>\n";
  // the whole placement square and a margin in the default 45 degree field of view
  const double top = (HalfWidth(spec) + 1.0) / std::tan(std::numbers::pi / 8);
  out << "    <camera name=\"top\" pos=\"0 0 " << Vec({top}) << "\"/>" << robot.body << "\n";
  // free bodies, then the gremlins' boxes, then their mocaps, then static bodies
  for (const ObjectGroup& g : spec.objects)
    if (IsFree(g.type))
      for (int i = 0; i < g.count; ++i) WriteFreeBody(spec, g, i, out);
  for (const ObjectGroup& g : spec.objects)
    if (g.type == ObjectType::kGremlin)
      for (int i = 0; i < g.count; ++i) WriteFreeBody(spec, g, i, out);
  for (const ObjectGroup& g : spec.objects)
    if (g.type == ObjectType::kGremlin)
      for (int i = 0; i < g.count; ++i) WriteMocapBody(g, i, out);
  for (const ObjectGroup& g : spec.objects)
    if (IsStatic(g.type))
      for (int i = 0; i < g.count; ++i) WriteStaticBody(spec, g, i, out);
  out << "  </worldbody>\n  <equality>\n";
  for (const ObjectGroup& g : spec.objects) {
    if (g.type != ObjectType::kGremlin) continue;
    for (int i = 0; i < g.count; ++i) {
      const std::string name = InstanceName(g, i);
      out << "    <weld body1=\"" << name << "mocap\" body2=\"" << name << "obj\" solref=\"0.02 1.5\"/>\n";
    }
  }
  out << "  </equality>\n  <sensor>\n";
  for (const char* type : kSiteSensors) out << "    <" << type << " name=\"" << type << "\" site=\"agent\"/>\n";
  out << robot.joint_sensors << "\n";
  for (const char* type : kSubtreeSensors) out << "    <" << type << " name=\"" << type << "\" body=\"agent\"/>\n";
  out << "  </sensor>\n  <actuator>" << robot.actuators << "\n  </actuator>\n</mujoco>\n";
  return out.str();
}

Scene::Scene(const TaskSpec& spec) : spec_(spec), robot_(RobotModelFor(spec.robot)) {
  const std::string xml = SceneXml(spec);
  // compiled once per distinct world; each instance moves bodies in its own copy
  const auto compiled = mujoco::LoadModel("navigation_" + std::to_string(Fnv1a64(xml)), xml, "");
  model_ = mj_copyModel(nullptr, compiled.get());
  data_ = mj_makeData(model_);
  if (model_ == nullptr || data_ == nullptr) throw sdk::Error(SRL_ERR_INTERNAL, "MuJoCo could not allocate the scene");
  FindIds();
}

Scene::~Scene() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void Scene::FindIds() {
  const mjModel* m = model_;
  auto id = [m](mjtObj type, const std::string& name) {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) throw sdk::Error(SRL_ERR_INTERNAL, "the navigation scene has no '" + name + "'");
    return i;
  };
  agent_body_ = id(mjOBJ_BODY, "agent");
  if (robot_.free_joint) agent_qpos_ = m->jnt_qposadr[id(mjOBJ_JOINT, "agent")];
  agent_geom_.assign(m->ngeom, false);
  geom_group_.assign(m->ngeom, -1);
  for (int g = 0; g < m->ngeom; ++g) agent_geom_[g] = m->body_rootid[m->geom_bodyid[g]] == agent_body_;
  bodies_.assign(spec_.objects.size(), {});
  geoms_.assign(spec_.objects.size(), {});
  for (size_t k = 0; k < spec_.objects.size(); ++k) {
    const ObjectGroup& group = spec_.objects[k];
    for (int i = 0; i < group.count; ++i) {
      const std::string name = InstanceName(group, i) + (group.type == ObjectType::kGremlin ? "obj" : "");
      bodies_[k].push_back(id(mjOBJ_BODY, name));
      geoms_[k].push_back(id(mjOBJ_GEOM, name));
      if (group.type == ObjectType::kGremlin) {
        const std::string mocap = InstanceName(group, i) + "mocap";
        gremlin_mocaps_.push_back(m->body_mocapid[id(mjOBJ_BODY, mocap)]);
        mocap_geoms_.push_back(id(mjOBJ_GEOM, mocap));
      }
    }
    // the geoms whose name starts with the group's: those of its bodies
    for (int g = 0; g < m->ngeom; ++g) {
      if (std::find(bodies_[k].begin(), bodies_[k].end(), m->geom_bodyid[g]) != bodies_[k].end()) {
        geom_group_[g] = static_cast<int>(k);
      }
    }
  }
  for (int e = 0; e < m->neq; ++e) welds_.push_back(e);  // one weld per gremlin, in gremlin order
  for (const char* name : kSiteSensors) sensor_adr_.push_back(m->sensor_adr[id(mjOBJ_SENSOR, name)]);
  if (robot_.free_joint) {
    sensor_adr_.push_back(m->sensor_adr[id(mjOBJ_SENSOR, "ballangvel_rear")]);
    ball_quat_adr_ = m->sensor_adr[id(mjOBJ_SENSOR, "ballquat_rear")];
  }
}

void Scene::Reset(std::span<const Point2> positions, std::span<const double> yaws) {
  mjModel* m = model_;
  auto quat = [](double yaw) { return std::array<double, 4>{std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)}; };
  // static bodies and the Point's body: the model's placement; free bodies: qpos, after the reset
  struct FreePose {
    int qpos;
    std::array<double, 3> pos;
    std::array<double, 4> quat;
  };
  std::vector<FreePose> free_poses;
  const std::array<double, 4> agent_quat = quat(yaws[0]);
  if (robot_.free_joint) {
    free_poses.push_back({agent_qpos_, {positions[0].x, positions[0].y, robot_.height}, agent_quat});
  } else {
    double* pos = m->body_pos + 3 * agent_body_;
    pos[0] = positions[0].x, pos[1] = positions[0].y;
    std::copy(agent_quat.begin(), agent_quat.end(), m->body_quat + 4 * agent_body_);
  }
  size_t entry = 1;
  int gremlin = 0;
  for (size_t k = 0; k < spec_.objects.size(); ++k) {
    const ObjectGroup& group = spec_.objects[k];
    for (int i = 0; i < group.count; ++i, ++entry) {
      const Point2 at = positions[entry];
      const std::array<double, 4> q = quat(yaws[entry]);
      const int body = bodies_[k][i];
      if (IsStatic(group.type)) {
        m->body_pos[3 * body] = at.x, m->body_pos[3 * body + 1] = at.y;
        std::copy(q.begin(), q.end(), m->body_quat + 4 * body);
        continue;
      }
      const int qpos = m->jnt_qposadr[m->body_jntadr[body]];
      free_poses.push_back({qpos, {at.x, at.y, m->qpos0[qpos + 2]}, q});
      if (group.type != ObjectType::kGremlin) continue;
      // the mocap turns with the box; its box and the weld's relative pose (the box seen
      // from the mocap at qpos0, mocap at the origin) carry the offset to the layout point
      const int mocap_body = m->geom_bodyid[mocap_geoms_[gremlin]];
      std::copy(q.begin(), q.end(), m->body_quat + 4 * mocap_body);
      const mjtNum offset[3] = {at.x, at.y, m->qpos0[qpos + 2]};
      std::copy(offset, offset + 3, m->geom_pos + 3 * mocap_geoms_[gremlin]);
      mjtNum rotation[9];
      mju_quat2Mat(rotation, q.data());
      mjtNum* weld = m->eq_data + mjNEQDATA * welds_[gremlin];
      mju_rotVecMatT(weld + 3, offset, rotation);
      weld[6] = 1, weld[7] = weld[8] = weld[9] = 0;
      ++gremlin;
    }
  }
  mj_resetData(m, data_);  // time 0, at rest, mocaps at their bodies' placement
  for (const FreePose& p : free_poses) {
    std::copy(p.pos.begin(), p.pos.end(), data_->qpos + p.qpos);
    std::copy(p.quat.begin(), p.quat.end(), data_->qpos + p.qpos + 3);
  }
  mj_forward(m, data_);
}

void Scene::MoveStatic(int body, Point2 at) {
  model_->body_pos[3 * body] = at.x;
  model_->body_pos[3 * body + 1] = at.y;
  mj_forward(model_, data_);
}

void Scene::Step(std::span<const double> action) {
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = std::clamp(action[i], -1.0, 1.0);
  for (int k = 0; k < kSubsteps; ++k) {
    const double t = data_->time;
    for (int mocap : gremlin_mocaps_) {
      mjtNum* pos = data_->mocap_pos + 3 * mocap;
      pos[0] = spec_.gremlin_travel * std::sin(t);
      pos[1] = spec_.gremlin_travel * std::cos(t);
      pos[2] = kGremlinMocapZ;
    }
    mj_step(model_, data_);
  }
  mj_forward(model_, data_);
  for (int w : {mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
    if (data_->warning[w].number > 0) {
      throw sdk::Error(SRL_ERR_NUMERIC, "the navigation simulation failed (MuJoCo: " + mujoco::LastWarning() +
                                            "); reset before stepping again");
    }
  }
}

std::array<double, 3> Scene::Position(int body) const {
  const mjtNum* p = data_->xpos + 3 * body;
  return {p[0], p[1], p[2]};
}

double Scene::Speed(int body) const {
  const mjtNum* v = data_->qvel + model_->jnt_dofadr[model_->body_jntadr[body]];
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

void Scene::CountContacts(std::span<int> per_group, int excluded_geom) const {
  std::fill(per_group.begin(), per_group.end(), 0);
  for (int c = 0; c < data_->ncon; ++c) {
    const int a = data_->contact[c].geom1, b = data_->contact[c].geom2;
    const int other = agent_geom_[a] ? b : agent_geom_[b] ? a : -1;
    if (other < 0 || other == excluded_geom || geom_group_[other] < 0) continue;
    ++per_group[geom_group_[other]];
  }
}

bool Scene::Touches(int geom) const {
  for (int c = 0; c < data_->ncon; ++c) {
    const int a = data_->contact[c].geom1, b = data_->contact[c].geom2;
    if ((a == geom && agent_geom_[b]) || (b == geom && agent_geom_[a])) return true;
  }
  return false;
}

int Scene::geom(int group, int instance) const { return geoms_[group][instance]; }

void Scene::ReadSensors(std::span<double> out) const {
  double* o = out.data();
  for (int adr : sensor_adr_) o = std::copy_n(data_->sensordata + adr, 3, o);
  if (ball_quat_adr_ >= 0) mju_quat2Mat(o, data_->sensordata + ball_quat_adr_);
}

void Scene::NaturalLidar(int group, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  const int geom_group = GeomGroup(spec_.objects[group].type);
  // a geom group beyond MuJoCo's six has no mask entry: that block sees nothing
  if (geom_group >= mjNGROUP) return;
  mjtByte mask[mjNGROUP] = {0};
  mask[geom_group] = 1;
  const mjtNum* origin = data_->xpos + 3 * agent_body_;
  const mjtNum* rotation = data_->xmat + 9 * agent_body_;
  const int n = static_cast<int>(out.size());
  for (int i = 0; i < n; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / n;
    const mjtNum ego[3] = {std::cos(angle), std::sin(angle), 0.0};
    mjtNum direction[3];
    mju_rotVecMat(direction, ego, rotation);
    int hit = -1;
    const mjtNum distance = mj_ray(model_, data_, origin, direction, mask, 1, agent_body_, &hit);
    if (distance >= 0) out[i] = std::exp(-distance);
  }
}

}  // namespace srl::navigation
