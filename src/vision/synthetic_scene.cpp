#include "domo/vision/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "domo/vision/motion_prediction.hpp"

namespace domo::vision::synthetic {

namespace {

cv::Mat toCv(const Mat3& H) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = H(r, c);
  }
  return m;
}

double logUniform(Rng& rng, double lo, double hi) { return std::exp(rng.uniform(std::log(lo), std::log(hi))); }

// Random shapes drawn into a grey image at the given scale (pixels of the image per unit size).
void drawShapes(cv::Mat& img, Rng& rng, int shapes, double min_size, double max_size) {
  for (int i = 0; i < shapes; ++i) {
    const cv::Scalar grey(rng.uniform(0.0, 255.0));
    const cv::Point2f c(float(rng.uniform(0.0, img.cols)), float(rng.uniform(0.0, img.rows)));
    const double a = logUniform(rng, min_size, max_size), b = logUniform(rng, min_size, max_size);
    const double angle = rng.uniform(0.0, 180.0);
    switch (rng.uniformInt(0, 3)) {
      case 0: {  // rotated rectangle
        cv::Point2f pts[4];
        cv::RotatedRect(c, cv::Size2f(float(a), float(b)), float(angle)).points(pts);
        cv::Point ip[4];
        for (int k = 0; k < 4; ++k) ip[k] = cv::Point(int(std::lround(pts[k].x * 16)), int(std::lround(pts[k].y * 16)));
        cv::fillConvexPoly(img, ip, 4, grey, cv::LINE_AA, 4);
        break;
      }
      case 1:  // ellipse
        cv::ellipse(img, cv::RotatedRect(c, cv::Size2f(float(a), float(b)), float(angle)), grey, cv::FILLED,
                    cv::LINE_AA);
        break;
      case 2: {  // bar
        const double t = angle * M_PI / 180.0;
        const cv::Point2f d(float(0.5 * a * std::cos(t)), float(0.5 * a * std::sin(t)));
        const int thick = std::max(1, int(std::lround(std::min(b, 0.2 * max_size) / 3)));
        cv::line(img, c - d, c + d, grey, thick, cv::LINE_AA);
        break;
      }
      default:  // disc
        cv::circle(img, cv::Point(int(std::lround(c.x * 16)), int(std::lround(c.y * 16))),
                   int(std::lround(0.5 * a * 16)), grey, cv::FILLED, cv::LINE_AA, 4);
    }
  }
}

}  // namespace

cv::Mat randomTexture(cv::Size size, Rng& rng, int shapes, double blur_sigma) {
  if (size.width <= 0 || size.height <= 0) throw std::invalid_argument("randomTexture: empty size");
  // Smooth shading: a coarse random grid upsampled.
  cv::Mat coarse(4, 4, CV_8UC1);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) coarse.at<std::uint8_t>(y, x) = std::uint8_t(rng.uniformInt(60, 190));
  }
  cv::Mat img;
  cv::resize(coarse, img, size, 0, 0, cv::INTER_CUBIC);
  const double max_size = 0.25 * std::min(size.width, size.height);
  drawShapes(img, rng, shapes, 2.0, std::max(3.0, max_size));
  if (blur_sigma > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma);
  return img;
}

