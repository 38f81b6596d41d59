#ifndef KENNING_ONTOLOGY_API_TOKEN_H_
#define KENNING_ONTOLOGY_API_TOKEN_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "base/status_or.h"

namespace kenning::ontology {

//! What a token may do; the server maps roles to allowed routes.
enum class Role { kRobot, kExpert, kAuditor, kAdmin };

std::string_view RoleName(Role role);  //!< "robot", "expert", "auditor", "admin"
StatusOr<Role> ParseRole(std::string_view name);

//! A token as stored: only the SHA-256 of its text is kept.
struct ApiToken {
  int64_t id = 0;
  std::string name;  //!< who or what holds it ("robot-7", "alice")
  Role role = Role::kRobot;
  std::string created_by;
  std::string created_at;
  std::string expires_at;  //!< empty: never
  std::string revoked_at;  //!< empty: not revoked

  friend bool operator==(const ApiToken&, const ApiToken&) = default;
};

//! A fresh token: the plaintext exists only here, once.
struct NewToken {
  ApiToken token;
  std::string plaintext;
};

//! "kn_" + base64url (no padding) of 32 bytes from OpenSSL RAND_bytes (256
//! bits). Internal on RNG failure.
StatusOr<std::string> GenerateTokenText();

//! Hex SHA-256 of the token text: the stored lookup key.
std::string HashTokenText(std::string_view text);

//! RFC 4648 §5 base64url without padding.
std::string Base64UrlEncode(const unsigned char* data, size_t size);

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_API_TOKEN_H_
