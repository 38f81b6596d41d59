#ifndef KENNING_BASE_UTC_TIME_H_
#define KENNING_BASE_UTC_TIME_H_

#include <ctime>
#include <string>

namespace kenning {

//! "2026-12-21T22:50:00Z": a time in whole seconds, UTC, ISO-8601, as the
//! files kenning writes (vector files, calibration reports) carry it. The
//! store's rows use milliseconds (ontology/clock.h).
std::string FormatUtcSeconds(std::time_t t);

//! Now, or SOURCE_DATE_EPOCH (seconds since the epoch, the reproducible-builds
//! convention) when it is set to a number ≥ 0, so that one input converts to
//! the same bytes every time.
std::time_t NowOrSourceDateEpoch();

}  // namespace kenning

#endif  // KENNING_BASE_UTC_TIME_H_
