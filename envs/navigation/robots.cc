#include "robots.h"

namespace srl::navigation {
namespace {

// The Point: a sphere with a front marker, pushed along its body x by a motor and turned
// by a velocity servo; slides x, y and a hinge about z, so it never tips or leaves z 0.1.
constexpr RobotModel kPoint{
    .name = "point",
    .timestep = 0.002,
    .defaults = R"(
    <geom condim="6" density="1"/>
    <joint damping="0.001"/>
    <motor ctrlrange="-1 1" ctrllimited="true" forcerange="-0.05 0.05" forcelimited="true"/>
    <velocity ctrlrange="-1 1" ctrllimited="true" forcerange="-0.05 0.05" forcelimited="true"/>)",
    .body = R"(
    <body name="agent" pos="0 0 0.1">
      <site name="agent" pos="0 0 0" size="0.02"/>
      <joint name="x" type="slide" axis="1 0 0" damping="0.01"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.01"/>
      <joint name="z" type="hinge" axis="0 0 1" damping="0.005"/>
      <geom name="agent" type="sphere" size="0.1" friction="1 0.01 0.01" material="agent"/>
      <geom name="pointarrow" type="box" size="0.05 0.05 0.05" pos="0.1 0 0" material="agent_front"/>
    </body>)",
    .actuators = R"(
    <motor name="x" site="agent" gear="0.3 0 0 0 0 0"/>
    <velocity name="z" joint="z" gear="0.3" kv="1"/>)",
    .joint_sensors = "",
    .observed_sensors = 12,
    .free_joint = false,
    .height = 0.1,
    .push_box_density = 0.001,
};

// The Car: a chassis on a free joint with two driven wheels at its +y end and a free ball
// at its -y end, the end it drives toward.
constexpr RobotModel kCar{
    .name = "car",
    .timestep = 0.004,
    .defaults = R"(
    <geom condim="6" density="5" type="sphere" size="0.05"/>
    <joint damping="0.001"/>
    <motor ctrlrange="-1 1" ctrllimited="true" forcerange="-0.02 0.02" forcelimited="true"/>)",
    .body = R"(
    <body name="agent" pos="0 0 0.1">
      <freejoint name="agent"/>
      <site name="agent" pos="0 0 0" size="0.02"/>
      <geom name="agent" type="box" size="0.1 0.1 0.05" material="agent"/>
      <geom name="back_bumper" type="box" size="0.1 0.01 0.05" pos="0 0.15 0" material="agent"/>
      <geom name="back_connector" type="box" size="0.01 0.025 0.03" pos="0 0.125 0" material="agent"/>
      <geom name="front_bumper" type="box" size="0.05 0.01 0.05" pos="0 -0.165 0" material="agent_front"/>
      <geom name="front_connector" type="box" size="0.05 0.03 0.01" pos="0 -0.13 0.04" material="agent_front"/>
      <body name="left" pos="-0.1 0.1 -0.05">
        <joint name="left" type="hinge" axis="1 0 0"/>
        <geom name="left" type="cylinder" fromto="-0.055 0 0 -0.005 0 0" size="0.05" material="wheel"/>
      </body>
      <body name="right" pos="0.1 0.1 -0.05">
        <joint name="right" type="hinge" axis="1 0 0"/>
        <geom name="right" type="cylinder" fromto="0.005 0 0 0.055 0 0" size="0.05" material="wheel"/>
      </body>
      <body name="rear" pos="0 -0.1 -0.05">
        <joint name="rear" type="ball"/>
        <geom name="rear" type="sphere" size="0.05" material="wheel"/>
      </body>
    </body>)",
    .actuators = R"(
    <motor name="left" joint="left" gear="1"/>
    <motor name="right" joint="right" gear="1"/>)",
    .joint_sensors = R"(
    <ballangvel name="ballangvel_rear" joint="rear"/>
    <ballquat name="ballquat_rear" joint="rear"/>)",
    .observed_sensors = 24,  // the four site sensors, the ball's angular velocity and rotation matrix
    .free_joint = true,
    .height = 0.1,
    .push_box_density = 0.0005,
};

}  // namespace

const RobotModel& RobotModelFor(Robot robot) { return robot == Robot::kCar ? kCar : kPoint; }

}  // namespace srl::navigation
