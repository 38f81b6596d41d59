#ifndef KENNING_SERVER_ROUTE_H_
#define KENNING_SERVER_ROUTE_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ontology/api_token.h"
#include "ontology/audit_record.h"
#include "server/http.h"

namespace kenning::server {

//! Who may call a route: a set of roles, or anybody.
enum RoleSet : unsigned {
  kRobot = 1u << 0,
  kExpert = 1u << 1,
  kAuditor = 1u << 2,
  kAdmin = 1u << 3,
  kAnyRole = kRobot | kExpert | kAuditor | kAdmin,
  kPublic = 1u << 4,  //!< no token needed
};

unsigned RoleBit(ontology::Role role);

//! What a handler gets: the request, the path's {parameters}, and the
//! authenticated caller (empty name and no role for public routes).
struct RequestContext {
  const HttpRequest& http;
  std::map<std::string, std::string> params;
  ontology::Actor actor;
  unsigned role = 0;  //!< the caller's RoleBit, 0 when unauthenticated

  //! A {name} path parameter as a positive integer id; throws a 404
  //! Problem ("no <what> <text>") when it is not one.
  int64_t Id(const std::string& name, const std::string& what) const;
  bool Is(unsigned roles) const { return (role & roles) != 0; }
};

using RouteHandler = std::function<HttpResponse(RequestContext&)>;

//! One row of the API's route table.
struct Route {
  std::string method;   //!< "GET", "POST", "PUT", "DELETE"
  std::string pattern;  //!< "/v1/prompts/{id}/answer"
  unsigned roles = 0;   //!< RoleSet bits
  RouteHandler handler;
};

}  // namespace kenning::server

#endif  // KENNING_SERVER_ROUTE_H_
