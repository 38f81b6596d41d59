#include "ontology/statement_parser.h"

#include <array>
#include <sstream>
#include <vector>

#include "ontology/concept.h"

namespace kenning::ontology {
namespace {

constexpr std::string_view kForms =
    "  [the robot|it|i ...] [is|am] [not] competent [at SKILL] in CONCEPT\n"
    "  [the robot|it|i ...] [is|am] incompetent [at SKILL] in CONCEPT\n"
    "  [the robot|it|i ...] can|cannot|can't VERB-PHRASE in CONCEPT\n"
    "  [the robot|it|i ...] is able to|is unable to|is not able to VERB-PHRASE in CONCEPT\n"
    "  e.g. \"not competent in nature\", \"competent in corridors\", "
    "\"cannot detect people in forests\", \"not competent at person detection in forests\"";

using Tokens = std::vector<std::string>;

class Cursor {
 public:
  explicit Cursor(Tokens tokens) : tokens_(std::move(tokens)) {}
  bool Done() const { return pos_ >= tokens_.size(); }
  const std::string& Peek(size_t ahead = 0) const {
    static const std::string kEmpty;
    return pos_ + ahead < tokens_.size() ? tokens_[pos_ + ahead] : kEmpty;
  }
  //! Consumes the given words if they come next.
  bool Accept(std::initializer_list<std::string_view> words) {
    size_t i = 0;
    for (std::string_view w : words) {
      if (Peek(i) != w) return false;
      ++i;
    }
    pos_ += i;
    return true;
  }
  template <size_t N>
  bool AcceptAny(const std::array<std::string_view, N>& words) {
    for (std::string_view w : words) {
      if (Peek() == w) {
        ++pos_;
        return true;
      }
    }
    return false;
  }
  //! Consumes tokens up to (not including) the first "in"; false if none.
  bool TakeUntilIn(std::string* out) {
    size_t end = pos_;
    while (end < tokens_.size() && tokens_[end] != "in") ++end;
    if (end == tokens_.size()) return false;
    *out = Join(pos_, end);
    pos_ = end;
    return true;
  }
  std::string TakeRest() {
    std::string out = Join(pos_, tokens_.size());
    pos_ = tokens_.size();
    return out;
  }

