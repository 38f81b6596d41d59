#include "ontology/postgres/postgres_connection.h"

#include <libpq-fe.h>

#include <charconv>
#include <cstdlib>
#include <optional>
#include <vector>

namespace kenning::ontology {

void PgResultDeleter::operator()(pg_result* result) const { PQclear(result); }

namespace {

// The server's message (its primary text for a failed statement, else
// libpq's), on one line.
std::string ServerMessage(PGconn* conn, const PGresult* result) {
  const char* primary =
      result != nullptr ? PQresultErrorField(result, PG_DIAG_MESSAGE_PRIMARY) : nullptr;
  std::string text = primary != nullptr ? primary : (conn ? PQerrorMessage(conn) : "");
  if (text.empty() && result != nullptr) text = PQresultErrorMessage(result);
  std::string message;
  for (char c : text) {
    const bool space = c == '\n' || c == '\t' || c == '\r' || c == ' ';
    if (!space) {
      message.push_back(c);
    } else if (!message.empty() && message.back() != ' ') {
      message.push_back(' ');
    }
  }
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "no message from the server" : message;
}

bool Succeeded(const PGresult* result) {
  if (result == nullptr) return false;
  ExecStatusType status = PQresultStatus(result);
  return status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK;
}

}  // namespace

Status PostgresError(PGconn* conn, const PGresult* result, std::string_view what) {
  const std::string message = std::string(what) + ": " + ServerMessage(conn, result);
  const char* field = result != nullptr ? PQresultErrorField(result, PG_DIAG_SQLSTATE) : nullptr;
  const std::string state = field != nullptr ? field : "";
  if (state.empty() || (conn != nullptr && PQstatus(conn) == CONNECTION_BAD) ||
      state.starts_with("08") || state == "57P01" || state == "57P02" || state == "57P03") {
    return UnavailableError(message +
                            "; the connection to PostgreSQL was lost or refused, so nothing "
                            "was saved: check that the server runs, then retry");
  }
  if (state == "40001" || state == "40P01" || state == "55P03" || state == "57014") {
    return UnavailableError(message + "; the database is busy, retry");
  }
  if (state.starts_with("53")) {
    return UnavailableError(message +
                            "; the PostgreSQL server is out of disk, memory or connections, so "
                            "nothing was saved: free them on the server, then retry");
  }
  if (state.starts_with("23")) return ConflictError(message);
  if (state.starts_with("22")) return InvalidArgumentError(message);
  if (state == "XX001" || state == "XX002") {
    return DataLossError(message + "; the database is damaged, restore a backup");
  }
  if (state.starts_with("28") || state.starts_with("42501") || state == "3D000") {
    return FailedPreconditionError(message + "; check the user's rights on the database");
  }
  return InternalError(message + " (SQLSTATE " + state + ")");
}

std::string PostgresPlaceholders(std::string_view sql) {
  std::string out;
  out.reserve(sql.size() + 16);
  int largest = 0;
  char quote = 0;
  for (size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (quote != 0) {
      if (c == quote) quote = 0;  // a doubled quote reopens at the next character
      out.push_back(c);
    } else if (c == '\'' || c == '"') {
      quote = c;
      out.push_back(c);
    } else if (c == '?') {
      size_t end = i + 1;
      while (end < sql.size() && sql[end] >= '0' && sql[end] <= '9') ++end;
      int number = largest + 1;
      if (end > i + 1) std::from_chars(sql.data() + i + 1, sql.data() + end, number);
      largest = std::max(largest, number);
      out += "$" + std::to_string(number);
      i = end - 1;
    } else {
      out.push_back(c);
    }
  }
  return out;
}

// One statement: parameters collected by Bind*, run by the first Step.
class PostgresCursor final : public SqlCursor {
 public:
  PostgresCursor(PostgresConnection& db, std::string sql) : db_(db), sql_(std::move(sql)) {}

  void BindInt(int index, int64_t value) override { Set(index, std::to_string(value), false); }
  void BindDouble(int index, double value) override {
    char text[32];
    auto [end, error] = std::to_chars(text, text + sizeof(text), value);  // shortest exact
    Set(index, std::string(text, end), false);
  }
  void BindText(int index, std::string_view value) override {
    if (value.find('\0') != std::string_view::npos && bind_error_.ok()) {
      bind_error_ = InvalidArgumentError(
          "text with a NUL character cannot be stored; remove the NUL (\\u0000) from it");
    }
    Set(index, std::string(value), false);
  }
  void BindBlob(int index, BlobRef blob) override {
    Set(index, std::string(static_cast<const char*>(blob.data), blob.size), true);
  }
  void BindNull(int index) override { Slot(index) = Param{}; }

