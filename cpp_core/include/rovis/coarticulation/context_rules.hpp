#pragma once
// Stage "context rules": named adjustments of the timed segments, each from the paper's
// section 3, each tested on its own (tests/cpp/engine_test.cpp). Parameters: timing.tsv "rule".
#include <vector>

#include "rovis/coarticulation/timing.hpp"

namespace rovis {

// astm: a dental (t d s z ț n) right before a labial is cut hard so the lips can close.
void reduce_dentals_before_labials(std::vector<Segment>& segments, const Utterance& u,
                                   const TimingTable& table = TimingTable::romanian());

// mama, apa, pom: p b m f v reach at least labial_min_alpha, whatever their neighbours.
void resist_labials(std::vector<Segment>& segments, const TimingTable& table = TimingTable::romanian());

// croitor, pom: a rounded vowel (o u and their semivowels) starts rounding at the first consonant
// of its syllable's onset, so the consonants before it round too, the nearer ones more (the
// vowel's omega1 < 1 makes its rise reach far).
void round_before_back_vowels(std::vector<Segment>& segments, const Utterance& u);

// All the stages, in the order the paper describes them.
void apply_context_rules(std::vector<Segment>& segments, const Utterance& u,
                         const TimingTable& table = TimingTable::romanian());

}  // namespace rovis
