#include "wordvec/wink_json_tokenizer.h"

namespace kenning::wordvec {
namespace {

constexpr size_t kMaxStringBytes = 1 << 20;

bool IsDigit(int c) { return c >= '0' && c <= '9'; }

std::string Describe(int c) {
  if (c < 0) return "the end of the file";
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  return "byte " + std::to_string(c);
}

}  // namespace

JsonPullParser::JsonPullParser(VectorInput& input, int max_depth)
    : input_(input), max_depth_(max_depth) {}

void JsonPullParser::SkipWhitespace() {
  for (int c = input_.Peek(); c == ' ' || c == '\n' || c == '\r' || c == '\t'; c = input_.Peek()) {
    input_.Get();
  }
}

Status JsonPullParser::Unexpected(const char* expected) {
  if (!input_.status().ok()) return input_.status();
  int c = input_.Peek();
  return ErrorAt(input_.offset(), std::string("expected ") + expected + ", found " + Describe(c) +
                                      (c < 0 ? " (truncated?)" : ""));
}

void JsonPullParser::ValueDone() {
  if (stack_.empty()) {
    done_ = true;
  } else {
    stack_.back() = stack_.back() == State::kObjectValue ? State::kObjectNext : State::kArrayNext;
  }
}

StatusOr<JsonEvent> JsonPullParser::Next() {
  SkipWhitespace();
  offset_ = input_.offset();
  if (stack_.empty()) {
    if (!done_) return Value();
    if (input_.Peek() >= 0) return Unexpected("the end of the file after the JSON value");
    KENNING_RETURN_IF_ERROR(input_.status());
    return JsonEvent::kEnd;
  }
  const State state = stack_.back();
  if (state == State::kObjectValue) return Value();
  const bool in_object = state == State::kObjectFirst || state == State::kObjectNext;
  const int c = input_.Peek();
  if (c == (in_object ? '}' : ']')) {
    input_.Get();
    stack_.pop_back();
    ValueDone();
    return in_object ? JsonEvent::kEndObject : JsonEvent::kEndArray;
  }
  if (state == State::kObjectNext || state == State::kArrayNext) {
    if (c != ',') return Unexpected(in_object ? "',' or '}'" : "',' or ']'");
    input_.Get();
    SkipWhitespace();
    offset_ = input_.offset();
  }
  return in_object ? Key() : Value();
}

StatusOr<JsonEvent> JsonPullParser::Key() {
  if (input_.Peek() != '"') return Unexpected("a member name in double quotes");
  KENNING_RETURN_IF_ERROR(ReadString());
  SkipWhitespace();
  if (input_.Peek() != ':') return Unexpected("':' after the member name");
  input_.Get();
  stack_.back() = State::kObjectValue;
  return JsonEvent::kKey;
}

StatusOr<JsonEvent> JsonPullParser::Value() {
  int c = input_.Peek();
  if (c == '{' || c == '[') {
    if (static_cast<int>(stack_.size()) >= max_depth_) {
      return ErrorAt(offset_, "JSON nested deeper than " + std::to_string(max_depth_) + " levels");
    }
    input_.Get();
    stack_.push_back(c == '{' ? State::kObjectFirst : State::kArrayFirst);
    return c == '{' ? JsonEvent::kBeginObject : JsonEvent::kBeginArray;
  }
  JsonEvent event;
  if (c == '"') {
    KENNING_RETURN_IF_ERROR(ReadString());
    event = JsonEvent::kString;
  } else if (c == '-' || IsDigit(c)) {
    KENNING_RETURN_IF_ERROR(ReadNumber());
    event = JsonEvent::kNumber;
  } else if (c == 't') {
    KENNING_RETURN_IF_ERROR(ReadLiteral("true"));
    event = JsonEvent::kTrue;
  } else if (c == 'f') {
    KENNING_RETURN_IF_ERROR(ReadLiteral("false"));
    event = JsonEvent::kFalse;
  } else if (c == 'n') {
    KENNING_RETURN_IF_ERROR(ReadLiteral("null"));
    event = JsonEvent::kNull;
  } else {
    return Unexpected("a JSON value");
  }
  ValueDone();
  return event;
}

Status JsonPullParser::ReadLiteral(std::string_view literal) {
  for (char expected : literal) {
    if (input_.Peek() != expected) return Unexpected(std::string(literal).c_str());
    input_.Get();
  }
  return Status::Ok();
}

Status JsonPullParser::ReadNumber() {
  text_.clear();
  auto take_digits = [&] {
    size_t before = text_.size();
    while (IsDigit(input_.Peek())) text_.push_back(static_cast<char>(input_.Get()));
    return text_.size() > before;
  };
  if (input_.Peek() == '-') text_.push_back(static_cast<char>(input_.Get()));
  if (input_.Peek() == '0') {
    text_.push_back(static_cast<char>(input_.Get()));
  } else if (!take_digits()) {
    return Unexpected("a digit");
  }
  if (input_.Peek() == '.') {
    text_.push_back(static_cast<char>(input_.Get()));
    if (!take_digits()) return Unexpected("a digit after '.'");
  }
  if (input_.Peek() == 'e' || input_.Peek() == 'E') {
    text_.push_back(static_cast<char>(input_.Get()));
    if (input_.Peek() == '+' || input_.Peek() == '-') {
      text_.push_back(static_cast<char>(input_.Get()));
    }
    if (!take_digits()) return Unexpected("a digit in the exponent");
  }
  return Status::Ok();
}

Status JsonPullParser::ReadHex4(uint32_t* out) {
  *out = 0;
  for (int i = 0; i < 4; ++i) {
    int c = input_.Peek();
    int v = IsDigit(c)               ? c - '0'
            : (c >= 'a' && c <= 'f') ? c - 'a' + 10
            : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                                     : -1;
    if (v < 0) return Unexpected("4 hex digits after \\u");
    input_.Get();
    *out = *out * 16 + static_cast<uint32_t>(v);
  }
  return Status::Ok();
}

void JsonPullParser::AppendUtf8(uint32_t cp) {
  if (cp < 0x80) {
    text_.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    text_.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    text_.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    text_.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    text_.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    text_.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    text_.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    text_.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    text_.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    text_.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

Status JsonPullParser::ReadString() {
  uint64_t start = input_.offset();
  input_.Get();  // the opening quote
  text_.clear();
  for (;;) {
    int c = input_.Get();
    if (c == '"') return Status::Ok();
    if (c < 0) {
      KENNING_RETURN_IF_ERROR(input_.status());
      return ErrorAt(input_.offset(),
                     "the file ends inside the string that starts at byte offset " +
                         std::to_string(start) + " (truncated?)");
    }
    if (c < 0x20) {
      return ErrorAt(input_.offset() - 1, "control character " + std::to_string(c) +
                                              " inside a string (must be escaped)");
    }
    if (text_.size() >= kMaxStringBytes) {
      return ErrorAt(start, "string longer than 1 MiB");
    }
    if (c != '\\') {
      text_.push_back(static_cast<char>(c));
      continue;
    }
    int e = input_.Get();
    switch (e) {
      case '"': text_.push_back('"'); break;
      case '\\': text_.push_back('\\'); break;
      case '/': text_.push_back('/'); break;
      case 'b': text_.push_back('\b'); break;
      case 'f': text_.push_back('\f'); break;
      case 'n': text_.push_back('\n'); break;
      case 'r': text_.push_back('\r'); break;
      case 't': text_.push_back('\t'); break;
      case 'u': {
        uint64_t escape_at = input_.offset() - 2;
        uint32_t cp = 0;
        KENNING_RETURN_IF_ERROR(ReadHex4(&cp));
        if (cp >= 0xDC00 && cp <= 0xDFFF) {
          return ErrorAt(escape_at, "lone low surrogate \\u escape");
        }
        if (cp >= 0xD800 && cp <= 0xDBFF) {
          uint32_t low = 0;
          if (input_.Get() != '\\' || input_.Get() != 'u') {
            return ErrorAt(escape_at, "high surrogate \\u escape without its low half");
          }
          KENNING_RETURN_IF_ERROR(ReadHex4(&low));
          if (low < 0xDC00 || low > 0xDFFF) {
            return ErrorAt(escape_at, "high surrogate \\u escape without its low half");
          }
          cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
        }
        AppendUtf8(cp);
        break;
      }
      default:
        return ErrorAt(input_.offset() - 1, "invalid escape \\" + Describe(e) + " in a string");
    }
  }
}

Status JsonPullParser::SkipValue() {
  size_t depth = stack_.size();
  KENNING_ASSIGN_OR_RETURN(JsonEvent event, Next());
  if (event == JsonEvent::kKey || event == JsonEvent::kEndObject || event == JsonEvent::kEndArray ||
      event == JsonEvent::kEnd) {
    return ErrorAt(offset_, "expected a value");
  }
  while (stack_.size() > depth) {
    KENNING_RETURN_IF_ERROR(Next().status());
  }
  return Status::Ok();
}

}  // namespace kenning::wordvec
