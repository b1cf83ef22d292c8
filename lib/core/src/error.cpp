#include "headway/core/error.hpp"

namespace headway::core {
namespace {

std::string Compose(const std::filesystem::path& file, const std::string& where,
                    const std::string& what) {
  std::string message = file.string();
  if (!where.empty()) message += ":" + where;
  return message + ": " + what;
}

}  // namespace

DataError::DataError(const std::filesystem::path& file, const std::string& where,
                     const std::string& what)
    : std::runtime_error(Compose(file, where, what)), file_(file) {}

DataError::DataError(const std::filesystem::path& file, std::size_t line, const std::string& what)
    : DataError(file, std::to_string(line), what) {}

}  // namespace headway::core
