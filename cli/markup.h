#ifndef KENNING_CLI_MARKUP_H_
#define KENNING_CLI_MARKUP_H_

#include <string>
#include <string_view>

namespace kenning::cli {

//! `text` safe inside SVG/HTML text and double-quoted attributes: & < > " '
//! replaced by entities.
inline std::string EscapeMarkup(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace kenning::cli

#endif  // KENNING_CLI_MARKUP_H_
