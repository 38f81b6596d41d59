#include "ontology/sql_connection.h"

#include <bit>
#include <cstring>

namespace kenning::ontology {

static_assert(std::endian::native == std::endian::little,
              "embeddings are stored as little-endian float32 bytes");

Status SqlQuery::Run() {
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool row, Step());
    if (!row) return Status::Ok();
  }
}

Status SqlQuery::ForEachRow(const std::function<Status()>& row) {
  while (true) {
    KENNING_ASSIGN_OR_RETURN(bool more, Step());
    if (!more) return Status::Ok();
    KENNING_RETURN_IF_ERROR(row());
  }
}

StatusOr<int64_t> SqlQuery::RunReturningId() {
  KENNING_ASSIGN_OR_RETURN(bool row, Step());
  if (!row) return InternalError("an INSERT ... RETURNING id returned no row");
  int64_t id = Int(0);
  KENNING_RETURN_IF_ERROR(Run());
  return id;
}

std::optional<int64_t> SqlQuery::OptionalInt(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Int(column);
}

std::optional<double> SqlQuery::OptionalDouble(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Double(column);
}

StatusOr<std::vector<float>> SqlQuery::Floats(int column, int64_t dim) const {
  const std::string bytes = Blob(column);
  const size_t size = bytes.size();
  if (size % sizeof(float) != 0 || (dim >= 0 && size != static_cast<size_t>(dim) * sizeof(float))) {
    return DataLossError("a stored embedding has " + std::to_string(size) +
                         " bytes, which does not match its recorded dimension " +
                         std::to_string(dim));
  }
  std::vector<float> out(size / sizeof(float));
  if (size > 0) std::memcpy(out.data(), bytes.data(), size);
  return out;
}

StatusOr<int64_t> SqlConnection::QueryInt(std::string_view sql) {
  KENNING_ASSIGN_OR_RETURN(SqlQuery query, Prepare(sql));
  KENNING_ASSIGN_OR_RETURN(bool row, query.Step());
  if (!row) return NotFoundError("no row for '" + std::string(sql) + "'");
  return query.Int(0);
}

}  // namespace kenning::ontology
