// CommandRecognizer: the espeak-ng → pocketsphinx round trip for every phrase of the vocabulary with
// two voices, rejection of speech not addressed to Domo (thesis §8.1.4), no speech, bad input, the
// text path, determinism. Real espeak-ng and pocketsphinx; the measured numbers are printed and the
// floors asserted are below them (docs/speech.md has the table).
#include "domo/speech/command_recognizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "domo/core/data_path.hpp"
#include "speech_test_util.hpp"

namespace domo::speech {
namespace {

const char* const kVoices[] = {"en-us", "en-us+m3"};
constexpr double kMicrophoneSnrDb = 30.0;  // the simulator's default microphone noise floor

// The twelve non-addressed sentences of the recogniser set-up (docs/speech.md "Set-up").
const char* const kNotAddressed[] = {"take the cup",  "give me the ball",        "hold this for me",
                                     "stop it",       "help me please",          "put it on the shelf",
                                     "hello robot",   "what time is it",         "tomorrow",
                                     "do more stuff", "the cup is on the shelf", "take it"};

class Recognizer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { recognizer_ = std::make_unique<CommandRecognizer>(); }
  static void TearDownTestSuite() { recognizer_.reset(); }
  static CommandRecognizer& rec() { return *recognizer_; }
  static std::vector<std::int16_t> say(const char* voice, const std::string& text, double snr_db, std::uint64_t seed) {
    SynthesizerParams p;
    p.voice = voice;
    return testutil::withNoise(SpeechSynthesizer(p).synthesize(text), snr_db, seed);
  }

