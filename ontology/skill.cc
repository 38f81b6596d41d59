#include "ontology/skill.h"

#include "ontology/concept.h"

namespace kenning::ontology {

StatusOr<std::string> SkillName(std::string_view text) {
  std::string name = NormalizeName(text);
  if (name.empty()) return InvalidArgumentError("a skill needs a name, e.g. 'person detection'");
  if (name.size() > kMaxSkillNameBytes) {
    return InvalidArgumentError("a skill name has at most " + std::to_string(kMaxSkillNameBytes) +
                                " bytes; this one has " + std::to_string(name.size()));
  }
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) {
      return InvalidArgumentError("a skill name must not contain control characters");
    }
  }
  return name;
}

}  // namespace kenning::ontology
