#pragma once
// Private helpers for the line-based text formats: tokenised lines with their numbers and strict
// number parsing that names the file and line on failure.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "headway/io/error.hpp"

namespace headway::io::internal {

struct TextLine {
  std::size_t number = 0;                // 1-based line number in the file
  std::vector<std::string_view> tokens;  // into the TextFile's text
};

// A file's text and its tokenised lines, which view into it: keep the TextFile while using them.
class TextFile {
 public:
  using const_iterator = std::vector<TextLine>::const_iterator;
  TextFile(std::unique_ptr<const std::string> text, std::vector<TextLine> lines)
      : text_(std::move(text)), lines_(std::move(lines)) {}
  const_iterator begin() const { return lines_.begin(); }
  const_iterator end() const { return lines_.end(); }
  std::size_t size() const { return lines_.size(); }
  bool empty() const { return lines_.empty(); }
  const TextLine& operator[](std::size_t i) const { return lines_[i]; }

 private:
  std::unique_ptr<const std::string> text_;  // on the heap: moving the TextFile keeps the views
  std::vector<TextLine> lines_;
};

// A file's bytes, plain or gunzipped (gzip detected by content): a regular file in one read of
// its size; a stream checked as it is read (no NUL byte, under 4 GiB). Throws DataError naming
// the file when it cannot be read or is a folder.
std::string ReadWholeFile(const std::filesystem::path& file);

// Reads a text file (plain or gzip-compressed; gzip is detected by content) and splits each line
// on spaces, tabs and commas. Blank lines and lines whose first non-blank character is '#' are
// dropped. Throws DataError when the file cannot be read or holds NUL bytes (binary garbage).
TextFile ReadTokenizedLines(const std::filesystem::path& file);
// The first token of every line ReadTokenizedLines keeps, in order, without splitting the rest.
std::vector<std::string> ReadFirstTokens(const std::filesystem::path& file);

class LineParser {
 public:
  LineParser(const std::filesystem::path& file, const TextLine& line) : file_(file), line_(line) {}

  // Throws unless the line has exactly / at least `n` tokens.
  void ExpectCount(std::size_t n, const std::string& what) const;
  void ExpectAtLeast(std::size_t n, const std::string& what) const;

  double Double(std::size_t i, bool require_finite = true) const;
  long long Int(std::size_t i) const;
  std::string Token(std::size_t i) const;
  std::size_t size() const { return line_.tokens.size(); }

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string_view View(std::size_t i) const;

  const std::filesystem::path& file_;
  const TextLine& line_;
};

// Strict parses of a whole token; false when the token is not a number of that kind.
bool ParseDouble(std::string_view token, double& value);
bool ParseInt(std::string_view token, long long& value);

}  // namespace headway::io::internal
