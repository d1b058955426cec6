#pragma once
// Exporter: the document of `rovis tracks --keys` (JSON or CSV, schema in docs/tracks.md),
// written a passage at a time. Each channel's keys and the timeline wait in spill files until
// the end, so a long text needs the memory of a few passages, not of the whole document.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rovis/core/files.hpp"
#include "rovis/phonology/phonemize.hpp"
#include "rovis/tracks/animation.hpp"
#include "rovis/tracks/keys.hpp"
#include "rovis/tracks/passages.hpp"

namespace rovis {

enum class KeysFormat { Json, Csv };

class KeysDocument {
 public:
  KeysDocument(KeysFormat format, double fps);

  // One passage's part of the document, already written as text: the work of a passage, which
  // any thread may do (format_passage) before the part joins the document in order (add).
  struct ChannelPart {
    std::string name, group;
    Key first, last;     // they may meet the neighbouring passages' keys
    std::string middle;  // the keys between them, formatted
    std::size_t key_count = 0;
  };
  struct Part {
    std::vector<ChannelPart> channels;
    std::string words, syllables, phonemes, diagnostics;  // JSON objects, comma-separated
    Seconds duration{0.0};
    std::size_t word_count = 0;
  };
  // `where` places the passage's spans and diagnostics in the whole text; `words_before` counts
  // the earlier passages' words, for its word indices.
  static Part format_passage(KeysFormat format, const Tracks& tracks, const Utterance& u, const KeySet& keys, const TextPassage& where,
                             std::size_t words_before);

  // The next passage: where its keys start at the time the previous passage's end, the two
  // keys are one.
  void add(Part part);
  void add(const Tracks& tracks, const Utterance& u, const KeySet& keys, const TextPassage& where = {});

  // The whole document (JSON without a final newline), in pieces. Throws rovis::Error when a
  // spill file cannot be read back.
  void write(const std::function<void(std::string_view)>& sink);
  // The same, straight to a file descriptor (`path` names it in errors): the spilled keys go
  // without passing through memory where the system allows (Spill::copy_to).
  void write_to(int descriptor, const std::filesystem::path& path);
  std::string str();

 private:
  struct ChannelSpill {
    std::string name, group;
    Spill keys;           // the channel's keys as text
    bool held = false;    // `last` waits: the next passage may start with a key at its time
    Key last;
    std::size_t count = 0;
  };
  void emit(ChannelSpill& channel, const Key& key);
  // The document: its own text to `sink`, the spills' by `copy`.
  void write(const std::function<void(std::string_view)>& sink, const std::function<void(const Spill&)>& copy);

  KeysFormat format_;
  double fps_;
  Seconds duration_{0.0};
  std::vector<ChannelSpill> channels_;
  Spill words_, syllables_, phonemes_, diagnostics_;  // JSON objects, comma-separated
  std::size_t words_before_ = 0;                      // the earlier passages' words
  std::string scratch_;
};

// `rovis tracks --keys` for the paper's model: `utf8` phonemized, animated and fitted a passage
// at a time (about `passage_characters` code points each), the fits on `threads` threads (0:
// one per core; 1: all on the caller's). Throws InputError for the text and rovis::Error for the
// settings, as phonemize, animate and fit_keys do.
KeysDocument keys_document(std::string_view utf8, const AnimationSettings& settings, double tolerance, KeysFormat format, double fps,
                           std::size_t passage_characters = 4096, unsigned threads = 0);

}  // namespace rovis
