// kenning-full opens PostgreSQL stores (--store postgresql://...); the light
// `kenning` does not link this file or libpq, and hands every command given
// --store to kenning-full (cli/front/hand_over.cc).
#include "ontology/postgres/postgres_store.h"

namespace kenning::cli {
namespace {

const bool kPostgresStores = [] {
  ontology::EnablePostgresStores();
  return true;
}();

}  // namespace
}  // namespace kenning::cli
