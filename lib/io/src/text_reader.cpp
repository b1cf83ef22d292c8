#include "text_reader.hpp"

#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace headway::io::internal {
namespace {

std::string ReadWholeFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw DataError(file, "", "is a folder, not a file");
  // gzopen reads plain files unchanged, so one path serves both.
  gzFile gz = gzopen(file.c_str(), "rb");
  if (gz == nullptr) {
    throw DataError(file, "", std::string("cannot open: ") + std::strerror(errno));
  }
  std::string data;
  char buffer[1 << 16];
  while (true) {
    const int n = gzread(gz, buffer, sizeof(buffer));
    if (n < 0) {
      int code = 0;
      const std::string msg = gzerror(gz, &code);
      gzclose(gz);
      throw DataError(file, "", "read error: " + msg);
    }
    if (n == 0) break;
    data.append(buffer, static_cast<std::size_t>(n));
  }
  const int close_status = gzclose(gz);
  if (close_status == Z_BUF_ERROR) throw DataError(file, "", "truncated gzip stream");
  if (close_status != Z_OK) throw DataError(file, "", "corrupt gzip stream");
  return data;
}

}  // namespace

std::vector<TextLine> ReadTokenizedLines(const std::filesystem::path& file) {
  const std::string data = ReadWholeFile(file);
  std::vector<TextLine> lines;
  std::size_t number = 0;
  std::size_t start = 0;
  while (start <= data.size()) {
    std::size_t end = data.find('\n', start);
    if (end == std::string::npos) end = data.size();
    ++number;
    TextLine line{number, {}};
    std::string token;
    bool comment = false;
    for (std::size_t i = start; i < end; ++i) {
      const char c = data[i];
      if (c == '\0') throw DataError(file, number, "binary data (NUL byte) in a text file");
      if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
        if (!token.empty()) line.tokens.push_back(std::move(token)), token.clear();
        continue;
      }
      if (c == '#' && line.tokens.empty() && token.empty()) {
        comment = true;
        break;
      }
      token.push_back(c);
    }
    if (!token.empty()) line.tokens.push_back(std::move(token));
    if (!comment && !line.tokens.empty()) lines.push_back(std::move(line));
    if (end == data.size()) break;
    start = end + 1;
  }
  return lines;
}

bool ParseDouble(const std::string& token, double& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

bool ParseInt(const std::string& token, long long& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

void LineParser::ExpectCount(std::size_t n, const std::string& what) const {
  if (line_.tokens.size() != n) {
    Fail("expected " + std::to_string(n) + " fields (" + what + "), found " +
         std::to_string(line_.tokens.size()));
  }
}

void LineParser::ExpectAtLeast(std::size_t n, const std::string& what) const {
  if (line_.tokens.size() < n) {
    Fail("expected at least " + std::to_string(n) + " fields (" + what + "), found " +
         std::to_string(line_.tokens.size()));
  }
}

double LineParser::Double(std::size_t i, bool require_finite) const {
  double v = 0.0;
  if (!ParseDouble(Token(i), v)) {
    Fail("field " + std::to_string(i + 1) + " is not a number: '" + Token(i) + "'");
  }
  if (require_finite && !std::isfinite(v)) {
    Fail("field " + std::to_string(i + 1) + " is not finite: '" + Token(i) + "'");
  }
  return v;
}

long long LineParser::Int(std::size_t i) const {
  long long v = 0;
  if (!ParseInt(Token(i), v)) {
    Fail("field " + std::to_string(i + 1) + " is not an integer: '" + Token(i) + "'");
  }
  return v;
}

const std::string& LineParser::Token(std::size_t i) const {
  if (i >= line_.tokens.size()) Fail("missing field " + std::to_string(i + 1));
  return line_.tokens[i];
}

void LineParser::Fail(const std::string& what) const { throw DataError(file_, line_.number, what); }

}  // namespace headway::io::internal
