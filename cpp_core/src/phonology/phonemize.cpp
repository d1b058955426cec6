// Words -> syllables -> phonemes. The recipe, per word (phonemize_word):
//   1. syllable rules mark forced breaks and forced nuclei (syllable_rules.tsv, written accents);
//   2. consonant units: ch gh before e/i, c g before e/i, x; the e/i after them is silent before
//      a o u (letters.tsv);
//   3. a final i after a consonant is non-syllabic [ʲ] when the word has another vowel, unless
//      the word is a verb's infinitive (verbs.tsv, hunspell_verbs.tsv) standing alone or after a
//      word of infinitive_markers.tsv;
//   4. each run of vowel letters splits into syllable nuclei with diphthongs.tsv;
//   5. consonants between nuclei split by DOOM's rules (consonant_groups.tsv);
//   6. phonemes are emitted with their classes, syllables and spans.
#include "rovis/phonology/phonemize.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"
#include "rovis/phonology/letter_classes.hpp"

namespace rovis {
namespace {

// ---------------------------------------------------------------------------------------------
// Tables

struct LetterSound {
  bool vowel = false;
  std::string_view ipa, semivowel, before_front;  // before_front: before e/i (c g, ch gh)
};

enum class Role : std::uint8_t { Nucleus, Semivowel };

struct Group {  // diphthongs.tsv
  std::u32string letters;
  std::array<Role, 3> roles{};
  bool falling = false;  // ends with a semivowel
  bool splits_before_consonant = false;
  bool only_when_marked = false;  // a group only where syllable_rules.tsv marks its semivowel
};

struct WordException {  // words.tsv
  std::vector<std::size_t> syllable_starts;           // letter index of each syllable
  std::vector<std::vector<std::string_view>> phonemes;  // per syllable
};

struct RuleToken {  // one position of a syllable_rules.tsv pattern
  enum class Kind : std::uint8_t { Letter, Consonant, Vowel, Obstruent, NotFrontGroup, Set, NotSet };
  Kind kind = Kind::Letter;
  char32_t letter = 0;
  std::u32string set;
  bool break_before = false, nucleus = false, semivowel = false;
};

struct SyllableRule {
  std::vector<RuleToken> tokens;
  bool at_start = false, at_end = false;
  std::size_t anchor = 0;  // position of the first literal letter, used to find candidates fast
};

class Tables {
 public:
  Tables() {
    load_letters();
    // Romanian letters all lie below U+0250: a flat index avoids hashing in the hot loop.
    for (const auto& [c, sound] : letters_)
      if (c < kFlat) flat_letters_[c] = &sound;
    load_groups();
    load_rules();
    load_consonant_groups();
    load_words();
    for (const auto& row : parse_tsv(require_embedded_file("infinitive_markers.tsv"))) {
      if (row.fields.size() != 1) throw DataError("infinitive_markers.tsv", row.line, "one word per line");
      const std::u32string marker = to_codes(row.fields[0]);
      if (marker.empty()) throw DataError("infinitive_markers.tsv", row.line, "empty word");
      if (marker[0] < kFlat) marker_first_[marker[0]] = true;
      longest_marker_ = std::max(longest_marker_, marker.size());
      infinitive_markers_.insert(marker);
    }
    load_verbs("verbs.tsv");
    load_verbs("hunspell_verbs.tsv");
    for (const auto& [word, e] : words_) {
      if (word[0] < kFlat) word_first_[word[0]] = true;
      longest_word_ = std::max(longest_word_, word.size());
    }
    for (const auto& [c, rules] : rules_by_letter_)
      if (c < kFlat) flat_rules_[c] = &rules;
    for (const auto& [c, groups] : groups_)
      if (c < kFlat) flat_groups_[c] = &groups;
  }

  const LetterSound* letter(char32_t c) const {
    if (c < kFlat) return flat_letters_[c];
    const auto found = letters_.find(c);
    return found == letters_.end() ? nullptr : &found->second;
  }
  bool is_vowel(char32_t c) const {
    const auto* l = letter(c);
    return l != nullptr && l->vowel;
  }
  std::string_view digraph_before_front(char32_t first) const {
    const auto found = digraphs_.find(first);
    return found == digraphs_.end() ? std::string_view{} : found->second;
  }
  const std::vector<Group>& groups_starting(char32_t c) const {
    static const std::vector<Group> none;
    if (c < kFlat) return flat_groups_[c] ? *flat_groups_[c] : none;
    const auto found = groups_.find(c);
    return found == groups_.end() ? none : found->second;
  }
  const std::vector<SyllableRule>& rules() const { return rules_; }
  // The rules whose first plain letter is `c`.
  // The rules anchored at the word's end whose last letter is `c`.
  const std::vector<std::size_t>* end_rules_with_letter(char32_t c) const {
    const auto found = end_rules_by_letter_.find(c);
    return found == end_rules_by_letter_.end() ? nullptr : &found->second;
  }
  const std::vector<std::size_t>* rules_with_letter(char32_t c) const {
    if (c < kFlat) return flat_rules_[c];
    const auto found = rules_by_letter_.find(c);
    return found == rules_by_letter_.end() ? nullptr : &found->second;
  }
  bool is_onset(char32_t a, char32_t b) const { return onsets_.count(std::u32string{a, b}) != 0; }
  // Where a consonant group splits, counted in letters from its start; 0 if no rule.
  std::size_t split_point(std::u32string_view cluster) const {
    for (const auto& [letters, at] : splits_)
      if (cluster.substr(0, letters.size()) == letters) return at;
    return 0;
  }
  // Interned strings for phonemes: every IPA string lives as long as the program.
  std::string_view intern(std::string_view s) {
    const auto found = interned_.find(std::string(s));
    if (found != interned_.end()) return *found;
    return *interned_.insert(std::string(s)).first;
  }
  // An infinitive in -i of verbs.tsv or hunspell_verbs.tsv: its final i is a vowel (găti, bănui).
  bool is_verb(std::u32string_view w) const {
    if (w.size() < 2 || w.back() != U'i') return false;
    return verbs_.count(std::u32string(w)) != 0;
  }
  bool is_infinitive_marker(std::u32string_view w) const {
    if (w.empty() || w.size() > longest_marker_ || (w[0] < kFlat && !marker_first_[w[0]])) return false;
    return infinitive_markers_.count(std::u32string(w)) != 0;
  }
  // Most words start with a letter no exception starts with: that test needs no allocation.
  const WordException* word_exception(std::u32string_view w) const {
    if (w.empty() || w.size() > longest_word_ || (w[0] < kFlat && !word_first_[w[0]])) return nullptr;
    const auto found = words_.find(std::u32string(w));
    return found == words_.end() ? nullptr : &found->second;
  }
  std::string_view palatalized(std::string_view ipa) const {
    const auto found = palatalized_.find(ipa);
    return found == palatalized_.end() ? ipa : found->second;
  }

