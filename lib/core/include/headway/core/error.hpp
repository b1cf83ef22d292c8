#pragma once
// The error every reader and stage throws on bad input data: it names the file (or the frame's
// image) and the line (text files) or the record (binary files), so a command can print
// `headway <cmd>: <file>:<where>: <what>`.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace headway::core {

class DataError : public std::runtime_error {
 public:
  // `where` is a line number (text) or "record N" / "byte N" (binary); empty for the whole file.
  DataError(const std::filesystem::path& file, const std::string& where, const std::string& what);
  DataError(const std::filesystem::path& file, std::size_t line, const std::string& what);

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

}  // namespace headway::core
