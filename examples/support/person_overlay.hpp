#pragma once
// What PersonDetect found (thesis §8.1.2), drawn over an eye image for the example programs' pictures and
// videos: the face (green: detected by the Viola-Jones cascade, orange: followed by the block tracker) and
// the hands (magenta: skin-coloured moving interest regions).
#include <opencv2/core.hpp>

#include "domo/skills/percepts.hpp"

namespace domo::examples {

/// Draws `p` over `img`; `scale` maps the detector's pixels to img's (img width / detector width).
void drawPersonPercept(cv::Mat& img, const skills::PersonPercept& p, double scale);

}  // namespace domo::examples
