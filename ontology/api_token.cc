#include "ontology/api_token.h"

#include <openssl/rand.h>

#include <array>

#include "base/sha256.h"

namespace kenning::ontology {

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kRobot: return "robot";
    case Role::kExpert: return "expert";
    case Role::kAuditor: return "auditor";
    case Role::kAdmin: return "admin";
  }
  return "robot";
}

StatusOr<Role> ParseRole(std::string_view name) {
  for (Role role : {Role::kRobot, Role::kExpert, Role::kAuditor, Role::kAdmin}) {
    if (name == RoleName(role)) return role;
  }
  return InvalidArgumentError("unknown role '" + std::string(name) +
                              "'; use robot, expert, auditor or admin");
}

std::string Base64UrlEncode(const unsigned char* data, size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  std::string out;
  out.reserve((size * 4 + 2) / 3);
  size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8) | data[i + 2];
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (size - i == 1) {
    uint32_t v = uint32_t{data[i]} << 16;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
  } else if (size - i == 2) {
    uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
  }
  return out;
}

StatusOr<std::string> GenerateTokenText() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    return InternalError("the random number generator failed; cannot create a token");
  }
  return "kn_" + Base64UrlEncode(bytes.data(), bytes.size());
}

std::string HashTokenText(std::string_view text) { return Sha256Hex(text); }

}  // namespace kenning::ontology
