#include "json.hpp"

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <taskwrench/types.hpp>  // check.hpp expects Eigen

#include "check.hpp"

namespace taskwrench::detail::json {

const Value* Value::find(const std::string& key) const {
  for (const auto& [k, v] : object)
    if (k == key) return &v;
  return nullptr;
}

const char* kind_name(Value::Kind kind) {
  switch (kind) {
    case Value::Kind::Null: return "null";
    case Value::Kind::Bool: return "a boolean";
    case Value::Kind::Number: return "a number";
    case Value::Kind::String: return "a string";
    case Value::Kind::Array: return "an array";
    case Value::Kind::Object: return "an object";
  }
  return "?";
}

std::pair<std::size_t, std::size_t> line_and_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

namespace {

using Sax = nlohmann::json_sax<nlohmann::json>;

// Builds our tree from nlohmann's SAX events. Containers being filled are on `open_`; a parent
// gets no new child while one of its children is open, so the pointers stay valid.
class Builder final : public Sax {
 public:
  explicit Builder(const std::string& source) : source_(source) {}

  Value& root() { return root_; }
  bool failed() const { return failed_; }
  std::size_t error_offset() const { return error_offset_; }
  const std::string& error() const { return error_; }

  bool null() override {
    add(Value());
    return true;
  }
  bool boolean(bool b) override {
    Value v;
    v.kind = Value::Kind::Bool;
    v.boolean = b;
    add(std::move(v));
    return true;
  }
  bool number_integer(number_integer_t n) override { return number(static_cast<double>(n)); }
  bool number_unsigned(number_unsigned_t n) override { return number(static_cast<double>(n)); }
  bool number_float(number_float_t x, const string_t&) override { return number(x); }
  bool string(string_t& s) override {
    Value v;
    v.kind = Value::Kind::String;
    v.string = std::move(s);
    add(std::move(v));
    return true;
  }
  bool binary(binary_t&) override { return refuse("no binary values"); }
  bool start_object(std::size_t) override { return open(Value::Kind::Object); }
  bool key(string_t& k) override {
    Value& object = *open_.back();
    if (object.find(k)) return refuse("unique member names, got \"" + k + "\" twice in " + path());
    object.object.emplace_back(std::move(k), Value());
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(Value::Kind::Array); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& e) override {
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1, column
    // 2: <reason>" (or "[json.exception.out_of_range.406] <reason>"): keep only the reason; the
    // line and column are ours, from the byte position.
    std::string reason = e.what();
    if (!reason.empty() && reason[0] == '[') {
      const std::size_t tag = reason.find("] ");
      if (tag != std::string::npos) reason = reason.substr(tag + 2);
    }
    if (reason.rfind("parse error", 0) == 0) {
      const std::size_t colon = reason.find(": ");
      if (colon != std::string::npos) reason = reason.substr(colon + 2);
    }
    failed_ = true;
    error_offset_ = position > 0 ? position - 1 : 0;
    error_ = reason;
    return false;
  }

 private:
  // Sidecars are a few levels deep; the cap keeps a hostile file from building a tree whose
  // (recursive) destruction could exhaust the stack.
  static constexpr std::size_t kMaxDepth = 64;

  bool number(double x) {
    Value v;
    v.kind = Value::Kind::Number;
    v.number = x;
    add(std::move(v));
    return true;
  }

  // The slot of the next value: the root, the pending member or a new array element.
  Value& add(Value v) {
    if (open_.empty()) {
      root_ = std::move(v);
      return root_;
    }
    Value& parent = *open_.back();
    if (parent.is_object()) return parent.object.back().second = std::move(v);
    parent.array.push_back(std::move(v));
    return parent.array.back();
  }

  bool open(Value::Kind kind) {
    if (open_.size() >= kMaxDepth) return refuse("at most 64 nested levels, got deeper nesting");
    Value v;
    v.kind = kind;
    open_.push_back(&add(std::move(v)));
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  // The JSON path of the innermost open container, as callers name members ("fingers[0]").
  std::string path() const {
    std::string out;
    for (std::size_t i = 0; i + 1 < open_.size(); ++i) {
      const Value& parent = *open_[i];
      if (parent.is_object()) {
        out += (out.empty() ? "" : ".") + parent.object.back().first;
      } else {
        out += "[" + std::to_string(parent.array.size() - 1) + "]";
      }
    }
    return out.empty() ? "the top level" : out;
  }

  bool refuse(const std::string& what) {
    fail(source_, ": invalid JSON: expected ", what);
  }

  const std::string& source_;
  Value root_;
  std::vector<Value*> open_;
  bool failed_ = false;
  std::size_t error_offset_ = 0;
  std::string error_;
};

}  // namespace

Value parse(const std::string& text, const std::string& source) {
  Builder builder(source);
  nlohmann::json::sax_parse(text, &builder, nlohmann::json::input_format_t::json, true);
  if (builder.failed()) {
    const auto [line, column] = line_and_column(text, builder.error_offset());
    fail(source, ": invalid JSON at line ", line, ", column ", column, ": ", builder.error());
  }
  return std::move(builder.root());
}

Value parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, ": expected a readable JSON file, got a file that cannot be opened");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

}  // namespace taskwrench::detail::json
