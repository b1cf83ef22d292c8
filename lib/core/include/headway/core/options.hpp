#pragma once
// One validation style for every stage's Options (Ceres's): `bool IsValid(std::string* why)`,
// and RequireValid where invalid options are the caller's error.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace headway::core {

// The checks of an IsValid: `need(ok, what)` for each, then `Passed(why)`; the first failure is
// the reason, prefixed (e.g. "octree option ").
class OptionChecks {
 public:
  explicit OptionChecks(std::string prefix = {}) : prefix_(std::move(prefix)) {}
  void operator()(bool ok, const std::string& what) {
    if (!ok && failed_.empty()) failed_ = prefix_ + what;
  }
  bool Passed(std::string* why) const {
    if (why && !failed_.empty()) *why = failed_;
    return failed_.empty();
  }

 private:
  std::string prefix_, failed_;
};

// Throws std::invalid_argument with IsValid's reason.
template <typename Options>
void RequireValid(const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
}

// A list of records of type T inside an options' Fields (`key: [{a: 1, b: 2}, ...]`), each item
// named by its own Fields(io, T&), for any Io (io::ConfigReader, ConfigWriter, ConfigFlattener).
template <typename Io, typename T>
void ListField(Io& io, const std::string& key, std::vector<T>& items) {
  items.resize(io.BeginList(key, items.size()));
  for (std::size_t i = 0; i < items.size(); ++i) {
    io.BeginItem(i);
    Fields(io, items[i]);
    io.EndItem();
  }
  io.EndList();
}

}  // namespace headway::core
