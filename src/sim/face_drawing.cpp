#include "domo/sim/face_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "domo/core/random.hpp"

namespace domo::sim {
namespace {

cv::Scalar bgr(const Vec3& rgb) { return cv::Scalar(255.0 * rgb.z(), 255.0 * rgb.y(), 255.0 * rgb.x()); }

/// A soft elliptical mask in [0, 1] (a filled ellipse blurred with sigma).
cv::Mat softEllipse(cv::Size size, cv::Point c, cv::Size axes, double sigma) {
  cv::Mat m(size, CV_32F, cv::Scalar(0));
  cv::ellipse(m, c, axes, 0, 0, 360, cv::Scalar(1.0), cv::FILLED, cv::LINE_AA);
  if (sigma > 0) cv::GaussianBlur(m, m, cv::Size(0, 0), sigma);
  return m;
}

/// Multiplies each channel of img (CV_32FC3) by (1 + k · mask) inside the region.
void modulate(cv::Mat& img, const cv::Mat& mask, double k) {
  cv::Mat factor = 1.0 + k * mask;
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  for (cv::Mat& c : ch) c = c.mul(factor);
  cv::merge(ch, img);
}

/// Low-frequency noise in [−1, 1]: a coarse random grid upsampled smoothly.
cv::Mat lowFrequencyNoise(cv::Size size, int cells, Rng& rng) {
  cv::Mat grid(cells, cells, CV_32F);
  for (int r = 0; r < cells; ++r)
    for (int c = 0; c < cells; ++c) grid.at<float>(r, c) = static_cast<float>(rng.uniform(-1.0, 1.0));
  cv::Mat up;
  cv::resize(grid, up, size, 0, 0, cv::INTER_CUBIC);
  return cv::max(cv::min(up, 1.0), -1.0);
}

/// Applies independent low-frequency tints to the three channels of a float image within mask.
void tint(cv::Mat& img, const cv::Mat& mask, double amplitude, Rng& rng) {
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  for (cv::Mat& c : ch) {
    cv::Mat n = lowFrequencyNoise(img.size(), 4, rng);
    c = c.mul(1.0 + amplitude * n.mul(mask));
  }
  cv::merge(ch, img);
}

}  // namespace

cv::Mat drawFace(const FaceDrawingParams& p, std::uint64_t seed) {
  Rng rng(seed);
  const double sx = p.width / 200.0, sy = p.height / 240.0;
  auto P = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(x * sx)), static_cast<int>(std::lround(y * sy)));
  };
  auto A = [&](double a, double b) {
    return cv::Size(static_cast<int>(std::lround(a * sx)), static_cast<int>(std::lround(b * sy)));
  };
  const cv::Size size(p.width, p.height);
  const cv::Scalar hair = bgr(p.hair_rgb);
  const cv::Scalar skin = bgr(p.skin_rgb);

  cv::Mat img(size, CV_32FC3, hair);
  // Hair cap, then the skin ellipse.
  cv::ellipse(img, P(100, 118), A(88, 110), 0, 0, 360, hair, cv::FILLED, cv::LINE_AA);
  cv::Mat skin_mask(size, CV_32F, cv::Scalar(0));
  cv::ellipse(skin_mask, P(100, 136), A(80, 100), 0, 0, 360, cv::Scalar(1), cv::FILLED, cv::LINE_AA);
  // Hair over the forehead above y = 62 and the fringe arc.
  cv::rectangle(skin_mask, cv::Point(0, 0), P(200, 62), cv::Scalar(0), cv::FILLED);
  cv::ellipse(skin_mask, P(100, 60), A(76, 18), 0, 0, 360, cv::Scalar(0), cv::FILLED, cv::LINE_AA);
  {
    cv::Mat skin_img(size, CV_32FC3, skin);
    cv::Mat m3;
    cv::merge(std::vector<cv::Mat>{skin_mask, skin_mask, skin_mask}, m3);
    img = img.mul(cv::Scalar::all(1.0) - m3) + skin_img.mul(m3);
  }
  // Tone variation: low-frequency tint (±5 %) and rosy cheeks.
  tint(img, skin_mask, p.tint_variation, rng);
  {
    cv::Mat cheeks =
        softEllipse(size, P(58, 160), A(20, 14), 8 * sx) + softEllipse(size, P(142, 160), A(20, 14), 8 * sx);
    std::vector<cv::Mat> ch;
    cv::split(img, ch);
    ch[2] = ch[2].mul(1.0 + 0.10 * cheeks);  // more red
    ch[1] = ch[1].mul(1.0 - 0.04 * cheeks);
    cv::merge(ch, img);
  }
  // Side shading ×(1 − 0.45·clamp((r − 0.55)/0.45)), r the normalised radius of the skin ellipse.
  {
    cv::Mat shade(size, CV_32F);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        const double dx = (x / sx - 100.0) / 80.0, dy = (y / sy - 136.0) / 100.0;
        const double r = std::sqrt(dx * dx + dy * dy);
        shade.at<float>(y, x) = static_cast<float>(-0.45 * std::clamp((r - 0.55) / 0.45, 0.0, 1.0));
      }
    }
    modulate(img, shade.mul(skin_mask), 1.0);
  }
  // Eye sockets (darker), nose bridge (lighter), cheek highlights, nose shadows.
  modulate(img, softEllipse(size, P(68, 112), A(26, 15), 6 * sx) + softEllipse(size, P(132, 112), A(26, 15), 6 * sx),
           -0.35);
  modulate(img, softEllipse(size, P(100, 132), A(9, 36), 4 * sx), 0.22);
  modulate(img, softEllipse(size, P(60, 150), A(18, 12), 6 * sx) + softEllipse(size, P(140, 150), A(18, 12), 6 * sx),
           0.10);
  modulate(img, softEllipse(size, P(91, 150), A(4, 13), 3 * sx) + softEllipse(size, P(109, 150), A(4, 13), 3 * sx),
           -0.18);
  modulate(img, softEllipse(size, P(100, 172), A(15, 4), 3 * sx), -0.25);
  // Eyes: sclera, iris, pupil, upper lid.
  for (double ex : {68.0, 132.0}) {
    cv::ellipse(img, P(ex, 112), A(14, 6), 0, 0, 360, cv::Scalar(200, 200, 205), cv::FILLED, cv::LINE_AA);
    cv::circle(img, P(ex, 112), static_cast<int>(std::lround(6 * sx)), cv::Scalar(45, 55, 70), cv::FILLED, cv::LINE_AA);
    cv::circle(img, P(ex, 112), static_cast<int>(std::lround(3 * sx)), cv::Scalar(10, 10, 10), cv::FILLED, cv::LINE_AA);
    cv::ellipse(img, P(ex, 112), A(15, 8), 0, 190, 350, hair * 0.8, std::max(1, static_cast<int>(2 * sx)), cv::LINE_AA);
    // Brow.
    cv::ellipse(img, P(ex, 100), A(22, 8), 0, 200, 340, hair, std::max(1, static_cast<int>(std::lround(6 * sx))),
                cv::LINE_AA);
  }
  // Nostrils and mouth with a dark centre line and a chin shadow.
  cv::ellipse(img, P(93, 166), A(4, 2), 0, 0, 360, cv::Scalar(40, 45, 70), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, P(107, 166), A(4, 2), 0, 0, 360, cv::Scalar(40, 45, 70), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, P(100, 193), A(25, 7), 0, 0, 360, cv::Scalar(60, 60, 150), cv::FILLED, cv::LINE_AA);
  cv::line(img, P(76, 193), P(124, 193), cv::Scalar(30, 30, 70), std::max(1, static_cast<int>(2 * sx)), cv::LINE_AA);
  modulate(img, softEllipse(size, P(100, 214), A(22, 6), 4 * sx).mul(skin_mask), -0.2);

  if (p.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), p.blur_sigma * sx);
  cv::Mat out;
  img.convertTo(out, CV_8UC3);
  return out;
}

