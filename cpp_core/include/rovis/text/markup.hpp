#pragma once
// Stage "markup": normalized text -> a script of words and events. Emotion tags in the paper's
// syntax (<trist> ... <trist>, or </trist>), optional intensity (<vesel 0.6>), pause tags
// (<pauză 0.5>), punctuation pauses with the ? and ! cues, numbers and abbreviations spelled
// out in Romanian words, and non-speech symbols skipped with a warning.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rovis/core/error.hpp"
#include "rovis/text/normalize.hpp"

namespace rovis {

// The six universal emotions of the paper (section 4); tag names live in emotions.tsv.
enum class Emotion : std::uint8_t { Happy, Sad, Angry, Disgusted, Scared, Surprised };
inline constexpr std::size_t kEmotionCount = 6;
std::string_view to_string(Emotion e) noexcept;       // "happy", "sad", ...
std::string_view romanian_name(Emotion e) noexcept;   // "vesel", "trist", ...

// What a punctuation pause tells the engine besides "pause" (punctuation.tsv).
enum class Cue : std::uint8_t {
  None,         // a pause inside a sentence: , ; : dashes
  Sentence,     // . … and paragraph breaks
  Question,     // ?: the brows rise towards the end of the sentence
  Exclamation,  // !: the mouth widens slightly during the sentence
};
std::string_view to_string(Cue c) noexcept;

enum class TokenKind : std::uint8_t { Word, Pause, EmotionStart, EmotionEnd };
std::string_view to_string(TokenKind k) noexcept;

struct Token {
  TokenKind kind = TokenKind::Word;
  Span source;                       // characters of the source text it came from
  std::uint32_t letters_begin = 0;   // Word: its letters are Script::letters[begin, end)
  std::uint32_t letters_end = 0;
  double value = 0.0;                // Pause: seconds; EmotionStart: intensity in (0, 1]
  Emotion emotion = Emotion::Happy;  // EmotionStart, EmotionEnd
  Cue cue = Cue::None;               // Pause from punctuation
  bool spelled_out = false;          // Word: generated from a number or an abbreviation
};

// Flags per letter of Script::letters.
inline constexpr std::uint8_t kLetterAccented = 1;     // written with an acute accent: syllabic, stressed
inline constexpr std::uint8_t kLetterAfterHyphen = 2;  // first letter after the hyphen of s-a, mi-a

struct Script {
  std::u32string letters;                  // the words' letters: lower case, accents removed
  std::vector<Span> letter_spans;          // the source characters of each letter
  std::vector<std::uint8_t> letter_flags;  // kLetter* bits, one per letter
  std::vector<Token> tokens;
  std::vector<Diagnostic> diagnostics;     // skipped symbols and other non-fatal findings

  std::u32string_view word(const Token& t) const {
    return std::u32string_view(letters).substr(t.letters_begin, t.letters_end - t.letters_begin);
  }
};

// Whether a text is all there is, or a part of a longer one that goes on after it.
enum class TextEnd : std::uint8_t { Final, Continues };

// Throws InputError (line:column, caret snippet) for an unknown, malformed, stray or unclosed
// tag, and for a text with no words to speak. A text that `Continues` may end with an emotion
// open and may have no words: the rest of the text has them.
Script parse_script(const NormalizedText& text, TextEnd end = TextEnd::Final);

// Romanian words for a number, as spoken in counting ("douăzeci și unu"). `feminine` gives the
// form that agrees with a feminine noun ("două", "douăzeci și una").
std::vector<std::string> cardinal_words(std::uint64_t value, bool feminine = false);
// "al doilea" (masculine) / "a doua" (feminine) for value >= 1.
std::vector<std::string> ordinal_words(std::uint64_t value, bool feminine);

}  // namespace rovis
