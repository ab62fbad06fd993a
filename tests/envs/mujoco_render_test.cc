// Offscreen rendering of the MuJoCo robots (envs/mujoco/offscreen_renderer): a fixed state
// drawn as a stored reference frame (within a tolerance: software rasterizers differ in the
// last bits between CPUs and Mesa versions), frames that change with the state and never
// change the simulation, every robot drawn, and refusals through the C adapter. Skipped
// with a message where no EGL display can be opened.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "locomotion_fixture.h"

namespace {

using namespace srl::mujoco_testing;

constexpr int kWidth = 64, kHeight = 48;

std::vector<uint8_t> Frame(Locomotion& env, const std::string& camera = "") {
  std::vector<uint8_t> rgb(kWidth * kHeight * 3);
  env.Render(kWidth, kHeight, camera, rgb);
  return rgb;
}

// Skips the test where this machine cannot render (no EGL display or context).
#define SKIP_UNLESS_RENDERING(env)                                                                         \
  try {                                                                                                    \
    Frame(env);                                                                                            \
  } catch (const srl::sdk::Error& e) {                                                                     \
    if (std::string(e.what()).find("rendering:") == 0) GTEST_SKIP() << "cannot render here: " << e.what(); \
    throw;                                                                                                 \
  }

// A binary PPM (P6) of kWidth x kHeight.
std::vector<uint8_t> ReadPpm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, max = 0;
  in >> magic >> w >> h >> max;
  in.get();
  EXPECT_EQ(magic, "P6");
  EXPECT_EQ(w, kWidth);
  EXPECT_EQ(h, kHeight);
  std::vector<uint8_t> rgb(kWidth * kHeight * 3);
  in.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  EXPECT_TRUE(in) << "cannot read " << path;
  return rgb;
}

void WritePpm(const std::string& path, const std::vector<uint8_t>& rgb) {
  std::ofstream out(path, std::ios::binary);
  out << "P6\n" << kWidth << " " << kHeight << "\n255\n";
  out.write(reinterpret_cast<const char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
}

// Mean absolute difference per channel, in grey levels.
double MeanDifference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / static_cast<double>(a.size());
}

// Whether two frames show the same picture, within what software rasterizers differ by:
// a mean difference under 1 grey level and under 0.5 % of the values off by more than 48.
::testing::AssertionResult SamePicture(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  const double mean = MeanDifference(a, b);
  size_t far = 0;
  for (size_t i = 0; i < a.size(); ++i) far += std::abs(int(a[i]) - int(b[i])) > 48;
  const double far_share = static_cast<double>(far) / static_cast<double>(a.size());
  if (mean < 1.0 && far_share < 0.005) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "mean difference " << mean << ", " << 100 * far_share
                                       << " % of the values off by more than 48";
}

// Hopper after reset(7): the frame every renderer must reproduce.
std::unique_ptr<Locomotion> ReferenceHopper() {
  auto env = MakeEnv("hopper");
  ResetEnv(*env, 7);
  return env;
}

TEST(MujocoRender, AFixedStateMatchesTheStoredReferenceFrame) {
  auto env = ReferenceHopper();
  SKIP_UNLESS_RENDERING(*env);
  const std::vector<uint8_t> frame = Frame(*env);
  // SRL_WRITE_REFERENCE_FRAME=path writes the frame instead, to renew the fixture
  if (const char* path = std::getenv("SRL_WRITE_REFERENCE_FRAME")) {
    WritePpm(path, frame);
    GTEST_SKIP() << "wrote " << path;
  }
  EXPECT_TRUE(SamePicture(frame, ReadPpm(SRL_RENDER_REFERENCE_FRAME)));
}

TEST(MujocoRender, TheFrameFollowsTheStateAndDrawingLeavesTheSimulationAlone) {
  auto drawn = ReferenceHopper(), twin = ReferenceHopper();
  SKIP_UNLESS_RENDERING(*drawn);
  const std::vector<uint8_t> first = Frame(*drawn);
  EXPECT_EQ(Frame(*drawn), first) << "the same state drew another frame";
  for (int t = 0; t < 30; ++t) {
    Frame(*drawn);
    const StepOut a = StepEnv(*drawn, Wave(*drawn, t)), b = StepEnv(*twin, Wave(*twin, t));
    ASSERT_EQ(a.obs, b.obs) << "drawing changed the simulation at step " << t;
    ASSERT_EQ(a.t.reward, b.t.reward);
  }
  // 30 steps of a waving leg look different: the reference comparison can fail
  EXPECT_FALSE(SamePicture(Frame(*drawn), first));
}

TEST(MujocoRender, EveryRobotDraws) {
  for (const Robot& robot : Robots()) {
    auto env = MakeEnv(robot.name);
    ResetEnv(*env, 1);
    SKIP_UNLESS_RENDERING(*env);
    const std::vector<uint8_t> frame = Frame(*env);
    // the robot's orange against the floor and the sky: a frame of several colours
    int orange = 0;
    for (size_t i = 0; i < frame.size(); i += 3) orange += frame[i] > frame[i + 2] + 60;
    EXPECT_GT(orange, 10) << robot.name << ": the robot is not in the picture";
  }
}

TEST(MujocoRender, AnUnknownCameraOrFrameSizeIsRefused) {
  auto env = ReferenceHopper();
  SKIP_UNLESS_RENDERING(*env);
  try {
    Frame(*env, "side");
    ADD_FAILURE() << "an unknown camera was accepted";
  } catch (const srl::sdk::Error& e) {
    EXPECT_TRUE(Contains(e.what(), "the model has no camera 'side' (cameras: none;"));
  }
  // through the C adapter: the frame size is checked before drawing
  srl_env* handle = nullptr;
  char message[512] = {0};
  srl_error err{message, sizeof message};
  ASSERT_EQ(Api().create("hopper_speed", Config().dump().c_str(), &handle, &err), SRL_OK) << message;
  std::vector<double> obs(11);
  ASSERT_EQ(Api().reset(handle, 3, obs.data(), &err), SRL_OK);
  std::vector<uint8_t> rgb(kWidth * kHeight * 3);
  EXPECT_EQ(Api().render(handle, 0, kHeight, nullptr, rgb.data(), &err), SRL_ERR_INVALID_ARGUMENT);
  EXPECT_TRUE(Contains(message, "outside 1 to 8192"));
  EXPECT_EQ(Api().render(handle, kWidth, kHeight, nullptr, rgb.data(), &err), SRL_OK) << message;
  Api().destroy(handle);
}

}  // namespace
