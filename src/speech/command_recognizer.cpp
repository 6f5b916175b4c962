#include "domo/speech/command_recognizer.hpp"

#include <pocketsphinx.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/cmd_ln.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/logmath.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "domo/core/data_path.hpp"

#ifndef DOMO_POCKETSPHINX_MODELDIR
#define DOMO_POCKETSPHINX_MODELDIR "/usr/share/pocketsphinx/model"
#endif

namespace domo::speech {

namespace {

// The 39 context-independent phones of the CMU dictionary (and of the en-us acoustic model): one
// pseudo-word each for the garbage loop (docs/speech.md "The grammar").
constexpr std::array<const char*, 39> kPhones = {
    "AA", "AE", "AH", "AO", "AW", "AY", "B", "CH", "D", "DH", "EH", "ER", "EY", "F",  "G", "HH", "IH", "IY", "JH", "K",
    "L",  "M",  "N",  "NG", "OW", "OY", "P", "R",  "S", "SH", "T",  "TH", "UH", "UW", "V", "W",  "Y",  "Z",  "ZH"};
constexpr std::string_view kPhoneWordPrefix = "ph_";

constexpr const char* kCommandSearch = "domo";
constexpr const char* kGarbageSearch = "garbage";
constexpr double kFrameRate = 100.0;  // pocketsphinx frames per second

std::string phoneWord(const char* phone) {
  std::string w(kPhoneWordPrefix);
  for (const char* c = phone; *c; ++c) w += static_cast<char>(*c - 'A' + 'a');
  return w;
}

// splitmix64: the deterministic dither source.
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() noexcept {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() noexcept { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
};

void ensureQuietLogging() {
  static const bool once = [] {
    err_set_logfp(nullptr);  // pocketsphinx logs to stderr by default
    return true;
  }();
  (void)once;
}

bool isFiller(std::string_view w) noexcept { return w.empty() || w.front() == '<' || w.front() == '['; }
std::string_view baseWord(std::string_view w) noexcept {
  // "the(2)" -> "the": alternative pronunciations
  const std::size_t p = w.find('(');
  return p == std::string_view::npos ? w : w.substr(0, p);
}

}  // namespace

void RecognizerParams::validate() const {
  auto bad = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("RecognizerParams.") + field + " " + why);
  };
  if (!(garbage_phone_probability > 0.0 && garbage_phone_probability < 1.0))
    bad("garbage_phone_probability", "must be in (0, 1)");
  if (!(prefix_garbage_phone_probability >= 0.0 && prefix_garbage_phone_probability < 1.0)) {
    bad("prefix_garbage_phone_probability", "must be in [0, 1) (0 removes the branch)");
  }
  if (prefix_garbage_min_phones < 1 || prefix_garbage_min_phones > 20)
    bad("prefix_garbage_min_phones", "must be in [1, 20]");
  if (!(command_word_probability >= 0.0 && command_word_probability <= 1.0)) {
    bad("command_word_probability", "must be in [0, 1] (0: 1 / number of branches)");
  }
  if (!(language_weight > 0.0 && std::isfinite(language_weight))) bad("language_weight", "must be finite and > 0");
  if (!(dither_rms >= 0.0 && std::isfinite(dither_rms))) bad("dither_rms", "must be finite and >= 0");
  if (!(padding_s >= 0.0 && padding_s <= 2.0)) bad("padding_s", "must be in [0, 2] s");
  if (!(max_duration_s > 0.0 && max_duration_s <= 600.0)) bad("max_duration_s", "must be in (0, 600] s");
  if (!(confidence_scale > 0.0 && std::isfinite(confidence_scale))) bad("confidence_scale", "must be finite and > 0");
  if (vad.sample_rate != CommandRecognizer::kSampleRate)
    bad("vad.sample_rate", "must be 16000 (the acoustic model's rate)");
  vad.validate();
}

Stamped<Recognition> stamped(const Recognition& r, double stamp) noexcept {
  Stamped<Recognition> s;
  s.stamp = stamp;
  s.value = r;
  s.status = r.rejection == Rejection::none            ? Status::ok
             : r.rejection == Rejection::invalid_input ? Status::invalid_input
                                                       : Status::no_estimate;
  return s;
}

