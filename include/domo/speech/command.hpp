#pragma once
// The commands VocalRequest understands (thesis §8.1.4: "a small vocabulary of commands such as
// 'Take', 'Give', and 'Shelf'. The prefix 'Domo' is required") and the value a recognition
// produces. Which phrases say which command is data (data/speech/commands.txt, vocabulary.hpp);
// which module a command raises is configuration (vocal_request.hpp). docs/speech.md has the table.
//
// Everything here is fixed-size and allocation-free, so a Recognition can cross a lock-free queue
// and a Slate wire.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace domo::speech {

/// A vocal request. Each names one task skill of the thesis (docs/speech.md, "Vocabulary").
enum class Command : std::uint8_t {
  none = 0,      // no command
  take,          // AssistedGrasp (§8.2): take the object the person offers
  hold,          // AssistedGrasp (§8.2: "Domo, hold this")
  give,          // AssistedGive (§8.2: "Domo, give it")
  shelf,         // PuttingStuffAway / SurfacePlace (§8.1.4: "Domo, put this on the shelf")
  box,           // BimanualFixture (§10.2, §10.5 step 7: hold the box while the table is cleared)
  lower,         // BimanualPlace (§10.2, Fig. 10-5 Success: "Upon VocalRequest, lower the box")
  stir,          // ContainerInsert (§10.3, §10.5 steps 2-3: pour and stir a drink)
  switch_hands,  // SwitchHands (§10.1)
  stop,          // interrupt the current task (§10.5: "asking it to stop (VocalRequest)")
  help,          // a request for help: AssistedGrasp by default (§10.5: the person hands Domo an object)
};
inline constexpr std::size_t kCommandCount = 11;  // including none
inline constexpr std::array<Command, kCommandCount - 1> kCommands = {
    Command::take,  Command::hold, Command::give,         Command::shelf, Command::box,
    Command::lower, Command::stir, Command::switch_hands, Command::stop,  Command::help};

inline constexpr std::size_t index(Command c) noexcept { return static_cast<std::size_t>(c); }

/// "none", "take", "hold", "give", "shelf", "box", "lower", "stir", "switch_hands", "stop", "help".
std::string_view name(Command c) noexcept;
/// The command with that name (as written in data/speech/commands.txt), if any.
std::optional<Command> parseCommand(std::string_view name) noexcept;

/// The Appendix A modules a command asks for by default, in order of preference (docs/speech.md,
/// "Vocabulary"): take, hold, help → AssistedGrasp; give → AssistedGive; shelf → PuttingStuffAway,
/// else SurfacePlace (§8.1.4); box → BimanualFixture; lower → BimanualPlace; stir → ContainerInsert;
/// switch_hands → SwitchHands; stop → none (it ends the others). Empty entries are unused.
std::array<std::string_view, 2> defaultModules(Command c) noexcept;

/// Why an utterance gave no command.
enum class Rejection : std::uint8_t {
  none = 0,           // a command was recognised
  no_speech,          // silence or stationary noise: nothing was said
  not_addressed,      // speech without the "Domo" prefix (§8.1.4: ignored)
  not_in_vocabulary,  // "Domo" followed by something that is not a command
  invalid_input,      // the input was rejected (empty, wrong sample rate, NaN, too long)
};
std::string_view name(Rejection r) noexcept;

/// A NUL-terminated string of at most N - 1 characters, for wires and queues.
template <std::size_t N>
struct FixedText {
  std::array<char, N> chars{};

  /// Replace the text; a longer text is cut at N - 1 characters (returns false if it was cut).
  bool assign(std::string_view s) noexcept {
    const std::size_t n = s.size() < N ? s.size() : N - 1;
    for (std::size_t i = 0; i < n; ++i) chars[i] = s[i];
    chars[n] = '\0';
    return n == s.size();
  }
  /// Append a word with a separating space (cut like assign).
  bool appendWord(std::string_view w) noexcept {
    std::size_t n = size();
    bool fits = true;
    if (n > 0 && n + 1 < N) chars[n++] = ' ';
    for (char c : w) {
      if (n + 1 >= N) {
        fits = false;
        break;
      }
      chars[n++] = c;
    }
    chars[n] = '\0';
    return fits;
  }
  void clear() noexcept { chars[0] = '\0'; }
  std::size_t size() const noexcept {
    std::size_t n = 0;
    while (n < N && chars[n] != '\0') ++n;
    return n;
  }
  bool empty() const noexcept { return chars[0] == '\0'; }
  std::string_view view() const noexcept { return std::string_view(chars.data(), size()); }
};

/// What one utterance (audio or text) was recognised as. Meaningful fields depend on `rejection`.
struct Recognition {
  Command command = Command::none;             // the command (none unless rejection == none)
  Rejection rejection = Rejection::no_speech;  // why there is no command (none: a command)
  int phrase = -1;                             // index of the matched phrase in the Vocabulary, -1 if none
  FixedText<96>
      words;  // what was heard: the decoded words (garbage phones shown as "<phones>"), or the normalised text
  FixedText<96> phrase_text;  // the matched phrase without the prefix, e.g. "hold this" (what Domo repeats)
  double score = 0.0;  // audio: the decoder's path score per 10 ms frame, natural log (higher is better); text: 0
  // [0, 1]: audio: from the margin of the command over the garbage-phone model; text: 1 for a match
  double confidence = 0.0;
  double speech_start = 0.0;    // audio: start of the detected speech, s from the start of the buffer
  double speech_end = 0.0;      // audio: end of the detected speech, s from the start of the buffer
  double decode_seconds = 0.0;  // audio: wall time spent decoding, s
  std::string_view problem{};   // invalid_input: what was wrong (static text)
  bool from_text = false;       // true if the utterance came through the text channel
};

}  // namespace domo::speech
