// Strict reader for TOML case files.
//
// Every process reads the sections it owns through a Section, which remembers
// the keys it handed out; finish() then rejects any key nobody asked for, so a
// misspelt key is an error rather than a silently ignored setting. Errors name
// the file, the key and what was expected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace mpsfem::cases {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Closed or open interval a number must lie in.
struct Bounds {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_inclusive = true;
  bool max_inclusive = true;

  bool contains(double x) const;
  std::string describe() const;

  static Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Bounds at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, true}; }
  static Bounds between(double lo, double hi) { return {lo, hi, true, true}; }
};

class Section {
 public:
  Section(std::shared_ptr<const toml::table> root, const toml::table* table,
          std::string file, std::string path);

  bool has(const std::string& key) const;

  double number(const std::string& key, Bounds bounds = {});
  double number_or(const std::string& key, double fallback, Bounds bounds = {});
  std::int64_t integer(const std::string& key, Bounds bounds = {});
  std::int64_t integer_or(const std::string& key, std::int64_t fallback, Bounds bounds = {});
  bool flag_or(const std::string& key, bool fallback);
  // A string that must be one of `allowed` (any string when `allowed` is empty).
  std::string text(const std::string& key, const std::vector<std::string>& allowed = {});
  std::string text_or(const std::string& key, const std::string& fallback,
                      const std::vector<std::string>& allowed = {});
  std::vector<double> numbers(const std::string& key, std::size_t count = 0, Bounds bounds = {});

  Section table(const std::string& key);
  std::optional<Section> optional_table(const std::string& key);
  std::vector<Section> tables(const std::string& key);  // array of tables; empty when absent

  // Marks a key as read by someone else (a section shared by two processes).
  void skip(const std::string& key);
  void skip_all();

  // Throws for the first key of this section that was not read (sub-sections finish themselves).
  void finish() const;

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const toml::node* node(const std::string& key) const;
  std::string where(const std::string& key) const;

  std::shared_ptr<const toml::table> root_;  // keeps the parsed document alive
  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

class CaseFile {
 public:
  static CaseFile load(const std::filesystem::path& file);
  static CaseFile parse(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }
  bool has(const std::string& section) const;
  Section section(const std::string& name);
  std::optional<Section> optional_section(const std::string& name);
  std::vector<Section> sections(const std::string& name);  // [[name]] arrays of tables

 private:
  CaseFile(std::shared_ptr<const toml::table> root, std::string name);
  Section top();
  std::shared_ptr<const toml::table> root_;
  std::string name_;
};

}  // namespace mpsfem::cases
