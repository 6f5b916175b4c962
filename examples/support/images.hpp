#pragma once
// Pictures the example programs make: captions that stay legible on any image, the external view
// with the two eye images inset, tiled panels, PNG files and MP4 videos.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace domo::examples {

/// Writes `text` in white over a black outline `outline` px thick (Hershey simplex at `scale`), so
/// that it reads on light and dark images alike.
void outlinedText(cv::Mat& img, const std::string& text, cv::Point origin, double scale, int outline = 3,
                  int line_type = cv::LINE_AA);

/// The external view with the two eye images inset side by side at its top left — the left eye on
/// the left, as the robot sees them — each 1/`fraction` of the view's width and framed in white, and
/// `caption` at the bottom.
cv::Mat eyesInset(const cv::Mat& external, const cv::Mat& right, const cv::Mat& left, int fraction,
                  const std::string& caption);

/// Panels tiled: each row side by side (equal heights), the rows one below the other (equal widths).
cv::Mat tile(const std::vector<std::vector<cv::Mat>>& rows);

/// Writes `img` (PNG by the extension of `file`); throws std::runtime_error naming the file when it
/// cannot.
void writeImage(const std::filesystem::path& file, const cv::Mat& img);

/// An MP4 video (MPEG-4 part 2, "mp4v"). When no writer can be opened it says so on stderr, as
/// "<program>: cannot open <file>; no video", and the program goes on without a video.
class Mp4Writer {
 public:
  Mp4Writer() = default;
  /// Opens `file` for frames of `size` at `fps`; returns whether it is open.
  bool open(const std::filesystem::path& file, double fps, cv::Size size, const std::string& program);
  bool isOpen() const { return writer_.isOpened(); }
  /// Appends a frame (of the size given to open()); nothing when not open.
  void write(const cv::Mat& frame);
  int frames() const noexcept { return frames_; }

 private:
  cv::VideoWriter writer_;
  int frames_ = 0;
};

}  // namespace domo::examples
