#include "rovis/io/keys_document.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>

#include "rovis/core/limits.hpp"
#include "rovis/io/json_export.hpp"

namespace rovis {
namespace {

// A double as JSON: the shortest text that reads back to the same number, with ".0" on whole
// numbers so that readers see the same type every time (as Python's json and nlohmann write).
void append_number(std::string& out, double x) {
  char text[32];
  const auto [end, error] = std::to_chars(text, text + sizeof text, x);
  out.append(text, end);
  if (std::find_if(text, end, [](char c) { return c == '.' || c == 'e'; }) == end) out.append(".0");
}

void append_whole(std::string& out, std::size_t x) {
  char text[24];
  out.append(text, std::to_chars(text, text + sizeof text, x).ptr);
}

// A JSON string: quotes, backslashes and control characters escaped, the rest as UTF-8.
void append_string(std::string& out, std::string_view s) {
  out.push_back('"');
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
      out.append(escape);
    } else {
      out.push_back(c);
    }
  }
  out.push_back('"');
}

void append_span(std::string& out, const Span& s, std::size_t offset) {
  out.append("\"span\":[");
  append_whole(out, s.begin + offset);
  out.push_back(',');
  append_whole(out, s.end + offset);
  out.push_back(']');
}

// ,"start":s,"end":e, between an object's first member and its next
void append_times(std::string& out, Seconds start, Seconds end) {
  out.append(",\"start\":");
  append_number(out, start.count());
  out.append(",\"end\":");
  append_number(out, end.count());
  out.push_back(',');
}

// Appends one JSON object to a comma-separated list.
void append_item(Spill& list, const std::string& item) {
  if (list.size() > 0) list.append(",");
  list.append(item);
}

void append_json_key(std::string& out, const Key& k) {
  out.append("{\"time\":");
  append_number(out, k.time);
  out.append(",\"value\":");
  append_number(out, k.value);
  out.append(",\"left\":[");
  append_number(out, k.left_time);
  out.push_back(',');
  append_number(out, k.left_value);
  out.append("],\"right\":[");
  append_number(out, k.right_time);
  out.push_back(',');
  append_number(out, k.right_value);
  out.append("]}");
}

void append_csv_key(std::string& out, std::string_view channel, const Key& k) {
  out.append(channel);
  char number[32];
  for (const double x : {k.time, k.value, k.left_time, k.left_value, k.right_time, k.right_value}) {
    // Ten digits (printf's %.10g, without its locale and parsing): the handles keep the fit's
    // precision, far below the 0.01 tolerance.
    out.push_back(',');
    out.append(number, std::to_chars(number, number + sizeof number, x, std::chars_format::general, 10).ptr);
  }
  out.push_back('\n');
}

}  // namespace

KeysDocument::KeysDocument(KeysFormat format, double fps) : format_(format), fps_(fps) {}

void KeysDocument::append_key(ChannelSpill& channel, const Key& key) {
  if (channel.held && channel.last.time == key.time) {
    // The previous passage's last key and this one's first are one key: the curve's value at
    // the cut, its left handle from before and its right handle from after.
    channel.last.right_time = key.right_time, channel.last.right_value = key.right_value;
    return;
  }
  if (channel.held) {
    channel.keys.append(&channel.last, sizeof(Key));
    ++channel.count;
  }
  channel.last = key;
  channel.held = true;
}

void KeysDocument::add(const Tracks& t, const Utterance& u, const KeySet& keys, const TextPassage& where) {
  if (channels_.empty())
    for (const Channel& c : t.channels) channels_.push_back({c.name, c.group, Spill{}, false, {}, 0});
  if (channels_.size() != t.channels.size()) throw Error("every passage of a keys document must have the same channels");
  for (const ChannelKeys& ck : keys.channels)
    for (const Key& k : ck.keys) append_key(channels_.at(ck.channel), k);
  duration_ = std::max(duration_, t.duration);
  if (format_ == KeysFormat::Json) append_timeline(t, u, where);
  words_before_ += u.words.size();
}

