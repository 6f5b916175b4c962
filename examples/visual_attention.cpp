// The visual attention pictures of docs/vision.md, after the thesis's Fig. 6-2 and Fig. 6-4, made
// from synthetic sequences with known motion:
//   vision_ego_prediction.png       a fast pan while the camera tracks a person, without (top) and
//                                   with (bottom) the ego-motion prediction A_ego (§6.1.2, Fig. 6-2)
//   vision_interest_regions.png     InterestRegions on motion-weighted (top) and unweighted (bottom)
//                                   edges (§6.2, Fig. 6-4)
//   vision_hand_prediction.png      without (top) and with (bottom) the hand prediction A_hand
//   vision_circles.png              InterestRegions (green) against drawn circles (red) over clutter
// Left column: the weighted edge map (brighter = heavier); right: the frame with the top interest
// region(s) (green circles), the salient edges (red) and the background motion A on a grid (green
// lines, magnified 2×, as in Fig. 6-2).
//
//   domo_visual_attention [output directory, default docs/images]
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "domo/vision/affine_motion.hpp"
#include "domo/vision/interest_regions.hpp"
#include "domo/vision/synthetic_scene.hpp"
#include "support/cli.hpp"
#include "support/hand_scene.hpp"
#include "support/images.hpp"
#include "support/output.hpp"

using namespace domo;
using namespace domo::vision;

