#include "rovis/io/keys_document.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <future>
#include <thread>

#include "rovis/core/files.hpp"
#include "rovis/core/limits.hpp"
#include "rovis/io/json_export.hpp"

namespace rovis {
namespace {

// Two decimal digits at a time.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// A number as the keys document writes it, at `p` (room for 32 characters); returns its end.
// Rounded to six decimals, trailing zeros cut: a microsecond and a millionth of a weight, finer
// than Blender's float frames past frame 256, and far inside the key tolerance (docs/tracks.md).
// In JSON whole numbers keep ".0", so that readers see the same type every time. Integer digits
// rather than a general double-to-text: the document holds millions of numbers.
char* put_number(char* p, double x, bool json) {
  if (!(std::abs(x) < 1e9)) {  // beyond any time or weight RoVis makes; and NaN
    char* end = std::to_chars(p, p + 32, x).ptr;
    if (json && std::find_if(p, end, [](char c) { return c == '.' || c == 'e' || c == 'n' || c == 'i'; }) == end) *end++ = '.', *end++ = '0';
    return end;
  }
  const double scaled = x * 1e6;
  auto millionths = static_cast<long long>(scaled < 0.0 ? scaled - 0.5 : scaled + 0.5);
  if (millionths == 0) {
    *p++ = '0';
    if (json) *p++ = '.', *p++ = '0';
    return p;
  }
  if (millionths < 0) *p++ = '-', millionths = -millionths;
  const auto magnitude = static_cast<unsigned long long>(millionths);
  const auto whole = static_cast<std::uint32_t>(magnitude / 1'000'000u);
  const auto fraction = static_cast<std::uint32_t>(magnitude % 1'000'000u);
  auto pair = [](char* at, std::uint32_t two_digits) { std::memcpy(at, kDigitPairs + 2 * two_digits, 2); };
  // The whole part, up to five digits without a loop (a day of speech is 86,400 s).
  if (whole < 10) *p++ = static_cast<char>('0' + whole);
  else if (whole < 100) pair(p, whole), p += 2;
  else if (whole < 1000) *p = static_cast<char>('0' + whole / 100), pair(p + 1, whole % 100), p += 3;
  else if (whole < 10000) pair(p, whole / 100), pair(p + 2, whole % 100), p += 4;
  else if (whole < 100000) *p = static_cast<char>('0' + whole / 10000), pair(p + 1, whole / 100 % 100), pair(p + 3, whole % 100), p += 5;
  else p = std::to_chars(p, p + 16, whole).ptr;
  if (fraction == 0) {
    if (json) *p++ = '.', *p++ = '0';
    return p;
  }
  // Six digits, then the trailing zeros cut (the fraction is not 0: a digit stays).
  *p++ = '.';
  pair(p, fraction / 10000), pair(p + 2, fraction / 100 % 100), pair(p + 4, fraction % 100);
  char* end = p + 6;
  while (end[-1] == '0') --end;
  return end;
}

void append_number(std::string& out, double x, bool json = true) {
  char text[32];
  out.append(text, put_number(text, x, json));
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

template <std::size_t N>
char* put_text(char* p, const char (&text)[N]) {
  return std::copy_n(text, N - 1, p);
}

// A key as JSON, written whole into a buffer and appended once (keys are most of a document).
void append_json_key(std::string& out, const Key& k) {
  char text[256];
  char* p = put_text(text, "{\"time\":");
  p = put_number(p, k.time, true);
  p = put_text(p, ",\"value\":");
  p = put_number(p, k.value, true);
  p = put_text(p, ",\"left\":[");
  p = put_number(p, k.left_time, true);
  *p++ = ',';
  p = put_number(p, k.left_value, true);
  p = put_text(p, "],\"right\":[");
  p = put_number(p, k.right_time, true);
  *p++ = ',';
  p = put_number(p, k.right_value, true);
  p = put_text(p, "]}");
  out.append(text, p);
}

void append_csv_key(std::string& out, std::string_view channel, const Key& k) {
  out.append(channel);
  char text[256];
  char* p = text;
  for (const double x : {k.time, k.value, k.left_time, k.left_value, k.right_time, k.right_value}) {
    *p++ = ',';
    p = put_number(p, x, false);
  }
  *p++ = '\n';
  out.append(text, p);
}

}  // namespace

KeysDocument::KeysDocument(KeysFormat format, double fps) : format_(format), fps_(fps) {}

KeysDocument::Part KeysDocument::format_passage(KeysFormat format, const Tracks& t, const Utterance& u, const KeySet& keys, const TextPassage& where,
                                        std::size_t words_before) {
  Part part;
  part.duration = t.duration;
  part.word_count = u.words.size();
  for (const Channel& c : t.channels) part.channels.push_back({c.name, c.group, {}, {}, {}, 0});
  for (const ChannelKeys& ck : keys.channels) {
    if (ck.keys.empty()) continue;
    ChannelPart& c = part.channels.at(ck.channel);
    c.first = ck.keys.front(), c.last = ck.keys.back(), c.key_count = ck.keys.size();
    // The keys between the first and the last, each after its comma (JSON) or on its line (CSV).
    c.middle.reserve(ck.keys.size() * (format == KeysFormat::Csv ? 80 + c.name.size() : 100));
    for (std::size_t k = 1; k + 1 < ck.keys.size(); ++k) {
      if (format == KeysFormat::Csv) {
        append_csv_key(c.middle, c.name, ck.keys[k]);
      } else {
        c.middle.push_back(',');
        append_json_key(c.middle, ck.keys[k]);
      }
    }
  }
  if (format != KeysFormat::Json) return part;

  const std::size_t chars = where.char_begin;
  auto append = [](std::string& list, const std::string& item) {
    if (!list.empty()) list.push_back(',');
    list.append(item);
  };
  std::string item;
  for (const TimedWord& w : t.words) {
    item.assign("{\"text\":");
    append_string(item, w.text);
    append_times(item, w.start, w.end);
    append_span(item, w.span, chars);
    item.push_back('}');
    append(part.words, item);
  }
  for (const TimedSyllable& s : t.syllables) {
    item.assign("{\"text\":");
    append_string(item, s.text);
    append_times(item, s.start, s.end);
    item.append("\"word\":");
    append_whole(item, s.word + words_before);
    item.push_back(',');
    append_span(item, s.span, chars);
    item.push_back('}');
    append(part.syllables, item);
  }
  for (const TimedPhoneme& p : t.phonemes) {
    const Phoneme& ph = u.phonemes[p.phoneme];
    item.assign("{\"ipa\":");
    append_string(item, ph.ipa);
    append_times(item, p.start, p.end);
    append_span(item, ph.source, chars);
    item.append(",\"word\":");
    if (ph.phoneme_class == PhonemeClass::Pause) item.append("null");
    else append_whole(item, ph.word + words_before);
    item.push_back('}');
    append(part.phonemes, item);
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
    append(part.diagnostics, item);
  }
  return part;
}

void KeysDocument::emit(ChannelSpill& channel, const Key& key) {
  scratch_.clear();
  if (format_ == KeysFormat::Csv) {
    append_csv_key(scratch_, channel.name, key);
  } else {
    if (channel.count > 0) scratch_.push_back(',');
    append_json_key(scratch_, key);
  }
  channel.keys.append(scratch_);
  ++channel.count;
}

void KeysDocument::add(Part part) {
  if (channels_.empty())
    for (const ChannelPart& c : part.channels) channels_.push_back({c.name, c.group, Spill{}, false, {}, 0});
  if (channels_.size() != part.channels.size()) throw Error("every passage of a keys document must have the same channels");
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    ChannelSpill& channel = channels_[i];
    ChannelPart& c = part.channels[i];
    if (c.key_count == 0) continue;
    Key first = c.first;
    if (channel.held && channel.last.time == first.time) {
      // The previous passage's last key and this one's first are one key: the curve's value at
      // the cut, its left handle from before and its right handle from after.
      channel.last.right_time = first.right_time, channel.last.right_value = first.right_value;
      first = channel.last;
    } else if (channel.held) {
      emit(channel, channel.last);
    }
    channel.held = true;
    channel.last = first;
    if (c.key_count == 1) continue;
    emit(channel, first);
    channel.keys.take(std::move(c.middle));
    channel.count += c.key_count - 2;
    channel.last = c.last;
  }
  duration_ = std::max(duration_, part.duration);
  for (auto [list, items] : {std::pair{&words_, &part.words}, {&syllables_, &part.syllables}, {&phonemes_, &part.phonemes},
                             {&diagnostics_, &part.diagnostics}}) {
    if (items->empty()) continue;
    if (list->size() > 0) list->append(",");
    list->take(std::move(*items));
  }
  words_before_ += part.word_count;
}

void KeysDocument::add(const Tracks& t, const Utterance& u, const KeySet& keys, const TextPassage& where) {
  add(format_passage(format_, t, u, keys, where, words_before_));
}

void KeysDocument::write(const std::function<void(std::string_view)>& sink) {
  write(sink, [&](const Spill& s) { s.read([&](const char* data, std::size_t size) { sink(std::string_view(data, size)); }); });
}

void KeysDocument::write_to(int descriptor, const std::filesystem::path& path) {
  write([&](std::string_view text) { write_all(descriptor, text.data(), text.size(), path); },
        [&](const Spill& s) { s.copy_to(descriptor, path); });
}

void KeysDocument::write(const std::function<void(std::string_view)>& sink, const std::function<void(const Spill&)>& copy_spill) {
  for (ChannelSpill& c : channels_)
    if (c.held) {
      emit(c, c.last);
      c.held = false;
    }
  std::string out;
  auto flush = [&] {
    sink(out);
    out.clear();
  };
  auto copy = [&](const Spill& s) {
    flush();
    copy_spill(s);
  };

  if (format_ == KeysFormat::Csv) {
    out.append(tracks_csv_version_line(fps_)).append("channel,time,value,left_time,left_value,right_time,right_value\n");
    for (const ChannelSpill& c : channels_) copy(c.keys);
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
    copy(c.keys);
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
                           std::size_t passage_characters, unsigned threads) {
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
  // The engine's state runs from passage to passage, so passages are phonemized and animated
  // in turn here; their fits and text (most of the work) run on other threads, and join the
  // document in order. One passage per thread is in flight (with the one animated here, the
  // cores stay busy: more only took memory), so memory stays that of a few passages.
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t in_flight = threads > 1 ? threads : 0;
  std::deque<std::future<KeysDocument::Part>> pending;
  std::size_t words_before = 0;
  for (std::size_t i = 0; i < passages.size(); ++i) {
    Utterance u = utterance_of(passages[i]);
    PassageTracks passage;
    try {
      passage = animator.animate(u, i + 1 == passages.size());
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {  // a limit the text crosses here, such as the longest animation
      throw InputError(utf8, passages[i].byte_begin, e.what());
    }
    const std::size_t word_count = u.words.size();
    auto part = [format, tolerance, where = passages[i], words_before, u = std::move(u), p = std::move(passage)] {
      return KeysDocument::format_passage(format, p.tracks, u, fit_keys(p.tracks, tolerance, p.range), where, words_before);
    };
    words_before += word_count;
    if (in_flight == 0) {
      document.add(part());
      continue;
    }
    if (pending.size() >= in_flight) {
      document.add(pending.front().get());
      pending.pop_front();
    }
    pending.push_back(std::async(std::launch::async, std::move(part)));
  }
  for (; !pending.empty(); pending.pop_front()) document.add(pending.front().get());
  return document;
}

}  // namespace rovis
