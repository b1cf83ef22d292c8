#include "headway/io/config.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "headway/io/error.hpp"
#include "yaml_util.hpp"

namespace headway::io {

struct ConfigReader::Impl {
  std::filesystem::path file;
  YAML::Node root;
  // The open sections; nullopt for a section the file does not have.
  std::vector<std::optional<internal::YamlMap>> stack;
  std::vector<std::optional<internal::YamlMap>> finished;

  const internal::YamlMap* Top() const { return stack.back() ? &*stack.back() : nullptr; }
  // The open lists (a null node for a list the file does not have) and their keys.
  std::vector<YAML::Node> lists;
  std::vector<std::string> list_keys;
};

ConfigReader::ConfigReader(const std::filesystem::path& file) : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  impl_->root = internal::LoadYamlFile(file);
  if (impl_->root.IsNull()) impl_->root = YAML::Node(YAML::NodeType::Map);  // empty file
  impl_->stack.emplace_back(internal::YamlMap(file, impl_->root, ""));
}

ConfigReader::~ConfigReader() = default;

std::map<std::string, std::string> SplitConfigSections(const std::filesystem::path& file,
                                                       const std::vector<std::string>& sections) {
  YAML::Node root = internal::LoadYamlFile(file);
  std::map<std::string, std::string> out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw DataError(file, "line 1", "a config file must be a map of sections");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(sections.begin(), sections.end(), key) == sections.end()) {
      std::string known;
      for (const auto& s : sections) known += (known.empty() ? "" : ", ") + s;
      throw DataError(file, "line " + std::to_string(internal::LineOf(kv.first)),
                      "unknown section '" + key + "' (known: " + known + ")");
    }
    YAML::Emitter e;
    e << YAML::BeginMap << YAML::Key << key << YAML::Value << kv.second << YAML::EndMap;
    out[key] = std::string(e.c_str()) + "\n";
  }
  return out;
}

void ConfigReader::Section(const std::string& name) {
  const internal::YamlMap* top = impl_->Top();
  if (top && top->Has(name)) {
    impl_->stack.emplace_back(internal::YamlMap(impl_->file, top->Get(name), name));
  } else {
    impl_->stack.emplace_back(std::nullopt);
  }
}

void ConfigReader::EndSection() {
  if (impl_->stack.size() <= 1) throw std::logic_error("EndSection without Section");
  impl_->finished.push_back(std::move(impl_->stack.back()));
  impl_->stack.pop_back();
}

void ConfigReader::Field(const std::string& key, double& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) value = m->Double(key);
}

void ConfigReader::Field(const std::string& key, int& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) {
    const long long v = m->Int(key);
    if (v < -2147483647LL || v > 2147483647LL) m->Fail(m->Get(key), "'" + key + "' out of range");
    value = static_cast<int>(v);
  }
}

void ConfigReader::Field(const std::string& key, std::uint64_t& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) {
    const long long v = m->Int(key);
    if (v < 0) m->Fail(m->Get(key), "'" + key + "' must not be negative");
    value = static_cast<std::uint64_t>(v);
  }
}

void ConfigReader::Field(const std::string& key, bool& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) {
    const YAML::Node n = m->Get(key);
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      m->Fail(n, "'" + key + "' must be true or false");
    }
    value = v;
  }
}

void ConfigReader::Field(const std::string& key, std::string& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) value = m->String(key);
}

void ConfigReader::Field(const std::string& key, std::vector<double>& value) {
  if (const auto* m = impl_->Top(); m && m->Has(key)) value = m->Doubles(key);
}

std::size_t ConfigReader::BeginList(const std::string& key, std::size_t current) {
  const internal::YamlMap* top = impl_->Top();
  if (!top || !top->Has(key)) {
    impl_->lists.push_back(YAML::Node());
    return current;
  }
  const YAML::Node list = top->Get(key);
  if (!list.IsSequence()) top->Fail(list, "'" + key + "' must be a list of {key: value} items");
  impl_->lists.push_back(list);
  impl_->list_keys.push_back(key);
  return list.size();
}