struct CommandRecognizer::Impl {
  RecognizerParams params;
  Vocabulary vocabulary;
  std::string grammar;
  std::string garbage_grammar;
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  std::vector<std::int16_t> work;  // padded, dithered utterance

  ~Impl() {
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }

  // The FSG (pocketsphinx text format) generated from the vocabulary: header comment in
  // command_recognizer.hpp; probabilities in docs/speech.md.
  std::string buildGrammar(bool with_commands) const {
    struct Arc {
      int from, to;
      double p;
      std::string word;  // empty: null transition
    };
    std::vector<Arc> arcs;
    int n_states = 2;  // 0 start, 1 final
    const int start = 0, final_state = 1;
    if (with_commands) {
      const int after_prefix = n_states++;
      arcs.push_back({start, after_prefix, 1.0, vocabulary.prefix()});
      // A trie of the phrases from after_prefix; a node that ends a phrase has a null arc to final.
      struct Node {
        int state;
        std::vector<std::pair<std::string, int>> children;  // word -> node index
        bool ends = false;
      };
      std::vector<Node> nodes{Node{after_prefix, {}, false}};
      for (const auto& phrase : vocabulary.phrases()) {
        int node = 0;
        for (const auto& w : phrase.words) {
          int next = -1;
          for (const auto& [cw, ci] : nodes[static_cast<std::size_t>(node)].children) {
            if (cw == w) next = ci;
          }
          if (next < 0) {
            nodes.push_back(Node{n_states++, {}, false});
            next = static_cast<int>(nodes.size()) - 1;
            nodes[static_cast<std::size_t>(node)].children.emplace_back(w, next);
          }
          node = next;
        }
        nodes[static_cast<std::size_t>(node)].ends = true;
      }
      for (const Node& n : nodes) {
        const std::size_t outs = n.children.size() + (n.ends ? 1 : 0);
        const double p =
            params.command_word_probability > 0.0 ? params.command_word_probability : 1.0 / static_cast<double>(outs);
        for (const auto& [w, ci] : n.children)
          arcs.push_back({n.state, nodes[static_cast<std::size_t>(ci)].state, p, w});
        if (n.ends) arcs.push_back({n.state, final_state, p, ""});
      }
      if (params.prefix_garbage_phone_probability > 0.0) {
        // At least prefix_garbage_min_phones phones: a chain, then a loop.
        const double q = params.prefix_garbage_phone_probability;
        int from = after_prefix;
        for (int k = 1; k < params.prefix_garbage_min_phones; ++k) {
          const int next = n_states++;
          for (const char* ph : kPhones) arcs.push_back({from, next, q, phoneWord(ph)});
          from = next;
        }
        const int loop = n_states++;
        for (const char* ph : kPhones) {
          arcs.push_back({from, loop, q, phoneWord(ph)});
          arcs.push_back({loop, loop, q, phoneWord(ph)});
        }
        arcs.push_back({loop, final_state, 1.0, ""});
      }
    }
    const int loop = n_states++;
    for (const char* ph : kPhones) {
      arcs.push_back({start, loop, params.garbage_phone_probability, phoneWord(ph)});
      arcs.push_back({loop, loop, params.garbage_phone_probability, phoneWord(ph)});
    }
    arcs.push_back({loop, final_state, 1.0, ""});

    std::ostringstream os;
    os.precision(6);
    os << "FSG_BEGIN " << (with_commands ? kCommandSearch : kGarbageSearch) << "\n"
       << "NUM_STATES " << n_states << "\nSTART_STATE " << start << "\nFINAL_STATE " << final_state << "\n";
    for (const Arc& a : arcs) {
      os << "TRANSITION " << a.from << " " << a.to << " " << a.p;
      if (!a.word.empty()) os << " " << a.word;
      os << "\n";
    }
    os << "FSG_END\n";
    return os.str();
  }

