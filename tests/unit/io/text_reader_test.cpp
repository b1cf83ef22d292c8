// The private tokenizer every line-based reader uses (lib/io/src/text_reader.hpp).
#include "text_reader.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <string>
#include <utility>
#include <vector>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"
#include "yaml_util.hpp"

namespace headway::io::internal {
namespace {

using testing::TempDir;
using testing::WriteText;

std::vector<std::vector<std::string>> Tokens(const TextFile& file) {
  std::vector<std::vector<std::string>> out;
  for (const auto& line : file) out.emplace_back(line.tokens.begin(), line.tokens.end());
  return out;
}

void WriteGzip(const std::filesystem::path& file, const std::string& text) {
  gzFile gz = gzopen(file.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
}

const std::string kText =
    "# header\n\nA 1,2\t3\r\n   # indented comment\n  B  x  \nC";  // no final newline

TEST(TextReader, SplitsOnSpacesTabsCommasAndDropsCommentsAndBlankLines) {
  TempDir dir;
  WriteText(dir / "t.txt", kText);
  const TextFile file = ReadTokenizedLines(dir / "t.txt");
  ASSERT_EQ(file.size(), 3u);
  EXPECT_EQ(Tokens(file),
            (std::vector<std::vector<std::string>>{{"A", "1", "2", "3"}, {"B", "x"}, {"C"}}));
  // Line numbers count every line of the file, 1-based.
  EXPECT_EQ(file[0].number, 3u);
  EXPECT_EQ(file[1].number, 5u);
  EXPECT_EQ(file[2].number, 6u);
  EXPECT_EQ(ReadFirstTokens(dir / "t.txt"), (std::vector<std::string>{"A", "B", "C"}));
}

TEST(TextReader, GzipGivesTheSameLines) {
  TempDir dir;
  WriteText(dir / "t.txt", kText);
  WriteGzip(dir / "t.txt.gz", kText);
  const TextFile plain = ReadTokenizedLines(dir / "t.txt");
  const TextFile gz = ReadTokenizedLines(dir / "t.txt.gz");
  EXPECT_EQ(Tokens(plain), Tokens(gz));
  ASSERT_EQ(plain.size(), gz.size());
  for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(plain[i].number, gz[i].number);
}

TEST(TextReader, TokensStayValidWhenTheFileIsMoved) {
  TempDir dir;
  WriteText(dir / "t.txt", "ab c\n");  // short enough for a string's inline buffer
  TextFile file = ReadTokenizedLines(dir / "t.txt");
  const TextFile moved = std::move(file);
  std::vector<TextFile> many;
  many.push_back(ReadTokenizedLines(dir / "t.txt"));
  for (int i = 0; i < 20; ++i) many.push_back(ReadTokenizedLines(dir / "t.txt"));  // reallocates
  EXPECT_EQ(Tokens(moved), (std::vector<std::vector<std::string>>{{"ab", "c"}}));
  for (const auto& f : many) EXPECT_EQ(Tokens(f)[0][0], "ab");
}

TEST(TextReader, DevicesFailAtOnceInsteadOfFillingTheMemory) {
  // /dev/zero and /dev/urandom never end; a NUL byte in the first chunk stops the read.
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    if (!std::filesystem::exists(device)) GTEST_SKIP() << device << " absent";
    testing::ExpectErrorContaining<DataError>([&] { ReadTokenizedLines(device); },
                                              "binary data (NUL byte)");
    testing::ExpectErrorContaining<DataError>([&] { LoadYamlFile(device); }, "binary data");
  }
}

TEST(TextReader, EmptyFileHasNoLines) {
  TempDir dir;
  WriteText(dir / "e.txt", "");
  EXPECT_TRUE(ReadTokenizedLines(dir / "e.txt").empty());
  WriteText(dir / "c.txt", "# only a comment\n\n");
  EXPECT_TRUE(ReadTokenizedLines(dir / "c.txt").empty());
}

TEST(TextReader, NulByteIsAnErrorNamingItsLine) {
  TempDir dir;
  WriteText(dir / "n.txt", std::string("a 1\nb 2\nc \0 3\n", 14));
  try {
    ReadTokenizedLines(dir / "n.txt");
    FAIL() << "no error";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("n.txt:3: "), std::string::npos) << what;
    EXPECT_NE(what.find("NUL"), std::string::npos) << what;
  }
}

TEST(TextReader, MissingFileAndFolderAreErrors) {
  TempDir dir;
  EXPECT_THROW(ReadTokenizedLines(dir / "missing.txt"), DataError);
  EXPECT_THROW(ReadTokenizedLines(dir.path()), DataError);
}

TEST(TextReader, StrictNumbers) {
  double d = 0.0;
  long long i = 0;
  EXPECT_TRUE(ParseDouble("+1.5e3", d));
  EXPECT_EQ(d, 1500.0);
  EXPECT_FALSE(ParseDouble("1.5x", d));
  EXPECT_FALSE(ParseDouble("", d));
  EXPECT_TRUE(ParseInt("-42", i));
  EXPECT_EQ(i, -42);
  EXPECT_FALSE(ParseInt("4.2", i));
}

}  // namespace
}  // namespace headway::io::internal
