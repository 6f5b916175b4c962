#pragma once
// Vocabulary: the phrases VocalRequest accepts and the command each one says (thesis §8.1.4: "a
// small vocabulary of commands ... The prefix 'Domo' is required, allowing VocalRequest to ignore
// speech that is not directed at it"). Loaded from data/speech/commands.txt:
//
//   prefix domo
//   take    take | take it
//   hold    hold this | hold it
//   ...
//
// One line per command: the command's name (command.hpp) and its phrases after the prefix,
// separated by '|'. '#' starts a comment. The same rules parse the text channel (parseText) and
// build the recogniser's grammar (command_recognizer.hpp), so text and audio agree on what is a
// command. docs/speech.md, "How to add a command".
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "domo/speech/command.hpp"

namespace domo::speech {

class Vocabulary {
 public:
  struct Phrase {
    Command command = Command::none;  // what the phrase says
    std::vector<std::string> words;   // the words after the prefix, lower case
    std::string text;                 // the words joined by single spaces, e.g. "put this on the shelf"
    int line = 0;                     // line in the source file
  };

  static constexpr std::size_t kMaxWords = 24;        // longest utterance parsed, words
  static constexpr std::size_t kMaxTextLength = 255;  // longest text parsed, characters

  /// Parse a vocabulary; throws std::runtime_error "<source>:<line>: <problem>" (unknown command,
  /// word with characters other than a-z and ', empty or duplicate phrase, missing prefix, ...).
  static Vocabulary parse(std::string_view text, const std::string& source = "<string>");
  /// Load a vocabulary file (throws naming the file if it cannot be read or is invalid).
  static Vocabulary load(const std::string& path);
  /// data/speech/commands.txt (domo::dataPath).
  static Vocabulary loadDefault();

  const std::string& prefix() const noexcept { return prefix_; }
  const std::vector<Phrase>& phrases() const noexcept { return phrases_; }
  const std::string& source() const noexcept { return source_; }
  /// Every distinct word (the prefix included), sorted.
  std::vector<std::string> words() const;
  /// Indices of the phrases of one command.
  std::vector<std::size_t> phrasesOf(Command c) const;

  /// The phrase whose words are exactly `words` (after the prefix), or -1. Never allocates.
  int match(const std::string_view* words, std::size_t count) const noexcept;

  /// The text channel: lower-case the text, split it into words at anything that is not a letter,
  /// a digit or an apostrophe, and apply the rules: no words → no_speech; first word not the prefix
  /// → not_addressed; the rest not exactly a phrase → not_in_vocabulary; else the command.
  /// invalid_input for text longer than kMaxTextLength or with more than kMaxWords words. Never
  /// allocates or throws (callable from a Slate tick).
  Recognition parseText(std::string_view text) const noexcept;

 private:
  std::string source_;
  std::string prefix_;
  std::vector<Phrase> phrases_;
};

}  // namespace domo::speech
