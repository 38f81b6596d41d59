// ParseStatement on arbitrary sentences. Besides memory safety it checks the
// contract of statement_parser.h: the parser is case-insensitive, and a
// parsed statement names a non-empty concept and a skill in the normalised
// form names are compared in (lower-case, single spaces, trimmed).

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "ontology/concept.h"
#include "ontology/statement_parser.h"
#include "tests/fuzz/fuzz_check.h"

namespace kenning::fuzz {
namespace {

bool Normalised(const std::string& text) { return ontology::NormalizeName(text) == text; }

std::string AsciiUpper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace
}  // namespace kenning::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kenning;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto parsed = ontology::ParseStatement(text);
  auto upper = ontology::ParseStatement(fuzz::AsciiUpper(text));
  fuzz::Require(parsed.ok() == upper.ok(), "parsing does not depend on letter case");
  if (!parsed.ok()) {
    fuzz::Require(parsed.status().code() == StatusCode::kInvalidArgument,
                  "a rejected sentence is InvalidArgument");
    return 0;
  }
  fuzz::Require(*parsed == *upper, "parsing does not depend on letter case");
  const std::string& concept_text = parsed->concept_text;
  fuzz::Require(!concept_text.empty() && fuzz::Normalised(concept_text),
                "the concept is non-empty and normalised");
  fuzz::Require(fuzz::Normalised(parsed->skill), "the skill is normalised");
  return 0;
}