  StatusOr<bool> Step() override {
    if (!bind_error_.ok()) return bind_error_;
    if (result_ == nullptr) {
      std::vector<const char*> values;
      std::vector<int> lengths;
      std::vector<int> formats;
      for (const Param& p : params_) {
        values.push_back(p.value ? p.value->data() : nullptr);
        lengths.push_back(p.value ? static_cast<int>(p.value->size()) : 0);
        formats.push_back(p.binary ? 1 : 0);
      }
      result_.reset(PQexecParams(db_.conn_, sql_.c_str(), static_cast<int>(params_.size()), nullptr,
                                 values.data(), lengths.data(), formats.data(), 0));
      if (!Succeeded(result_.get())) {
        return PostgresError(db_.conn_, result_.get(), "running '" + sql_.substr(0, 60) + "'");
      }
      const char* changed = PQcmdTuples(result_.get());
      db_.changes_ = changed[0] != '\0' ? std::atoll(changed) : 0;
      rows_ = PQntuples(result_.get());
    }
    return ++row_ < rows_;
  }

  bool IsNull(int column) const override { return PQgetisnull(result_.get(), row_, column) != 0; }
  int64_t Int(int column) const override {
    int64_t value = 0;
    const char* text = Value(column);
    std::from_chars(text, text + std::char_traits<char>::length(text), value);
    return value;
  }
  double Double(int column) const override { return std::strtod(Value(column), nullptr); }
  std::string Text(int column) const override {
    return std::string(Value(column),
                       static_cast<size_t>(PQgetlength(result_.get(), row_, column)));
  }
  std::string Blob(int column) const override {
    if (IsNull(column)) return "";
    size_t size = 0;
    unsigned char* bytes =
        PQunescapeBytea(reinterpret_cast<const unsigned char*>(Value(column)), &size);
    if (bytes == nullptr) return "";
    std::string out(reinterpret_cast<const char*>(bytes), size);
    PQfreemem(bytes);
    return out;
  }

 private:
  struct Param {
    std::optional<std::string> value;  // nullopt: SQL NULL
    bool binary = false;
  };

  Param& Slot(int index) {
    if (params_.size() < static_cast<size_t>(index)) params_.resize(static_cast<size_t>(index));
    return params_[static_cast<size_t>(index) - 1];
  }
  void Set(int index, std::string value, bool binary) {
    Slot(index) = Param{std::move(value), binary};
  }
  const char* Value(int column) const { return PQgetvalue(result_.get(), row_, column); }

  PostgresConnection& db_;
  std::string sql_;
  std::vector<Param> params_;
  Status bind_error_;
  PgResult result_;
  int rows_ = 0;
  int row_ = -1;
};

StatusOr<std::unique_ptr<PostgresConnection>> PostgresConnection::Open(const std::string& uri,
                                                                       int lock_timeout_ms) {
  const char* keys[] = {"dbname", "client_encoding", "fallback_application_name", nullptr};
  const char* values[] = {uri.c_str(), "UTF8", "kenning", nullptr};
  PGconn* conn = PQconnectdbParams(keys, values, 1);
  if (conn == nullptr) return InternalError("libpq could not allocate a connection");
  std::unique_ptr<PostgresConnection> db(new PostgresConnection(conn, lock_timeout_ms));
  if (PQstatus(conn) != CONNECTION_OK) {
    return FailedPreconditionError("cannot connect to PostgreSQL (" + db->Describe() +
                                   "): " + ServerMessage(conn, nullptr) +
                                   "; check that the server runs, that the database exists "
                                   "(createdb) and the user and password in the URI");
  }
  KENNING_RETURN_IF_ERROR(db->Configure());
  return db;
}

PostgresConnection::~PostgresConnection() { PQfinish(conn_); }

Status PostgresConnection::Configure() {
  // Notices ("already exists, skipping") would go to stderr; warnings still do.
  return Exec("SET lock_timeout = " + std::to_string(lock_timeout_ms_) +
              "; SET client_min_messages = warning");
}

bool PostgresConnection::alive() const { return PQstatus(conn_) == CONNECTION_OK; }

bool PostgresConnection::Reset() {
  PQreset(conn_);
  return alive() && Configure().ok();
}

std::string PostgresConnection::Describe() const {
  auto text = [](const char* value) { return std::string(value != nullptr ? value : ""); };
  return "database '" + text(PQdb(conn_)) + "' on '" + text(PQhost(conn_)) + ":" +
         text(PQport(conn_)) + "' as user '" + text(PQuser(conn_)) + "'";
}

Status PostgresConnection::Exec(std::string_view sql) {
  const std::string text(sql);
  PgResult result(PQexec(conn_, text.c_str()));
  if (!Succeeded(result.get())) {
    return PostgresError(conn_, result.get(), "running '" + text.substr(0, 60) + "'");
  }
  return Status::Ok();
}

StatusOr<SqlQuery> PostgresConnection::Prepare(std::string_view sql) {
  return SqlQuery(std::make_unique<PostgresCursor>(*this, PostgresPlaceholders(sql)));
}

Status PostgresConnection::IdsWereGiven(std::string_view table) {
  for (char c : table) {
    if (!(c == '_' || (c >= 'a' && c <= 'z'))) {
      return InternalError("not a table name: '" + std::string(table) + "'");
    }
  }
  const std::string name(table);
  return Exec("SELECT setval(pg_get_serial_sequence('" + name + "', 'id'), max(id)) FROM " + name);
}

}  // namespace kenning::ontology