cv::Mat render(const std::vector<Layer>& layers, cv::Size size, int ss, std::vector<cv::Mat>* masks) {
  if (size.width <= 0 || size.height <= 0 || ss < 1) throw std::invalid_argument("render: bad size");
  const cv::Size hr(size.width * ss, size.height * ss);
  // Hi-res pixel → output pixel: x = (x_h + 0.5) / ss − 0.5.
  Mat3 S = Mat3::Identity();
  S(0, 0) = S(1, 1) = 1.0 / ss;
  S(0, 2) = S(1, 2) = 0.5 / ss - 0.5;
  cv::Mat canvas(hr, CV_32FC1, cv::Scalar(0));
  std::vector<cv::Mat> cover;
  for (const Layer& l : layers) {
    if (l.texture.empty() || l.texture.type() != CV_8UC1)
      throw std::invalid_argument("render: texture must be CV_8UC1");
    const cv::Mat H = toCv(l.G * S);
    cv::Mat tex;
    cv::warpPerspective(l.texture, tex, H, hr, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
    tex.convertTo(tex, CV_32F);
    cv::Mat a;
    if (l.alpha.empty()) {
      a = cv::Mat(hr, CV_32FC1, cv::Scalar(1.0));
    } else {
      cv::warpPerspective(l.alpha, a, H, hr, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                          cv::Scalar(0));
      a.convertTo(a, CV_32F, 1.0 / 255.0);
    }
    canvas = canvas.mul(1.0 - a) + tex.mul(a);
    for (cv::Mat& c : cover) c = c.mul(1.0 - a);
    cover.push_back(a);
  }
  cv::Mat out;
  cv::resize(canvas, out, size, 0, 0, cv::INTER_AREA);
  out.convertTo(out, CV_8U);
  if (masks) {
    masks->clear();
    for (const cv::Mat& c : cover) {
      cv::Mat m;
      cv::resize(c, m, size, 0, 0, cv::INTER_AREA);
      masks->push_back(m >= 0.5);
    }
  }
  return out;
}

void addNoise(cv::Mat& image, double sigma, Rng& rng) {
  if (sigma <= 0.0) return;
  for (int y = 0; y < image.rows; ++y) {
    std::uint8_t* p = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols * image.channels(); ++x) {
      p[x] = cv::saturate_cast<std::uint8_t>(std::lround(p[x] + rng.normal(0.0, sigma)));
    }
  }
}

Mat3 homography(const Mat23& A) {
  Mat3 H = Mat3::Identity();
  H.topRows<2>() = A;
  return H;
}

namespace {

// A disc texture at 4× the image resolution with a sharp circular coverage mask.
struct DiscSprite {
  cv::Mat texture, alpha;
  double radius;
  static constexpr int kScale = 4;
  DiscSprite(double r, Rng& rng, double grey = -1.0) : radius(r) {
    const int side = int(std::ceil(2 * r + 8));
    if (grey >= 0.0) {
      texture = cv::Mat(side * kScale, side * kScale, CV_8UC1, cv::Scalar(std::min(grey, 255.0)));
    } else {
      cv::Mat lo = randomTexture(cv::Size(side, side), rng, std::max(20, int(r * r / 3)), 1.0);
      cv::resize(lo, texture, cv::Size(side * kScale, side * kScale), 0, 0, cv::INTER_CUBIC);
    }
    alpha = cv::Mat(texture.size(), CV_8UC1, cv::Scalar(0));
    const double c = 0.5 * (side * kScale) - 0.5;
    cv::circle(alpha, cv::Point(int(std::lround(c * 16)), int(std::lround(c * 16))), int(std::lround(r * kScale * 16)),
               cv::Scalar(255), cv::FILLED, cv::LINE_AA, 4);
  }
  // Image pixel → sprite pixel for a disc centred at `centre`: j = c + kScale (x − centre), with c
  // the sprite's centre (pixel centres at integer coordinates in both).
  Mat3 map(const Vec2& centre) const {
    const double c = 0.5 * texture.cols - 0.5;
    Mat3 G = Mat3::Identity();
    G(0, 0) = G(1, 1) = kScale;
    G(0, 2) = c - kScale * centre.x();
    G(1, 2) = c - kScale * centre.y();
    return G;
  }
};

}  // namespace

