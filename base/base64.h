#ifndef KENNING_BASE_BASE64_H_
#define KENNING_BASE_BASE64_H_

#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning {

//! Decodes RFC 4648 base64 (standard or URL-safe alphabet, padding optional,
//! ASCII white space ignored; a "data:...;base64," prefix is skipped).
//! InvalidArgument naming the first bad character's offset.
StatusOr<std::string> Base64Decode(std::string_view text);

//! Standard alphabet with padding.
std::string Base64Encode(std::string_view bytes);

}  // namespace kenning

#endif  // KENNING_BASE_BASE64_H_
