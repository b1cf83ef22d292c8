#pragma once
// One validation style for every stage's Options (Ceres's): `bool IsValid(std::string* why)`,
// and RequireValid where invalid options are the caller's error.

#include <stdexcept>
#include <string>
#include <utility>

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

}  // namespace headway::core
