// Private: a small strict JSON reader for the sidecar files (RFC 8259 values; no comments, no
// trailing commas). Debian ships no JSON development package in our dependency set, and these
// files are tiny, so a parser of our own beats a new dependency. Errors throw InvalidArgument
// with the file name, line and column.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace taskwrench::detail::json {

struct Value {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Value> array;
  std::vector<std::pair<std::string, Value>> object;  ///< in file order; keys unique

  bool is_object() const { return kind == Kind::Object; }
  bool is_array() const { return kind == Kind::Array; }
  bool is_string() const { return kind == Kind::String; }
  bool is_number() const { return kind == Kind::Number; }
  bool is_bool() const { return kind == Kind::Bool; }
  /// Member `key` of an object, or nullptr.
  const Value* find(const std::string& key) const;
};

const char* kind_name(Value::Kind kind);

/// Parses `text`; `source` names the file in messages.
Value parse(const std::string& text, const std::string& source);
/// Reads and parses a file. Throws InvalidArgument naming it when it cannot be read.
Value parse_file(const std::string& path);

}  // namespace taskwrench::detail::json