cv::Mat drawSkin(const Vec3& skin_rgb, int width, int height, double variation, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(cv::Size(width, height), CV_32FC3, bgr(skin_rgb));
  cv::Mat ones(img.size(), CV_32F, cv::Scalar(1));
  tint(img, ones, 1.5 * variation, rng);
  // Fine texture.
  cv::Mat noise(img.size(), CV_32FC3);
  cv::RNG(seed | 1).fill(noise, cv::RNG::NORMAL, 0.0, 3.0);
  img += noise;
  cv::Mat out;
  img.convertTo(out, CV_8UC3);
  return out;
}

cv::Mat drawClutter(int width, int height, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(cv::Size(width, height), CV_8UC3);
  // Vertical gradient of a random muted wall colour.
  const cv::Vec3d top(rng.uniform(140, 220), rng.uniform(140, 220), rng.uniform(140, 220));
  const cv::Vec3d bottom = top * rng.uniform(0.55, 0.85);
  for (int y = 0; y < height; ++y) {
    const double t = static_cast<double>(y) / std::max(1, height - 1);
    const cv::Vec3d c = (1 - t) * top + t * bottom;
    img.row(y).setTo(cv::Scalar(c[0], c[1], c[2]));
  }
  auto colour = [&]() {
    // Random colour, rejecting saturated greens (hue 40-90 in OpenCV units with S > 80).
    for (;;) {
      cv::Mat px(1, 1, CV_8UC3, cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)));
      cv::Mat hsv;
      cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
      const cv::Vec3b h = hsv.at<cv::Vec3b>(0, 0);
      if (h[0] >= 35 && h[0] <= 90 && h[1] > 70) continue;
      const cv::Vec3b b = px.at<cv::Vec3b>(0, 0);
      return cv::Scalar(b[0], b[1], b[2]);
    }
  };
  auto pt = [&]() { return cv::Point(rng.uniformInt(0, width - 1), rng.uniformInt(0, height - 1)); };
  // Bookshelf bands of spines (one per 256 px of height).
  const int shelves = std::max(1, height / 256);
  for (int k = 0; k < shelves; ++k) {
    const int shelf_y = (k * height) / shelves + rng.uniformInt(height / (4 * shelves), height / (2 * shelves));
    int x = rng.uniformInt(0, width / 4);
    const int shelf_end = x + rng.uniformInt(width / 3, width / 2);
    while (x < shelf_end) {
      const int w = rng.uniformInt(4, 12), h = rng.uniformInt(height / (8 * shelves), height / (4 * shelves));
      cv::rectangle(img, cv::Point(x, shelf_y - h), cv::Point(x + w, shelf_y), colour(), cv::FILLED);
      x += w + rng.uniformInt(0, 2);
    }
    cv::rectangle(img, cv::Point(0, shelf_y), cv::Point(width, shelf_y + 4), cv::Scalar(40, 60, 90), cv::FILLED);
  }
  // 15-40 shapes per 320x240 of texture.
  const int n = rng.uniformInt(15, 40) * std::max(1, (width * height) / (320 * 240));
  for (int i = 0; i < n; ++i) {
    switch (rng.uniformInt(0, 4)) {
      case 0: cv::rectangle(img, pt(), pt(), colour(), rng.bernoulli(0.6) ? cv::FILLED : rng.uniformInt(1, 3)); break;
      case 1:
        cv::circle(img, pt(), rng.uniformInt(3, 40), colour(), rng.bernoulli(0.6) ? cv::FILLED : 2, cv::LINE_AA);
        break;
      case 2: cv::line(img, pt(), pt(), colour(), rng.uniformInt(1, 4), cv::LINE_AA); break;
      case 3: {
        std::vector<cv::Point> poly;
        const cv::Point c = pt();
        const int k = rng.uniformInt(3, 6);
        for (int j = 0; j < k; ++j) {
          poly.emplace_back(c.x + rng.uniformInt(-40, 40), c.y + rng.uniformInt(-40, 40));
        }
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, colour(), cv::LINE_AA);
        break;
      }
      default: {
        static const char* words[] = {"Domo", "MIT", "CSAIL", "TODO", "notes", "2007", "lab"};
        cv::putText(img, words[rng.uniformInt(0, 6)], pt(), cv::FONT_HERSHEY_SIMPLEX, rng.uniform(0.4, 1.2), colour(),
                    rng.uniformInt(1, 2), cv::LINE_AA);
        break;
      }
    }
  }
  return img;
}

