#include <gtest/gtest.h>

#include "rovis/core/embedded_data.hpp"
#include "rovis/core/error.hpp"
#include "rovis/core/tsv.hpp"
#include "rovis/core/version.hpp"

namespace rovis {
namespace {

TEST(Locate, CountsLinesAndCharactersNotBytes) {
  // "ă" is two bytes: the column after it must still be 2, as an editor shows it.
  const std::string_view text = "ăb\nțara";
  const TextPosition b = locate(text, 2);
  EXPECT_EQ(b.line, 1u);
  EXPECT_EQ(b.column, 2u);
  const TextPosition a = locate(text, text.find("ara"));
  EXPECT_EQ(a.line, 2u);
  EXPECT_EQ(a.column, 2u);
}

TEST(InputError, NamesLineColumnAndShowsCaret) {
  const std::string text = "Bună ziua!\nAzi a <plouat";
  const InputError e(text, text.find('<'), "unclosed tag");
  EXPECT_EQ(e.where().line, 2u);
  EXPECT_EQ(e.where().column, 7u);
  EXPECT_EQ(e.snippet(), "  Azi a <plouat\n        ^");
  EXPECT_EQ(std::string(e.what()).rfind("2:7: unclosed tag\n", 0), 0u) << e.what();
}

TEST(InputError, PositionAtEndOfTextIsAfterTheLastCharacter) {
  const InputError e("mama", 4, "text ends inside a tag");
  EXPECT_EQ(e.where().column, 5u);
  EXPECT_EQ(e.snippet(), "  mama\n      ^");
}

TEST(DataError, NamesFileAndLine) {
  const DataError e("visemes.tsv", 12, "unknown class");
  EXPECT_STREQ(e.what(), "visemes.tsv:12: unknown class");
}

TEST(ParseTsv, SkipsCommentsAndBlankLinesAndKeepsLineNumbers) {
  const auto rows = parse_tsv("# header\n\na\tvowel\t# trailing comment\r\nb\tconsonant\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 3u);
  ASSERT_EQ(rows[0].fields.size(), 2u);
  EXPECT_EQ(rows[0].fields[1], "vowel");
  EXPECT_EQ(rows[1].line, 4u);
  EXPECT_EQ(rows[1].fields[0], "b");
}

TEST(EmbeddedData, EveryDataFileIsEmbeddedAndNonEmpty) {
  const auto names = embedded_file_names();
  ASSERT_FALSE(names.empty());
  for (auto name : names) {
    SCOPED_TRACE(std::string(name));
    const auto contents = embedded_file(name);
    ASSERT_TRUE(contents.has_value());
    EXPECT_FALSE(contents->empty());
  }
  EXPECT_FALSE(embedded_file("no-such-file.tsv").has_value());
  EXPECT_THROW(require_embedded_file("no-such-file.tsv"), DataError);
}

TEST(Version, IsSemanticVersionFromBlInfo) {
  const std::string v(version());
  EXPECT_EQ(std::count(v.begin(), v.end(), '.'), 2) << v;
}

}  // namespace
}  // namespace rovis
