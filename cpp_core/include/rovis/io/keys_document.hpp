#pragma once
// Exporter: the document of `rovis tracks --keys` (JSON or CSV, schema in docs/tracks.md),
// written a passage at a time. Each channel's keys and the timeline wait in spill files until
// the end, so a long text needs the memory of one passage, not of the whole document.
#include <cstddef>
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

  // The next passage's tracks, utterance and keys; `where` places its spans, word indices and
  // diagnostics in the whole text. Where its keys start at the time the previous passage's end,
  // the two keys are one.
  void add(const Tracks& tracks, const Utterance& u, const KeySet& keys, const TextPassage& where = {});

  // The whole document (JSON without a final newline), in pieces. Throws rovis::Error when a
  // spill file cannot be read back.
  void write(const std::function<void(std::string_view)>& sink);
  std::string str();

 private:
  struct ChannelSpill {
    std::string name, group;
    Spill keys;           // Key records
    bool held = false;    // `last` waits: the next passage may start with a key at its time
    Key last;
    std::size_t count = 0;
  };
  void append_key(ChannelSpill& channel, const Key& key);
  void append_timeline(const Tracks& t, const Utterance& u, const TextPassage& where);

  KeysFormat format_;
  double fps_;
  Seconds duration_{0.0};
  std::vector<ChannelSpill> channels_;
  Spill words_, syllables_, phonemes_, diagnostics_;  // JSON objects, comma-separated
  std::size_t words_before_ = 0;                      // the earlier passages' words
  std::string scratch_;
};

// `rovis tracks --keys` for the paper's model: `utf8` phonemized, animated and fitted a passage
// at a time (about `passage_characters` code points each). Throws InputError for the text and
// rovis::Error for the settings, as phonemize, animate and fit_keys do.
KeysDocument keys_document(std::string_view utf8, const AnimationSettings& settings, double tolerance, KeysFormat format, double fps,
                           std::size_t passage_characters = 4096);

}  // namespace rovis