cv::Mat drawWood(int width, int height, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(cv::Size(width, height), CV_8UC3);
  const double f1 = rng.uniform(0.05, 0.09), f2 = rng.uniform(0.2, 0.35), ph = rng.uniform(0, 6.28);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double g = 0.5 + 0.3 * std::sin(f1 * x + 2.0 * std::sin(0.02 * y + ph)) + 0.1 * std::sin(f2 * x + 0.3 * y);
      const double v = 0.75 + 0.25 * g;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(150 * v * 0.6), cv::saturate_cast<uchar>(150 * v),
                                          cv::saturate_cast<uchar>(150 * v * 1.25));
    }
  }
  return img;
}

cv::Mat drawFloor(int width, int height, std::uint64_t seed) {
  Rng rng(seed);
  cv::Mat img(cv::Size(width, height), CV_8UC3, cv::Scalar(120, 125, 130));
  const int tiles = 4, tw = width / tiles, th = height / tiles;
  for (int i = 0; i < tiles; ++i) {
    for (int j = 0; j < tiles; ++j) {
      const double v = rng.uniform(100, 150);
      cv::rectangle(img, cv::Point(i * tw + 1, j * th + 1), cv::Point((i + 1) * tw - 2, (j + 1) * th - 2),
                    cv::Scalar(v * 0.95, v, v * 1.05), cv::FILLED);
    }
  }
  cv::Mat noise(img.size(), CV_16SC3);
  cv::RNG(seed | 1).fill(noise, cv::RNG::NORMAL, 0, 6);
  cv::Mat out;
  cv::add(img, noise, out, cv::noArray(), CV_8UC3);
  return out;
}

}  // namespace domo::sim
