#pragma once
// Stage "speech": word boundaries moved onto the acoustic landmarks that the sounds on either side
// make, as a phonetician reading a spectrogram places them: where a stop's closure silences
// everything above the voice bar, where voicing starts after a stop's release, where a
// sibilant's hiss starts, where a voiceless stop bursts after a pause. The decoder's 10 ms frames
// and borrowed English phones put a boundary a frame or several off; a landmark is sharp to a few
// milliseconds, in any voice, since it is the sound's physics and not a model of one speaker.
// Each word edge is classed by what placed it, which is what its confidence rests on.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "rovis/core/time.hpp"
#include "rovis/speech/samples.hpp"

namespace rovis {

// The classes of acoustic_phones.tsv's third column.
enum class SoundClass { Vowel, Glide, Sonorant, Stop, VoicelessStop, Sibilant, Fricative };
// Throws rovis::Error for a name that is not a class.
SoundClass sound_class(std::string_view name);

// What placed a word's edge: a landmark; the edge of a pause or breath (voicing or frication
// fading into silence, or starting from it, with no sharp landmark); or the decoder alone,
// between two sounds that flow into each other (vowels, glides, liquids, nasals, weak fricatives).
enum class EdgeKind { Landmark, Pause, Junction };
std::string_view edge_name(EdgeKind kind);

struct WordEdges {
  Seconds start{0.0}, end{0.0};
  SoundClass first = SoundClass::Vowel, last = SoundClass::Vowel;  // its first and last sound
  Seconds shortest{0.0};  // what its phones need (30 ms each): a landmark never squeezes it below
  EdgeKind start_kind = EdgeKind::Junction, end_kind = EdgeKind::Junction;
};

// Moves the edges of `words` (in order, not overlapping; a gap between two is a silence the
// decoder placed) to their landmarks in `samples` and classes every edge. A
// voiceless stop's closure of 100 ms or more between two touching words is a pause: the word
// before ends where the closure starts and the next starts at the burst. Returns those pauses.
// Each edge's stretch is fetched in time order, so a streamed source reads its file once.
std::vector<std::pair<Seconds, Seconds>> refine_at_landmarks(std::vector<WordEdges>& words, SampleSource& samples);

}  // namespace rovis
