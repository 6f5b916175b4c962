// skillStatus and TracePublisher (docs/ports.md).
#include "domo/ports/slate_messages.hpp"

#include <algorithm>
#include <streambuf>

namespace domo::ports {

namespace {
template <std::size_t N>
void setCut(Text<N>& t, std::string_view s) noexcept {
  t.set(s.substr(0, std::min(s.size(), N - 1)));
}
}  // namespace

SkillStatus skillStatus(const slate::ManualSkill& skill) noexcept {
  SkillStatus m;
  const slate::Stage stage = skill.stage();
  setCut(m.skill, skill.name());
  setCut(m.stage, slate::toString(stage));
  m.stage_index = static_cast<std::uint8_t>(stage);
  m.active = stage != slate::Stage::wait;
  m.outcome = stage == slate::Stage::success ? 1 : stage == slate::Stage::failure ? 2 : 0;
  return m;
}

// Collects characters into the line of a preallocated TraceLine; a newline sends it.
class TracePublisher::Buffer final : public std::streambuf {
 public:
  Buffer(slate::Transport& transport, const std::string& topic, const Clock& clock)
      : out_(transport, topic), clock_(clock), line_(std::make_unique<TraceLine>()) {}

  std::uint64_t sent = 0;
  std::uint64_t cut = 0;

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    put(traits_type::to_char_type(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    for (std::streamsize i = 0; i < n; ++i) put(s[i]);
    return n;
  }

 private:
  void put(char ch) noexcept {
    if (ch == '\n') {
      line_->text.chars[length_] = '\0';
      out_.send(*line_, clock_.nowNs());
      ++sent;
      if (overlong_) ++cut;
      length_ = 0;
      overlong_ = false;
      return;
    }
    if (length_ + 1 < decltype(TraceLine::text)::kCapacity) {
      line_->text.chars[length_++] = ch;
    } else {
      overlong_ = true;
    }
  }

  slate::OutPort<TraceLine> out_;
  const Clock& clock_;
  std::unique_ptr<TraceLine> line_;
  std::size_t length_ = 0;
  bool overlong_ = false;
};

TracePublisher::TracePublisher(slate::Transport& transport, const std::string& topic, const Clock& clock)
    : buffer_(std::make_unique<Buffer>(transport, topic, clock)),
      stream_(std::make_unique<std::ostream>(buffer_.get())) {}

TracePublisher::~TracePublisher() = default;

std::ostream& TracePublisher::stream() noexcept { return *stream_; }
std::uint64_t TracePublisher::linesSent() const noexcept { return buffer_->sent; }
std::uint64_t TracePublisher::linesCut() const noexcept { return buffer_->cut; }

}  // namespace domo::ports
