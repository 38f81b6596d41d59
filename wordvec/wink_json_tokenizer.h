#ifndef KENNING_WORDVEC_WINK_JSON_TOKENIZER_H_
#define KENNING_WORDVEC_WINK_JSON_TOKENIZER_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"
#include "wordvec/vector_readers_input.h"

namespace kenning::wordvec {

//! What JsonPullParser::Next() found.
enum class JsonEvent {
  kBeginObject,
  kEndObject,
  kBeginArray,
  kEndArray,
  kKey,     //!< an object member's name; text() holds it, unescaped
  kString,  //!< text() holds the value, unescaped (UTF-8)
  kNumber,  //!< text() holds the number exactly as written (RFC 8259 grammar)
  kTrue,
  kFalse,
  kNull,
  kEnd,  //!< the top-level value is complete and only whitespace follows
};

//! A streaming (pull) JSON parser over a VectorInput: it holds one token and
//! the stack of open containers, never the document, so a 300 MB file parses
//! in constant memory. It enforces the whole grammar (RFC 8259): separators,
//! nesting, string escapes (\uXXXX with surrogate pairs -> UTF-8), number
//! syntax, a single top-level value. Errors name the file and byte offset.
//! Not thread-safe.
class JsonPullParser {
 public:
  //! `max_depth` bounds nesting (deeper input is an error, not a crash).
  explicit JsonPullParser(VectorInput& input, int max_depth = 64);

  //! The next event; InvalidArgument/DataLoss on malformed or truncated input.
  StatusOr<JsonEvent> Next();
  //! Skips the next whole value (after a kKey, or where an array element is due).
  Status SkipValue();

  //! The key, string or number text of the last event.
  const std::string& text() const { return text_; }
  //! Byte offset at which the last event started.
  uint64_t offset() const { return offset_; }
  //! Open containers.
  size_t depth() const { return stack_.size(); }

  //! InvalidArgument (DataLoss at the end of the file) naming the file and `offset`.
  Status ErrorAt(uint64_t offset, const std::string& message) const {
    return input_.ErrorAtOffset(offset, message);
  }

 private:
  enum class State { kObjectFirst, kObjectValue, kObjectNext, kArrayFirst, kArrayNext };

  void SkipWhitespace();
  StatusOr<JsonEvent> Value();
  StatusOr<JsonEvent> Key();
  Status ReadString();
  Status ReadNumber();
  Status ReadLiteral(std::string_view literal);
  Status ReadHex4(uint32_t* out);
  void AppendUtf8(uint32_t code_point);
  //! After a complete value: the parent expects ',' or its end.
  void ValueDone();
  Status Unexpected(const char* expected);

  VectorInput& input_;
  int max_depth_;
  std::vector<State> stack_;
  bool done_ = false;
  std::string text_;
  uint64_t offset_ = 0;
};

}  // namespace kenning::wordvec

#endif  // KENNING_WORDVEC_WINK_JSON_TOKENIZER_H_
