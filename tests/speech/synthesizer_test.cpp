// SpeechSynthesizer (espeak-ng, resampled to 16 kHz) and the polyphase resampler.
#include "domo/speech/speech_synthesizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "../../src/speech/resampler.hpp"
#include "speech_test_util.hpp"

namespace domo::speech {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Resampler, KeepsThePassbandAndRemovesAliases) {
  const detail::Resampler r(22050, 16000);
  for (const double f : {200.0, 1000.0, 3000.0, 6000.0, 9000.0}) {
    std::vector<std::int16_t> x(22050);
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = static_cast<std::int16_t>(std::lround(10000.0 * std::sin(2 * kPi * f * static_cast<double>(i) / 22050.0)));
    }
    const auto y = r.process(x.data(), x.size());
    ASSERT_EQ(y.size(), 16000u);
    // Amplitude of the component at f in the output (away from the edges).
    double c = 0.0, s = 0.0;
    const std::size_t a = 1000, b = y.size() - 1000;
    for (std::size_t i = a; i < b; ++i) {
      c += y[i] * std::cos(2 * kPi * f * static_cast<double>(i) / 16000.0);
      s += y[i] * std::sin(2 * kPi * f * static_cast<double>(i) / 16000.0);
    }
    const double amplitude = 2.0 * std::hypot(c, s) / static_cast<double>(b - a);
    if (f <= 6000.0) {
      EXPECT_NEAR(amplitude, 10000.0, 30.0) << f;  // passband (cutoff 7.2 kHz)
    } else {
      EXPECT_LT(amplitude, 10.0) << f;  // above 8 kHz: would alias, must be removed (> 60 dB)
    }
  }
  const detail::Resampler same(16000, 16000);
  const std::vector<std::int16_t> x = {1, 2, 3};
  EXPECT_EQ(same.process(x.data(), x.size()), x);
  EXPECT_THROW(detail::Resampler(0, 16000), std::invalid_argument);
}

TEST(SpeechSynthesizer, SpeaksAt16kHzDeterministically) {
  const SpeechSynthesizer tts;
  EXPECT_EQ(tts.params().sample_rate, 16000);
  EXPECT_EQ(tts.nativeSampleRate(), 22050);
  const auto a = tts.synthesize("domo hold this");
  const auto b = tts.synthesize("domo hold this");
  EXPECT_EQ(a, b);
  const double seconds = static_cast<double>(a.size()) / 16000.0;
  EXPECT_GT(seconds, 0.6);
  EXPECT_LT(seconds, 2.0);
  EXPECT_GT(testutil::voicedRms(a), 1000.0);
  // The same phrase at the native rate has the same duration.
  SynthesizerParams native;
  native.sample_rate = 22050;
  const auto n = SpeechSynthesizer(native).synthesize("domo hold this");
  EXPECT_NEAR(static_cast<double>(n.size()) / 22050.0, seconds, 1e-3);
}

TEST(SpeechSynthesizer, VoiceAndRateChangeTheSound) {
  SynthesizerParams slow, fast, female;
  slow.rate_wpm = 120;
  fast.rate_wpm = 200;
  female.voice = "en-us+f3";
  const auto s = SpeechSynthesizer(slow).synthesize("domo put this on the shelf");
  const auto f = SpeechSynthesizer(fast).synthesize("domo put this on the shelf");
  const auto w = SpeechSynthesizer(female).synthesize("domo put this on the shelf");
  EXPECT_GT(static_cast<double>(s.size()), 1.3 * static_cast<double>(f.size()));
  EXPECT_NE(w, SpeechSynthesizer().synthesize("domo put this on the shelf"));
  // Interleaved synthesizers keep their own settings on the shared engine.
  const SpeechSynthesizer a(slow), b(fast);
  const auto a1 = a.synthesize("stop");
  (void)b.synthesize("stop");
  EXPECT_EQ(a.synthesize("stop"), a1);
}

TEST(SpeechSynthesizer, BadInputGetsAStatus) {
  const SpeechSynthesizer tts;
  std::vector<std::int16_t> out = {1, 2};
  EXPECT_EQ(tts.synthesize("", out), Status::invalid_input);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tts.synthesize("  \t\n", out), Status::invalid_input);
  EXPECT_EQ(tts.synthesize(std::string_view("do\0mo", 5), out), Status::invalid_input);
  EXPECT_THROW(tts.synthesize(""), std::invalid_argument);
  EXPECT_EQ(tts.synthesize("domo", out), Status::ok);
  EXPECT_FALSE(out.empty());
}

TEST(SpeechSynthesizer, BadParametersThrow) {
  auto message = [](const SynthesizerParams& p) -> std::string {
    try {
      SpeechSynthesizer s(p);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  SynthesizerParams p;
  p.rate_wpm = 10;
  EXPECT_NE(message(p).find("SynthesizerParams.rate_wpm"), std::string::npos);
  p = {};
  p.pitch = 101;
  EXPECT_NE(message(p).find("SynthesizerParams.pitch"), std::string::npos);
  p = {};
  p.sample_rate = 100;
  EXPECT_NE(message(p).find("SynthesizerParams.sample_rate"), std::string::npos);
  p = {};
  p.voice = "no-such-voice";
  EXPECT_NE(message(p).find("no voice 'no-such-voice'"), std::string::npos);
}

}  // namespace
}  // namespace domo::speech
