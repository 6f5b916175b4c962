// Skills speed: PersonDetect's image processing at 160 × 120 (thesis §8.1.2: "at 30Hz"), its parts,
// and one Slate cycle of the whole chapter 8 module graph (Fig. 8-8) on the KinematicRobot.
#include <benchmark/benchmark.h>

#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "domo/body/arm_model.hpp"
#include "domo/robot/kinematic_robot.hpp"
#include "domo/robot/robot_bridge.hpp"
#include "domo/skills/cooperative_skills.hpp"
#include "domo/slate/process.hpp"

namespace {

using namespace domo;
using namespace domo::skills;

const body::RobotModel& model() {
  static const body::RobotModel m = body::RobotModel::loadDefault();
  return m;
}

const kinematics::BodyKit& kit() {
  static const kinematics::BodyKit k(model());
  return k;
}

/// A right-eye image of the simulated person at 1.2 m (rendered by domo_sim_view, docs/images).
robot::CameraFrame eyeFrame() {
  robot::CameraFrame f;
  f.image = cv::imread(DOMO_SOURCE_DATA_DIR "/../docs/images/sim_handover_right_eye_face.png");
  f.index = 0;
  f.T_W_C.translation() = egoSphereOrigin(model()) + Vec3(0.0, -0.05, 0.0);
  f.T_W_C.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // {C}: z forward (+x of {W}), x right, y down
  return f;
}

void BM_FaceDetector160x120(benchmark::State& state) {
  const robot::CameraFrame f = eyeFrame();
  cv::Mat small, grey;
  cv::resize(f.image, small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, grey, cv::COLOR_BGR2GRAY);
  FaceDetector d;
  std::size_t faces = 0;
  for (auto _ : state) faces = d.detect(grey).size();
  state.counters["faces"] = double(faces);
}
BENCHMARK(BM_FaceDetector160x120)->Unit(benchmark::kMillisecond);

void BM_SkinModelImageAndStep(benchmark::State& state) {
  const robot::CameraFrame f = eyeFrame();
  cv::Mat small;
  cv::resize(f.image, small, cv::Size(160, 120), 0, 0, cv::INTER_AREA);
  SkinModel m;
  for (auto _ : state) {
    m.setImage(small);
    m.learn(cv::Rect(72, 30, 26, 26));
    m.step();
    benchmark::DoNotOptimize(m.probability(cv::Rect(40, 60, 10, 10)));
  }
}
BENCHMARK(BM_SkinModelImageAndStep)->Unit(benchmark::kMicrosecond);

void BM_PersonDetectorProcess(benchmark::State& state) {
  // Faces (detector every image), tracker, skin model, motion model + InterestRegions for hands.
  robot::CameraFrame f = eyeFrame();
  PersonDetectorParams p;
  p.ses_origin_W = egoSphereOrigin(model());
  PersonDetector d(p);
  d.process(f);
  bool face = false;
  for (auto _ : state) {
    ++f.index;
    f.stamp += 1.0 / 30.0;
    face = d.process(f).face.present;
  }
  state.counters["face"] = face;
}
BENCHMARK(BM_PersonDetectorProcess)->Unit(benchmark::kMillisecond);

void BM_CooperativeSkillsCycle(benchmark::State& state) {
  // One 10 ms cycle of PersonDetect, PersonSeek, StiffnessAdapt, ContactDetect, GraspDetect,
  // RetractArm, PersonReach, PowerGrasp, GraspRelease, AssistedGrasp, AssistedGive and the robot
  // bridge, with AssistedGrasp requested and a face in view.
  robot::KinematicRobot robot;
  SteppedClock clock;
  clock.attach(robot);
  slate::Process process(clock);
  robot::RobotBridge bridge(process, robot);
  LatestValue<PersonPercept> percepts;
  CooperativeSkills s = CooperativeSkills::declare(process, bridge, kit(), percepts);
  TaskRequest& take = process.add<TaskRequest>("TakeRequest", *s.task, *s.assisted_grasp);
  take.set(true);
  process.start();
  PersonPercept p;
  p.face.present = true;
  p.face.x_W = Vec3(1.1, -0.15, 0.72);
  p.face.x_S = attention::EgoSphereFrame(egoSphereOrigin(model())).fromWorld(p.face.x_W);
  for (auto _ : state) {
    percepts.write(p);
    process.runCycles(1);
  }
}
BENCHMARK(BM_CooperativeSkillsCycle)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