 private:
  // letters.tsv is parsed once, by LetterClassTable (letter_classes.cpp); its sounds are interned here.
  void load_letters() {
    const LetterClassTable& table = LetterClassTable::romanian();
    for (const auto& [c, entry] : table.letters()) {
      LetterSound sound;
      sound.vowel = entry.letter_class == LetterClass::Vowel;
      sound.ipa = intern(entry.ipa);
      if (!entry.semivowel.empty()) sound.semivowel = intern(entry.semivowel);
      if (!entry.before_e_i.empty()) sound.before_front = intern(entry.before_e_i);
      if (!sound.vowel) palatalized_[sound.ipa] = intern(std::string(sound.ipa) + "ʲ");
      letters_[c] = sound;
    }
    for (const auto& [first, ipa] : table.digraphs()) {
      digraphs_[first] = intern(ipa);
      palatalized_[digraphs_[first]] = intern(ipa + "ʲ");
    }
    for (std::string_view s : {"tʃ", "dʒ", "k", "s", "ɡ", "z"}) palatalized_[intern(s)] = intern(std::string(s) + "ʲ");
  }

  void load_groups() {
    constexpr std::string_view file = "diphthongs.tsv";
    for (const auto& row : parse_tsv(require_embedded_file(file))) {
      if (row.fields.size() != 2 && row.fields.size() != 3) throw DataError(file, row.line, "expected: letters, pattern [, use]");
      if (row.fields.size() == 3 && row.fields[2] != "one" && row.fields[2] != "two" && row.fields[2] != "marked")
        throw DataError(file, row.line, "the third field is 'one', 'two' or 'marked'");
      Group g;
      g.letters = to_codes(row.fields[0]);
      const std::string_view pattern = row.fields[1];
      if (g.letters.size() < 2 || g.letters.size() > 3 || pattern.size() != g.letters.size())
        throw DataError(file, row.line, "a group has 2 or 3 vowels and one pattern letter each");
      int nuclei = 0;
      for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] == 'V') { g.roles[i] = Role::Nucleus; ++nuclei; }
        else if (pattern[i] == 'S') g.roles[i] = Role::Semivowel;
        else throw DataError(file, row.line, "pattern letters are V and S");
        if (!is_vowel(g.letters[i])) throw DataError(file, row.line, "groups are made of vowel letters");
      }
      if (nuclei != 1) throw DataError(file, row.line, "a group has exactly one nucleus V");
      g.falling = g.roles[pattern.size() - 1] == Role::Semivowel;
      g.splits_before_consonant = row.fields.size() == 3 && row.fields[2] == "two";
      g.only_when_marked = row.fields.size() == 3 && row.fields[2] == "marked";
      groups_[g.letters[0]].push_back(g);
    }
  }

  // A rule is one marked pattern, e.g. "Cí-e$": the letters to find, with the marks to apply.
  void load_rules() {
    constexpr std::string_view file = "syllable_rules.tsv";
    for (const auto& row : parse_tsv(require_embedded_file(file))) {
      if (row.fields.size() != 1) throw DataError(file, row.line, "expected one marked pattern per line");
      const std::u32string text = to_codes(row.fields[0]);
      SyllableRule rule;
      bool pending_break = false;
      for (std::size_t i = 0; i < text.size(); ++i) {
        const char32_t c = text[i];
        if (c == U'^' && i == 0) { rule.at_start = true; continue; }
        if (c == U'$' && i + 1 == text.size()) { rule.at_end = true; continue; }
        if (c == U'-') {
          if (rule.tokens.empty() || pending_break) throw DataError(file, row.line, "'-' must stand between two letters");
          pending_break = true;
          continue;
        }
        if (c == U'\u032F') {  // combining inverted breve below: i̯, this vowel is a semivowel
          if (rule.tokens.empty() || rule.tokens.back().kind != RuleToken::Kind::Letter)
            throw DataError(file, row.line, "the semivowel mark follows a letter");
          rule.tokens.back().semivowel = true;
          continue;
        }
        RuleToken token;
        token.break_before = pending_break;
        pending_break = false;
        if (c == U'[') {
          const std::size_t close = text.find(U']', i);
          if (close == std::u32string::npos) throw DataError(file, row.line, "'[' without ']'");
          std::u32string set = text.substr(i + 1, close - i - 1);
          token.kind = RuleToken::Kind::Set;
          if (!set.empty() && set[0] == U'^') { token.kind = RuleToken::Kind::NotSet; set.erase(0, 1); }
          if (set.empty()) throw DataError(file, row.line, "empty letter set");
          token.set = set;
          i = close;
        } else if (c == U'C') token.kind = RuleToken::Kind::Consonant;
        else if (c == U'V') token.kind = RuleToken::Kind::Vowel;
        else if (c == U'O') token.kind = RuleToken::Kind::Obstruent;
        else if (c == U'K') token.kind = RuleToken::Kind::NotFrontGroup;
        else {
          token.letter = c;
          switch (c) {  // an acute accent: this vowel is a nucleus
            case U'á': token.letter = U'a'; token.nucleus = true; break;
            case U'é': token.letter = U'e'; token.nucleus = true; break;
            case U'í': token.letter = U'i'; token.nucleus = true; break;
            case U'ó': token.letter = U'o'; token.nucleus = true; break;
            case U'ú': token.letter = U'u'; token.nucleus = true; break;
            default: break;
          }
          if (!letters_.count(token.letter)) throw DataError(file, row.line, "'" + to_utf8(std::u32string(1, c)) + "' is not a letter or a class");
        }
        rule.tokens.push_back(std::move(token));
      }
      if (rule.tokens.empty() || pending_break) throw DataError(file, row.line, "a pattern cannot be empty or end in '-'");
      const auto literal = std::find_if(rule.tokens.begin(), rule.tokens.end(),
                                        [](const RuleToken& t) { return t.kind == RuleToken::Kind::Letter; });
      if (literal == rule.tokens.end()) throw DataError(file, row.line, "a pattern needs at least one plain letter");
      rule.anchor = static_cast<std::size_t>(literal - rule.tokens.begin());
      // Rules anchored at the end are looked up by the word's last letter (when their last
      // position is a plain letter); the others by their first plain letter.
      if (rule.at_end && rule.tokens.back().kind == RuleToken::Kind::Letter)
        end_rules_by_letter_[rule.tokens.back().letter].push_back(rules_.size());
      else
        rules_by_letter_[literal->letter].push_back(rules_.size());
      rules_.push_back(std::move(rule));
    }
  }

  void load_words() {
    constexpr std::string_view file = "words.tsv";
    for (const auto& row : parse_tsv(require_embedded_file(file))) {
      if (row.fields.size() != 3) throw DataError(file, row.line, "expected: word, syllables, phonemes");
      const std::u32string word = to_codes(row.fields[0]);
      const std::u32string syllables = to_codes(row.fields[1]);
      WordException e;
      e.syllable_starts.push_back(0);
      std::u32string letters;
      for (char32_t c : syllables) {
        if (c == U'-') e.syllable_starts.push_back(letters.size());
        else letters.push_back(c);
      }
      if (letters != word) throw DataError(file, row.line, "the syllables must spell the word");
      e.phonemes.emplace_back();
      std::string_view rest = row.fields[2];
      while (!rest.empty()) {
        const std::size_t space = rest.find(' ');
        const std::string_view segment = rest.substr(0, space);
        if (segment == "-") e.phonemes.emplace_back();
        else if (!segment.empty()) e.phonemes.back().push_back(intern(segment));
        rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
      }
      if (e.phonemes.size() != e.syllable_starts.size()) throw DataError(file, row.line, "one group of phonemes per syllable");
      words_[word] = std::move(e);
    }
  }

  // One infinitive per line, ending in i: the project's verbs.tsv and the list the build derives
  // from hunspell-ro (cmake/hunspell_verbs.py).
  void load_verbs(std::string_view file) {
    for (const auto& row : parse_tsv(require_embedded_file(file))) {
      if (row.fields.size() != 1) throw DataError(file, row.line, "one verb per line");
      std::u32string verb = to_codes(row.fields[0]);
      if (verb.size() < 2 || verb.back() != U'i') throw DataError(file, row.line, "an infinitive in -i");
      for (char32_t c : verb)
        if (letter(c) == nullptr) throw DataError(file, row.line, "'" + std::string(row.fields[0]) + "' has a letter that is not Romanian");
      verbs_.insert(std::move(verb));
    }
  }

  void load_consonant_groups() {
    constexpr std::string_view file = "consonant_groups.tsv";
    for (const auto& row : parse_tsv(require_embedded_file(file))) {
      if (row.fields[0] == "onset" && row.fields.size() == 2) {
        const auto letters = to_codes(row.fields[1]);
        if (letters.size() != 2) throw DataError(file, row.line, "an onset is two consonants");
        onsets_.insert(letters);
      } else if (row.fields[0] == "split" && row.fields.size() == 3) {
        const auto letters = to_codes(row.fields[1]);
        const auto marked = to_codes(row.fields[2]);
        const auto dash = marked.find(U'-');
        if (dash == std::u32string::npos || marked.substr(0, dash) + marked.substr(dash + 1) != letters)
          throw DataError(file, row.line, "split must repeat the letters with one '-'");
        splits_.emplace_back(letters, dash);
      } else {
        throw DataError(file, row.line, "expected 'onset LETTERS' or 'split LETTERS SPLIT'");
      }
    }
    std::sort(splits_.begin(), splits_.end(), [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  }

  static constexpr char32_t kFlat = 0x250;
  std::unordered_map<char32_t, LetterSound> letters_;
  std::array<const LetterSound*, kFlat> flat_letters_{};
  std::array<const std::vector<std::size_t>*, kFlat> flat_rules_{};
  std::array<const std::vector<Group>*, kFlat> flat_groups_{};
  std::unordered_map<char32_t, std::string_view> digraphs_;
  std::unordered_map<char32_t, std::vector<Group>> groups_;
  std::vector<SyllableRule> rules_;
  std::unordered_map<char32_t, std::vector<std::size_t>> rules_by_letter_;
  std::unordered_map<char32_t, std::vector<std::size_t>> end_rules_by_letter_;
  std::unordered_set<std::u32string> onsets_;
  std::vector<std::pair<std::u32string, std::size_t>> splits_;
  std::unordered_set<std::string> interned_;
  std::unordered_map<std::u32string, WordException> words_;
  std::unordered_set<std::u32string> infinitive_markers_;
  std::unordered_set<std::u32string> verbs_;
  std::array<bool, kFlat> word_first_{}, marker_first_{};
  std::size_t longest_word_ = 0, longest_marker_ = 0;
  std::unordered_map<std::string_view, std::string_view> palatalized_;
};

Tables& tables() {
  static Tables t;
  return t;
}

// ---------------------------------------------------------------------------------------------
// One word

constexpr std::uint8_t kBreakBefore = 1;  // a syllable must start at this letter
constexpr std::uint8_t kNucleus = 2;      // this vowel must be a syllable's nucleus
constexpr std::uint8_t kSilent = 4;       // spelling mark: the e/i of ce ci ge gi... before a o u
constexpr std::uint8_t kSemivowel = 8;    // this vowel is a semivowel
constexpr std::uint8_t kFinalI = 16;      // the non-syllabic final i: palatalizes its consonant
constexpr std::uint8_t kForcedSemivowel = 32;  // a rule says this vowel is a semivowel

struct Unit {  // a consonant (one or two letters) or a vowel letter
  std::uint32_t begin = 0, end = 0;  // letters of the word
  bool vowel = false;
  std::string_view ipa, ipa2;        // consonants; ipa2 for x = k s / ɡ z
  bool front_group = false;          // c g ch gh read before e/i: tʃ dʒ c ɟ
};

class WordPhonemizer {
 public:
  explicit WordPhonemizer(Tables& t) : t_(t) {}

  // `after_a`: the previous word marks an infinitive (a citi, voi vorbi; infinitive_markers.tsv).
  // `lone`: the word is the whole text, where a verb of the lexicon is read as its infinitive.
  void run(Utterance& u, std::uint32_t word_index, std::u32string_view w, const std::uint8_t* flags,
           const Span* spans, std::uint32_t letters_offset, bool after_a, bool lone) {
    after_infinitive_particle_ = after_a;
    if (const WordException* e = t_.word_exception(w)) {
      emit_exception(u, word_index, *e, spans, letters_offset, static_cast<std::uint32_t>(w.size()));
      return;
    }
    n_ = w.size();
    // y behaves as i in every group and rule (yoga = io-ga); only the final-i rule tells them
    // apart (hobby keeps its vowel).
    canonical_.assign(w.begin(), w.end());
    std::replace(canonical_.begin(), canonical_.end(), U'y', U'i');
    w_ = canonical_;
    original_last_ = n_ > 0 ? w[n_ - 1] : U'\0';
    flags_ = flags;
    marks_.assign(n_, 0);
    vowel_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      vowel_[i] = t_.is_vowel(w[i]);
      if (flags[i] & kLetterAccented) marks_[i] |= kNucleus;
    }
    mark_infinitive(lone);
    apply_rules();
    build_units();
    mark_final_i();
    find_nuclei();
    split_syllables();
    emit(u, word_index, spans, letters_offset);
  }

 private:
  bool consonant_at(std::size_t i) const { return i < n_ && !vowel_[i]; }

  bool matches(const RuleToken& token, std::size_t i) const {
    const char32_t c = w_[i];
    switch (token.kind) {
      case RuleToken::Kind::Letter: return c == token.letter;
      case RuleToken::Kind::Consonant: return !vowel_[i];
      case RuleToken::Kind::Vowel: return vowel_[i];
      case RuleToken::Kind::Obstruent: return is_obstruent(c);
      case RuleToken::Kind::NotFrontGroup: return !vowel_[i] && c != U'c' && c != U'g' && c != U'h';
      case RuleToken::Kind::Set: return token.set.find(c) != std::u32string::npos;
      case RuleToken::Kind::NotSet: return token.set.find(c) == std::u32string::npos;
    }
    return false;
  }

  // Each letter of the word looks up the rules that have it as their first plain letter; the
  // word's last letter looks up the rules anchored at the end.
  void apply_rules() {
    for (std::size_t j = 0; j < n_; ++j)
      if (const auto* candidates = t_.rules_with_letter(w_[j]))
        for (std::size_t r : *candidates) try_rule(t_.rules()[r], j, t_.rules()[r].anchor);
    if (n_ > 0)
      if (const auto* candidates = t_.end_rules_with_letter(w_[n_ - 1]))
        for (std::size_t r : *candidates) try_rule(t_.rules()[r], n_ - 1, t_.rules()[r].tokens.size() - 1);
    // A forced e̯ or o̯ leans on the vowel after it (prea-plin against the prefix rule pre-a):
    // the more specific rule wins over a break another rule put before that vowel.
    for (std::size_t j = 0; j + 1 < n_; ++j)
      if ((marks_[j] & kForcedSemivowel) && (w_[j] == U'e' || w_[j] == U'o') && vowel_[j + 1])
        marks_[j + 1] &= static_cast<std::uint8_t>(~kBreakBefore);
  }

  // Tries `rule` with its token number `offset` at letter `at`.
  void try_rule(const SyllableRule& rule, std::size_t at, std::size_t offset) {
    const std::size_t m = rule.tokens.size();
    if (at < offset || at - offset + m > n_) return;
    const std::size_t start = at - offset;
    if ((rule.at_start && start != 0) || (rule.at_end && start + m != n_)) return;
    for (std::size_t k = 0; k < m; ++k)
      if (!matches(rule.tokens[k], start + k) || (k > 0 && (flags_[start + k] & kLetterAfterHyphen))) return;
    for (std::size_t k = 0; k < m; ++k) {
      if (rule.tokens[k].break_before) marks_[start + k] |= kBreakBefore;
      if (rule.tokens[k].nucleus) marks_[start + k] |= kNucleus;
      if (rule.tokens[k].semivowel) marks_[start + k] |= kForcedSemivowel;
    }
  }

  // b c d f g h p t v: the consonants that start a syllable together with l or r.
  static bool is_obstruent(char32_t c) { return std::u32string_view(U"bcdfghptv").find(c) != std::u32string_view::npos; }

  static bool front(char32_t c) { return c == U'e' || c == U'i'; }
  static bool back_or_open(char32_t c) { return c == U'a' || c == U'o' || c == U'u' || c == U'ă' || c == U'â' || c == U'î'; }

  void build_units() {
    units_.clear();
    for (std::size_t i = 0; i < n_;) {
      const char32_t c = w_[i];
      const LetterSound* sound = t_.letter(c);
      if (sound == nullptr) {  // not a letter RoVis knows (a symbol inside a word): skip it
        ++i;
        continue;
      }
      if (sound->vowel) {
        units_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1), true, {}, {}, false});
        ++i;
        continue;
      }
      Unit unit{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i + 1), false, sound->ipa, {}, false};
      std::size_t front_vowel = n_;  // the e/i that makes a ce/ci/che/chi group
      bool digraph_unit = false;
      if (const auto digraph = t_.digraph_before_front(c); !digraph.empty() && i + 2 < n_ && w_[i + 1] == U'h' && front(w_[i + 2])) {
        unit.end = static_cast<std::uint32_t>(i + 2);
        unit.ipa = digraph;
        front_vowel = i + 2;
        digraph_unit = true;
      } else if (!sound->before_front.empty() && i + 1 < n_ && front(w_[i + 1])) {
        unit.ipa = sound->before_front;
        front_vowel = i + 1;
      } else if (c == U'x') {
        // ɡz in initial ex + vowel (examen, exact, exista), ks elsewhere (taxi, expert).
        const bool voiced = i == 1 && w_[0] == U'e' && i + 1 < n_ && vowel_[i + 1];
        unit.ipa = t_.intern(voiced ? "ɡ" : "k");
        unit.ipa2 = t_.intern(voiced ? "z" : "s");
      }
      // cioc, ciudat, giulgiu: before a o u the i of ci gi only marks the consonant and is not
      // spoken (the paper's ciob [tʃob]), except in a final -iu (abagiu [dʒiw]). The i of chi ghi
      // is spoken: [j] in a diphthong (chiar, ghiont, maghiar), a vowel in hiatus (chi-ot,
      // schi-or; syllable_rules.tsv). The e of cea, gea, chea is kept as the semivowel e̯ of the
      // diphthong ea, as WikiPron has it (ceapă [tʃe̯apə]).
      if (!digraph_unit && front_vowel + 1 < n_ && w_[front_vowel] == U'i' && back_or_open(w_[front_vowel + 1]) &&
          !(marks_[front_vowel] & kNucleus) && !(marks_[front_vowel + 1] & kBreakBefore) &&
          !(front_vowel + 2 == n_ && w_[front_vowel + 1] == U'u'))
        marks_[front_vowel] |= kSilent;
      unit.front_group = front_vowel < n_;
      units_.push_back(unit);
      i = unit.end;
    }
  }

  // A verb of the lexicon ends in a full, stressed i: after a vowel in any text (bă-nu-i, zgâl-ță-i:
  // these spellings are never plurals), after a consonant when the word stands alone (găti,
  // urmări: a teacher who types one word means the infinitive; in running text the same spelling
  // is often a plural, and the words before it decide: a găti, voi găti).
  void mark_infinitive(bool lone) {
    if (n_ < 2 || !t_.is_verb(w_.substr(0, n_)) || original_last_ != U'i') return;
    if (vowel_[n_ - 2] || lone || after_infinitive_particle_) marks_[n_ - 1] |= kNucleus;
  }

  // lupi, plopi, ochi, faci: a single final i after a consonant is [ʲ], unless it is the word's
  // only vowel (zi, și) or a rule or accent makes it a nucleus.
  void mark_final_i() {
    if (n_ < 2 || original_last_ != U'i' || !consonant_at(n_ - 2) || (marks_[n_ - 1] & kNucleus)) return;
    if (after_infinitive_particle_) return;  // a citi, a vorbi: the infinitive's i is a vowel
    for (std::size_t i = 0; i + 1 < n_; ++i)
      if (vowel_[i] && !(marks_[i] & kSilent)) {
        marks_[n_ - 1] |= kFinalI;
        return;
      }
  }

  bool speaks_vowel(std::size_t i) const { return vowel_[i] && !(marks_[i] & (kSilent | kFinalI)); }

  // Splits every run of spoken vowels into nuclei and semivowels (diphthongs.tsv).
  void find_nuclei() {
    nuclei_.clear();
    std::size_t i = 0;
    while (i < n_) {
      if (!speaks_vowel(i)) { ++i; continue; }
      // A run: spoken vowels with only silent letters between them (c-e-a: "ea" after ce is "a").
      run_.clear();
      std::size_t j = i;
      while (j < n_ && (speaks_vowel(j) || (vowel_[j] && (marks_[j] & kSilent)))) {
        if (speaks_vowel(j)) {
          if (!run_.empty() && (marks_[j] & kBreakBefore)) break;
          run_.push_back(j);
        }
        ++j;
      }
      split_run();
      i = run_.back() + 1;
    }
  }

  struct Cost {
    std::uint32_t overridden = 0;  // forced semivowels read as nuclei: only when no group takes them
    std::uint32_t syllables = 0, lone_weak = 0, falling = 0;
    bool operator<(const Cost& o) const {
      return std::tie(overridden, syllables, lone_weak, falling) < std::tie(o.overridden, o.syllables, o.lone_weak, o.falling);
    }
  };

  void split_run() {
    const std::size_t m = run_.size();
    const bool after_consonant = run_[0] > 0 && !vowel_[run_[0] - 1];
    run_after_front_group_ = run_[0] == front_group_vowel();
    run_in_first_syllable_ = !spoken_vowel_before(run_[0]);
    constexpr Cost kNone{~0u, ~0u, 0, 0};
    best_.assign(m + 1, kNone);
    choice_.assign(m + 1, {});
    best_[0] = {};
    for (std::size_t p = 0; p < m; ++p) {
      if (best_[p].syllables == kNone.syllables) continue;
      // A single vowel as a nucleus. A lone i or u right after another vowel is a poor nucleus.
      const char32_t c = w_[run_[p]];
      Cost single = best_[p];
      ++single.syllables;
      if (p > 0 && (c == U'i' || c == U'u') && !(marks_[run_[p]] & kNucleus)) ++single.lone_weak;
      if (marks_[run_[p]] & kForcedSemivowel) ++single.overridden;  // a rule no group can satisfy
      relax(p, 1, single, nullptr);
      for (const Group& g : t_.groups_starting(c)) {
        const std::size_t len = g.letters.size();
        if (p + len > m || !fits(g, p)) continue;
        if (g.only_when_marked && !forces_semivowel(g, p)) continue;
        if (g.letters == U"iu" && !(marks_[run_[p]] & kForcedSemivowel) && falling_iu(p, after_consonant) != g.falling) continue;
        if (p == 0 && after_consonant && !hiatus_allowed_after_consonant(g)) continue;
        if (g.splits_before_consonant && consonant_at(run_[p + len - 1] + 1) && !forces_semivowel(g, p)) continue;
        Cost cost = best_[p];
        ++cost.syllables;
        cost.falling += g.falling;
        relax(p, len, cost, &g);
      }
    }
    // Walk back through the choices and record nuclei and semivowels.
    std::size_t end = m;
    std::size_t first_nucleus = nuclei_.size();
    while (end > 0) {
      const auto [start, group] = choice_[end];
      std::size_t nucleus = run_[start];
      for (std::size_t k = start; k < end; ++k) {
        const bool semivowel = group != nullptr && group->roles[k - start] == Role::Semivowel;
        if (semivowel) marks_[run_[k]] |= kSemivowel;
        else nucleus = run_[k];
      }
      nuclei_.push_back({run_[start], run_[end - 1], nucleus});
      end = start;
    }
    std::reverse(nuclei_.begin() + static_cast<std::ptrdiff_t>(first_nucleus), nuclei_.end());
  }

  // iu is rising at a word's start or after a vowel (iute, aiurea), falling after a consonant
  // (fiu, studiu's -iu aside: syllable_rules.tsv); after ch gh it is rising inside the word
  // (o-chiul, chiu-ve-tă: the i of chi is [j]) and falling at its end (chiu, un-chiu).
  bool falling_iu(std::size_t p, bool after_consonant) const {
    if (p != 0 || !after_consonant) return false;
    if (run_after_front_group_ && run_[0] + 2 < n_) return false;
    return true;
  }

  // After a consonant, Romanian keeps i + vowel as a diphthong mostly in a word's first
  // syllable (piatră, fier, viață); later in the word it is hiatus (a-bre-vi-at, a-me-li-o-rat,
  // ac-ți-o-na). u + a is hiatus after any consonant (ac-tu-al, nu-an-ță).
  bool hiatus_allowed_after_consonant(const Group& g) const {
    if (marks_[run_[0]] & kForcedSemivowel) return true;  // a rule asked for this diphthong
    // The e/i of ce ci ge gi always leans on its vowel: ni-cio-da-tă, pi-cior, a-ceas-ta.
    if (run_after_front_group_) return true;
    const bool first_syllable = run_in_first_syllable_;
    const char32_t first = g.letters[0];
    if (first == U'i' && g.roles[0] == Role::Semivowel) return first_syllable;
    if (first == U'u' && g.roles[0] == Role::Semivowel) return run_[0] > 0 && w_[run_[0] - 1] == U'q';  // qua = kwa
    return true;
  }

  // The e or i right after c/g/ch/gh in the run being split, if there is one.
  std::size_t front_group_vowel() const {
    for (const Unit& unit : units_)
      if (unit.front_group && unit.end == run_[0]) return unit.end;
    return n_;
  }

  bool spoken_vowel_before(std::size_t letter) const {
    for (std::size_t i = 0; i < letter; ++i)
      if (speaks_vowel(i)) return true;
    return false;
  }

  bool forces_semivowel(const Group& g, std::size_t p) const {
    for (std::size_t k = 0; k < g.letters.size(); ++k)
      if (marks_[run_[p + k]] & kForcedSemivowel) return true;
    return false;
  }

  bool fits(const Group& g, std::size_t p) const {
    for (std::size_t k = 0; k < g.letters.size(); ++k) {
      const std::size_t letter = run_[p + k];
      if (w_[letter] != g.letters[k]) return false;
      if (k > 0 && (marks_[letter] & kBreakBefore)) return false;
      if (g.roles[k] == Role::Semivowel && (marks_[letter] & kNucleus)) return false;
      if (g.roles[k] == Role::Nucleus && (marks_[letter] & kForcedSemivowel)) return false;
    }
    return true;
  }

  void relax(std::size_t p, std::size_t len, const Cost& cost, const Group* g) {
    if (cost < best_[p + len]) {
      best_[p + len] = cost;
      choice_[p + len] = {p, g};
    }
  }

  // Decides where each syllable starts: the consonant units between two nuclei split by DOOM.
  void split_syllables() {
    starts_.clear();
    if (nuclei_.empty()) {  // hm, pst: one syllable without a vowel
      starts_.push_back(0);
      return;
    }
    starts_.push_back(0);
    for (std::size_t k = 1; k < nuclei_.size(); ++k) {
      const std::size_t left = nuclei_[k - 1].last + 1;  // first letter after the previous nucleus group
      const std::size_t right = nuclei_[k].first;        // first letter of this group
      starts_.push_back(syllable_start(left, right));
    }
  }

  std::size_t syllable_start(std::size_t left, std::size_t right) const {
    for (std::size_t i = left; i <= right; ++i)
      if ((marks_[i] & kBreakBefore) && i < n_ && !(marks_[i] & kSilent)) return i;
    // The consonant units between the nuclei.
    cluster_.clear();
    for (const Unit& unit : units_)
      if (!unit.vowel && unit.begin >= left && unit.end <= right) cluster_.push_back(&unit);
    if (cluster_.empty()) return right;
    if (cluster_.size() == 1) return cluster_[0]->begin;
    auto single_letter = [&](const Unit* u) { return u->end - u->begin == 1 ? w_[u->begin] : U'\0'; };
    if (cluster_.size() == 2) {
      const char32_t a = single_letter(cluster_[0]), b = single_letter(cluster_[1]);
      const bool onset = (a != U'\0' && b != U'\0' && t_.is_onset(a, b)) ||
                         (a == U'\0' && (b == U'l' || b == U'r'));  // ch/gh + l r: ghl? rare, keep together
      return onset ? cluster_[0]->begin : cluster_[1]->begin;
    }
    std::u32string letters;
    for (const Unit* u : cluster_) letters.append(w_.substr(u->begin, u->end - u->begin));
    if (const std::size_t at = t_.split_point(letters); at > 0) {
      std::size_t count = 0;
      for (const Unit* u : cluster_) {
        if (count >= at) return u->begin;
        count += u->end - u->begin;
      }
    }
    return cluster_[1]->begin;  // as-pru, ab-stract, in-stru-ment
  }

  void emit(Utterance& u, std::uint32_t word_index, const Span* spans, std::uint32_t letters_offset) {
    const auto first_syllable = static_cast<std::uint32_t>(u.syllables.size());
    for (std::size_t k = 0; k < starts_.size(); ++k) {
      Syllable s;
      s.word = word_index;
      s.letters_begin = letters_offset + static_cast<std::uint32_t>(starts_[k]);
      s.letters_end = letters_offset + static_cast<std::uint32_t>(k + 1 < starts_.size() ? starts_[k + 1] : n_);
      for (std::uint32_t i = s.letters_begin; i < s.letters_end; ++i)
        s.stressed = s.stressed || (u.script.letter_flags[i] & kLetterAccented);
      u.syllables.push_back(s);
    }
    auto syllable_of = [&](std::size_t letter) {
      const auto it = std::upper_bound(starts_.begin(), starts_.end(), letter);
      return first_syllable + static_cast<std::uint32_t>(it - starts_.begin() - 1);
    };
    auto push = [&](std::string_view ipa, PhonemeClass cls, std::size_t begin, std::size_t end) {
      Phoneme p;
      p.ipa = ipa;
      p.phoneme_class = cls;
      p.word = word_index;
      p.syllable = syllable_of(begin);
      p.source = {spans[begin].begin, spans[end - 1].end};
      p.stressed = u.syllables[p.syllable].stressed && u.syllables[p.syllable].letters_begin == letters_offset + begin;
      u.phonemes.push_back(p);
    };
    for (std::size_t k = 0; k < units_.size(); ++k) {
      const Unit& unit = units_[k];
      if (unit.vowel) {
        const std::uint8_t m = marks_[unit.begin];
        if (m & (kSilent | kFinalI)) continue;
        const LetterSound* sound = t_.letter(w_[unit.begin]);
        const bool semivowel = (m & kSemivowel) && !sound->semivowel.empty();
        push(semivowel ? sound->semivowel : sound->ipa, semivowel ? PhonemeClass::Semivowel : PhonemeClass::Vowel,
             unit.begin, unit.end);
        continue;
      }
      // The consonant before a non-syllabic final i (or before its silent-free i in ochi) is palatalized.
      const bool palatal = unit.end + 1 == n_ && (marks_[n_ - 1] & kFinalI);
      const std::size_t end = palatal ? n_ : unit.end;
      // A doubled consonant letter is one sound (watt, hobby, andorran), but nn is two (înnoi).
      if (k > 0 && !units_[k - 1].vowel && units_[k - 1].ipa2.empty() && unit.ipa2.empty() &&
          unit.ipa == units_[k - 1].ipa && w_[unit.begin] != U'n' && !palatal) {
        u.phonemes.back().source.end = spans[unit.end - 1].end;
        continue;
      }
      if (unit.ipa2.empty()) {
        push(palatal ? t_.palatalized(unit.ipa) : unit.ipa, PhonemeClass::Consonant, unit.begin, end);
      } else {
        push(unit.ipa, PhonemeClass::Consonant, unit.begin, unit.end);
        push(palatal ? t_.palatalized(unit.ipa2) : unit.ipa2, PhonemeClass::Consonant, unit.begin, end);
      }
    }
  }

  void emit_exception(Utterance& u, std::uint32_t word_index, const WordException& e, const Span* spans,
                      std::uint32_t letters_offset, std::uint32_t n) {
    for (std::size_t k = 0; k < e.syllable_starts.size(); ++k) {
      Syllable s;
      s.word = word_index;
      s.letters_begin = letters_offset + static_cast<std::uint32_t>(e.syllable_starts[k]);
      s.letters_end = letters_offset + (k + 1 < e.syllable_starts.size() ? static_cast<std::uint32_t>(e.syllable_starts[k + 1]) : n);
      const auto syllable = static_cast<std::uint32_t>(u.syllables.size());
      u.syllables.push_back(s);
      for (std::string_view ipa : e.phonemes[k]) {
        Phoneme p;
        p.ipa = ipa;
        p.phoneme_class = class_of(ipa);
        p.word = word_index;
        p.syllable = syllable;
        p.source = {spans[s.letters_begin - letters_offset].begin, spans[s.letters_end - 1 - letters_offset].end};
        u.phonemes.push_back(p);
      }
    }
  }

  static PhonemeClass class_of(std::string_view ipa) {
    if (ipa == "j" || ipa == "w" || ipa == "e̯" || ipa == "o̯") return PhonemeClass::Semivowel;
    static constexpr std::string_view kVowels[] = {"a", "e", "i", "o", "u", "ə", "ɨ"};
    for (std::string_view v : kVowels)
      if (ipa == v) return PhonemeClass::Vowel;
    return PhonemeClass::Consonant;
  }

  struct NucleusGroup {
    std::size_t first, last, nucleus;  // letters
  };

  Tables& t_;
  std::u32string canonical_;
  std::u32string_view w_;
  char32_t original_last_ = 0;
  bool after_infinitive_particle_ = false;
  bool run_after_front_group_ = false, run_in_first_syllable_ = false;  // of the run being split
  const std::uint8_t* flags_ = nullptr;
  std::size_t n_ = 0;
  std::vector<std::uint8_t> marks_;
  std::vector<bool> vowel_;
  std::vector<Unit> units_;
  std::vector<std::size_t> run_;
  std::vector<Cost> best_;
  std::vector<std::pair<std::size_t, const Group*>> choice_;
  std::vector<NucleusGroup> nuclei_;
  std::vector<std::size_t> starts_;
  mutable std::vector<const Unit*> cluster_;
};

}  // namespace

