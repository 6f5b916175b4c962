#include "sim_speaker.hpp"

#include <algorithm>
#include <string>

namespace domo::sim::detail {

void Speaker::say(std::string_view utterance, double now) noexcept {
  Record& r = said_[said_total_ % said_.size()];
  r.time = now;
  const std::size_t n = std::min(utterance.size(), r.text.size() - 1);
  for (std::size_t i = 0; i < n; ++i) r.text[i] = utterance[i];
  r.text[n] = '\0';
  ++said_total_;
  int words = 1;
  for (char c : utterance) words += c == ' ';
  speaking_until_ = now + 0.35 * words;  // about 0.35 s per word
}

std::vector<RobotSpeech> Speaker::said() const {
  std::vector<RobotSpeech> out;
  const std::size_t first = said_total_ > said_.size() ? said_total_ - said_.size() : 0;
  for (std::size_t i = first; i < said_total_; ++i) {
    const Record& r = said_[i % said_.size()];
    out.push_back(RobotSpeech{r.time, std::string(r.text.data())});
  }
  return out;
}

}  // namespace domo::sim::detail
