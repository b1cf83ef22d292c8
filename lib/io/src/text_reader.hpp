#pragma once
// Private helpers for the line-based text formats: tokenised lines with their numbers and strict
// number parsing that names the file and line on failure.

#include <filesystem>
#include <string>
#include <vector>

#include "headway/io/error.hpp"

namespace headway::io::internal {

struct TextLine {
  std::size_t number = 0;  // 1-based line number in the file
  std::vector<std::string> tokens;
};

// Reads a text file (plain or gzip-compressed; gzip is detected by content) and splits each line
// on spaces, tabs and commas. Blank lines and lines whose first non-blank character is '#' are
// dropped. Throws DataError when the file cannot be read or holds NUL bytes (binary garbage).
std::vector<TextLine> ReadTokenizedLines(const std::filesystem::path& file);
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
  const std::string& Token(std::size_t i) const;
  std::size_t size() const { return line_.tokens.size(); }

  [[noreturn]] void Fail(const std::string& what) const;

 private:
  const std::filesystem::path& file_;
  const TextLine& line_;
};

// Strict parses of a whole token; false when the token is not a number of that kind.
bool ParseDouble(const std::string& token, double& value);
bool ParseInt(const std::string& token, long long& value);

}  // namespace headway::io::internal
