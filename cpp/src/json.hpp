// Private: the JSON documents of the sidecar files (RFC 8259, strict: no comments, no trailing
// commas, unique member names), read with nlohmann-json into a small tree of our own so that no
// nlohmann type reaches the callers. Errors throw InvalidArgument naming the file and, for bad
// syntax, the line and column; callers name the member (its JSON path) when a value has the
// wrong type.
#pragma once

#include <string>
#include <utility>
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

/// Line and column (both from 1) of byte `offset` of `text`; an offset past the end counts as
/// the end of the text.
std::pair<std::size_t, std::size_t> line_and_column(const std::string& text, std::size_t offset);

/// Parses `text`; `source` names the file in messages.
Value parse(const std::string& text, const std::string& source);
/// Reads and parses a file. Throws InvalidArgument naming it when it cannot be read.
Value parse_file(const std::string& path);

}  // namespace taskwrench::detail::json
