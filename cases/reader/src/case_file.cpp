#include "mpsfem/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace mpsfem::cases {

namespace {

std::string format_number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", \"" : "\"") + items[i] + "\"";
  return out;
}

}  // namespace

bool Bounds::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = min_inclusive ? x >= min : x > min;
  const bool below = max_inclusive ? x <= max : x < max;
  return above && below;
}

std::string Bounds::describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return std::string("in ") + (min_inclusive ? "[" : "(") + format_number(min) + ", " +
           format_number(max) + (max_inclusive ? "]" : ")");
  if (has_min) return std::string(min_inclusive ? ">= " : "> ") + format_number(min);
  if (has_max) return std::string(max_inclusive ? "<= " : "< ") + format_number(max);
  return "";
}

namespace {

std::string expected(const std::string& what, const Bounds& bounds) {
  const std::string range = bounds.describe();
  return "expected " + what + (range.empty() ? "" : " " + range);
}

}  // namespace

Section::Section(std::shared_ptr<const toml::table> root, const toml::table* table,
                 std::string file, std::string path)
    : root_(std::move(root)), table_(table), file_(std::move(file)), path_(std::move(path)) {}

std::string Section::where(const std::string& key) const {
  std::string full = path_.empty() ? key : path_ + "." + key;
  return file_ + ": " + full;
}

void Section::fail(const std::string& key, const std::string& what) const {
  throw CaseError(where(key) + ": " + what);
}

const toml::node* Section::node(const std::string& key) const { return table_->get(key); }

bool Section::has(const std::string& key) const { return node(key) != nullptr; }

double Section::number(const std::string& key, Bounds bounds) {
  const toml::node* n = node(key);
  if (!n) fail(key, "missing (" + expected("a number", bounds) + ")");
  read_.insert(key);
  std::optional<double> value = n->value<double>();  // accepts integers too
  if (!n->is_number() || !value) fail(key, "expected a number, got " + std::string(toml::impl::node_type_friendly_names[static_cast<int>(n->type())]));
  if (!bounds.contains(*value)) fail(key, "= " + format_number(*value) + ": " + expected("a number", bounds));
  return *value;
}

double Section::number_or(const std::string& key, double fallback, Bounds bounds) {
  return has(key) ? number(key, bounds) : fallback;
}

std::int64_t Section::integer(const std::string& key, Bounds bounds) {
  const toml::node* n = node(key);
  if (!n) fail(key, "missing (" + expected("an integer", bounds) + ")");
  read_.insert(key);
  if (!n->is_integer()) fail(key, "expected an integer");
  const std::int64_t value = n->as_integer()->get();
  if (!bounds.contains(static_cast<double>(value)))
    fail(key, "= " + std::to_string(value) + ": " + expected("an integer", bounds));
  return value;
}

std::int64_t Section::integer_or(const std::string& key, std::int64_t fallback, Bounds bounds) {
  return has(key) ? integer(key, bounds) : fallback;
}

bool Section::flag_or(const std::string& key, bool fallback) {
  const toml::node* n = node(key);
  if (!n) return fallback;
  read_.insert(key);
  if (!n->is_boolean()) fail(key, "expected true or false");
  return n->as_boolean()->get();
}

std::string Section::text(const std::string& key, const std::vector<std::string>& allowed) {
  const toml::node* n = node(key);
  if (!n) fail(key, allowed.empty() ? "missing (expected a string)" : "missing (expected one of " + join(allowed) + ")");
  read_.insert(key);
  if (!n->is_string()) fail(key, "expected a string");
  std::string value = n->as_string()->get();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end())
    fail(key, "= \"" + value + "\": expected one of " + join(allowed));
  return value;
}

std::string Section::text_or(const std::string& key, const std::string& fallback,
                             const std::vector<std::string>& allowed) {
  return has(key) ? text(key, allowed) : fallback;
}

std::vector<double> Section::numbers(const std::string& key, std::size_t count, Bounds bounds) {
  const toml::node* n = node(key);
  if (!n) fail(key, "missing (expected an array of numbers)");
  read_.insert(key);
  const toml::array* array = n->as_array();
  if (!array) fail(key, "expected an array of numbers");
  if (count && array->size() != count)
    fail(key, "expected " + std::to_string(count) + " numbers, got " + std::to_string(array->size()));
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    std::optional<double> v = (*array)[i].value<double>();
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!(*array)[i].is_number() || !v) fail(item, "expected a number");
    if (!bounds.contains(*v)) fail(item, "= " + format_number(*v) + ": " + expected("a number", bounds));
    values.push_back(*v);
  }
  return values;
}

Section Section::table(const std::string& key) {
  std::optional<Section> section = optional_table(key);
  if (!section) fail(key, "missing (expected a table)");
  return *section;
}

std::optional<Section> Section::optional_table(const std::string& key) {
  const toml::node* n = node(key);
  if (!n) return std::nullopt;
  read_.insert(key);
  if (!n->is_table()) fail(key, "expected a table");
  Section child(root_, n->as_table(), file_, path_.empty() ? key : path_ + "." + key);
  return child;
}

std::vector<Section> Section::tables(const std::string& key) {
  std::vector<Section> out;
  const toml::node* n = node(key);
  if (!n) return out;
  read_.insert(key);
  const toml::array* array = n->as_array();
  if (!array || !array->is_array_of_tables()) fail(key, "expected an array of tables ([[" + key + "]])");
  for (std::size_t i = 0; i < array->size(); ++i)
    out.emplace_back(root_, (*array)[i].as_table(), file_,
                     (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(i) + "]");
  return out;
}

void Section::skip(const std::string& key) { read_.insert(key); }

void Section::skip_all() {
  for (auto&& [key, value] : *table_) read_.insert(std::string(key.str()));
}

void Section::finish() const {
  for (auto&& [key, value] : *table_) {
    const std::string name(key.str());
    if (!read_.count(name)) {
      std::vector<std::string> known(read_.begin(), read_.end());
      fail(name, "unknown key" + (known.empty() ? std::string() : " (this section reads: " + join(known) + ")"));
    }
  }
}

CaseFile::CaseFile(std::shared_ptr<const toml::table> root, std::string name)
    : root_(std::move(root)), name_(std::move(name)) {}

CaseFile CaseFile::parse(const std::string& text, const std::string& name) {
  try {
    return CaseFile(std::make_shared<const toml::table>(toml::parse(text, name)), name);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw CaseError(out.str());
  }
}

CaseFile CaseFile::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw CaseError(file.string() + ": cannot open the case file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

Section CaseFile::top() { return Section(root_, root_.get(), name_, ""); }

bool CaseFile::has(const std::string& section) const { return root_->get(section) != nullptr; }

Section CaseFile::section(const std::string& name) { return top().table(name); }

std::optional<Section> CaseFile::optional_section(const std::string& name) { return top().optional_table(name); }

std::vector<Section> CaseFile::sections(const std::string& name) { return top().tables(name); }

}  // namespace mpsfem::cases