  void addSearch(const char* name, const std::string& text) {
    std::string buf = text;  // fmemopen needs a mutable buffer
    FILE* fp = fmemopen(buf.data(), buf.size(), "r");
    if (!fp) throw std::runtime_error("CommandRecognizer: cannot open the generated grammar");
    fsg_model_t* fsg = fsg_model_read(fp, ps_get_logmath(ps), static_cast<float>(params.language_weight));
    std::fclose(fp);
    if (!fsg)
      throw std::runtime_error(std::string("CommandRecognizer: pocketsphinx rejected the generated grammar '") + name +
                               "'");
    const int rc = ps_set_fsg(ps, name, fsg);
    fsg_model_free(fsg);  // ps_set_fsg keeps its own reference
    if (rc < 0)
      throw std::runtime_error(std::string("CommandRecognizer: pocketsphinx could not build the search '") + name +
                               "'");
  }

  struct Decoded {
    std::vector<std::string> words;  // without fillers, base forms
    bool garbage = false;            // phone words present
    std::string shown;               // words with garbage phones in brackets
    double score = 0.0;              // natural log
    int frames = 0;
  };

  // A decoder in its initial state. The front end's noise and silence removal keep noise statistics
  // from one utterance to the next, so without this the same samples decode differently depending on
  // what came before (scores moved by up to 10 %). Re-initialising costs about 20 ms; turning both
  // off instead cost 1-4 points of accuracy (docs/speech.md, "Determinism").
  void freshDecoder() {
    if (ps_reinit(ps, nullptr) < 0) throw std::runtime_error("CommandRecognizer: pocketsphinx failed to re-initialise");
    addPhoneWords();
    addSearch(kCommandSearch, grammar);
    addSearch(kGarbageSearch, garbage_grammar);
  }

  void addPhoneWords() {
    for (const char* ph : kPhones) {
      if (ps_add_word(ps, phoneWord(ph).c_str(), ph, FALSE) < 0) {
        throw std::runtime_error("CommandRecognizer: the acoustic model has no phone " + std::string(ph));
      }
    }
  }

  Decoded decode(const char* search, const std::int16_t* s, std::size_t n) {
    Decoded d;
    freshDecoder();
    if (ps_set_search(ps, search) < 0) return d;
    if (ps_start_utt(ps) < 0) return d;
    ps_process_raw(ps, s, n, FALSE, TRUE);
    ps_end_utt(ps);
    d.frames = ps_get_n_frames(ps);
    int32 score = 0;
    const char* hyp = ps_get_hyp(ps, &score);
    if (hyp == nullptr) return d;  // no path reached the final state (pruned): nothing addressed to Domo
    d.score = logmath_log_to_ln(ps_get_logmath(ps), score);
    bool in_phones = false;
    for (ps_seg_t* seg = ps_seg_iter(ps); seg != nullptr; seg = ps_seg_next(seg)) {
      const std::string_view w = baseWord(ps_seg_word(seg));
      if (isFiller(w)) continue;
      if (w.substr(0, kPhoneWordPrefix.size()) == kPhoneWordPrefix) {
        d.garbage = true;
        d.shown += in_phones ? " " : (d.shown.empty() ? "[" : " [");
        d.shown += w.substr(kPhoneWordPrefix.size());
        in_phones = true;
        continue;
      }
      if (in_phones) d.shown += "]";
      in_phones = false;
      if (!d.shown.empty()) d.shown += ' ';
      d.shown += w;
      d.words.emplace_back(w);
    }
    if (in_phones) d.shown += "]";
    return d;
  }