void ConfigReader::BeginItem(std::size_t index) {
  const YAML::Node& list = impl_->lists.back();
  if (list.IsSequence() && index < list.size()) {
    impl_->stack.emplace_back(internal::YamlMap(
        impl_->file, list[index], impl_->list_keys.back() + "[" + std::to_string(index) + "]"));
  } else {
    impl_->stack.emplace_back(std::nullopt);
  }
}

void ConfigReader::EndList() {
  if (impl_->lists.empty()) throw std::logic_error("EndList without BeginList");
  if (impl_->lists.back().IsSequence()) impl_->list_keys.pop_back();
  impl_->lists.pop_back();
}

void ConfigReader::Finish() {
  for (const auto& m : impl_->finished) {
    if (m) m->RejectUnknownKeys();
  }
  for (const auto& m : impl_->stack) {
    if (m) m->RejectUnknownKeys();
  }
}

struct ConfigWriter::Impl {
  YAML::Emitter out;
};

ConfigWriter::ConfigWriter() : impl_(std::make_unique<Impl>()) {
  impl_->out.SetDoublePrecision(10);
  impl_->out << YAML::BeginMap;
}

ConfigWriter::~ConfigWriter() = default;

void ConfigWriter::Section(const std::string& name) {
  impl_->out << YAML::Key << name << YAML::Value << YAML::BeginMap;
}
void ConfigWriter::EndSection() { impl_->out << YAML::EndMap; }
void ConfigWriter::Field(const std::string& key, const double& value) {
  impl_->out << YAML::Key << key << YAML::Value << value;
}
void ConfigWriter::Field(const std::string& key, const int& value) {
  impl_->out << YAML::Key << key << YAML::Value << value;
}
void ConfigWriter::Field(const std::string& key, const std::uint64_t& value) {
  impl_->out << YAML::Key << key << YAML::Value << value;
}
void ConfigWriter::Field(const std::string& key, const bool& value) {
  impl_->out << YAML::Key << key << YAML::Value << value;
}
void ConfigWriter::Field(const std::string& key, const std::string& value) {
  impl_->out << YAML::Key << key << YAML::Value << value;
}
void ConfigWriter::Field(const std::string& key, const std::vector<double>& value) {
  impl_->out << YAML::Key << key << YAML::Value;
  internal::EmitDoubles(impl_->out, value);
}

std::size_t ConfigWriter::BeginList(const std::string& key, std::size_t current) {
  impl_->out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  return current;
}
void ConfigWriter::BeginItem(std::size_t) { impl_->out << YAML::Flow << YAML::BeginMap; }
void ConfigWriter::EndItem() { impl_->out << YAML::EndMap; }
void ConfigWriter::EndList() { impl_->out << YAML::EndSeq; }

std::string ConfigWriter::Text() const {
  // The root map is left open so that Text() can be called at any time; a block map's closing
  // adds no text.
  return std::string(impl_->out.c_str()) + "\n";
}

std::string ConfigFlattener::Name(const std::string& key) const {
  std::string name;
  for (const auto& p : prefix_) name += p + ".";
  return name + key;
}

void ConfigFlattener::Field(const std::string& key, const double& value) {
  std::string buf;
  buf = fmt::sprintf("%.10g", value);
  values_[Name(key)] = buf;
}
void ConfigFlattener::Field(const std::string& key, const int& value) {
  values_[Name(key)] = std::to_string(value);
}
void ConfigFlattener::Field(const std::string& key, const std::uint64_t& value) {
  values_[Name(key)] = std::to_string(value);
}
void ConfigFlattener::Field(const std::string& key, const bool& value) {
  values_[Name(key)] = value ? "true" : "false";
}
void ConfigFlattener::Field(const std::string& key, const std::string& value) {
  values_[Name(key)] = value;
}
void ConfigFlattener::Field(const std::string& key, const std::vector<double>& value) {
  std::string text = "[";
  std::string buf;
  for (std::size_t i = 0; i < value.size(); ++i) {
    buf = fmt::sprintf("%s%.10g", i ? ", " : "", value[i]);
    text += buf;
  }
  values_[Name(key)] = text + "]";
}

}  // namespace headway::io