 private:
  std::string Join(size_t begin, size_t end) const {
    std::string out;
    for (size_t i = begin; i < end; ++i) {
      if (!out.empty()) out.push_back(' ');
      out += tokens_[i];
    }
    return out;
  }
  Tokens tokens_;
  size_t pos_ = 0;
};

Tokens Tokenize(std::string_view text) {
  std::string normalized = NormalizeName(text);
  while (!normalized.empty() && (normalized.back() == '.' || normalized.back() == '!' ||
                                 normalized.back() == ';' || normalized.back() == ' ')) {
    normalized.pop_back();
  }
  Tokens tokens;
  std::istringstream in(normalized);
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

// Drops "the robot is", "i am", "it's", ... Returns true when the copula was
// negated ("isn't").
bool SkipSubject(Cursor& c) {
  static constexpr std::array<std::string_view, 3> kContracted = {"i'm", "it's", "we're"};
  if (c.AcceptAny(kContracted)) return false;
  if (!c.Accept({"the", "robot"}) && !c.Accept({"this", "robot"}) && !c.Accept({"robot"}) &&
      !c.Accept({"it"}) && !c.Accept({"i"})) {
    c.Accept({"we"});
  }
  static constexpr std::array<std::string_view, 3> kCopula = {"is", "am", "are"};
  if (c.AcceptAny(kCopula)) return false;
  static constexpr std::array<std::string_view, 3> kNegCopula = {"isn't", "aren't", "ain't"};
  if (c.AcceptAny(kNegCopula)) return true;
  return false;
}

std::string Singular(const std::string& word) {
  static const std::array<std::pair<std::string_view, std::string_view>, 6> kIrregular = {
      {{"people", "person"},
       {"persons", "person"},
       {"men", "man"},
       {"women", "woman"},
       {"children", "child"},
       {"pedestrians", "pedestrian"}}};
  for (const auto& [plural, singular] : kIrregular) {
    if (word == plural) return std::string(singular);
  }
  if (word.size() > 3 && word.ends_with("ies")) return word.substr(0, word.size() - 3) + "y";
  if (word.size() > 2 && word.ends_with('s') && !word.ends_with("ss")) {
    return word.substr(0, word.size() - 1);
  }
  return word;
}

// "detect people" -> "person detection"; other phrases are returned as given.
std::string NominaliseSkill(const std::string& phrase) {
  static const std::array<std::pair<std::string_view, std::string_view>, 16> kVerbs = {
      {{"detect", "detection"},
       {"detecting", "detection"},
       {"recognise", "recognition"},
       {"recognising", "recognition"},
       {"recognize", "recognition"},
       {"recognizing", "recognition"},
       {"track", "tracking"},
       {"tracking", "tracking"},
       {"classify", "classification"},
       {"classifying", "classification"},
       {"segment", "segmentation"},
       {"segmenting", "segmentation"},
       {"localise", "localisation"},
       {"localising", "localisation"},
       {"localize", "localization"},
       {"localizing", "localization"}}};
  size_t space = phrase.find(' ');
  if (space == std::string::npos) return phrase;
  std::string verb = phrase.substr(0, space);
  std::string object = phrase.substr(space + 1);
  if (object.find(' ') != std::string::npos) return phrase;  // only "<verb> <noun>"
  for (const auto& [v, noun] : kVerbs) {
    if (verb == v) return Singular(object) + " " + std::string(noun);
  }
  return phrase;
}

Status Rejected(std::string_view text, std::string_view why) {
  std::string message = "cannot read the statement '" + std::string(text) + "' (" +
                        std::string(why) + "); write one of these forms:\n" + std::string(kForms);
  return InvalidArgumentError(std::move(message));
}

// Reads "in CONCEPT" at the cursor.
StatusOr<std::string> ReadConcept(Cursor& c, std::string_view text) {
  if (!c.Accept({"in"})) return Rejected(text, "expected 'in' before the environment");
  static constexpr std::array<std::string_view, 3> kArticles = {"the", "a", "an"};
  if (c.Peek(1) != "") c.AcceptAny(kArticles);
  std::string concept_text = c.TakeRest();
  if (concept_text.empty()) return Rejected(text, "no environment after 'in'");
  return concept_text;
}

}  // namespace

std::string_view AcceptedStatementForms() { return kForms; }

StatusOr<ParsedStatement> ParseStatement(std::string_view text) {
  Cursor c(Tokenize(text));
  if (c.Done()) return Rejected(text, "it is empty");
  ParsedStatement out;
  bool negated = SkipSubject(c);
  if (c.Accept({"not"})) negated = !negated;

  bool verb_form = false;
  bool verb_negated = false;
  if (c.Accept({"incompetent"})) {
    negated = !negated;
  } else if (c.Accept({"can", "not"}) || c.Accept({"cannot"}) || c.Accept({"can't"}) ||
             c.Accept({"unable", "to"})) {
    verb_form = true;
    verb_negated = true;
  } else if (c.Accept({"can"}) || c.Accept({"able", "to"})) {
    verb_form = true;
  } else {
    if (!c.Accept({"competent"})) {
      return Rejected(text, "expected 'competent', 'incompetent', 'can' or 'cannot'");
    }
  }
  out.polarity = (negated != verb_negated) ? Polarity::kNotCompetent : Polarity::kCompetent;

  if (verb_form) {
    std::string phrase;
    if (!c.TakeUntilIn(&phrase)) return Rejected(text, "expected 'in' before the environment");
    if (phrase.empty()) return Rejected(text, "no skill between 'can' and 'in'");
    out.skill = NominaliseSkill(phrase);
  } else if (c.Accept({"at"}) || c.Accept({"for"})) {
    std::string phrase;
    if (!c.TakeUntilIn(&phrase)) return Rejected(text, "expected 'in' before the environment");
    if (phrase.empty()) return Rejected(text, "no skill between 'at' and 'in'");
    out.skill = NominaliseSkill(phrase);
  }
  KENNING_ASSIGN_OR_RETURN(out.concept_text, ReadConcept(c, text));
  return out;
}

}  // namespace kenning::ontology
