// The eye cameras: rendered images agree with the library's pinhole model (known world points are
// found at the predicted pixel within 1 px), the camera pose at capture follows the head chain,
// frames arrive at 30 Hz, and the scripted person's face is detected by OpenCV's stock Haar
// cascades at the distances the skills use; skin has tone variation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "domo/sim/face_drawing.hpp"
#include "domo/sim/sim_robot.hpp"
#include "domo/vision/pinhole_camera.hpp"
#include "marker_scene.hpp"

using namespace domo;
using namespace domo::sim;
using body::Joint;
using namespace domo::sim::test;

namespace {

void expectMarkersAtPredictedPixels(SimRobot& r, Eye eye, const std::vector<Marker>& ms) {
  const CameraFrame f = r.renderEye(eye);
  const vision::PinholeCamera cam(f.intrinsics);
  ASSERT_EQ(f.image.cols, f.intrinsics.width);
  ASSERT_EQ(f.image.rows, f.intrinsics.height);
  int seen = 0;
  for (const Marker& m : ms) {
    const auto predicted = cam.project(f.T_W_C, m.p);
    ASSERT_TRUE(predicted.has_value());
    if (!cam.inImage(*predicted, 3.0)) continue;
    const auto found = centroid(f.image, m.bgr);
    ASSERT_TRUE(found.has_value()) << "marker at " << m.p.transpose() << " not visible";
    EXPECT_LT((*found - *predicted).norm(), 1.0)
        << "marker " << m.p.transpose() << ": found " << found->transpose() << ", predicted " << predicted->transpose();
    ++seen;
  }
  EXPECT_GE(seen, 4);
}

}  // namespace

TEST(SimCamera, KnownWorldPointsProjectWithinOnePixel_320x240) {
  SimRobot r(markerScene(kMarkers), renderParams(320, 240));
  expectMarkersAtPredictedPixels(r, Eye::right, kMarkers);
  expectMarkersAtPredictedPixels(r, Eye::left, kMarkers);
}

TEST(SimCamera, KnownWorldPointsProjectWithinOnePixel_160x120_AfterHeadMotion) {
  SimRobot r(markerScene(kMarkers), renderParams(160, 120));
  const vision::CameraIntrinsics k = r.eyeIntrinsics();
  EXPECT_NEAR(k.f, 277.1 / 2, 1e-9);  // the 320x240 intrinsics scaled by 1/2
  EXPECT_NEAR(k.uc, 79.5, 1e-9);
  actuation::JointArray<double> q{};
  q[body::index(Joint::neck_pan)] = 0.12;
  q[body::index(Joint::head_pitch)] = -0.05;
  q[body::index(Joint::eye_tilt)] = 0.08;
  q[body::index(Joint::right_eye_pan)] = -0.06;
  q[body::index(Joint::left_eye_pan)] = 0.04;
  r.setPosture(q);
  expectMarkersAtPredictedPixels(r, Eye::right, kMarkers);
  expectMarkersAtPredictedPixels(r, Eye::left, kMarkers);
}

TEST(SimCamera, FramesArriveAt30HzWithThePoseAtCapture) {
  SimParams p = renderParams(160, 120);
  SimRobot r(markerScene(kMarkers), p);
  // Pan the neck while the camera runs: each frame carries the pose it was rendered from.
  actuation::JointArray<actuation::JointCommand> c{};
  for (auto& x : c) x = actuation::JointCommand{0.0, 1.0, 0.0, actuation::JointMode::angle};
  c[body::index(Joint::neck_pan)].angle = 0.4;
  robot::CameraFrame f;
  std::vector<double> stamps;
  for (int i = 0; i < 50; ++i) {
    r.setCommands(c);
    r.run(0.01);
    if (r.grabFrame(Eye::right, f) == Status::ok && (stamps.empty() || f.stamp != stamps.back())) {
      stamps.push_back(f.stamp);
      if (stamps.size() == 8) {
        // This frame's pose is the camera pose at its stamp, not now.
        EXPECT_LT(f.stamp, r.time() + 1e-9);
      }
    }
  }
  ASSERT_GE(stamps.size(), 14u);  // 0.5 s at 30 Hz
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_NEAR(stamps[i] - stamps[i - 1], 1.0 / 30.0, 0.0011);
  robot::StereoFrame pair;
  ASSERT_EQ(r.grabStereo(pair), Status::ok);
  EXPECT_EQ(pair.right.stamp, pair.left.stamp);
  EXPECT_EQ(pair.right.index, pair.left.index);
  // The stereo baseline is the URDF's 0.1 m between the eyes.
  EXPECT_NEAR((pair.right.T_W_C.translation() - pair.left.T_W_C.translation()).norm(), 0.1, 1e-6);
}

