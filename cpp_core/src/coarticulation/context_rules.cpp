#include "rovis/coarticulation/context_rules.hpp"

#include <algorithm>

namespace rovis {
namespace {
bool is_labial(const Segment& s) { return s.timing_class == "labial" || s.timing_class == "labiodental"; }
bool is_rounded(std::string_view ipa) { return ipa == "o" || ipa == "u" || ipa == "o̯" || ipa == "w"; }
}  // namespace

void reduce_dentals_before_labials(std::vector<Segment>& segments, const Utterance& u, const TimingTable& table) {
  const double factor = table.rule("dental_before_labial_alpha");
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    Segment& s = segments[i];
    const Segment& next = segments[i + 1];
    if (s.pause || next.pause || s.timing_class != "dental" || !is_labial(next)) continue;
    if (u.phonemes[s.phoneme].word != u.phonemes[next.phoneme].word) continue;
    s.lips.alpha *= factor;
  }
}

void resist_labials(std::vector<Segment>& segments, const TimingTable& table) {
  const double minimum = table.rule("labial_min_alpha");
  for (Segment& s : segments)
    if (!s.pause && is_labial(s)) s.lips.alpha = std::max(s.lips.alpha, minimum);
}

void round_before_back_vowels(std::vector<Segment>& segments, const Utterance& u) {
  for (std::size_t i = 1; i < segments.size(); ++i) {
    Segment& vowel = segments[i];
    if (vowel.pause || !is_rounded(u.phonemes[vowel.phoneme].ipa)) continue;
    const Phoneme& v = u.phonemes[vowel.phoneme];
    // Walk back over the consonants of the same syllable (its onset).
    std::size_t first = i;
    while (first > 0) {
      const Segment& before = segments[first - 1];
      const Phoneme& p = u.phonemes[before.phoneme];
      if (before.pause || p.phoneme_class != PhonemeClass::Consonant || p.syllable != v.syllable) break;
      --first;
    }
    if (first == i) continue;
    vowel.lips.t1 = std::min(vowel.lips.t1, segments[first].lips.t1);
  }
}

void apply_context_rules(std::vector<Segment>& segments, const Utterance& u, const TimingTable& table) {
  round_before_back_vowels(segments, u);
  reduce_dentals_before_labials(segments, u, table);
  resist_labials(segments, table);
}

}  // namespace rovis