 private:
  static std::unique_ptr<CommandRecognizer> recognizer_;
};
std::unique_ptr<CommandRecognizer> Recognizer::recognizer_;

TEST_F(Recognizer, RoundTripOfEveryPhraseWithTwoVoices) {
  const auto& phrases = rec().vocabulary().phrases();
  std::map<std::string, int> correct;  // per condition
  int total = 0;
  double decode_s = 0.0, audio_s = 0.0, confidence_sum = 0.0;
  for (const char* voice : kVoices) {
    std::map<Command, int> per_command;
    for (const double snr : {kMicrophoneSnrDb, -1.0}) {
      const std::string condition = std::string(voice) + (snr < 0 ? " clean" : " 30 dB");
      for (std::size_t i = 0; i < phrases.size(); ++i) {
        const auto audio = say(voice, "domo " + phrases[i].text, snr, 100 + i);
        const auto r = rec().recognize(audio.data(), audio.size(), 16000, 1.5);
        decode_s += r.value.decode_seconds;
        audio_s += static_cast<double>(audio.size()) / 16000.0;
        const bool ok = r.ok() && r.value.command == phrases[i].command;
        correct[condition] += ok;
        if (ok) {
          ++per_command[phrases[i].command];
          EXPECT_EQ(r.stamp, 1.5);
          EXPECT_EQ(r.value.rejection, Rejection::none);
          EXPECT_GE(r.value.confidence, 0.0);
          EXPECT_LE(r.value.confidence, 1.0);
          confidence_sum += r.value.confidence;
          EXPECT_LT(r.value.speech_start, r.value.speech_end);
        } else {
          std::printf("  miss (%s): 'domo %s' -> %s '%s'\n", condition.c_str(), phrases[i].text.c_str(),
                      std::string(name(r.value.rejection)).c_str(), std::string(r.value.words.view()).c_str());
        }
      }
    }
    total += 2 * static_cast<int>(phrases.size());
    // Every command is understood from this voice.
    for (Command c : kCommands) EXPECT_GE(per_command[c], 1) << voice << ": " << name(c);
  }
  int all = 0;
  for (const auto& [condition, n] : correct) {
    std::printf("  %-16s %2d/%zu phrases correct\n", condition.c_str(), n, phrases.size());
    all += n;
  }
  std::printf("  overall %d/%d (%.1f%%), mean confidence %.2f; decoding %.0f ms per utterance, real-time factor %.3f\n",
              all, total, 100.0 * all / total, confidence_sum / std::max(all, 1), 1000.0 * decode_s / total,
              decode_s / audio_s);
  // Measured 84/84 at 30 dB and 80-82/84 clean on this machine (docs/speech.md): floor 90 %.
  EXPECT_GE(all, static_cast<int>(std::ceil(0.90 * total)));
  for (const auto& [condition, n] : correct) EXPECT_GE(n, static_cast<int>(phrases.size()) - 4) << condition;
}

TEST_F(Recognizer, SpeechNotAddressedToDomoIsRejected) {
  int accepted = 0, total = 0;
  for (const char* voice : kVoices) {
    for (std::size_t i = 0; i < std::size(kNotAddressed); ++i) {
      const auto audio = say(voice, kNotAddressed[i], kMicrophoneSnrDb, 500 + i);
      const auto r = rec().recognize(audio.data(), audio.size(), 16000);
      ++total;
      if (r.ok()) {
        ++accepted;
        std::printf("  false accept (%s): '%s' -> '%s'\n", voice, kNotAddressed[i],
                    std::string(r.value.words.view()).c_str());
      } else {
        EXPECT_EQ(r.status, Status::no_estimate);
        EXPECT_NE(r.value.rejection, Rejection::no_speech) << kNotAddressed[i];  // it is speech
      }
      // Two sentences built from command words are always rejected here; a closed grammar forces such
      // sentences onto a command (docs/speech.md "Set-up").
      if (std::string(kNotAddressed[i]) == "take the cup" || std::string(kNotAddressed[i]) == "put it on the shelf") {
        EXPECT_FALSE(r.ok()) << voice << ": " << kNotAddressed[i];
      }
    }
  }
  std::printf("  non-addressed sentences accepted: %d/%d\n", accepted, total);
  // Measured 0-1 of 24 (docs/speech.md): ceiling 3 (12.5 %).
  EXPECT_LE(accepted, 3);
}

TEST_F(Recognizer, AddressedSentencesOutsideTheVocabularyAreRejected) {
  int rejected = 0, total = 0;
  for (const char* voice : kVoices) {
    for (const char* s : {"domo do the dishes", "domo open the door", "domo what time is it"}) {
      const auto audio = say(voice, s, kMicrophoneSnrDb, 900);
      const auto r = rec().recognize(audio.data(), audio.size(), 16000);
      ++total;
      rejected += !r.ok();
      if (r.ok()) std::printf("  accepted (%s): '%s' -> '%s'\n", voice, s, std::string(r.value.words.view()).c_str());
      if (!r.ok()) {
        EXPECT_NE(r.value.rejection, Rejection::no_speech);
      }
    }
    // "Domo" alone is addressed but says nothing.
    const auto audio = say(voice, "domo", kMicrophoneSnrDb, 901);
    const auto r = rec().recognize(audio.data(), audio.size(), 16000);
    EXPECT_FALSE(r.ok()) << voice;
  }
  std::printf("  addressed, not in the vocabulary, rejected: %d/%d\n", rejected, total);
  EXPECT_GE(rejected, total - 2);
}

TEST_F(Recognizer, SilenceAndWhiteNoiseAreNoSpeech) {
  const std::vector<std::int16_t> silence(32000, 0);
  for (const auto& audio : {silence, testutil::whiteNoise(32000, 2.0, 1), testutil::whiteNoise(32000, 300.0, 2),
                            testutil::whiteNoise(32000, 3000.0, 3)}) {
    const auto r = rec().recognize(audio.data(), audio.size(), 16000);
    EXPECT_EQ(r.status, Status::no_estimate);
    EXPECT_EQ(r.value.rejection, Rejection::no_speech);
    EXPECT_EQ(r.value.command, Command::none);
  }
}

TEST_F(Recognizer, BadInputGetsAClearStatus) {
  const std::vector<std::int16_t> one(16000, 0);
  auto r = rec().recognize(one.data(), 0, 16000);
  EXPECT_EQ(r.status, Status::invalid_input);
  EXPECT_EQ(r.value.problem, "empty buffer");
  r = rec().recognize(static_cast<const std::int16_t*>(nullptr), 10, 16000);
  EXPECT_EQ(r.value.problem, "empty buffer");
  r = rec().recognize(one.data(), one.size(), 8000);
  EXPECT_EQ(r.status, Status::invalid_input);
  EXPECT_EQ(r.value.rejection, Rejection::invalid_input);
  EXPECT_EQ(r.value.problem, "sample rate must be 16000 Hz");
  const std::vector<std::int16_t> longer(31 * 16000, 0);
  r = rec().recognize(longer.data(), longer.size(), 16000);
  EXPECT_EQ(r.value.problem, "buffer longer than max_duration_s");
  std::vector<float> f(16000, 0.0f);
  f[100] = std::nanf("");
  r = rec().recognize(f.data(), f.size(), 16000);
  EXPECT_EQ(r.status, Status::invalid_input);
  EXPECT_EQ(r.value.problem, "float sample is not finite");
  f[100] = INFINITY;
  EXPECT_EQ(rec().recognize(f.data(), f.size(), 16000).value.problem, "float sample is not finite");
  f[100] = 1.5f;
  EXPECT_EQ(rec().recognize(f.data(), f.size(), 16000).value.problem, "float sample outside [-1, 1]");
  EXPECT_EQ(rec().recognize(f.data(), 0, 16000).value.problem, "empty buffer");
}

TEST_F(Recognizer, FloatSamplesGiveTheSameResult) {
  const auto audio = say("en-us", "domo give it", kMicrophoneSnrDb, 7);
  std::vector<float> f(audio.size());
  for (std::size_t i = 0; i < audio.size(); ++i) f[i] = static_cast<float>(audio[i] / 32767.0);
  const auto a = rec().recognize(audio.data(), audio.size(), 16000);
  const auto b = rec().recognize(f.data(), f.size(), 16000);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(b.value.command, Command::give);
  EXPECT_EQ(b.value.words.view(), a.value.words.view());
  EXPECT_DOUBLE_EQ(b.value.score, a.value.score);
}

TEST_F(Recognizer, RecognitionIsAPureFunctionOfTheSamples) {
  const auto a = say("en-us", "domo switch hands", kMicrophoneSnrDb, 11);
  const auto b = say("en-us+m3", "hello robot", kMicrophoneSnrDb, 12);
  const auto r1 = rec().recognize(a.data(), a.size(), 16000);
  (void)rec().recognize(b.data(), b.size(), 16000);
  const auto r2 = rec().recognize(a.data(), a.size(), 16000);
  EXPECT_EQ(r1.value.command, Command::switch_hands);
  EXPECT_EQ(r2.value.words.view(), r1.value.words.view());
  EXPECT_EQ(r2.value.score, r1.value.score);
  EXPECT_EQ(r2.value.confidence, r1.value.confidence);
  // A second recogniser agrees.
  CommandRecognizer other;
  const auto r3 = other.recognize(a.data(), a.size(), 16000);
  EXPECT_EQ(r3.value.words.view(), r1.value.words.view());
  EXPECT_EQ(r3.value.score, r1.value.score);
}

TEST_F(Recognizer, TextPathFollowsTheSameRules) {
  const auto& phrases = rec().vocabulary().phrases();
  for (std::size_t i = 0; i < phrases.size(); ++i) {
    const auto r = rec().recognizeText("Domo, " + phrases[i].text + ".", 2.0);
    ASSERT_TRUE(r.ok()) << phrases[i].text;
    EXPECT_EQ(r.value.command, phrases[i].command);
    EXPECT_EQ(r.value.phrase, static_cast<int>(i));
    EXPECT_EQ(r.stamp, 2.0);
    EXPECT_TRUE(r.value.from_text);
  }
  for (const char* s : kNotAddressed) {
    const auto r = rec().recognizeText(s);
    EXPECT_EQ(r.value.rejection, Rejection::not_addressed) << s;
    EXPECT_EQ(r.status, Status::no_estimate);
  }
  EXPECT_EQ(rec().recognizeText("domo do the dishes").value.rejection, Rejection::not_in_vocabulary);
  EXPECT_EQ(rec().recognizeText("").value.rejection, Rejection::no_speech);
  EXPECT_EQ(rec().recognizeText(std::string(400, 'x')).status, Status::invalid_input);
  // The audio path names the same phrase for a clean utterance.
  const auto audio = say("en-us", "domo put this on the shelf", kMicrophoneSnrDb, 13);
  const auto heard = rec().recognize(audio.data(), audio.size(), 16000);
  const auto read = rec().recognizeText("domo put this on the shelf");
  EXPECT_EQ(heard.value.phrase, read.value.phrase);
  EXPECT_EQ(heard.value.phrase_text.view(), read.value.phrase_text.view());
  EXPECT_EQ(heard.value.words.view(), read.value.words.view());
  test::AllocationCounter count;
  for (int k = 0; k < 50; ++k) (void)rec().recognizeText("Domo, hold this!");
  EXPECT_EQ(count.allocations(), 0u);
}

TEST_F(Recognizer, GrammarHasTheThreeBranches) {
  const std::string& g = rec().grammar();
  EXPECT_EQ(g.rfind("FSG_BEGIN domo\n", 0), 0u);
  EXPECT_NE(g.find("TRANSITION 0 2 1 domo\n"), std::string::npos);  // the prefix
  EXPECT_NE(g.find(" 0.03 ph_aa\n"), std::string::npos);            // the not-addressed phone loop
  EXPECT_NE(g.find(" 0.003 ph_zh\n"), std::string::npos);           // the "domo <phones>" branch
  std::size_t arcs = 0;
  for (std::size_t p = g.find("TRANSITION"); p != std::string::npos; p = g.find("TRANSITION", p + 1)) ++arcs;
  // The prefix, the phrase trie, 39 * (min_phones + 1) prefix-garbage arcs + 1, 78 + 1 garbage arcs.
  std::size_t words = 0;
  std::map<std::string, int> prefixes;  // trie nodes = distinct word prefixes
  for (const auto& p : rec().vocabulary().phrases()) {
    std::string key;
    for (const auto& w : p.words) {
      key += w + " ";
      prefixes[key] = 1;
    }
    ++words;
  }
  const std::size_t min_phones = static_cast<std::size_t>(rec().params().prefix_garbage_min_phones);
  EXPECT_EQ(arcs, 1 + prefixes.size() + words + 39 * (min_phones + 1) + 1 + 78 + 1);
}

TEST(RecognizerSetup, MissingFilesAndWordsAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "domo_speech_test";
  std::filesystem::create_directories(dir);
  const auto vocab = (dir / "commands.txt").string();
  std::ofstream(vocab) << "prefix domo\ntake take | take the banana\n";
  RecognizerParams p;
  p.vocabulary = vocab;
  try {
    CommandRecognizer r(p);
    ADD_FAILURE() << "a word missing from the dictionary was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(vocab + ": word 'banana' is not in the dictionary"), std::string::npos)
        << e.what();
  }
  p = {};
  p.acoustic_model = (dir / "no-model").string();
  try {
    CommandRecognizer r(p);
    ADD_FAILURE() << "a missing model was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no-model: not a pocketsphinx acoustic model directory"), std::string::npos);
  }
  p = {};
  p.dictionary = (dir / "none.dict").string();
  EXPECT_THROW(CommandRecognizer{p}, std::runtime_error);
  p = {};
  p.garbage_phone_probability = 0.0;
  try {
    CommandRecognizer r(p);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RecognizerParams.garbage_phone_probability"), std::string::npos);
  }
  p = {};
  p.vad.sample_rate = 8000;
  EXPECT_THROW(CommandRecognizer{p}, std::invalid_argument);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace domo::speech
