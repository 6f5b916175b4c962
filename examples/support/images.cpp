#include "support/images.hpp"

#include <iostream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace domo::examples {

void outlinedText(cv::Mat& img, const std::string& text, cv::Point origin, double scale, int outline, int line_type) {
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), outline, line_type);
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, line_type);
}

cv::Mat eyesInset(const cv::Mat& external, const cv::Mat& right, const cv::Mat& left, int fraction,
                  const std::string& caption) {
  cv::Mat out = external.clone();
  const int w = out.cols / fraction, h = w * right.rows / right.cols;
  cv::Mat r, l;
  cv::resize(right, r, cv::Size(w, h));
  cv::resize(left, l, cv::Size(w, h));
  l.copyTo(out(cv::Rect(8, 8, w, h)));
  r.copyTo(out(cv::Rect(16 + w, 8, w, h)));
  cv::rectangle(out, cv::Rect(8, 8, w, h), cv::Scalar(255, 255, 255), 1);
  cv::rectangle(out, cv::Rect(16 + w, 8, w, h), cv::Scalar(255, 255, 255), 1);
  outlinedText(out, caption, cv::Point(10, out.rows - 12), 0.5);
  return out;
}

cv::Mat tile(const std::vector<std::vector<cv::Mat>>& rows) {
  std::vector<cv::Mat> stacked;
  for (const std::vector<cv::Mat>& r : rows) {
    cv::Mat row;
    cv::hconcat(r, row);
    stacked.push_back(row);
  }
  cv::Mat out;
  cv::vconcat(stacked, out);
  return out;
}

void writeImage(const std::filesystem::path& file, const cv::Mat& img) {
  if (!cv::imwrite(file.string(), img)) throw std::runtime_error("cannot write " + file.string());
}

bool Mp4Writer::open(const std::filesystem::path& file, double fps, cv::Size size, const std::string& program) {
  writer_.open(file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size);
  if (!writer_.isOpened()) std::cerr << program << ": cannot open " << file.string() << "; no video\n";
  return writer_.isOpened();
}

void Mp4Writer::write(const cv::Mat& frame) {
  if (!writer_.isOpened()) return;
  writer_.write(frame);
  ++frames_;
}

}  // namespace domo::examples
