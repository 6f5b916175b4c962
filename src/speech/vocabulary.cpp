#include "domo/speech/vocabulary.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "domo/core/data_path.hpp"

namespace domo::speech {

namespace {

constexpr std::array<std::string_view, kCommandCount> kCommandNames = {
    "none", "take", "hold", "give", "shelf", "box", "lower", "stir", "switch_hands", "stop", "help"};

bool isWordChar(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '\'';
}
char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> splitWords(std::string_view s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) out.emplace_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

[[noreturn]] void fail(const std::string& source, int line, const std::string& problem) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + problem);
}

void checkWord(const std::string& source, int line, const std::string& w) {
  for (char c : w) {
    if (!((c >= 'a' && c <= 'z') || c == '\'')) {
      fail(source, line, "word '" + w + "' may contain only the letters a-z and ' (lower case)");
    }
  }
}

}  // namespace

std::string_view name(Command c) noexcept {
  const auto i = index(c);
  return i < kCommandNames.size() ? kCommandNames[i] : "unknown";
}

std::optional<Command> parseCommand(std::string_view n) noexcept {
  for (std::size_t i = 1; i < kCommandNames.size(); ++i) {
    if (kCommandNames[i] == n) return static_cast<Command>(i);
  }
  return std::nullopt;
}

std::array<std::string_view, 2> defaultModules(Command c) noexcept {
  switch (c) {
    case Command::take:
    case Command::hold:
    case Command::help: return {"AssistedGrasp", ""};
    case Command::give: return {"AssistedGive", ""};
    case Command::shelf: return {"PuttingStuffAway", "SurfacePlace"};
    case Command::box: return {"BimanualFixture", ""};
    case Command::lower: return {"BimanualPlace", ""};
    case Command::stir: return {"ContainerInsert", ""};
    case Command::switch_hands: return {"SwitchHands", ""};
    case Command::stop:
    case Command::none: break;
  }
  return {"", ""};
}

std::string_view name(Rejection r) noexcept {
  switch (r) {
    case Rejection::none: return "none";
    case Rejection::no_speech: return "no_speech";
    case Rejection::not_addressed: return "not_addressed";
    case Rejection::not_in_vocabulary: return "not_in_vocabulary";
    case Rejection::invalid_input: return "invalid_input";
  }
  return "unknown";
}

Vocabulary Vocabulary::parse(std::string_view text, const std::string& source) {
  Vocabulary v;
  v.source_ = source;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    std::size_t sep = 0;
    while (sep < line.size() && line[sep] != ' ' && line[sep] != '\t') ++sep;
    const std::string key(line.substr(0, sep));
    const std::string_view rest = trim(line.substr(sep));
    if (key == "prefix") {
      if (!v.prefix_.empty()) fail(source, line_no, "the prefix is given twice");
      const auto w = splitWords(rest);
      if (w.size() != 1) fail(source, line_no, "'prefix' takes exactly one word");
      checkWord(source, line_no, w[0]);
      v.prefix_ = w[0];
    } else {
      const auto command = parseCommand(key);
      if (!command) fail(source, line_no, "unknown command '" + key + "' (see domo/speech/command.hpp)");
      if (rest.empty()) fail(source, line_no, "command '" + key + "' has no phrase");
      std::size_t p = 0;
      while (p <= rest.size()) {
        const std::size_t bar = std::min(rest.find('|', p), rest.size());
        const std::string_view alt = trim(rest.substr(p, bar - p));
        p = bar + 1;
        Phrase ph;
        ph.command = *command;
        ph.line = line_no;
        ph.words = splitWords(alt);
        if (ph.words.empty()) fail(source, line_no, "empty phrase for command '" + key + "'");
        if (ph.words.size() + 1 > kMaxWords) fail(source, line_no, "phrase '" + std::string(alt) + "' is too long");
        for (const auto& w : ph.words) {
          checkWord(source, line_no, w);
          if (!ph.text.empty()) ph.text += ' ';
          ph.text += w;
        }
        v.phrases_.push_back(std::move(ph));
        if (bar == rest.size()) break;
      }
    }
    if (end == text.size()) break;
  }
  if (v.prefix_.empty()) fail(source, line_no, "no 'prefix' line (e.g. 'prefix domo')");
  if (v.phrases_.empty()) fail(source, line_no, "no command phrases");
  for (std::size_t i = 0; i < v.phrases_.size(); ++i) {
    const Phrase& a = v.phrases_[i];
    if (a.words.front() == v.prefix_) {
      fail(source, a.line, "phrase '" + a.text + "' starts with the prefix; write the words after it");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (v.phrases_[j].words == a.words) {
        fail(source, a.line, "phrase '" + a.text + "' is already given on line " + std::to_string(v.phrases_[j].line));
      }
    }
  }
  return v;
}

Vocabulary Vocabulary::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the vocabulary file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

Vocabulary Vocabulary::loadDefault() { return load(dataPath("speech/commands.txt")); }

std::vector<std::string> Vocabulary::words() const {
  std::vector<std::string> out{prefix_};
  for (const auto& p : phrases_) out.insert(out.end(), p.words.begin(), p.words.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::size_t> Vocabulary::phrasesOf(Command c) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < phrases_.size(); ++i) {
    if (phrases_[i].command == c) out.push_back(i);
  }
  return out;
}

int Vocabulary::match(const std::string_view* words, std::size_t count) const noexcept {
  for (std::size_t i = 0; i < phrases_.size(); ++i) {
    const auto& w = phrases_[i].words;
    if (w.size() != count) continue;
    bool same = true;
    for (std::size_t k = 0; k < count && same; ++k) same = (w[k] == words[k]);
    if (same) return static_cast<int>(i);
  }
  return -1;
}

Recognition Vocabulary::parseText(std::string_view text) const noexcept {
  Recognition r;
  r.from_text = true;
  if (text.size() > kMaxTextLength) {
    r.rejection = Rejection::invalid_input;
    r.problem = "text longer than 255 characters";
    return r;
  }
  // Normalise into a fixed buffer: lower case, one space between words.
  std::array<char, kMaxTextLength + 1> buf{};
  std::array<std::string_view, kMaxWords> words{};
  std::size_t n_words = 0;
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && !isWordChar(text[i])) ++i;
    if (i >= text.size()) break;
    if (n_words == kMaxWords) {
      r.rejection = Rejection::invalid_input;
      r.problem = "text has more than 24 words";
      return r;
    }
    const std::size_t start = n;
    while (i < text.size() && isWordChar(text[i])) buf[n++] = lower(text[i++]);
    words[n_words++] = std::string_view(buf.data() + start, n - start);
    buf[n++] = ' ';  // at most one separator per word: n stays <= text.size() + 1
  }
  for (std::size_t k = 0; k < n_words; ++k) r.words.appendWord(words[k]);
  if (n_words == 0) {
    r.rejection = Rejection::no_speech;
    return r;
  }
  if (words[0] != prefix_) {
    r.rejection = Rejection::not_addressed;
    return r;
  }
  const int phrase = match(words.data() + 1, n_words - 1);
  if (phrase < 0) {
    r.rejection = Rejection::not_in_vocabulary;
    return r;
  }
  const Phrase& p = phrases_[static_cast<std::size_t>(phrase)];
  r.rejection = Rejection::none;
  r.command = p.command;
  r.phrase = phrase;
  r.phrase_text.assign(p.text);
  r.confidence = 1.0;
  return r;
}

}  // namespace domo::speech
