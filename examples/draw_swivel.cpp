// domo_draw_swivel: draws the swivel circle of the right arm for one target (thesis Fig. 4-7) and
// the canonical postures of both arms (§4.3.3) to a PNG (docs/images/kinematics_swivel.png is made
// with `domo_draw_swivel --out docs/images/kinematics_swivel.png`).
//
// Left: the arm seen from the front right, above. The wrist target x, the shoulder centre s, the
// circle of elbow positions (centre c, radius r, axes u and v), the arm at several swivel angles,
// and in bold the posture for the canonical φ of x.
// Right: the hands of the 100 canonical postures of each arm seen from the front, coloured by
// their swivel angle, over the hands of the ~4000 recorded samples (grey).
//
// usage: domo_draw_swivel [--out FILE]   (default: kinematics_swivel.png)
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/body/arm_model.hpp"
#include "domo/body/kinematics.hpp"
#include "domo/body/robot_model.hpp"
#include "domo/core/data_path.hpp"
#include "domo/kinematics/canonical_postures.hpp"
#include "domo/kinematics/swivel_ik.hpp"
#include "support/cli.hpp"
#include "support/images.hpp"

using namespace domo;

namespace {

// An orthographic view: the viewer is far away along `eye` (from the scene toward the viewer).
struct View {
  Vec3 right, up;
  double scale;
  cv::Point2d origin;  // pixel of the {W} point `centre`
  Vec3 centre;
  View(const Vec3& eye, double s, cv::Point2d o, const Vec3& c) : scale(s), origin(o), centre(c) {
    const Vec3 e = eye.normalized();
    right = (-e).cross(Vec3::UnitZ()).normalized();
    up = right.cross(-e).normalized();
  }
  cv::Point operator()(const Vec3& p) const {
    const Vec3 d = p - centre;
    return cv::Point(static_cast<int>(std::lround(origin.x + scale * d.dot(right))),
                     static_cast<int>(std::lround(origin.y - scale * d.dot(up))));
  }
};

void drawBox(cv::Mat& img, const View& v, const Iso3& T, const Vec3& size, const cv::Scalar& colour) {
  std::vector<Vec3> c;
  for (int i = 0; i < 8; ++i) {
    c.push_back(
        T * Vec3((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z()));
  }
  for (int i = 0; i < 8; ++i) {
    for (int b = 1; b < 8; b <<= 1) {
      if (!(i & b))
        cv::line(img, v(c[static_cast<std::size_t>(i)]), v(c[static_cast<std::size_t>(i | b)]), colour, 1, cv::LINE_AA);
    }
  }
}

// The body's collision boxes (torso, head) at the zero posture.
void drawBody(cv::Mat& img, const View& v, const body::RobotModel& model, bool with_head, const cv::Scalar& colour) {
  body::RobotData data(model);
  body::forwardKinematics(model, data, VecX::Zero(static_cast<Eigen::Index>(body::kJointCount)));
  for (const char* name : {"torso", "head_link"}) {
    if (!model.hasLink(name) || (!with_head && std::string(name) == "head_link")) continue;
    const int l = model.linkIndex(name);
    for (const body::CollisionShape& s : model.link(l).collisions) {
      if (s.type == body::CollisionShape::Type::box)
        drawBox(img, v, body::linkPose(data, l) * s.origin, s.size, colour);
    }
  }
}

cv::Scalar phiColour(double phi) {
  // swivel angle in [−π, π] → a hue (OpenCV HSV, H in [0, 180))
  const double h = (phi + M_PI) / (2 * M_PI) * 170.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 220, 220)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

void label(cv::Mat& img, const std::string& text, cv::Point p, double size = 0.5,
           const cv::Scalar& c = cv::Scalar(20, 20, 20)) {
  cv::putText(img, text, p, cv::FONT_HERSHEY_SIMPLEX, size, c, 1, cv::LINE_AA);
}

void drawArm(cv::Mat& img, const View& v, const Vec3& s, const Vec3& e, const Vec3& x, const cv::Scalar& c, int w) {
  cv::line(img, v(s), v(e), c, w, cv::LINE_AA);
  cv::line(img, v(e), v(x), c, w, cv::LINE_AA);
  cv::circle(img, v(e), w + 2, c, cv::FILLED, cv::LINE_AA);
}

}  // namespace

int drawSwivel(const std::string& out);

int main(int argc, char** argv) {
  std::string out = "kinematics_swivel.png";
  CLI::App app{
      "Draws the swivel circle of the right arm (thesis Fig. 4-7) and the canonical postures of both arms "
      "(§4.3.3) to a PNG.",
      "domo_draw_swivel"};
  app.add_option("--out", out, "the picture to write")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_draw_swivel", [&] { return drawSwivel(out); });
}

int drawSwivel(const std::string& out) {
  const body::RobotModel model = body::RobotModel::loadDefault();
  const body::ArmModel right(model, body::Side::right), left(model, body::Side::left);
  const kinematics::SwivelIK ik_r(right), ik_l(left);
  const kinematics::CanonicalPostures can_r = kinematics::CanonicalPostures::loadDefault(ik_r, model);
  const kinematics::CanonicalPostures can_l = kinematics::CanonicalPostures::loadDefault(ik_l, model);

  cv::Mat img(620, 1240, CV_8UC3, cv::Scalar(255, 255, 255));

  // --- left panel: the swivel circle of one target --------------------------------------------
  const View v3(Vec3(1.0, -0.9, 0.55), 700.0, cv::Point2d(300, 330), Vec3(0.15, -0.2, 0.25));
  drawBody(img, v3, model, false, cv::Scalar(215, 215, 215));
  const Vec3 s = ik_r.shoulder();
  const Vec3 x = s + Vec3(0.38, -0.05, -0.16);
  const kinematics::SwivelCircle c = ik_r.circle(x);
  std::vector<cv::Point> ring;
  for (int k = 0; k <= 120; ++k) ring.push_back(v3(c.elbow(2 * M_PI * k / 120.0)));
  cv::polylines(img, ring, false, cv::Scalar(200, 120, 30), 2, cv::LINE_AA);
  for (int k = 0; k < 8; ++k) {
    const double phi = -M_PI + 2 * M_PI * k / 8.0;
    const kinematics::IkSolution sol = ik_r.solve(x, phi);
    drawArm(img, v3, s, sol.elbow, x, sol.ok() ? cv::Scalar(190, 190, 190) : cv::Scalar(200, 200, 240), 1);
  }
  const kinematics::CanonicalMatch m = can_r.nearest(x);
  const kinematics::IkSolution best = ik_r.solve(x, m.phi);
  drawArm(img, v3, s, best.elbow, x, cv::Scalar(40, 40, 200), 4);
  // c, u, v
  cv::circle(img, v3(c.centre), 3, cv::Scalar(200, 120, 30), cv::FILLED, cv::LINE_AA);
  cv::line(img, v3(s), v3(x), cv::Scalar(200, 120, 30), 1, cv::LINE_AA);
  cv::arrowedLine(img, v3(c.centre), v3(c.centre + 0.09 * c.u), cv::Scalar(0, 140, 0), 2, cv::LINE_AA, 0, 0.2);
  cv::arrowedLine(img, v3(c.centre), v3(c.centre + 0.09 * c.v), cv::Scalar(140, 0, 140), 2, cv::LINE_AA, 0, 0.2);
  label(img, "u", v3(c.centre + 0.1 * c.u) + cv::Point(4, 4), 0.6, cv::Scalar(0, 140, 0));
  label(img, "v", v3(c.centre + 0.1 * c.v) + cv::Point(4, 4), 0.6, cv::Scalar(140, 0, 140));
  label(img, "c", v3(c.centre) + cv::Point(-16, -6), 0.6);
  cv::circle(img, v3(s), 5, cv::Scalar(20, 20, 20), cv::FILLED, cv::LINE_AA);
  label(img, "s", v3(s) + cv::Point(-18, -8), 0.6);
  cv::circle(img, v3(x), 6, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  label(img, "x", v3(x) + cv::Point(8, 16), 0.6);
  label(img, "e(phi)", v3(best.elbow) + cv::Point(8, -8), 0.55, cv::Scalar(40, 40, 200));
  label(img, "Swivel circle of the right arm (thesis Fig. 4-7)", cv::Point(20, 30), 0.65);
  label(img, "e(phi) = c + r (cos phi u + sin phi v)", cv::Point(20, 55), 0.45);
  label(img, "thin: phi every 45 deg (grey within the joint limits, pink outside)", cv::Point(20, 100), 0.45);
  char buf[160];
  std::snprintf(buf, sizeof buf, "bold: canonical phi = %.0f deg (nearest canonical hand %.0f mm away)",
                m.phi * 180.0 / M_PI, m.distance * 1000.0);
  label(img, buf, cv::Point(20, 78), 0.45, cv::Scalar(40, 40, 200));
  std::snprintf(buf, sizeof buf, "l1 = %.0f mm, l2 = %.0f mm, r = %.0f mm (from data/domo.urdf)",
                ik_r.upperArmLength() * 1000.0, ik_r.forearmLength() * 1000.0, c.radius * 1000.0);
  label(img, buf, cv::Point(20, 600), 0.45);

  // --- right panel: canonical postures, front view -----------------------------------------------
  const int x0 = 640;
  cv::line(img, cv::Point(x0, 20), cv::Point(x0, 600), cv::Scalar(220, 220, 220), 1);
  const View vf(Vec3(1.0, 0.0, 0.0), 330.0, cv::Point2d(x0 + 300, 300), Vec3(0.0, 0.0, 0.4));
  drawBody(img, vf, model, true, cv::Scalar(150, 150, 150));
  for (body::Side side : {body::Side::right, body::Side::left}) {
    const kinematics::SwivelIK& ik = side == body::Side::right ? ik_r : ik_l;
    for (const auto& q :
         kinematics::readPostureFile(dataPath(kinematics::CanonicalPostures::samplesFile(side)), side)) {
      cv::circle(img, vf(ik.arm().handPose(q).translation()), 1, cv::Scalar(205, 205, 205), cv::FILLED);
    }
  }
  for (const kinematics::CanonicalPostures* can : {&can_r, &can_l}) {
    for (const kinematics::CanonicalPosture& p : can->postures()) {
      if (p.usable()) {
        cv::circle(img, vf(p.hand), 4, phiColour(p.phi), cv::FILLED, cv::LINE_AA);
      } else {
        cv::drawMarker(img, vf(p.hand), cv::Scalar(0, 0, 0), cv::MARKER_TILTED_CROSS, 8, 1);
      }
    }
  }
  label(img, "Canonical postures, k = 100 per arm (thesis 4.3.3)", cv::Point(x0 + 20, 30), 0.65);
  label(img, "hands seen from the front, coloured by swivel angle;", cv::Point(x0 + 20, 55), 0.45);
  label(img, "grey: the ~4000 recorded samples per arm; x: not usable", cv::Point(x0 + 20, 78), 0.45);
  label(img, "robot's right", cv::Point(x0 + 30, 585), 0.45);
  label(img, "robot's left", cv::Point(x0 + 480, 585), 0.45);
  // colour bar
  for (int k = 0; k < 200; ++k) {
    const double phi = -M_PI + 2 * M_PI * k / 199.0;
    cv::line(img, cv::Point(x0 + 200 + k, 540), cv::Point(x0 + 200 + k, 555), phiColour(phi), 1);
  }
  label(img, "-180", cv::Point(x0 + 180, 575), 0.4);
  label(img, "0", cv::Point(x0 + 296, 575), 0.4);
  label(img, "180 deg", cv::Point(x0 + 385, 575), 0.4);
  label(img, "phi", cv::Point(x0 + 160, 553), 0.45);

  examples::writeImage(out, img);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
