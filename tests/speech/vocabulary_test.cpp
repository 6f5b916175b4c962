// The vocabulary file and the text channel's rules (thesis §8.1.4: the prefix "Domo" is required;
// a small vocabulary of commands).
#include "domo/speech/vocabulary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

#include "allocation_counter.hpp"

namespace domo::speech {
namespace {

std::string errorOf(const std::string& text) {
  try {
    Vocabulary::parse(text, "test.txt");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Vocabulary, DefaultFileCoversEveryCommand) {
  const Vocabulary v = Vocabulary::loadDefault();
  EXPECT_EQ(v.prefix(), "domo");
  for (Command c : kCommands) EXPECT_FALSE(v.phrasesOf(c).empty()) << name(c) << " has no phrase";
  std::set<std::string> texts;
  for (const auto& p : v.phrases()) EXPECT_TRUE(texts.insert(p.text).second) << p.text;
  // The thesis's examples (§8.1.4, §8.2) are in it.
  for (const char* s : {"domo take", "domo give", "domo shelf", "domo put this on the shelf", "domo hold this",
                        "domo give it", "domo stop"}) {
    EXPECT_TRUE(v.parseText(s).rejection == Rejection::none) << s;
  }
  const auto words = v.words();
  EXPECT_TRUE(std::is_sorted(words.begin(), words.end()));
  EXPECT_NE(std::find(words.begin(), words.end(), "domo"), words.end());
}

TEST(Vocabulary, CommandNamesRoundTrip) {
  for (Command c : kCommands) {
    const auto parsed = parseCommand(name(c));
    ASSERT_TRUE(parsed.has_value()) << name(c);
    EXPECT_EQ(*parsed, c);
  }
  EXPECT_FALSE(parseCommand("none").has_value());
  EXPECT_FALSE(parseCommand("dance").has_value());
  EXPECT_EQ(name(Rejection::not_addressed), "not_addressed");
}

TEST(Vocabulary, ParsesCommandsAndAlternatives) {
  const Vocabulary v =
      Vocabulary::parse("# comment\nprefix domo\n\ntake  take | take it   # trailing comment\nstop stop\n");
  ASSERT_EQ(v.phrases().size(), 3u);
  EXPECT_EQ(v.phrases()[1].text, "take it");
  EXPECT_EQ(v.phrases()[1].command, Command::take);
  EXPECT_EQ(v.phrases()[1].line, 4);
  EXPECT_EQ(v.phrases()[2].command, Command::stop);
  EXPECT_EQ(v.phrasesOf(Command::take).size(), 2u);
  const std::string_view w[] = {"take", "it"};
  EXPECT_EQ(v.match(w, 2), 1);
  EXPECT_EQ(v.match(w, 1), 0);
  EXPECT_EQ(v.match(w + 1, 1), -1);
}

TEST(Vocabulary, BadFilesNameTheLineAndTheProblem) {
  EXPECT_NE(errorOf("prefix domo\ndance dance\n").find("test.txt:2: unknown command 'dance'"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\ntake Take\n").find("test.txt:2: word 'Take'"), std::string::npos);
  EXPECT_NE(errorOf("take take\n").find("no 'prefix' line"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\ntake take\ngive take\n").find("test.txt:3: phrase 'take' is already given on line 2"),
            std::string::npos);
  EXPECT_NE(errorOf("prefix domo\ntake domo take\n").find("starts with the prefix"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\ntake take | \n").find("test.txt:2: empty phrase"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\ntake\n").find("test.txt:2: command 'take' has no phrase"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\nprefix robot\n").find("test.txt:2: the prefix is given twice"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo robot\n").find("exactly one word"), std::string::npos);
  EXPECT_NE(errorOf("prefix domo\n").find("no command phrases"), std::string::npos);
  EXPECT_THROW(Vocabulary::load("/nonexistent/commands.txt"), std::runtime_error);
}

TEST(Vocabulary, TextChannelRules) {
  const Vocabulary v = Vocabulary::loadDefault();
  struct Case {
    const char* text;
    Rejection rejection;
    Command command;
  };
  const Case cases[] = {
      {"Domo, put this on the shelf.", Rejection::none, Command::shelf},
      {"DOMO   HOLD   THIS!!", Rejection::none, Command::hold},
      {"domo take", Rejection::none, Command::take},
      {"domo give it", Rejection::none, Command::give},
      {"Domo, stop!", Rejection::none, Command::stop},
      {"domo lower the box", Rejection::none, Command::lower},
      {"domo help me make a drink", Rejection::none, Command::stir},
      {"take the cup", Rejection::not_addressed, Command::none},  // no prefix (§8.1.4)
      {"put it on the shelf", Rejection::not_addressed, Command::none},
      {"hey domo take", Rejection::not_addressed, Command::none},  // the prefix comes first
      {"domino take", Rejection::not_addressed, Command::none},
      {"domo do the dishes", Rejection::not_in_vocabulary, Command::none},
      {"domo take it please", Rejection::not_in_vocabulary, Command::none},
      {"domo", Rejection::not_in_vocabulary, Command::none},
      {"", Rejection::no_speech, Command::none},
      {"  ,, !", Rejection::no_speech, Command::none},
  };
  for (const Case& c : cases) {
    const Recognition r = v.parseText(c.text);
    EXPECT_EQ(r.rejection, c.rejection) << c.text;
    EXPECT_EQ(r.command, c.command) << c.text;
    EXPECT_TRUE(r.from_text);
  }
  const Recognition shelf = v.parseText("Domo, put this on the shelf.");
  EXPECT_EQ(shelf.words.view(), "domo put this on the shelf");
  EXPECT_EQ(shelf.phrase_text.view(), "put this on the shelf");
  EXPECT_EQ(shelf.confidence, 1.0);
  EXPECT_GE(shelf.phrase, 0);
  EXPECT_EQ(v.phrases()[static_cast<std::size_t>(shelf.phrase)].text, "put this on the shelf");
}

TEST(Vocabulary, TextChannelBadInput) {
  const Vocabulary v = Vocabulary::loadDefault();
  const Recognition longer = v.parseText(std::string(300, 'a'));
  EXPECT_EQ(longer.rejection, Rejection::invalid_input);
  EXPECT_EQ(longer.problem, "text longer than 255 characters");
  std::string many;
  for (int i = 0; i < 30; ++i) many += "domo ";
  const Recognition words = v.parseText(many);
  EXPECT_EQ(words.rejection, Rejection::invalid_input);
  EXPECT_EQ(words.problem, "text has more than 24 words");
  // 255 characters of one word is accepted (and not addressed).
  EXPECT_EQ(v.parseText(std::string(255, 'a')).rejection, Rejection::not_addressed);
}

TEST(Vocabulary, TextChannelDoesNotAllocate) {
  const Vocabulary v = Vocabulary::loadDefault();
  test::AllocationCounter count;
  int commands = 0;
  for (int i = 0; i < 100; ++i) {
    commands += v.parseText("Domo, put this on the shelf.").rejection == Rejection::none;
    commands += v.parseText("take the cup").rejection == Rejection::none;
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_EQ(commands, 100);
}

TEST(FixedText, CutsAndAppends) {
  FixedText<8> t;
  EXPECT_TRUE(t.assign("domo"));
  EXPECT_TRUE(t.appendWord("go"));
  EXPECT_EQ(t.view(), "domo go");
  EXPECT_FALSE(t.appendWord("x"));  // no room for " x"
  EXPECT_EQ(t.size(), 7u);
  EXPECT_FALSE(t.assign("0123456789"));
  EXPECT_EQ(t.view(), "0123456");
  t.clear();
  EXPECT_TRUE(t.empty());
}

}  // namespace
}  // namespace domo::speech
