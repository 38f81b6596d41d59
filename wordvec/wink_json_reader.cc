#include "wordvec/wink_json_reader.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <vector>

#include "wordvec/vector_readers_formats.h"
#include "wordvec/wink_json_tokenizer.h"

namespace kenning::wordvec {
namespace {

constexpr double kNormTolerance = 1e-5;

std::optional<uint64_t> ParseIndex(const std::string& text) {
  uint64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

class WinkReader {
 public:
  WinkReader(VectorInput& input, VectorFileWriter& writer)
      : input_(input), writer_(writer), json_(input) {}

  StatusOr<std::string> Read();

 private:
  Status Expect(JsonEvent want, const char* what) {
    KENNING_ASSIGN_OR_RETURN(JsonEvent got, json_.Next());
    if (got != want) return json_.ErrorAt(json_.offset(), std::string("expected ") + what);
    return Status::Ok();
  }
  Status ReadInteger(const std::string& key, std::optional<uint64_t>* out);
  Status ReadWords();
  Status ReadVectors();
  Status ReadVector(const std::string& word, uint64_t at);
  Status Check();

  VectorInput& input_;
  VectorFileWriter& writer_;
  JsonPullParser json_;
  std::optional<uint64_t> precision_, l2norm_index_, word_index_, size_, dimensions_;
  bool words_seen_ = false;
  bool vectors_seen_ = false;
  uint64_t vector_count_ = 0;
  double max_norm_error_ = 0;
  std::vector<std::string> skipped_;
  std::vector<float> row_;
  std::string tail_[2];  // texts of the last two numbers of a vector
};

StatusOr<std::string> WinkReader::Read() {
  KENNING_RETURN_IF_ERROR(Expect(JsonEvent::kBeginObject, "a JSON object ('{')"));
  std::set<std::string> keys;
  for (;;) {
    KENNING_ASSIGN_OR_RETURN(JsonEvent event, json_.Next());
    if (event == JsonEvent::kEndObject) break;
    std::string key = json_.text();
    if (!keys.insert(key).second) {
      return json_.ErrorAt(json_.offset(), "duplicate top-level key \"" + key + "\"");
    }
    if (key == "precision") {
      KENNING_RETURN_IF_ERROR(ReadInteger(key, &precision_));
    } else if (key == "l2NormIndex") {
      KENNING_RETURN_IF_ERROR(ReadInteger(key, &l2norm_index_));
    } else if (key == "wordIndex") {
      KENNING_RETURN_IF_ERROR(ReadInteger(key, &word_index_));
    } else if (key == "size") {
      KENNING_RETURN_IF_ERROR(ReadInteger(key, &size_));
      writer_.Reserve(ReserveHint(*size_, input_));
    } else if (key == "dimensions") {
      uint64_t at = json_.offset();
      KENNING_RETURN_IF_ERROR(ReadInteger(key, &dimensions_));
      if (*dimensions_ > kvec::kMaxDim || (writer_.dim() != 0 && writer_.dim() != *dimensions_)) {
        return json_.ErrorAt(at, "\"dimensions\" " + std::to_string(*dimensions_) +
                                     " does not match the vectors (" +
                                     std::to_string(writer_.dim()) + " values)");
      }
      KENNING_RETURN_IF_ERROR(writer_.SetDimension(static_cast<uint32_t>(*dimensions_)));
    } else if (key == "words") {
      KENNING_RETURN_IF_ERROR(ReadWords());
    } else if (key == "vectors") {
      KENNING_RETURN_IF_ERROR(ReadVectors());
    } else {
      skipped_.push_back(key);
      KENNING_RETURN_IF_ERROR(json_.SkipValue());
    }
  }
  KENNING_RETURN_IF_ERROR(Expect(JsonEvent::kEnd, "the end of the file after the object"));
  KENNING_RETURN_IF_ERROR(Check());
  nlohmann::json extra = {{"max_l2norm_deviation", max_norm_error_}};
  if (precision_) extra["precision"] = *precision_;
  if (!skipped_.empty()) extra["skipped_keys"] = skipped_;
  // Skipped keys are raw bytes from the file: invalid UTF-8 is replaced, not thrown.
  return extra.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Status WinkReader::ReadInteger(const std::string& key, std::optional<uint64_t>* out) {
  KENNING_ASSIGN_OR_RETURN(JsonEvent event, json_.Next());
  std::optional<uint64_t> value =
      event == JsonEvent::kNumber ? ParseIndex(json_.text()) : std::nullopt;
  if (!value) {
    return json_.ErrorAt(json_.offset(), "\"" + key + "\" must be a non-negative integer");
  }
  *out = value;
  return Status::Ok();
}

Status WinkReader::ReadWords() {
  KENNING_RETURN_IF_ERROR(Expect(JsonEvent::kBeginArray, "an array of words after \"words\""));
  words_seen_ = true;
  for (uint64_t position = 0;; ++position) {
    KENNING_ASSIGN_OR_RETURN(JsonEvent event, json_.Next());
    if (event == JsonEvent::kEndArray) {
      if (vectors_seen_ && position != writer_.size()) {
        return json_.ErrorAt(json_.offset(), "\"words\" has " + std::to_string(position) +
                                                 " entries but \"vectors\" " +
                                                 std::to_string(writer_.size()));
      }
      return Status::Ok();
    }
    std::string where = "word " + std::to_string(position) + " of \"words\"";
    if (event != JsonEvent::kString) {
      return json_.ErrorAt(json_.offset(), where + " is not a string");
    }
    if (!vectors_seen_) {
      Status s = writer_.AddWord(json_.text()).status();
      if (!s.ok()) return json_.ErrorAt(json_.offset(), where + ": " + s.message());
    } else if (position >= writer_.size() || writer_.word(position) != json_.text()) {
      return json_.ErrorAt(json_.offset(), where + " '" + json_.text() +
                                               "' differs from the vector with that index");
    }
  }
}

Status WinkReader::ReadVectors() {
  KENNING_RETURN_IF_ERROR(Expect(JsonEvent::kBeginObject, "an object after \"vectors\""));
  vectors_seen_ = true;
  for (;;) {
    KENNING_ASSIGN_OR_RETURN(JsonEvent event, json_.Next());
    if (event == JsonEvent::kEndObject) return Status::Ok();
    std::string word = json_.text();
    KENNING_RETURN_IF_ERROR(ReadVector(word, json_.offset()));
    ++vector_count_;
  }
}

Status WinkReader::ReadVector(const std::string& word, uint64_t at) {
  KENNING_ASSIGN_OR_RETURN(JsonEvent event, json_.Next());
  if (event != JsonEvent::kBeginArray) {
    return json_.ErrorAt(json_.offset(), "the vector of '" + word + "' is not an array");
  }
  const uint64_t dim = writer_.dim();
  row_.clear();
  size_t n = 0;
  for (;; ++n) {
    KENNING_ASSIGN_OR_RETURN(event, json_.Next());
    if (event == JsonEvent::kEndArray) break;
    if (event != JsonEvent::kNumber) {
      return json_.ErrorAt(json_.offset(), "element " + std::to_string(n) + " of the vector of '" +
                                               word + "' is not a number");
    }
    if (dim != 0 && n >= dim + 2) {
      return json_.ErrorAt(at, "the vector of '" + word + "' has more than " +
                                   std::to_string(dim + 2) + " values; expected " +
                                   std::to_string(dim) + " dimensions, then l2norm and index");
    }
    float value = 0;
    if (!ParseFloatToken(json_.text(), &value)) {
      return json_.ErrorAt(json_.offset(),
                           "element " + std::to_string(n) + " of '" + word + "' is not a number");
    }
    row_.push_back(value);
    tail_[0].swap(tail_[1]);
    tail_[1] = json_.text();
  }
  if (dim == 0 && n >= 3) KENNING_RETURN_IF_ERROR(writer_.SetDimension(n - 2));
  if (writer_.dim() == 0 || n != writer_.dim() + 2) {
    return json_.ErrorAt(at, "the vector of '" + word + "' has " + std::to_string(n) +
                                 " values; expected " + std::to_string(writer_.dim() + 2) + " (" +
                                 std::to_string(writer_.dim()) +
                                 " dimensions, then l2norm and index)");
  }
  double stored_norm = std::strtod(tail_[0].c_str(), nullptr);
  std::optional<uint64_t> index = ParseIndex(tail_[1]);
  if (!index) {
    return json_.ErrorAt(
        at, "the index of '" + word + "' (" + tail_[1] + ") is not a non-negative integer");
  }
  uint64_t expected = writer_.size();
  if (words_seen_) {
    std::optional<uint64_t> position = writer_.Find(word);
    if (!position) return json_.ErrorAt(at, "'" + word + "' has a vector but is not in \"words\"");
    expected = *position;
  }
  if (*index != expected) {
    return json_.ErrorAt(at, "the index of '" + word + "' is " + tail_[1] + " but its position " +
                                 (words_seen_ ? "in \"words\"" : "in \"vectors\"") + " is " +
                                 std::to_string(expected));
  }
  double sum = 0;
  for (uint64_t j = 0; j < writer_.dim(); ++j) sum += double{row_[j]} * row_[j];
  double deviation = std::abs(std::sqrt(sum) - stored_norm);
  if (std::isfinite(sum) && deviation > kNormTolerance * std::max(1.0, stored_norm)) {
    return json_.ErrorAt(at, "the l2norm of '" + word + "' is " + tail_[0] +
                                 " but its values have norm " + std::to_string(std::sqrt(sum)));
  }
  if (std::isfinite(deviation)) max_norm_error_ = std::max(max_norm_error_, deviation);
  Status s =
      words_seen_ ? writer_.SetRow(expected, row_.data()) : writer_.Append(word, row_.data());
  if (!s.ok()) return json_.ErrorAt(at, s.message());
  return Status::Ok();
}

Status WinkReader::Check() {
  auto fail = [&](const std::string& message) {
    return InvalidArgumentError("'" + input_.name() + "': " + message);
  };
  if (!words_seen_ || !vectors_seen_) {
    return fail(std::string("no \"") + (words_seen_ ? "vectors" : "words") +
                "\" key; is this a wink-embeddings JSON file?");
  }
  if (std::optional<uint64_t> missing = writer_.FirstWordWithoutRow()) {
    return fail(std::to_string(writer_.size() - vector_count_) +
                " words of \"words\" have no entry in \"vectors\" (the first is '" +
                std::string(writer_.word(*missing)) + "')");
  }
  if (size_ && *size_ != writer_.size()) {
    return fail("\"size\" is " + std::to_string(*size_) + " but there are " +
                std::to_string(writer_.size()) + " words");
  }
  if (l2norm_index_ && *l2norm_index_ != writer_.dim()) {
    return fail("\"l2NormIndex\" is " + std::to_string(*l2norm_index_) + ", expected " +
                std::to_string(writer_.dim()));
  }
  if (word_index_ && *word_index_ != writer_.dim() + 1) {
    return fail("\"wordIndex\" is " + std::to_string(*word_index_) + ", expected " +
                std::to_string(writer_.dim() + 1));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<std::string> ReadWinkJson(VectorInput& input, VectorFileWriter& writer) {
  return WinkReader(input, writer).Read();
}

}  // namespace kenning::wordvec
