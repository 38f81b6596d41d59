// `kenning token create|list|revoke`: API tokens in the store of --data DIR
// (or --store URI).

#include <cstdio>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "cli/command_table.h"
#include "ontology/clock.h"
#include "ontology/store_location.h"

namespace kenning::cli {
namespace {

struct TokenOptions {
  std::string data;
  std::string store;
  std::string role;
  std::string name;
  int expires_days = 0;
  int64_t id = 0;
};

void RunCreate(const TokenOptions& o) {
  auto role = ontology::ParseRole(o.role);
  if (!role.ok()) Fail(role.status());
  if (o.expires_days < 0) Fail(InvalidArgumentError("--expires-days must be 0 (never) or more"));
  std::string expires;
  if (o.expires_days > 0) {
    expires = ontology::FormatUtcMillis(ontology::NowUnixMillis() +
                                        int64_t{o.expires_days} * 24 * 3600 * 1000);
  }
  auto store = ontology::OpenStoreAt({o.data, o.store});
  if (!store.ok()) Fail(store.status());
  auto token = (*store)->CreateToken(o.name, *role, expires, ontology::LocalOperator());
  if (!token.ok()) Fail(token.status());
  // Only the token on stdout, so `TOKEN=$(kenning token create ...)` works.
  std::printf("%s\n", token->plaintext.c_str());
  std::fprintf(stderr, "kenning: token %lld for '%s' (%s)%s%s; it is shown only once\n",
               static_cast<long long>(token->token.id), token->token.name.c_str(), o.role.c_str(),
               expires.empty() ? "" : ", expires ", expires.c_str());
}

void RunList(const TokenOptions& o) {
  auto store = ontology::OpenStoreAt({o.data, o.store}, ontology::StoreAccess::kExisting);
  if (!store.ok()) Fail(store.status());
  auto tokens = (*store)->ListTokens();
  if (!tokens.ok()) Fail(tokens.status());
  std::printf("%-5s %-24s %-8s %-24s %-24s %s\n", "id", "name", "role", "created", "expires",
              "revoked");
  for (const ontology::ApiToken& t : *tokens) {
    std::printf("%-5lld %-24s %-8s %-24s %-24s %s\n", static_cast<long long>(t.id), t.name.c_str(),
                std::string(ontology::RoleName(t.role)).c_str(), t.created_at.c_str(),
                t.expires_at.empty() ? "never" : t.expires_at.c_str(),
                t.revoked_at.empty() ? "-" : t.revoked_at.c_str());
  }
}

void RunRevoke(const TokenOptions& o) {
  auto store = ontology::OpenStoreAt({o.data, o.store}, ontology::StoreAccess::kExisting);
  if (!store.ok()) Fail(store.status());
  Status status = (*store)->RevokeToken(o.id, ontology::LocalOperator());
  if (!status.ok()) Fail(status);
  std::printf("revoked token %lld\n", static_cast<long long>(o.id));
}

static CommandRegistration reg(Command("token").order, [](CLI::App& root) {
  auto o = std::make_shared<TokenOptions>();
  auto* token = AddCommand(root, "token");
  token->require_subcommand(1);
  auto add_data = [&](CLI::App* sub) {
    AddStoreOption(sub, &o->store,
                   sub->add_option("--data", o->data, "Data folder holding kenning.db"));
  };

  auto* create = token->add_subcommand("create", "Create a token and print it (once) on stdout");
  add_data(create);
  create->add_option("--role", o->role, "robot, expert, auditor or admin")->required();
  create->add_option("--name", o->name, "Who holds the token (robot id, person)")->required();
  create->add_option("--expires-days", o->expires_days, "Days until it expires (0: never)");
  create->callback([o] { RunCreate(*o); });

  auto* list = token->add_subcommand("list", "List tokens (never their text)");
  add_data(list);
  list->callback([o] { RunList(*o); });

  auto* revoke = token->add_subcommand("revoke", "Revoke a token by id");
  add_data(revoke);
  revoke->add_option("id", o->id, "Token id (see 'kenning token list')")->required();
  revoke->callback([o] { RunRevoke(*o); });
});

}  // namespace
}  // namespace kenning::cli