namespace {

/// Renders the person at distance d (and lateral offset y) with the head turned to the face, and
/// counts detections overlapping the face's predicted position.
int detectFaceAt(double d, double y, int width, int height, const char* cascade_name, double scale_factor,
                 const std::string& lighting = "day") {
  const Scenario s = parseScenario(
      "{\"table\": {\"enabled\": false}, \"shelf\": {\"enabled\": false}, \"lighting\": \"" + lighting +
      "\", \"person\": {\"position\": [" + std::to_string(d + 0.095) + ", " + std::to_string(y) + ", 0]}}");
  SimParams p = renderParams(width, height);
  p.image_noise_stddev = 2.0;
  SimRobot r(s, p);
  const Vec3 face = r.person().headPosition();
  actuation::JointArray<double> q{};
  q[body::index(Joint::neck_pan)] = std::atan2(face.y(), face.x());
  q[body::index(Joint::eye_tilt)] = -std::atan2(face.z() - 0.66, face.x());
  r.setPosture(q);
  const CameraFrame f = r.renderEye(Eye::right);
  const vision::PinholeCamera cam(f.intrinsics);
  const auto centre = cam.project(f.T_W_C, face);
  if (!centre) return 0;
  cv::Mat grey;
  cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
  cv::normalize(grey, grey, 0, 255, cv::NORM_MINMAX);
  cv::CascadeClassifier cascade(std::string("/usr/share/opencv4/haarcascades/") + cascade_name);
  if (cascade.empty()) return -1;
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(grey, faces, scale_factor, 3);
  const double head_px = cam.intrinsics().f * r.person().headWidth() / (face - f.T_W_C.translation()).norm();
  int hits = 0;
  for (const cv::Rect& b : faces) {
    const Vec2 c(b.x + 0.5 * b.width, b.y + 0.5 * b.height);
    if ((c - *centre).norm() < 0.5 * head_px && b.width > 0.6 * head_px && b.width < 1.8 * head_px) ++hits;
  }
  return hits;
}

}  // namespace

TEST(SimFace, DetectedByTheStockCascadesAtTheSkillDistances_320x240) {
  // PersonReach and the hand-over work with the person 0.8-1.6 m away (§8.2).
  for (double d : {0.8, 1.2, 1.6}) {
    EXPECT_GE(detectFaceAt(d, 0.0, 320, 240, "haarcascade_frontalface_alt2.xml", 1.1), 1) << "alt2 at " << d << " m";
    EXPECT_GE(detectFaceAt(d, 0.0, 320, 240, "haarcascade_frontalface_default.xml", 1.1), 1)
        << "default at " << d << " m";
  }
  EXPECT_GE(detectFaceAt(1.2, 0.35, 320, 240, "haarcascade_frontalface_alt2.xml", 1.1), 1) << "off to the side";
}

TEST(SimFace, DetectedAt160x120AsPersonDetectRunsIt) {
  // PersonDetect runs Viola-Jones on 160x120 (§8.1.2); the head is 20-30 px wide at 0.8-1.1 m.
  for (double d : {0.8, 1.1}) {
    EXPECT_GE(detectFaceAt(d, 0.0, 160, 120, "haarcascade_frontalface_alt2.xml", 1.05), 1) << d << " m";
  }
}

