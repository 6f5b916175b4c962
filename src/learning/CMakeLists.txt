# domo::learning — regressors and detectors learned from the robot's own body (thesis chapter 7):
# support vector regression (cv::ml::SVM, EPS_SVR with an RBF kernel) for g_v(Kps) (§7.2.1) and
# g_a(Θ) (§7.3), the torque-error histograms of the contact force detector (§7.2.2), ContactDetect,
# GraspAperture and GraspDetect. The trained models are in data/learning/.
domo_add_layer(learning
  SOURCES support_vector_regressor.cpp contact_detect.cpp grasp.cpp
  DEPENDS domo::body
  PRIVATE_LIBS ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
