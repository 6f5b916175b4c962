#pragma once
// The robot's voice (internal to domo::sim): what robot::Robot::say sends to the speaker, kept
// as a ring of the last 32 utterances of fixed size (no allocation in say()), and whether the
// robot is still speaking (about 0.35 s per word).
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "domo/sim/sim_robot.hpp"

namespace domo::sim::detail {

class Speaker {
 public:
  /// Says `utterance` at time `now` [s] (truncated to 127 characters in the record).
  void say(std::string_view utterance, double now) noexcept;
  /// True while the last utterance is being spoken at time `now` [s].
  bool speaking(double now) const noexcept { return now < speaking_until_; }
  /// The recorded utterances, oldest first (allocates).
  std::vector<RobotSpeech> said() const;

 private:
  struct Record {
    double time = 0.0;
    std::array<char, 128> text{};
  };
  std::array<Record, 32> said_{};
  std::size_t said_total_ = 0;
  double speaking_until_ = 0.0;
};

}  // namespace domo::sim::detail
