#pragma once
// Field-by-field comparison of port messages (padding bytes are not compared).
#include <gtest/gtest.h>

#include "domo/ports/messages.hpp"

namespace domo::ports::test {

// --- field-by-field comparison -------------------------------------------------------------------

#define DOMO_FIELD(f) \
  if (!(a.f == b.f)) return ::testing::AssertionFailure() << #f " differs"
#define DOMO_ARRAY(f, n)                \
  for (std::size_t i = 0; i < (n); ++i) \
    if (!(a.f[i] == b.f[i])) return ::testing::AssertionFailure() << #f "[" << i << "] differs"

inline ::testing::AssertionResult same(const JointState& a, const JointState& b) {
  DOMO_FIELD(count);
  DOMO_ARRAY(name, a.count);
  DOMO_ARRAY(position, a.count);
  DOMO_ARRAY(velocity, a.count);
  DOMO_ARRAY(effort, a.count);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const JointCommands& a, const JointCommands& b) {
  DOMO_FIELD(count);
  DOMO_ARRAY(name, a.count);
  DOMO_ARRAY(angle, a.count);
  DOMO_ARRAY(stiffness, a.count);
  DOMO_ARRAY(bias_torque, a.count);
  DOMO_ARRAY(mode, a.count);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const SesTargets& a, const SesTargets& b) {
  DOMO_FIELD(count);
  for (std::size_t k = 0; k < a.count; ++k) {
    DOMO_FIELD(targets[k].id);
    DOMO_FIELD(targets[k].label);
    DOMO_FIELD(targets[k].theta);
    DOMO_FIELD(targets[k].phi);
    DOMO_FIELD(targets[k].r);
    DOMO_FIELD(targets[k].weight);
  }
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const CameraFrameInfo& a, const CameraFrameInfo& b) {
  DOMO_FIELD(index);
  DOMO_FIELD(eye);
  DOMO_FIELD(width);
  DOMO_FIELD(height);
  DOMO_FIELD(fx);
  DOMO_FIELD(fy);
  DOMO_FIELD(cx);
  DOMO_FIELD(cy);
  DOMO_FIELD(position);
  DOMO_FIELD(orientation);
  DOMO_FIELD(frame_id);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const Image& a, const Image& b) {
  DOMO_FIELD(width);
  DOMO_FIELD(height);
  DOMO_FIELD(step);
  DOMO_FIELD(is_bigendian);
  DOMO_FIELD(encoding);
  DOMO_FIELD(frame_id);
  DOMO_ARRAY(data, static_cast<std::size_t>(a.step) * a.height);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const SkillStatus& a, const SkillStatus& b) {
  DOMO_FIELD(skill);
  DOMO_FIELD(stage);
  DOMO_FIELD(stage_index);
  DOMO_FIELD(active);
  DOMO_FIELD(outcome);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const TraceLine& a, const TraceLine& b) {
  DOMO_FIELD(text);
  return ::testing::AssertionSuccess();
}
inline ::testing::AssertionResult same(const SpeechCommand& a, const SpeechCommand& b) {
  DOMO_FIELD(command);
  DOMO_FIELD(text);
  DOMO_FIELD(confidence);
  return ::testing::AssertionSuccess();
}
#undef DOMO_FIELD
#undef DOMO_ARRAY

}  // namespace domo::ports::test
