// A small, dependency-free JSON reader: enough of RFC 8259 to read an exported policy
// (srl/policy.h) without a JSON library. Numbers are read exactly (std::from_chars), in
// any locale; nesting is limited so that hostile input cannot exhaust the stack.
#ifndef SRL_POLICY_JSON_H_
#define SRL_POLICY_JSON_H_

#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace srl::policy_json {

struct Member;

// One parsed JSON value; object members keep their order.
struct Value {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Value> array;
  std::vector<Member> object;

  // The member `key` of an object; nullptr when absent or when this is not an object.
  const Value* Find(std::string_view key) const;
};

// One member of an object. (Not a std::pair: a pair of an incomplete type is refused by
// some standard libraries.)
struct Member {
  std::string name;
  Value value;
};

inline const Value* Value::Find(std::string_view key) const {
  for (const Member& m : object) {
    if (m.name == key) return &m.value;
  }
  return nullptr;
}

namespace detail {

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Value Document() {
    Value v = Parse(0);
    SkipSpace();
    if (pos_ != text_.size()) Fail("unexpected text after the document");
    return v;
  }

 private:
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at byte " + std::to_string(pos_));
  }
  void SkipSpace() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' || text_[pos_] == '\r')) {
      ++pos_;
    }
  }
  char Peek() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail("unexpected end of input");
    return text_[pos_];
  }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  void Literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) Fail("invalid literal");
    pos_ += word.size();
  }

  Value Parse(int depth) {
    if (depth >= kMaxDepth) Fail("nesting deeper than 64");
    Value v;
    switch (Peek()) {
      case '{':
        v.type = Value::Type::kObject;
        ++pos_;
        if (Peek() == '}') {
          ++pos_;
          return v;
        }
        do {
          if (Peek() != '"') Fail("expected a member name");
          std::string name = String();
          Expect(':');
          v.object.push_back(Member{std::move(name), Parse(depth + 1)});
        } while (Comma());
        Expect('}');
        return v;
      case '[':
        v.type = Value::Type::kArray;
        ++pos_;
        if (Peek() == ']') {
          ++pos_;
          return v;
        }
        do {
          v.array.push_back(Parse(depth + 1));
        } while (Comma());
        Expect(']');
        return v;
      case '"':
        v.type = Value::Type::kString;
        v.string = String();
        return v;
      case 't':
      case 'f':
        v.type = Value::Type::kBool;
        v.boolean = text_[pos_] == 't';
        Literal(v.boolean ? "true" : "false");
        return v;
      case 'n':
        Literal("null");
        return v;
      default:
        v.type = Value::Type::kNumber;
        v.number = Number();
        return v;
    }
  }

  bool Comma() {
    if (Peek() != ',') return false;
    ++pos_;
    return true;
  }

  double Number() {
    const char* first = text_.data() + pos_;
    const char* last = text_.data() + text_.size();
    if (first != last && *first == '+') Fail("invalid number");
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error != std::errc() || end == first) Fail("invalid number");
    pos_ += static_cast<size_t>(end - first);
    return value;
  }

  // A string's text; \uXXXX escapes are written as UTF-8 (surrogate pairs joined).
  std::string String() {
    ++pos_;  // the opening quote
    std::string out;
    while (true) {
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char c = text_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) Fail("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char e = text_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u':
          AppendUtf8(out, CodePoint());
          break;
        default:
          Fail("invalid escape");
      }
    }
  }

  uint32_t Hex4() {
    if (text_.size() - pos_ < 4) Fail("short \\u escape");
    uint32_t value = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_++];
      value <<= 4;
      if (c >= '0' && c <= '9')
        value |= static_cast<uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f')
        value |= static_cast<uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        value |= static_cast<uint32_t>(c - 'A' + 10);
      else
        Fail("invalid \\u escape");
    }
    return value;
  }

  uint32_t CodePoint() {
    const uint32_t high = Hex4();
    if (high < 0xD800 || high > 0xDFFF) return high;
    if (high > 0xDBFF || text_.substr(pos_, 2) != "\\u") Fail("unpaired surrogate");
    pos_ += 2;
    const uint32_t low = Hex4();
    if (low < 0xDC00 || low > 0xDFFF) Fail("unpaired surrogate");
    return 0x10000 + ((high - 0xD800) << 10) + (low - 0xDC00);
  }

  static void AppendUtf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::string_view text_;
  size_t pos_ = 0;
};

}  // namespace detail

// Parses one JSON document; throws std::runtime_error naming the problem and its byte offset.
inline Value Parse(std::string_view text) { return detail::Parser(text).Document(); }

}  // namespace srl::policy_json

#endif  // SRL_POLICY_JSON_H_
