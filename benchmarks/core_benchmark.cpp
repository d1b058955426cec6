// Throughput of the stages that exist so far, on inputs sized like real dialogue.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rovis/deform/blendshape.hpp"
#include "rovis/io/keys_document.hpp"
#include "rovis/tracks/passages.hpp"
#include "rovis/deform/circular.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/tracks/animation.hpp"
#include "rovis/tracks/keys.hpp"
#include "rovis/phonology/letter_classes.hpp"
#include "rovis/text/normalize.hpp"
#include "rovis/tracks/track.hpp"

namespace {

std::string dialogue(std::size_t sentences) {
  std::string text;
  for (std::size_t i = 0; i < sentences; ++i) text += "Bună ziua! Ce mai faci? Azi a plouat, şi apoi a fost soare.\n";
  return text;
}

void BM_NormalizeAndClassify(benchmark::State& state) {
  const std::string text = dialogue(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rovis::classify_letters(rovis::normalize_text(text)));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
}
BENCHMARK(BM_NormalizeAndClassify)->Arg(1)->Arg(100);

// The whole front end in one call on a running text of about N kilobytes: the issue asks for
// one megabyte in under a second.
void BM_PhonemizeKilobytes(benchmark::State& state) {
  std::string text;
  while (text.size() < static_cast<std::size_t>(state.range(0)) * 1024) text += dialogue(1);
  std::size_t words = 0;
  for (auto _ : state) {
    const rovis::Utterance u = rovis::phonemize(text);
    words = u.words.size();
    benchmark::DoNotOptimize(u.phonemes.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(text.size()));
  state.counters["words/s"] = benchmark::Counter(static_cast<double>(words) * static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhonemizeKilobytes)->Arg(64)->Arg(1024)->Unit(benchmark::kMillisecond);

// The engine's tracks for about ten minutes of speech, sampled at 60 fps, every channel
// (the issue asks for <= 20 ms).
void BM_SampleTenMinutesAt60Fps(benchmark::State& state) {
  const rovis::Tracks tracks = rovis::animate(rovis::phonemize(dialogue(180)));
  for (auto _ : state) benchmark::DoNotOptimize(tracks.sample(60.0, rovis::Seconds{0.0}, rovis::Seconds{600.0}).weights.data());
  state.counters["seconds of speech"] = tracks.duration.count();
}
BENCHMARK(BM_SampleTenMinutesAt60Fps)->Unit(benchmark::kMillisecond);

// Text to tracks to keys for a paragraph (about 100 words).
void BM_TextToKeys(benchmark::State& state) {
  const std::string text = dialogue(8);
  for (auto _ : state) benchmark::DoNotOptimize(rovis::fit_keys(rovis::animate(rovis::phonemize(text))).key_count);
}
BENCHMARK(BM_TextToKeys)->Unit(benchmark::kMillisecond);

// The keys' worst distance from the engine's curve, sampled at 1 kHz over [from, to], a minute
// at a time; each channel's keys read along with the frames.
double worst_error_at_1khz(const rovis::Tracks& t, const rovis::KeySet& keys, double from, double to) {
  from = std::max(from, 0.0), to = std::min(to, t.duration.count());
  double worst = 0.0;
  std::vector<std::size_t> next(keys.channels.size(), 0);  // per channel, the first key after the frame
  for (double start = std::ceil(from * 1000.0) / 1000.0; start < to; start += 60.0) {
    const rovis::SampledTracks fine = t.sample(1000.0, rovis::Seconds{start}, rovis::Seconds{std::min(start + 60.0, to)});
    for (std::size_t c = 0; c < keys.channels.size(); ++c) {
      const std::vector<rovis::Key>& k = keys.channels[c].keys;
      for (std::size_t f = 0; f < fine.frame_count; ++f) {
        const double time = start + static_cast<double>(f) / 1000.0;
        if (time > to) break;
        while (next[c] < k.size() && k[next[c]].time <= time) ++next[c];
        double keyed = 0.0;
        if (!k.empty()) {
          if (next[c] == 0) keyed = k.front().value;
          else if (next[c] == k.size()) keyed = k.back().value;
          else keyed = rovis::evaluate_segment(k[next[c] - 1], k[next[c]], time);
        }
        worst = std::max(worst, std::abs(keyed - fine.at(f, keys.channels[c].channel)));
      }
    }
  }
  return worst;
}

// benchmarks/running_text.txt repeated to about N words: the 200,000-word text.
std::string running_text(std::size_t words) {
  std::ifstream in(ROVIS_RUNNING_TEXT);
  std::stringstream sample;
  sample << in.rdbuf();
  const std::string once = sample.str();
  std::size_t per_copy = 0;
  std::istringstream count(once);
  for (std::string w; count >> w;) ++per_copy;
  std::string text;
  for (std::size_t n = 0; n < words && per_copy > 0; n += per_copy) text += once;
  return text;
}

// The stages of text -> keys on the text, apart and together (goal: <= 1 s in all).
void BM_RunningTextPhonemize(benchmark::State& state) {
  const std::string text = running_text(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rovis::phonemize(text).phonemes.data());
}
void BM_RunningTextAnimate(benchmark::State& state) {
  const rovis::Utterance u = rovis::phonemize(running_text(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(rovis::animate(u).duration);
}
void BM_RunningTextFitKeys(benchmark::State& state) {
  const rovis::Tracks t = rovis::animate(rovis::phonemize(running_text(static_cast<std::size_t>(state.range(0)))));
  rovis::KeySet keys;
  for (auto _ : state) benchmark::DoNotOptimize((keys = rovis::fit_keys(t)).key_count);
  state.counters["keys/occurrence"] = static_cast<double>(keys.key_count) / static_cast<double>(keys.occurrence_count);
  state.counters["max error"] = keys.max_error;
  if (state.range(0) <= 20000)  // sampling 200,000 words' curves at 1 kHz takes minutes: BM_KeysDocumentErrorAt1kHz
    state.counters["error at 1 kHz"] = worst_error_at_1khz(t, keys, 0.0, t.duration.count());
}
void BM_RunningTextToKeys(benchmark::State& state) {
  const std::string text = running_text(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(rovis::fit_keys(rovis::animate(rovis::phonemize(text))).key_count);
}
// `rovis tracks --keys` without the program around it: the text to its JSON document, a passage
// at a time with the fits on state.range(1) threads; the document is written to a counter.
void BM_KeysDocument(benchmark::State& state) {
  const std::string text = running_text(static_cast<std::size_t>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    rovis::KeysDocument document = rovis::keys_document(text, {}, 0.01, rovis::KeysFormat::Json, 24.0, 4096, static_cast<unsigned>(state.range(1)));
    document.write([&](std::string_view piece) { bytes += piece.size(); });
  }
  state.counters["MB written"] = static_cast<double>(bytes) / 1e6;
}

// The same passages' keys against their curves at 1 kHz, each over the stretch it owns (what
// the document writes): measured once, not timed.
void BM_KeysDocumentErrorAt1kHz(benchmark::State& state) {
  const std::string text = running_text(static_cast<std::size_t>(state.range(0)));
  double worst = 0.0;
  for (auto _ : state) {
    const std::vector<rovis::TextPassage> passages = rovis::split_into_passages(text, 4096);
    rovis::PassageAnimator animator{rovis::AnimationSettings{}};
    for (std::size_t i = 0; i < passages.size(); ++i) {
      const rovis::PassageTracks p = animator.animate(
          rovis::phonemize(std::string_view(text).substr(passages[i].byte_begin, passages[i].byte_end - passages[i].byte_begin)),
          i + 1 == passages.size());
      worst = std::max(worst, worst_error_at_1khz(p.tracks, rovis::fit_keys(p.tracks, 0.01, p.range), p.range.from, p.range.to));
    }
  }
  state.counters["worst error at 1 kHz"] = worst;
}

BENCHMARK(BM_RunningTextPhonemize)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RunningTextAnimate)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RunningTextFitKeys)->Arg(2000)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RunningTextToKeys)->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KeysDocument)->Args({200000, 1})->Args({200000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_KeysDocumentErrorAt1kHz)->Arg(200000)->Unit(benchmark::kMillisecond)->Iterations(1);

// 40 channels, one occurrence every 80 ms each, one minute at 60 fps.
void BM_SampleTracks(benchmark::State& state) {
  std::vector<rovis::Track> tracks(40);
  for (std::size_t c = 0; c < tracks.size(); ++c) {
    tracks[c].channel = "channel." + std::to_string(c);
    for (double t = 0.0; t < 60.0; t += 0.08 * 40)
      tracks[c].occurrences.push_back({rovis::Seconds{t}, rovis::Seconds{t + 0.08}, rovis::Seconds{t + 0.11},
                                       rovis::Seconds{t + 0.25}, 0.8, 1.0, 1.0});
  }
  for (auto _ : state) benchmark::DoNotOptimize(rovis::sample_tracks(tracks, 60.0, rovis::Seconds{60.0}));
}
BENCHMARK(BM_SampleTracks)->Unit(benchmark::kMillisecond);

// 20k vertices (the bundled head's size) and 40 shape keys.
void BM_BlendShapes(benchmark::State& state) {
  const std::size_t vertices = 20000;
  const std::vector<glm::vec3> basis(vertices, glm::vec3(0.0f));
  const std::vector<std::vector<glm::vec3>> targets(40, std::vector<glm::vec3>(vertices, glm::vec3(0.001f)));
  const std::vector<float> weights(40, 0.1f);
  for (auto _ : state) benchmark::DoNotOptimize(rovis::blend_shapes(basis, targets, weights));
}
BENCHMARK(BM_BlendShapes)->Unit(benchmark::kMillisecond);

// Circular interpolation: 50k vertices, 2 keys that turn every vertex, 60 frames into a buffer
// that is reused (the cost of the arcs, not of fresh memory); Arg = threads.
void BM_CircularBake(benchmark::State& state) {
  constexpr std::size_t kVertices = 50000, kFrames = 60;
  std::vector<glm::vec3> basis(kVertices);
  for (std::size_t v = 0; v < kVertices; ++v) basis[v] = glm::vec3(0.001f * static_cast<float>(v % 100), 0.1f, 0.001f * static_cast<float>(v / 100));
  rovis::ArcKey key;
  for (auto* column : {&key.angle, &key.arm_x, &key.arm_y, &key.arm_z, &key.tangent_x, &key.tangent_y, &key.tangent_z,
                       &key.line_x, &key.line_y, &key.line_z, &key.linear_share})
    column->assign(kVertices, 0.01f);
  key.angle.assign(kVertices, 0.7f);
  key.max_angle = 0.7f;
  const std::vector<rovis::ArcKey> keys = {key, key};
  std::vector<float> weights(kFrames * 2);
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = static_cast<float>(i % 17) / 16.0f;
  std::vector<glm::vec3> out(kFrames * kVertices);
  for (auto _ : state) {
    rovis::bake_circular(basis, keys, weights, out, static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kFrames * kVertices * keys.size()));
}
BENCHMARK(BM_CircularBake)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