AffinePair makeAffinePair(cv::Size size, const Mat23& background, const std::vector<MovingDisc>& discs,
                          double noise_sigma, std::uint64_t seed) {
  Rng rng(seed);
  const cv::Mat tex = randomTexture(cv::Size(2 * size.width, 2 * size.height), rng, 1600, 1.0);
  Mat3 T = Mat3::Identity();  // prev pixel → texture pixel: the image sits in the texture's centre
  T(0, 2) = 0.5 * size.width;
  T(1, 2) = 0.5 * size.height;
  const Mat3 Ainv = homography(background).inverse();
  std::vector<Layer> prev_layers{Layer{tex, cv::Mat(), T}}, next_layers{Layer{tex, cv::Mat(), T * Ainv}};
  std::vector<DiscSprite> sprites;
  for (const MovingDisc& d : discs) sprites.emplace_back(d.radius, rng, d.grey);
  for (std::size_t i = 0; i < discs.size(); ++i) {
    const Mat3 G = sprites[i].map(discs[i].centre);
    prev_layers.push_back(Layer{sprites[i].texture, sprites[i].alpha, G});
    next_layers.push_back(Layer{sprites[i].texture, sprites[i].alpha, G * homography(discs[i].motion).inverse()});
  }
  AffinePair out;
  std::vector<cv::Mat> mp, mn;
  out.prev = render(prev_layers, size, 4, &mp);
  out.next = render(next_layers, size, 4, &mn);
  addNoise(out.prev, noise_sigma, rng);
  addNoise(out.next, noise_sigma, rng);
  out.background = background;
  out.disc_prev.assign(mp.begin() + 1, mp.end());
  out.disc_next.assign(mn.begin() + 1, mn.end());
  return out;
}

PanoramaCamera::PanoramaCamera(const CameraIntrinsics& cam, std::uint64_t seed, double span) : cam_(cam), rng_(seed) {
  cam_.validate();
  const cv::Size ps(int(span * cam.width), int(span * cam.height));
  panorama_ = randomTexture(ps, rng_, int(1600 * span * span / 4), 1.0);
  K_ << cam.f, 0, cam.uc, 0, cam.f, cam.vc, 0, 0, 1;
  K_pan_ << cam.f, 0, 0.5 * ps.width - 0.5, 0, cam.f, 0.5 * ps.height - 0.5, 0, 0, 1;
}

cv::Mat PanoramaCamera::view(const Mat3& R_C0_C, const std::vector<MovingDisc>& discs, double noise_sigma,
                             std::vector<cv::Mat>* disc_masks) {
  std::vector<Layer> layers{Layer{panorama_, cv::Mat(), K_pan_ * R_C0_C * K_.inverse()}};
  std::vector<DiscSprite> sprites;
  Rng sprite_rng(rng_.seed() + 17);  // the same disc texture in every view
  for (const MovingDisc& d : discs) sprites.emplace_back(d.radius, sprite_rng, d.grey);
  for (std::size_t i = 0; i < discs.size(); ++i) {
    layers.push_back(Layer{sprites[i].texture, sprites[i].alpha, sprites[i].map(discs[i].centre)});
  }
  std::vector<cv::Mat> masks;
  cv::Mat img = render(layers, cv::Size(cam_.width, cam_.height), 4, &masks);
  addNoise(img, noise_sigma, rng_);
  if (disc_masks) disc_masks->assign(masks.begin() + 1, masks.end());
  return img;
}

Mat3 PanoramaCamera::backgroundMotion(const Mat3& R_C0_C1, const Mat3& R_C0_C2) const {
  return K_ * R_C0_C2.transpose() * R_C0_C1 * K_.inverse();
}

Mat23 bestAffine(const Mat3& H, int width, int height, int step) {
  Eigen::MatrixXd X(0, 3);
  std::vector<Vec3> xs;
  std::vector<Vec2> ys;
  for (int v = 0; v < height; v += step) {
    for (int u = 0; u < width; u += step) {
      const Vec3 p = H * Vec3(u, v, 1.0);
      xs.emplace_back(u, v, 1.0);
      ys.emplace_back(p.x() / p.z(), p.y() / p.z());
    }
  }
  Eigen::MatrixXd M(xs.size(), 3);
  Eigen::MatrixXd Y(xs.size(), 2);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    M.row(Eigen::Index(i)) = xs[i].transpose();
    Y.row(Eigen::Index(i)) = ys[i].transpose();
  }
  const Eigen::MatrixXd sol = M.colPivHouseholderQr().solve(Y);  // 3×2
  return sol.transpose();
}

