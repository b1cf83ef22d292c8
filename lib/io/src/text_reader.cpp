#include "text_reader.hpp"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string_view>

namespace headway::io::internal {
namespace {

// A plain file in one read of its size; nullopt when it is gzip-compressed (starts 1f 8b) or not
// a regular file (a pipe), which the gzip reader then reads.
std::optional<std::string> ReadPlainFile(const std::filesystem::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) {
    throw DataError(file, "", std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  unsigned char magic[2] = {0, 0};
  const bool regular = ::fstat(::fileno(f), &st) == 0 && S_ISREG(st.st_mode);
  if (!regular || (std::fread(magic, 1, 2, f) == 2 && magic[0] == 0x1f && magic[1] == 0x8b)) {
    std::fclose(f);
    return std::nullopt;
  }
  std::string data(static_cast<std::size_t>(st.st_size), '\0');
  std::rewind(f);
  const std::size_t got = std::fread(data.data(), 1, data.size(), f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw DataError(file, "", "read error");
  data.resize(got);  // shorter if the file shrank while read
  return data;
}

}  // namespace

std::string ReadWholeFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw DataError(file, "", "is a folder, not a file");
  if (auto plain = ReadPlainFile(file)) return std::move(*plain);
  // gzopen reads plain files unchanged too, so it serves whatever the fast path left.
  gzFile gz = gzopen(file.c_str(), "rb");
  if (gz == nullptr) {
    throw DataError(file, "", std::string("cannot open: ") + std::strerror(errno));
  }
  std::string data;
  char buffer[1 << 16];
  // A stream (a pipe, a device) or a gzip file is checked as it is read, so that /dev/zero or
  // /dev/urandom given as a log fails at once instead of filling the memory: text holds no NUL
  // byte, and no text input of Headway's comes near 4 GiB.
  constexpr std::size_t kMaxText = std::size_t{4} << 30;
  while (true) {
    const int n = gzread(gz, buffer, sizeof(buffer));
    if (n < 0) {
      int code = 0;
      const std::string msg = gzerror(gz, &code);
      gzclose(gz);
      throw DataError(file, "", "read error: " + msg);
    }
    if (n == 0) break;
    if (const void* nul = std::memchr(buffer, '\0', static_cast<std::size_t>(n))) {
      const auto before = static_cast<std::size_t>(static_cast<const char*>(nul) - buffer);
      const auto line = 1 + std::count(data.begin(), data.end(), '\n') +
                        std::count(buffer, buffer + before, '\n');
      gzclose(gz);
      throw DataError(file, static_cast<std::size_t>(line),
                      "binary data (NUL byte) in a text file");
    }
    data.append(buffer, static_cast<std::size_t>(n));
    if (data.size() > kMaxText) {
      gzclose(gz);
      throw DataError(file, "", "more than 4 GiB of text: not an input Headway reads");
    }
  }
  const int close_status = gzclose(gz);
  if (close_status == Z_BUF_ERROR) throw DataError(file, "", "truncated gzip stream");
  if (close_status != Z_OK) throw DataError(file, "", "corrupt gzip stream");
  return data;
}

namespace {

bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; }

// Calls visit(number, first, end) for every line of `data`, after checking it holds no NUL.
template <typename Visit>
void ForEachLine(const std::filesystem::path& file, const std::string& data, Visit&& visit) {
  if (const auto nul = data.find('\0'); nul != std::string::npos) {
    const auto number = 1 + std::count(data.begin(), data.begin() + static_cast<long>(nul), '\n');
    throw DataError(file, static_cast<std::size_t>(number),
                    "binary data (NUL byte) in a text file");
  }
  const char* p = data.data();
  const char* const stop = p + data.size();
  // A UTF-8 byte order mark (as Windows editors write) is not part of the first line.
  if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) p += 3;
  std::size_t number = 0;
  while (p < stop) {
    const char* eol =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(stop - p)));
    if (eol == nullptr) eol = stop;
    visit(++number, p, eol);
    p = eol + 1;
  }
}

// The first token of [p, end), or an empty view for a blank or comment line.
std::string_view FirstToken(const char* p, const char* end) {
  while (p < end && IsSeparator(*p)) ++p;
  if (p == end || *p == '#') return {};
  const char* q = p;
  while (q < end && !IsSeparator(*q)) ++q;
  return {p, static_cast<std::size_t>(q - p)};
}

// Calls visit(token) for every token of [p, end).
template <typename Visit>
void ForEachToken(const char* p, const char* end, Visit&& visit) {
  while (p < end) {
    while (p < end && IsSeparator(*p)) ++p;
    if (p == end) break;
    const char* t = p;
    while (p < end && !IsSeparator(*p)) ++p;
    visit(std::string_view(t, static_cast<std::size_t>(p - t)));
  }
}

}  // namespace

TextFile ReadTokenizedLines(const std::filesystem::path& file) {
  auto text = std::make_unique<const std::string>(ReadWholeFile(file));
  const std::string& data = *text;
  std::vector<TextLine> lines;
  lines.reserve(static_cast<std::size_t>(std::count(data.begin(), data.end(), '\n')) + 1);
  ForEachLine(file, data, [&](std::size_t number, const char* p, const char* end) {
    if (FirstToken(p, end).empty()) return;
    TextLine line{number, {}};
    std::size_t count = 0;  // counted first, so each line's tokens are allocated once
    ForEachToken(p, end, [&](std::string_view) { ++count; });
    line.tokens.reserve(count);
    ForEachToken(p, end, [&](std::string_view t) { line.tokens.push_back(t); });
    lines.push_back(std::move(line));
  });
  return TextFile(std::move(text), std::move(lines));
}

std::vector<std::string> ReadFirstTokens(const std::filesystem::path& file) {
  const std::string data = ReadWholeFile(file);
  std::vector<std::string> tokens;
  ForEachLine(file, data, [&](std::size_t, const char* p, const char* end) {
    if (const auto t = FirstToken(p, end); !t.empty()) tokens.emplace_back(t);
  });
  return tokens;
}

bool ParseDouble(std::string_view token, double& value) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && ptr == last;
}

bool ParseInt(std::string_view token, long long& value) {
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
  if (!ParseDouble(View(i), v)) {
    Fail("field " + std::to_string(i + 1) + " is not a number: '" + Token(i) + "'");
  }
  if (require_finite && !std::isfinite(v)) {
    Fail("field " + std::to_string(i + 1) + " is not finite: '" + Token(i) + "'");
  }
  return v;
}

long long LineParser::Int(std::size_t i) const {
  long long v = 0;
  if (!ParseInt(View(i), v)) {
    Fail("field " + std::to_string(i + 1) + " is not an integer: '" + Token(i) + "'");
  }
  return v;
}

std::string_view LineParser::View(std::size_t i) const {
  if (i >= line_.tokens.size()) Fail("missing field " + std::to_string(i + 1));
  return line_.tokens[i];
}

std::string LineParser::Token(std::size_t i) const { return std::string(View(i)); }

void LineParser::Fail(const std::string& what) const { throw DataError(file_, line_.number, what); }

}  // namespace headway::io::internal
