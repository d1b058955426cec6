#pragma once
// Stage "speech": timings from other tools. Word or phrase labels from Audacity label tracks,
// Praat TextGrids (the Montreal Forced Aligner's among them), SRT and WebVTT subtitles, RoVis's
// own alignment JSON, or Blender's timeline markers, fitted to an utterance's words. Within a
// label the words, and within a word the phonemes, share its time as the engine would time them.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rovis/phonology/phonemize.hpp"
#include "rovis/speech/align.hpp"

namespace rovis {

// One span of time and what was said in it (a word, a phrase, a subtitle). An end below the
// start (a marker, a point label) means "until the next label starts".
struct Label {
  Seconds start{0.0}, end{-1.0};
  std::string text;
};

// A file's word (or phrase) labels, and its phone labels where it has them (a TextGrid's).
struct LabelTiers {
  std::vector<Label> words, phones;
};

// Parsers. `name` is the file's name for errors: rovis::DataError names it and the line.
std::vector<Label> read_audacity_labels(std::string_view content, std::string_view name);
// Tier "words", else the first interval tier; and tier "phones", else none.
LabelTiers read_textgrid(std::string_view content, std::string_view name);
std::vector<Label> read_subtitles(std::string_view content, std::string_view name);       // SRT or WebVTT
std::vector<Label> read_alignment_json(std::string_view content, std::string_view name);  // rovis.alignment (docs/audio.md)

// The file's labels, by its extension (.txt Audacity, .TextGrid, .srt, .vtt, .json), read once.
// Throws rovis::Error for an unknown extension (before opening the file) or an unreadable
// file, DataError for bad content.
LabelTiers read_label_file(const std::filesystem::path& path);

// The labels fitted to the utterance: label words are matched to the utterance's words in order
// (so a missing or extra word costs only itself); the words of a label share its time, and a
// word's phonemes share the word's, in proportion to the engine's own durations. Words no label
// covers take their share of the time between their neighbours (a diagnostic says which).
// Every word's confidence is 1 where a label timed it, 0 where it was guessed. `phones` (a
// TextGrid's phone tier) then times the phonemes of each labelled word they fall in, matched to
// RoVis's phonemes as espeak-ng's are (match_phonemes).
Alignment timing_from_labels(const Utterance& u, const std::vector<Label>& labels, const std::vector<Label>& phones = {});

}  // namespace rovis
