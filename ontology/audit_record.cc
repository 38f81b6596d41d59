#include "ontology/audit_record.h"

#include <cstdlib>

namespace kenning::ontology {

Actor LocalOperator() {
  const char* user = std::getenv("USER");
  return {std::string("operator") + (user != nullptr && *user != 0 ? std::string(":") + user : ""),
          "admin"};
}

}  // namespace kenning::ontology