namespace {

constexpr int kZoom = 3;  // pictures are drawn at 3× the 160×120 frames

cv::Point zoomed(const Vec2& p) {
  return cv::Point(int(std::lround((p.x() + 0.5) * kZoom)), int(std::lround((p.y() + 0.5) * kZoom)));
}

cv::Mat edgePanel(const MotionEstimate& e, double full_scale) {
  cv::Mat m(e.weight_map.size(), CV_8UC1, cv::Scalar(0));
  for (const WeightedEdge& w : e.edges) {
    // Unweighted edges faintly, weighted ones by their weight (full_scale px = white).
    const double v = w.weight > 0 ? 60 + 195 * std::min(1.0, w.weight / full_scale) : 25;
    m.at<std::uint8_t>(int(w.v), int(w.u)) = cv::saturate_cast<std::uint8_t>(v);
  }
  cv::Mat big, colour;
  cv::resize(m, big, m.size() * kZoom, 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(big, colour, cv::COLOR_GRAY2BGR);
  return colour;
}

cv::Mat framePanel(const cv::Mat& frame, const MotionEstimate* e, const std::vector<InterestRegion>& regions,
                   int max_regions) {
  cv::Mat big, colour;
  cv::resize(frame, big, frame.size() * kZoom, 0, 0, cv::INTER_CUBIC);
  cv::cvtColor(big, colour, cv::COLOR_GRAY2BGR);
  if (e && e->status == Status::ok) {
    for (int v = 10; v < frame.rows; v += 20) {  // background motion A, magnified 2×
      for (int u = 10; u < frame.cols; u += 20) {
        const Vec2 p(u, v), q = p + 2.0 * (applyAffine(e->A, p) - p);
        cv::line(colour, zoomed(p), zoomed(q), cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
        cv::circle(colour, zoomed(p), 2, cv::Scalar(0, 200, 0), cv::FILLED, cv::LINE_AA);
      }
    }
    for (const SalientPoint& s : e->salient)
      cv::circle(colour, zoomed(s.prev_pixel), 3, cv::Scalar(0, 0, 255), cv::FILLED);
  }
  for (int i = 0; i < std::min<int>(max_regions, int(regions.size())); ++i) {
    const InterestRegion& r = regions[std::size_t(i)];
    cv::circle(colour, zoomed(r.centre), int(std::lround(r.radius * kZoom)), cv::Scalar(0, 255, 0), i == 0 ? 2 : 1,
               cv::LINE_AA);
  }
  return colour;
}

void label(cv::Mat& img, const std::string& text) { examples::outlinedText(img, text, cv::Point(6, 16), 0.45); }

void save(const std::filesystem::path& dir, const std::string& name, const cv::Mat& img) {
  examples::writeImage(dir / name, img);
  std::printf("wrote %s\n", (dir / name).string().c_str());
}

// Fig. 6-2: the camera pans 15 px per frame to follow a person.
void egoPrediction(const std::filesystem::path& dir) {
  const CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);
  synthetic::PanoramaCamera world(cam, 21);
  const double psi = std::atan(15.0 / cam.f);
  const Mat3 R1 = Mat3::Identity(), R2 = Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix();
  synthetic::MovingDisc head1, head2;
  head1.centre = Vec2(70, 50);
  head1.radius = head2.radius = 14;
  head1.grey = head2.grey = 225;  // a bright head
  head2.centre = head1.centre + Vec2(1.5, 0.5);
  const cv::Mat prev = world.view(R1, {head1}, 1.5), next = world.view(R2, {head2}, 1.5);
  const Mat23 A_ego = egoMotionPrediction(Iso3(Eigen::Isometry3d(Mat3(R2.transpose() * R1))), cam);

  AffineMotionModel model;
  InterestRegions ir;
  const MotionEstimate without = model.estimate(prev, next);
  const std::vector<InterestRegion> r0 = ir.detect(without.edges, prev.size());
  const MotionEstimate& with = model.estimate(prev, next, MotionPrediction::ego(A_ego));
  const std::vector<InterestRegion> r1 = ir.detect(with.edges, prev.size());
  std::vector<cv::Mat> top{edgePanel(without, 6.0), framePanel(prev, &without, r0, 1)};
  std::vector<cv::Mat> bottom{edgePanel(with, 6.0), framePanel(prev, &with, r1, 1)};
  label(top[0], "no prediction: weighted edges");
  label(top[1], "no prediction: A and top region");
  label(bottom[0], "with A_ego: weighted edges");
  label(bottom[1], "with A_ego: A and top region");
  save(dir, "vision_ego_prediction.png", examples::tile({top, bottom}));
}

// Fig. 6-4: InterestRegions on motion-weighted and on unweighted edges.
void interestRegions(const std::filesystem::path& dir) {
  const cv::Size size(160, 120);
  const synthetic::CircleScene scene = synthetic::makeCircleScene(size, {6, 10, 14, 18}, 60, 0.0, 5);
  const int ss = 4;
  const Vec2 c1(40, 80), c2 = c1 + Vec2(3, -2);
  cv::Mat tex(size.height * ss, size.width * ss, CV_8UC1, cv::Scalar(235)), alpha(tex.size(), CV_8UC1, cv::Scalar(0));
  cv::circle(alpha, cv::Point(size.width * ss / 2 * 16, size.height * ss / 2 * 16), 9 * ss * 16, cv::Scalar(255),
             cv::FILLED, cv::LINE_AA, 4);
  auto at = [&](const Vec2& c) {
    Mat3 G = Mat3::Identity();
    G(0, 0) = G(1, 1) = ss;
    G(0, 2) = size.width * ss / 2.0 - ss * c.x();
    G(1, 2) = size.height * ss / 2.0 - ss * c.y();
    return G;
  };
  cv::Mat prev = synthetic::render({{scene.image, cv::Mat(), Mat3::Identity()}, {tex, alpha, at(c1)}}, size);
  cv::Mat next = synthetic::render({{scene.image, cv::Mat(), Mat3::Identity()}, {tex, alpha, at(c2)}}, size);
  Rng rng(6);
  synthetic::addNoise(prev, 1.5, rng);
  synthetic::addNoise(next, 1.5, rng);

  AffineMotionModel model;
  InterestRegions ir;
  const MotionEstimate& e = model.estimate(prev, next);
  const std::vector<InterestRegion> weighted = ir.detect(e.edges, size);
  MotionEstimate unit = e;  // the same edges with w = 1
  for (WeightedEdge& w : unit.edges) w.weight = 1.0f;
  const std::vector<InterestRegion> plain = ir.detect(prev);
  std::vector<cv::Mat> top{edgePanel(e, 4.0), framePanel(prev, nullptr, weighted, 3)};
  std::vector<cv::Mat> bottom{edgePanel(unit, 1.0), framePanel(prev, nullptr, plain, 3)};
  label(top[0], "motion-weighted edges");
  label(top[1], "top 3 regions, motion weights");
  label(bottom[0], "unweighted edges (w = 1)");
  label(bottom[1], "top 3 regions, w = 1");
  save(dir, "vision_interest_regions.png", examples::tile({top, bottom}));
}

// §6.1.2: the hand moves right, another object moves left; A_hand selects the hand.
void handPrediction(const std::filesystem::path& dir) {
  const examples::HandScene scene = examples::handScene();
  const synthetic::AffinePair& pair = scene.pair;
  const CameraIntrinsics cam = CameraIntrinsics{}.scaled(0.5);
  const PinholeCamera camera(cam);
  const auto A_hand =
      handMotionPrediction(camera.backproject(scene.hand.centre, 0.6), camera.backproject(scene.hand_next, 0.6), cam);
  AffineMotionModel model;
  InterestRegions ir;
  const MotionEstimate plain = model.estimate(pair.prev, pair.next);
  const std::vector<InterestRegion> r0 = ir.detect(plain.edges, pair.prev.size());
  const MotionEstimate& with = model.estimate(pair.prev, pair.next, MotionPrediction::hand(*A_hand));
  const std::vector<InterestRegion> r1 = ir.detect(with.edges, pair.prev.size());
  std::vector<cv::Mat> top{edgePanel(plain, 6.0), framePanel(pair.prev, &plain, r0, 1)};
  std::vector<cv::Mat> bottom{edgePanel(with, model.params().hand_k), framePanel(pair.prev, &with, r1, 1)};
  label(top[0], "no prediction: weighted edges");
  label(top[1], "no prediction: salient edges");
  label(bottom[0], "A_hand: M_hand = max(0, k - M)");
  label(bottom[1], "A_hand: salient edges");
  save(dir, "vision_hand_prediction.png", examples::tile({top, bottom}));
}

// Circles over clutter: InterestRegions (green) and the drawn circles (red).
void circles(const std::filesystem::path& dir) {
  std::vector<cv::Mat> row;
  for (std::uint64_t seed : {10u, 11u}) {
    const synthetic::CircleScene s =
        synthetic::makeCircleScene(cv::Size(160, 120), {2, 3, 4.5, 7, 10, 15, 22}, 60, 2.0, seed);
    InterestRegions ir;
    cv::Mat panel = framePanel(s.image, nullptr, ir.detect(s.image), 10);
    for (const synthetic::Circle& c : s.circles) {
      cv::circle(panel, zoomed(c.centre), int(std::lround(c.radius * kZoom)) + 3, cv::Scalar(0, 0, 255), 1,
                 cv::LINE_AA);
    }
    label(panel, "top 10 regions (green), drawn circles (red)");
    row.push_back(panel);
  }
  save(dir, "vision_circles.png", examples::tile({row}));
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "docs/images";
  CLI::App app{"The visual attention pictures of docs/vision.md (thesis Fig. 6-2, Fig. 6-4) from synthetic sequences.",
               "domo_visual_attention"};
  app.add_option("dir", dir, "output folder")->capture_default_str();
  if (const auto code = examples::parseCommandLine(app, argc, argv)) return *code;
  return examples::reportErrors("domo_visual_attention", [&] {
    const examples::OutputDir out(dir);
    egoPrediction(out.path());
    interestRegions(out.path());
    handPrediction(out.path());
    circles(out.path());
    return 0;
  });
}
