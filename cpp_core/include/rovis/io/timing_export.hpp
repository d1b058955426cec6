#pragma once
// Stage "io": an alignment's word and phoneme times for people and other tools: JSON (schema in
// docs/audio.md), Praat TextGrid (tiers "words" and "phones") and Audacity labels (one word a line).
#include <string>
#include <string_view>

#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/align.hpp"

namespace rovis {

std::string alignment_to_json(const Utterance& u, const Alignment& a);
std::string alignment_to_textgrid(const Utterance& u, const Alignment& a);
std::string alignment_to_audacity(const Utterance& u, const Alignment& a);

// alignment_to_json read back, phoneme times and confidences included (a .blend keeps its
// alignment so). Throws DataError when the JSON is not an alignment of this utterance.
Alignment alignment_from_json(const Utterance& u, std::string_view json);

}  // namespace rovis