  // Pad, dither and decode samples [first, last) of s; fill r.
  void run(const std::int16_t* s, std::size_t n, std::size_t first, std::size_t last, Recognition& r) {
    const auto pad = static_cast<std::size_t>(params.padding_s * kSampleRate);
    const std::size_t a = first > pad ? first - pad : 0;
    const std::size_t b = std::min(n, last + pad);
    const std::size_t lead = pad > first ? pad - first : 0;  // missing context before: silence
    const std::size_t tail = last + pad > n ? last + pad - n : 0;
    work.assign(lead + (b - a) + tail, 0);
    std::copy(s + a, s + b, work.begin() + static_cast<std::ptrdiff_t>(lead));
    if (params.dither_rms > 0.0) {
      // Triangular dither: the sum of two uniforms on [-h, h] has RMS h * sqrt(2/3).
      const double h = params.dither_rms / std::sqrt(2.0 / 3.0);
      SplitMix rng{params.dither_seed};
      for (auto& v : work) {
        const double x = v + h * (2.0 * rng.uniform() - 1.0) + h * (2.0 * rng.uniform() - 1.0);
        const double q = std::round(x);
        v = static_cast<std::int16_t>(q > 32767.0 ? 32767.0 : (q < -32768.0 ? -32768.0 : q));
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Decoded d = decode(kCommandSearch, work.data(), work.size());
    r.score = d.frames > 0 ? d.score / d.frames : 0.0;
    r.words.assign(d.shown);
    const std::string& prefix = vocabulary.prefix();
    if (d.words.empty() || d.words.front() != prefix) {
      r.rejection = Rejection::not_addressed;
    } else if (d.garbage || d.words.size() < 2) {
      r.rejection = Rejection::not_in_vocabulary;
    } else {
      std::vector<std::string_view> rest(d.words.begin() + 1, d.words.end());
      const int phrase = vocabulary.match(rest.data(), rest.size());
      if (phrase < 0) {
        r.rejection = Rejection::not_in_vocabulary;
      } else {
        const auto& p = vocabulary.phrases()[static_cast<std::size_t>(phrase)];
        r.rejection = Rejection::none;
        r.command = p.command;
        r.phrase = phrase;
        r.phrase_text.assign(p.text);
        // Confidence: how much better the command explains the audio than the phone loop alone.
        if (params.compute_confidence) {
          const Decoded g = decode(kGarbageSearch, work.data(), work.size());
          const double margin = (g.frames > 0 && d.frames > 0) ? (d.score - g.score) / d.frames : 0.0;
          r.confidence = margin > 0.0 ? 1.0 - std::exp(-margin / params.confidence_scale) : 0.0;
        } else {
          r.confidence = 1.0;
        }
      }
    }
    r.decode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

CommandRecognizer::CommandRecognizer(const RecognizerParams& params) : impl_(std::make_unique<Impl>()) {
  params.validate();
  ensureQuietLogging();
  Impl& I = *impl_;
  I.params = params;
  const std::string hmm =
      params.acoustic_model.empty() ? std::string(DOMO_POCKETSPHINX_MODELDIR) + "/en-us/en-us" : params.acoustic_model;
  const std::string dict = params.dictionary.empty() ? dataPath("speech/domo.dict") : params.dictionary;
  I.vocabulary = params.vocabulary.empty() ? Vocabulary::loadDefault() : Vocabulary::load(params.vocabulary);
  namespace fs = std::filesystem;
  if (!fs::is_directory(hmm) || !fs::exists(hmm + "/mdef")) {
    throw std::runtime_error(hmm +
                             ": not a pocketsphinx acoustic model directory (no mdef; install pocketsphinx-en-us)");
  }
  if (!fs::exists(dict)) throw std::runtime_error(dict + ": dictionary file not found");
  // Dither is ours (seeded, in run()); pocketsphinx's own is random.
  I.config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(), "-dither", "no",
                         "-samprate", "16000", nullptr);
  if (!I.config) throw std::runtime_error("CommandRecognizer: pocketsphinx rejected its configuration");
  I.ps = ps_init(I.config);
  if (!I.ps) throw std::runtime_error("CommandRecognizer: pocketsphinx failed to load " + hmm + " with " + dict);
  for (const std::string& w : I.vocabulary.words()) {
    char* pron = ps_lookup_word(I.ps, w.c_str());
    if (!pron) {
      throw std::runtime_error(I.vocabulary.source() + ": word '" + w + "' is not in the dictionary " + dict);
    }
    ckd_free(pron);
  }
  I.addPhoneWords();
  I.grammar = I.buildGrammar(true);
  I.garbage_grammar = I.buildGrammar(false);
  I.addSearch(kCommandSearch, I.grammar);
  I.addSearch(kGarbageSearch, I.garbage_grammar);
  if (ps_set_search(I.ps, kCommandSearch) < 0) throw std::runtime_error("CommandRecognizer: cannot select the grammar");
  I.work.reserve(static_cast<std::size_t>((params.max_duration_s + 2 * params.padding_s) * kSampleRate));
}

CommandRecognizer::~CommandRecognizer() = default;
CommandRecognizer::CommandRecognizer(CommandRecognizer&&) noexcept = default;
CommandRecognizer& CommandRecognizer::operator=(CommandRecognizer&&) noexcept = default;

const Vocabulary& CommandRecognizer::vocabulary() const noexcept { return impl_->vocabulary; }
const RecognizerParams& CommandRecognizer::params() const noexcept { return impl_->params; }
const std::string& CommandRecognizer::grammar() const noexcept { return impl_->grammar; }

Stamped<Recognition> CommandRecognizer::recognize(const std::int16_t* samples, std::size_t n, int sample_rate,
                                                  double stamp) {
  Recognition r;
  auto invalid = [&](std::string_view why) {
    r.rejection = Rejection::invalid_input;
    r.problem = why;
    return stamped(r, stamp);
  };
  if (samples == nullptr || n == 0) return invalid("empty buffer");
  if (sample_rate != kSampleRate) return invalid("sample rate must be 16000 Hz");
  if (static_cast<double>(n) > impl_->params.max_duration_s * kSampleRate)
    return invalid("buffer longer than max_duration_s");
  // Endpointing: the extent of all speech in the buffer.
  VoiceActivityDetector vad(impl_->params.vad);
  std::array<SpeechSegment, 16> segs{};
  std::size_t first = n, last = 0;
  bool any = false;
  auto take = [&](const SpeechSegment& s) {
    any = true;
    first = std::min<std::size_t>(first, static_cast<std::size_t>(s.start));
    last = std::max<std::size_t>(last, static_cast<std::size_t>(s.end));
  };
  const std::size_t k = vad.process(samples, n, segs.data(), segs.size());
  for (std::size_t i = 0; i < k; ++i) take(segs[i]);
  if (vad.droppedSegments() > 0) {  // more than 16 segments: the whole buffer
    any = true;
    first = 0;
    last = n;
  }
  SpeechSegment tail;
  if (vad.flush(tail)) take(tail);
  if (!any) {
    r.rejection = Rejection::no_speech;
    return stamped(r, stamp);
  }
  r.speech_start = static_cast<double>(first) / kSampleRate;
  r.speech_end = static_cast<double>(last) / kSampleRate;
  impl_->run(samples, n, first, last, r);
  return stamped(r, stamp);
}

Stamped<Recognition> CommandRecognizer::recognize(const float* samples, std::size_t n, int sample_rate, double stamp) {
  Recognition r;
  r.rejection = Rejection::invalid_input;
  if (samples == nullptr || n == 0) {
    r.problem = "empty buffer";
    return stamped(r, stamp);
  }
  if (static_cast<double>(n) > impl_->params.max_duration_s * kSampleRate && sample_rate == kSampleRate) {
    r.problem = "buffer longer than max_duration_s";
    return stamped(r, stamp);
  }
  std::vector<std::int16_t> pcm(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = samples[i];
    if (!std::isfinite(x)) {
      r.problem = "float sample is not finite";
      return stamped(r, stamp);
    }
    if (x < -1.0f || x > 1.0f) {
      r.problem = "float sample outside [-1, 1]";
      return stamped(r, stamp);
    }
    pcm[i] = static_cast<std::int16_t>(std::lround(static_cast<double>(x) * 32767.0));
  }
  return recognize(pcm.data(), n, sample_rate, stamp);
}

Stamped<Recognition> CommandRecognizer::recognizeSegment(const std::int16_t* samples, std::size_t n, double stamp) {
  Recognition r;
  if (samples == nullptr || n == 0) {
    r.rejection = Rejection::invalid_input;
    r.problem = "empty buffer";
    return stamped(r, stamp);
  }
  if (static_cast<double>(n) > (impl_->params.max_duration_s + 2 * impl_->params.padding_s) * kSampleRate) {
    r.rejection = Rejection::invalid_input;
    r.problem = "buffer longer than max_duration_s";
    return stamped(r, stamp);
  }
  r.speech_start = 0.0;
  r.speech_end = static_cast<double>(n) / kSampleRate;
  const double saved = impl_->params.padding_s;
  impl_->params.padding_s = 0.0;  // the caller chose the extent
  impl_->run(samples, n, 0, n, r);
  impl_->params.padding_s = saved;
  return stamped(r, stamp);
}

Stamped<Recognition> CommandRecognizer::recognizeText(std::string_view text, double stamp) const noexcept {
  return stamped(impl_->vocabulary.parseText(text), stamp);
}

}  // namespace domo::speech