TEST(SimFace, DetectedAtNightAfterNormalisation) {
  EXPECT_GE(detectFaceAt(1.0, 0.0, 320, 240, "haarcascade_frontalface_alt2.xml", 1.1, "night"), 1);
}

TEST(SimFace, NotDetectedWhenNobodyIsThere) {
  // The same clutter without the person: no face near where the head would be.
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false}})");
  SimRobot r(s, renderParams(320, 240));
  const CameraFrame f = r.renderEye(Eye::right);
  cv::Mat grey;
  cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
  cv::CascadeClassifier cascade("/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml");
  ASSERT_FALSE(cascade.empty());
  std::vector<cv::Rect> faces;
  cascade.detectMultiScale(grey, faces, 1.1, 3, 0, cv::Size(20, 20));
  EXPECT_LE(faces.size(), 1u);  // clutter may give a rare false positive, never a crowd
}

TEST(SimSkin, ToneVariationSpreadsTheHueSaturationHistogram) {
  // A 16x16 hue-saturation histogram (§8.1.2) of the skin texture is not a single bin.
  const cv::Mat skin = drawSkin(Vec3(0.80, 0.59, 0.47), 64, 64, 0.06, 3);
  cv::Mat hsv;
  cv::cvtColor(skin, hsv, cv::COLOR_BGR2HSV);
  const int channels[] = {0, 1};
  const int bins[] = {16, 16};
  const float hr[] = {0, 180}, sr[] = {0, 256};
  const float* ranges[] = {hr, sr};
  cv::Mat hist;
  cv::calcHist(&hsv, 1, channels, cv::Mat(), hist, 2, bins, ranges);
  int populated = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) populated += hist.at<float>(i, j) > 0.03f * skin.total();
  EXPECT_GE(populated, 3);
  // And the face drawing is mostly skin-hued in its centre (H < 25, the orange-red range).
  const cv::Mat face = drawFace(FaceDrawingParams{}, 1);
  cv::Mat fhsv;
  cv::cvtColor(face(cv::Rect(60, 130, 80, 40)), fhsv, cv::COLOR_BGR2HSV);
  int skin_px = 0;
  for (int y = 0; y < fhsv.rows; ++y)
    for (int x = 0; x < fhsv.cols; ++x) skin_px += fhsv.at<cv::Vec3b>(y, x)[0] < 25 && fhsv.at<cv::Vec3b>(y, x)[1] > 40;
  EXPECT_GT(skin_px, static_cast<int>(0.7 * fhsv.total()));
}

TEST(SimSkin, TheWavingHandIsSkinColouredInTheRenderedImage) {
  const Scenario s = parseScenario(R"({"table": {"enabled": false}, "shelf": {"enabled": false},
    "person": {"position": [1.1, 0.0, 0], "script": [{"action": "wave", "hand": "right", "duration": 5}]}})");
  SimParams p = renderParams(320, 240);
  p.render_eyes = false;
  SimRobot r(s, p);
  r.run(1.0);
  const Vec3 hand = r.person().handPosition(0);
  EXPECT_GT(hand.z(), r.person().headPosition().z() - 0.25);  // the hand is raised
  const CameraFrame f = r.renderEye(Eye::right);
  const vision::PinholeCamera cam(f.intrinsics);
  const auto px = cam.project(f.T_W_C, hand);
  ASSERT_TRUE(px && cam.inImage(*px, 5));
  cv::Mat hsv;
  cv::cvtColor(f.image, hsv, cv::COLOR_BGR2HSV);
  int skin = 0, n = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const cv::Vec3b v = hsv.at<cv::Vec3b>(static_cast<int>(px->y()) + dy, static_cast<int>(px->x()) + dx);
      skin += v[0] < 25 && v[1] > 40 && v[2] > 60;
      ++n;
    }
  }
  EXPECT_GT(skin, n / 2);
  // The hand moves side to side while waving.
  r.run(0.33);
  EXPECT_GT((r.person().handPosition(0) - hand).norm(), 0.03);
}
