#ifndef KENNING_ONTOLOGY_CLOCK_H_
#define KENNING_ONTOLOGY_CLOCK_H_

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::ontology {

//! Milliseconds since the Unix epoch (UTC). Thread-safe.
int64_t NowUnixMillis();

//! A source of the current time in Unix milliseconds; stores take one so tests
//! can fix time (token expiry, audit time ranges).
using Clock = std::function<int64_t()>;

//! "2024-05-01T12:34:56.789Z": UTC ISO-8601 with milliseconds. Every time
//! kenning persists has this form, so times compare correctly as strings.
std::string FormatUtcMillis(int64_t unix_ms);

//! Parses "YYYY-MM-DD", "YYYY-MM-DDTHH:MM[:SS[.fff]]" with an optional "Z"
//! (UTC; no other offsets) into Unix milliseconds. InvalidArgument otherwise.
StatusOr<int64_t> ParseUtcMillis(std::string_view text);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_CLOCK_H_
