#include "domo/vision/edges.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace domo::vision {

CannyEdgeDetector::CannyEdgeDetector(const CannyParams& params) : params_(params) {}

void CannyEdgeDetector::resize(int width, int height) {
  width_ = width;
  height_ = height;
  gx_.create(height, width, CV_16SC1);
  gy_.create(height, width, CV_16SC1);
  edge_map_.create(height, width, CV_8UC1);
  mag_.assign(static_cast<std::size_t>(width + 2) * 3, 0);
  state_.assign(static_cast<std::size_t>(width + 2) * (height + 2), 1);
  stack_.assign(static_cast<std::size_t>(width) * height, 0);
  edges_.clear();
  edges_.reserve(static_cast<std::size_t>(width) * height);
}

Status CannyEdgeDetector::detect(const cv::Mat& gray) {
  edges_.clear();
  if (gray.empty() || gray.type() != CV_8UC1 || gray.rows < 3 || gray.cols < 3) {
    return Status::invalid_input;
  }
  if (gray.cols != width_ || gray.rows != height_) resize(gray.cols, gray.rows);
  const int w = width_, h = height_;

  // 3×3 Sobel on the interior; the border keeps a zero gradient.
  std::fill(gx_.ptr<std::int16_t>(0), gx_.ptr<std::int16_t>(0) + w, std::int16_t{0});
  std::fill(gx_.ptr<std::int16_t>(h - 1), gx_.ptr<std::int16_t>(h - 1) + w, std::int16_t{0});
  std::fill(gy_.ptr<std::int16_t>(0), gy_.ptr<std::int16_t>(0) + w, std::int16_t{0});
  std::fill(gy_.ptr<std::int16_t>(h - 1), gy_.ptr<std::int16_t>(h - 1) + w, std::int16_t{0});
  for (int y = 1; y < h - 1; ++y) {
    const std::uint8_t* __restrict p0 = gray.ptr<std::uint8_t>(y - 1);
    const std::uint8_t* __restrict p1 = gray.ptr<std::uint8_t>(y);
    const std::uint8_t* __restrict p2 = gray.ptr<std::uint8_t>(y + 1);
    std::int16_t* __restrict dx = gx_.ptr<std::int16_t>(y);
    std::int16_t* __restrict dy = gy_.ptr<std::int16_t>(y);
    dx[0] = dx[w - 1] = 0;
    dy[0] = dy[w - 1] = 0;
    for (int x = 1; x < w - 1; ++x) {
      const int right = p0[x + 1] + 2 * p1[x + 1] + p2[x + 1];
      const int left = p0[x - 1] + 2 * p1[x - 1] + p2[x - 1];
      const int down = p2[x - 1] + 2 * p2[x] + p2[x + 1];
      const int up = p0[x - 1] + 2 * p0[x] + p0[x + 1];
      dx[x] = static_cast<std::int16_t>(right - left);
      dy[x] = static_cast<std::int16_t>(down - up);
    }
  }

  const int low = static_cast<int>(std::floor(params_.low_threshold));
  const int high = static_cast<int>(std::floor(params_.high_threshold));
  const int ms = w + 2;  // state_ row stride; pixel (x, y) sits at (y + 1) * ms + x + 1
  auto magRow = [&](int slot) { return mag_.data() + static_cast<std::size_t>(slot) * ms + 1; };
  auto fillMag = [&](int y, int slot) {
    std::int32_t* m = magRow(slot);
    m[-1] = m[w] = 0;
    if (y < 0 || y >= h) {
      std::fill(m, m + w, 0);
      return;
    }
    const std::int16_t* dx = gx_.ptr<std::int16_t>(y);
    const std::int16_t* dy = gy_.ptr<std::int16_t>(y);
    for (int x = 0; x < w; ++x) m[x] = std::abs(dx[x]) + std::abs(dy[x]);
  };

  // Non-maximum suppression (the tan 22.5° test of OpenCV in fixed point) and strong seeds.
  constexpr int kShift = 15;
  const int tg22 = static_cast<int>(0.4142135623730950488 * (1 << kShift) + 0.5);
  std::size_t top = 0;
  std::fill(state_.begin(), state_.begin() + ms, std::uint8_t{1});
  std::fill(state_.end() - ms, state_.end(), std::uint8_t{1});
  fillMag(-1, 0);
  fillMag(0, 1);
  for (int y = 0; y < h; ++y) {
    fillMag(y + 1, (y + 2) % 3);
    const std::int32_t* mp = magRow(y % 3);
    const std::int32_t* mc = magRow((y + 1) % 3);
    const std::int32_t* mn = magRow((y + 2) % 3);
    const std::int16_t* dxr = gx_.ptr<std::int16_t>(y);
    const std::int16_t* dyr = gy_.ptr<std::int16_t>(y);
    std::uint8_t* st = state_.data() + static_cast<std::size_t>(y + 1) * ms + 1;
    st[-1] = st[w] = 1;
    for (int x = 0; x < w; ++x) {
      const int m = mc[x];
      std::uint8_t s = 1;
      if (m > low) {
        const int xs = dxr[x], ys = dyr[x];
        const int ax = std::abs(xs);
        const int ay = std::abs(ys) << kShift;
        const int tg22x = ax * tg22;
        bool maximum;
        if (ay < tg22x) {
          maximum = m > mc[x - 1] && m >= mc[x + 1];
        } else {
          const int tg67x = tg22x + (ax << (kShift + 1));
          if (ay > tg67x) {
            maximum = m > mp[x] && m >= mn[x];
          } else {
            const int sgn = (xs ^ ys) < 0 ? -1 : 1;
            maximum = m > mp[x - sgn] && m > mn[x + sgn];
          }
        }
        if (maximum) {
          if (m > high) {
            s = 2;
            stack_[top++] = (y + 1) * ms + x + 1;
          } else {
            s = 0;
          }
        }
      }
      st[x] = s;
    }
  }

  // Hysteresis: grow the strong seeds through 8-connected candidates.
  const int offsets[8] = {-ms - 1, -ms, -ms + 1, -1, 1, ms - 1, ms, ms + 1};
  std::uint8_t* state = state_.data();
  while (top > 0) {
    const int i = stack_[--top];
    for (int o : offsets) {
      if (state[i + o] == 0) {
        state[i + o] = 2;
        stack_[top++] = i + o;
      }
    }
  }

  for (int y = 0; y < h; ++y) {
    const std::uint8_t* st = state_.data() + static_cast<std::size_t>(y + 1) * ms + 1;
    std::uint8_t* out = edge_map_.ptr<std::uint8_t>(y);
    const std::int16_t* dxr = gx_.ptr<std::int16_t>(y);
    const std::int16_t* dyr = gy_.ptr<std::int16_t>(y);
    for (int x = 0; x < w; ++x) {
      const bool e = st[x] == 2 && x > 0 && y > 0 && x < w - 1 && y < h - 1;
      out[x] = e ? 255 : 0;
      if (e) {
        edges_.push_back(EdgePixel{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y), dxr[x], dyr[x]});
      }
    }
  }
  return Status::ok;
}

}  // namespace domo::vision
