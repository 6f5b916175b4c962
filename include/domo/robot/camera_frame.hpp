#pragma once
// Camera frames from the robot's eyes (thesis §4.1.1, §5.1): each image carries its capture time,
// the eye, the camera pose T_W_C at capture (so ego-motion and projection use the pose the image was
// taken from, §6.1.2) and the intrinsics. This is the only robot header that includes OpenCV.
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "domo/core/types.hpp"
#include "domo/robot/types.hpp"

namespace domo::robot {

struct CameraFrame {
  double stamp = 0.0;                              // capture time on the robot clock, s
  std::int64_t index = -1;                         // frame number of this eye (-1: no frame yet)
  Eye eye = Eye::right;                            // which camera
  cv::Mat image;                                   // BGR, CV_8UC3, intrinsics.width x intrinsics.height
  Iso3 T_W_C = Iso3::Identity();                   // camera frame {C} in the world {W} at capture
  JointVector joint_angles = JointVector::Zero();  // the measured joint angles T_W_C was computed from, rad
                                                   // (the arm's too: a hand seen in the image is at these)
  vision::CameraIntrinsics intrinsics;             // of the camera that took the image
};

/// A synchronised pair (Domo's framegrabbers deliver synchronised pairs at 30 Hz, §5.1).
struct StereoFrame {
  CameraFrame right;
  CameraFrame left;
  CameraFrame& operator[](Eye e) noexcept { return e == Eye::right ? right : left; }
  const CameraFrame& operator[](Eye e) const noexcept { return e == Eye::right ? right : left; }
};

}  // namespace domo::robot
