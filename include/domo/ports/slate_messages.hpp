#pragma once
// Slate's own state as port messages (docs/ports.md, "Skill status and the trace"): the stage of a
// manual skill as a SkillStatus, and the Slate trace as TraceLine messages, one per JSON line.
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "domo/core/clock.hpp"
#include "domo/ports/messages.hpp"
#include "domo/slate/manual_skill.hpp"
#include "domo/slate/port.hpp"

namespace domo::ports {

/// A manual skill's stage (Fig. 5-5): name (cut to 31 characters), stage name and index, active
/// (out of Wait), outcome (1 in Success, 2 in Failure, else 0). Never allocates.
SkillStatus skillStatus(const slate::ManualSkill& skill) noexcept;

/// A std::ostream whose every line is sent as one TraceLine: give stream() to
/// Process::setTraceSink, and the trace drained after each cycle goes out on the port. Lines longer
/// than 511 characters are cut and counted. Draining is outside the Slate tick; the stream does not
/// allocate per line.
class TracePublisher {
 public:
  /// Stamps are `clock`'s time when a line is complete.
  TracePublisher(slate::Transport& transport, const std::string& topic, const Clock& clock);
  ~TracePublisher();
  TracePublisher(const TracePublisher&) = delete;
  TracePublisher& operator=(const TracePublisher&) = delete;

  std::ostream& stream() noexcept;
  std::uint64_t linesSent() const noexcept;
  std::uint64_t linesCut() const noexcept;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

}  // namespace domo::ports