void KeysDocument::append_timeline(const Tracks& t, const Utterance& u, const TextPassage& where) {
  const std::size_t chars = where.char_begin;
  std::string& item = scratch_;
  for (const TimedWord& w : t.words) {
    item.assign("{\"text\":");
    append_string(item, w.text);
    append_times(item, w.start, w.end);
    append_span(item, w.span, chars);
    item.push_back('}');
    append_item(words_, item);
  }
  for (const TimedSyllable& s : t.syllables) {
    item.assign("{\"text\":");
    append_string(item, s.text);
    append_times(item, s.start, s.end);
    item.append("\"word\":");
    append_whole(item, s.word + words_before_);
    item.push_back(',');
    append_span(item, s.span, chars);
    item.push_back('}');
    append_item(syllables_, item);
  }
  for (const TimedPhoneme& p : t.phonemes) {
    const Phoneme& ph = u.phonemes[p.phoneme];
    item.assign("{\"ipa\":");
    append_string(item, ph.ipa);
    append_times(item, p.start, p.end);
    append_span(item, ph.source, chars);
    item.append(",\"word\":");
    if (ph.phoneme_class == PhonemeClass::Pause) item.append("null");
    else append_whole(item, ph.word + words_before_);
    item.push_back('}');
    append_item(phonemes_, item);
  }
  for (const Diagnostic& d : t.diagnostics) {
    // Positions in the passage, moved to the whole text's: only its first line starts mid-line.
    const std::size_t line = where.origin.line + d.where.line - 1;
    const std::size_t column = d.where.line == 1 ? where.origin.column + d.where.column - 1 : d.where.column;
    item.assign("{\"message\":");
    append_string(item, d.message);
    item.append(",\"line\":");
    append_whole(item, line);
    item.append(",\"column\":");
    append_whole(item, column);
    item.push_back('}');
    append_item(diagnostics_, item);
  }
}

void KeysDocument::write(const std::function<void(std::string_view)>& sink) {
  for (ChannelSpill& c : channels_)
    if (c.held) {
      c.keys.append(&c.last, sizeof(Key));
      ++c.count;
      c.held = false;
    }
  std::string out;
  auto flush = [&] {
    sink(out);
    out.clear();
  };
  // Keys come back from the spill in whole records, formatted a piece at a time.
  auto each_key = [&](const ChannelSpill& c, const std::function<void(const Key&)>& format) {
    c.keys.read([&](const char* data, std::size_t size) {
      for (std::size_t at = 0; at < size; at += sizeof(Key)) {
        Key k;
        std::memcpy(&k, data + at, sizeof(Key));
        format(k);
        if (out.size() > (1u << 16)) flush();
      }
    }, sizeof(Key));
  };
  auto copy = [&](const Spill& s) {
    flush();
    s.read([&](const char* data, std::size_t size) { sink(std::string_view(data, size)); });
  };

  if (format_ == KeysFormat::Csv) {
    out.append(tracks_csv_version_line(fps_)).append("channel,time,value,left_time,left_value,right_time,right_value\n");
    for (const ChannelSpill& c : channels_) each_key(c, [&](const Key& k) { append_csv_key(out, c.name, k); });
    flush();
    return;
  }
  out.append("{\"format\":");
  append_string(out, kTracksFormat);
  out.append(",\"version\":");
  append_whole(out, static_cast<std::size_t>(kTracksVersion));
  out.append(",\"fps\":");
  append_number(out, fps_);
  out.append(",\"duration\":");
  append_number(out, duration_.count());
  out.append(",\"channels\":[");
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const ChannelSpill& c = channels_[i];
    if (i > 0) out.push_back(',');
    out.append("{\"name\":");
    append_string(out, c.name);
    out.append(",\"group\":");
    append_string(out, c.group);
    out.append(",\"keys\":[");
    bool first = true;
    each_key(c, [&](const Key& k) {
      if (!first) out.push_back(',');
      first = false;
      append_json_key(out, k);
    });
    out.append("]}");
  }
  out.append("],\"timeline\":{\"words\":[");
  copy(words_);
  out.append("],\"syllables\":[");
  copy(syllables_);
  out.append("],\"phonemes\":[");
  copy(phonemes_);
  out.append("]},\"diagnostics\":[");
  copy(diagnostics_);
  out.append("]}");
  flush();
}

std::string KeysDocument::str() {
  std::string all;
  write([&](std::string_view piece) { all.append(piece); });
  return all;
}

KeysDocument keys_document(std::string_view utf8, const AnimationSettings& settings, double tolerance, KeysFormat format, double fps,
                           std::size_t passage_characters) {
  checked(tolerance, limits::kTolerance, "the key tolerance");
  const std::vector<TextPassage> passages = split_into_passages(utf8, passage_characters);
  PassageAnimator animator(settings);
  auto utterance_of = [&](const TextPassage& p) {
    try {
      return phonemize(utf8.substr(p.byte_begin, p.byte_end - p.byte_begin));
    } catch (const InputError& e) {  // named at its place in the whole text
      throw InputError(utf8, p.byte_begin + e.where().byte, e.reason());
    }
  };
  if (settings.syllables_per_second > 0.0)
    for (const TextPassage& p : passages) animator.measure_pace(utterance_of(p));
  KeysDocument document(format, fps);
  for (std::size_t i = 0; i < passages.size(); ++i) {
    const Utterance u = utterance_of(passages[i]);
    PassageTracks passage;
    try {
      passage = animator.animate(u, i + 1 == passages.size());
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {  // a limit the text crosses here, such as the longest animation
      throw InputError(utf8, passages[i].byte_begin, e.what());
    }
    document.add(passage.tracks, u, fit_keys(passage.tracks, tolerance, passage.range), passages[i]);
  }
  return document;
}

}  // namespace rovis