std::string_view to_string(PhonemeClass c) noexcept {
  switch (c) {
    case PhonemeClass::Vowel: return "vowel";
    case PhonemeClass::Semivowel: return "semivowel";
    case PhonemeClass::Consonant: return "consonant";
    case PhonemeClass::Pause: return "pause";
  }
  return "consonant";
}

Utterance phonemize(const NormalizedText& text) {
  Utterance u;
  u.script = parse_script(text);
  Tables& t = tables();
  WordPhonemizer word_phonemizer(t);
  const std::string_view pause_ipa = t.intern("_");
  u.phonemes.reserve(u.script.letters.size() + u.script.tokens.size());
  u.syllables.reserve(u.script.letters.size() / 2 + 1);
  // A text of one word (a word list, a lesson's single word) reads a verb as its infinitive.
  std::size_t word_tokens = 0;
  for (const Token& token : u.script.tokens)
    word_tokens += token.kind == TokenKind::Word && token.letters_end > token.letters_begin;
  const bool lone = word_tokens == 1;
  for (std::uint32_t k = 0; k < u.script.tokens.size(); ++k) {
    const Token& token = u.script.tokens[k];
    if (token.kind == TokenKind::Pause) {
      Phoneme p;
      p.ipa = pause_ipa;
      p.phoneme_class = PhonemeClass::Pause;
      p.word = static_cast<std::uint32_t>(u.words.size());
      p.syllable = static_cast<std::uint32_t>(u.syllables.size());
      p.source = token.source;
      p.pause_seconds = token.value;
      p.cue = token.cue;
      u.phonemes.push_back(p);
      continue;
    }
    if (token.kind != TokenKind::Word || token.letters_end == token.letters_begin) continue;
    Word w;
    w.token = k;
    w.source = token.source;
    w.syllables_begin = static_cast<std::uint32_t>(u.syllables.size());
    w.phonemes_begin = static_cast<std::uint32_t>(u.phonemes.size());
    const auto index = static_cast<std::uint32_t>(u.words.size());
    const bool after_a = !u.words.empty() && u.words.back().token + 1 == k &&
                         t.is_infinitive_marker(u.script.word(u.script.tokens[u.words.back().token]));
    word_phonemizer.run(u, index, u.script.word(token), u.script.letter_flags.data() + token.letters_begin,
                        u.script.letter_spans.data() + token.letters_begin, token.letters_begin, after_a, lone);
    w.syllables_end = static_cast<std::uint32_t>(u.syllables.size());
    w.phonemes_end = static_cast<std::uint32_t>(u.phonemes.size());
    u.words.push_back(w);
  }
  return u;
}

Utterance phonemize(std::string_view utf8) { return phonemize(normalize_text(utf8)); }

void append_syllables_text(std::string& out, const Utterance& u, const Word& w) {
  for (std::uint32_t s = w.syllables_begin; s < w.syllables_end; ++s) {
    if (s > w.syllables_begin) out += '-';
    append_utf8(out, u.syllable_letters(u.syllables[s]));
  }
}

void append_ipa_text(std::string& out, const Utterance& u, const Word& w) {
  for (std::uint32_t p = w.phonemes_begin; p < w.phonemes_end; ++p) {
    if (p > w.phonemes_begin) out += ' ';
    out += u.phonemes[p].ipa;
  }
}

std::string syllables_text(const Utterance& u, const Word& w) {
  std::string out;
  append_syllables_text(out, u, w);
  return out;
}

std::string ipa_text(const Utterance& u, const Word& w) {
  std::string out;
  append_ipa_text(out, u, w);
  return out;
}

}  // namespace rovis