CircleScene makeCircleScene(cv::Size size, const std::vector<double>& radii, int clutter, double noise_sigma,
                            std::uint64_t seed) {
  Rng rng(seed);
  constexpr int ss = 4;
  const cv::Size hr(size.width * ss, size.height * ss);
  cv::Mat coarse(3, 3, CV_8UC1);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) coarse.at<std::uint8_t>(y, x) = std::uint8_t(rng.uniformInt(90, 160));
  }
  cv::Mat canvas;
  cv::resize(coarse, canvas, hr, 0, 0, cv::INTER_CUBIC);
  // Clutter: bars and boxes, 2 px to a third of the image.
  for (int i = 0; i < clutter; ++i) {
    const cv::Scalar grey(rng.uniform(0.0, 255.0));
    const cv::Point2d c(rng.uniform(0.0, hr.width), rng.uniform(0.0, hr.height));
    const double len = logUniform(rng, 4.0, std::min(size.width, size.height) / 3.0) * ss;
    const double t = rng.uniform(0.0, M_PI);
    if (rng.bernoulli(0.6)) {
      const cv::Point2d d(0.5 * len * std::cos(t), 0.5 * len * std::sin(t));
      cv::line(canvas, c - d, c + d, grey, int(ss * rng.uniformInt(1, 2)), cv::LINE_AA);
    } else {
      const double w = logUniform(rng, 2.0, 8.0) * ss;
      cv::Point2f pts[4];
      cv::RotatedRect(cv::Point2f(c), cv::Size2f(float(len), float(w)), float(t * 180 / M_PI)).points(pts);
      cv::Point ip[4];
      for (int k = 0; k < 4; ++k) ip[k] = cv::Point(int(pts[k].x), int(pts[k].y));
      cv::fillConvexPoly(canvas, ip, 4, grey, cv::LINE_AA);
    }
  }
  CircleScene scene;
  for (double r : radii) {
    if (!(r > 0.0) || 2 * (r + 3) >= size.width || 2 * (r + 3) >= size.height) {
      throw std::invalid_argument("makeCircleScene: a circle of radius " + std::to_string(r) + " px does not fit in " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height));
    }
    Circle c;
    c.radius = r;
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      c.centre = Vec2(rng.uniform(r + 3, size.width - r - 3), rng.uniform(r + 3, size.height - r - 3));
      placed = true;
      for (const Circle& o : scene.circles) {
        if ((o.centre - c.centre).norm() < o.radius + c.radius + 4) placed = false;
      }
    }
    if (!placed) throw std::invalid_argument("makeCircleScene: the circles do not fit in the image");
    const double grey = rng.bernoulli(0.5) ? rng.uniform(10.0, 50.0) : rng.uniform(205.0, 245.0);
    const cv::Point ch(int(std::lround(((c.centre.x() + 0.5) * ss - 0.5) * 16)),
                       int(std::lround(((c.centre.y() + 0.5) * ss - 0.5) * 16)));
    cv::circle(canvas, ch, int(std::lround(r * ss * 16)), cv::Scalar(grey), cv::FILLED, cv::LINE_AA, 4);
    scene.circles.push_back(c);
  }
  cv::GaussianBlur(canvas, canvas, cv::Size(0, 0), 0.5 * ss);
  cv::resize(canvas, scene.image, size, 0, 0, cv::INTER_AREA);
  addNoise(scene.image, noise_sigma, rng);
  return scene;
}

}  // namespace domo::vision::synthetic
