#ifndef KENNING_SERVER_EMBEDDING_JSON_H_
#define KENNING_SERVER_EMBEDDING_JSON_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "search/types.h"

namespace kenning::server {

//! A JSON object body with its top-level "embedding" array taken out.
struct SplitBody {
  search::Vector embedding;  //!< the numbers, each rounded to float through double
  std::string rest;          //!< the body with the array replaced by `null`
};

//! The fast path for the robot's per-frame body: a 1280-number array parsed
//! into a JSON document costs more than the assessment's arithmetic. When
//! `body` is an object with exactly one top-level "embedding" member whose
//! value is a flat, non-empty array of at most `max_numbers` strict JSON
//! numbers, each finite as a float, returns them and the rest of the body
//! (every other member untouched, for the ordinary parser). Anything else —
//! malformed text, an escaped key, another value, too many numbers, NaN-like
//! overflow — returns nullopt, and the caller parses the whole body the
//! ordinary way, which reports the precise problem. The numbers equal what
//! the ordinary parser gives (decimal → double → float, correctly rounded),
//! and replacing one valid JSON value by another keeps the rest exactly as
//! valid or invalid as the body was.
std::optional<SplitBody> SplitEmbedding(std::string_view body, size_t max_numbers);

}  // namespace kenning::server

#endif  // KENNING_SERVER_EMBEDDING_JSON_H_
