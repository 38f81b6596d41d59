#ifndef KENNING_ONTOLOGY_SQL_CONNECTION_H_
#define KENNING_ONTOLOGY_SQL_CONNECTION_H_

// What the store's shared row code (ontology/sql_store*.cc) needs of a
// database, so that one body of SQL runs on SQLite and on PostgreSQL.
//
// The SQL dialect is the common subset of both: parameters written `?` or
// `?N` (1-based; PostgreSQL's connection rewrites them to `$N`), integers,
// doubles, text and byte strings only, `RETURNING id` for new rows.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/status_or.h"

namespace kenning::ontology {

//! A byte BLOB parameter (not owned).
struct BlobRef {
  const void* data = nullptr;
  size_t size = 0;
};

inline BlobRef FloatBlob(std::span<const float> values) {
  return {values.data(), values.size() * sizeof(float)};
}

//! The Bind overloads every statement type offers, written once over the five
//! primitive binds of `Derived` (BindInt, BindDouble, BindText, BindBlob,
//! BindNull). Parameters are 1-based.
template <typename Derived>
class SqlBinds {
 public:
  Derived& Bind(int index, int64_t value) { return self().BindInt(index, value); }
  Derived& Bind(int index, int value) { return Bind(index, int64_t{value}); }
  Derived& Bind(int index, bool value) { return Bind(index, int64_t{value ? 1 : 0}); }
  Derived& Bind(int index, double value) { return self().BindDouble(index, value); }
  Derived& Bind(int index, std::string_view value) { return self().BindText(index, value); }
  Derived& Bind(int index, const std::string& value) {
    return Bind(index, std::string_view(value));
  }
  Derived& Bind(int index, const char* value) { return Bind(index, std::string_view(value)); }
  Derived& Bind(int index, BlobRef blob) { return self().BindBlob(index, blob); }
  Derived& Bind(int index, std::nullopt_t) { return self().BindNull(index); }
  template <typename T>
  Derived& Bind(int index, const std::optional<T>& value) {
    return value ? Bind(index, *value) : Bind(index, std::nullopt);
  }
  //! Binds the arguments to parameters 1, 2, 3, ...
  template <typename... Args>
  Derived& BindAll(const Args&... args) {
    return BindFrom(1, args...);
  }
  //! Binds the arguments to parameters first, first + 1, ...
  template <typename... Args>
  Derived& BindFrom(int first, const Args&... args) {
    int index = first;
    (Bind(index++, args), ...);
    return self();
  }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

//! One statement of a backend: binds, then rows. Columns are 0-based.
class SqlCursor {
 public:
  virtual ~SqlCursor() = default;
  virtual void BindInt(int index, int64_t value) = 0;
  virtual void BindDouble(int index, double value) = 0;
  virtual void BindText(int index, std::string_view value) = 0;
  virtual void BindBlob(int index, BlobRef blob) = 0;
  virtual void BindNull(int index) = 0;
  //! True when a row is available, false when done (the first call runs it).
  virtual StatusOr<bool> Step() = 0;
  virtual bool IsNull(int column) const = 0;
  virtual int64_t Int(int column) const = 0;
  virtual double Double(int column) const = 0;
  virtual std::string Text(int column) const = 0;  //!< "" for NULL
  virtual std::string Blob(int column) const = 0;  //!< the bytes; "" for NULL
};

//! A statement of either backend, used by value. Not thread-safe (belongs to
//! its connection).
class SqlQuery : public SqlBinds<SqlQuery> {
 public:
  explicit SqlQuery(std::unique_ptr<SqlCursor> cursor) : cursor_(std::move(cursor)) {}

  SqlQuery& BindInt(int index, int64_t value) { return cursor_->BindInt(index, value), *this; }
  SqlQuery& BindDouble(int index, double value) { return cursor_->BindDouble(index, value), *this; }
  SqlQuery& BindText(int index, std::string_view value) {
    return cursor_->BindText(index, value), *this;
  }
  SqlQuery& BindBlob(int index, BlobRef blob) { return cursor_->BindBlob(index, blob), *this; }
  SqlQuery& BindNull(int index) { return cursor_->BindNull(index), *this; }

  StatusOr<bool> Step() { return cursor_->Step(); }
  //! Steps to completion, expecting no rows.
  Status Run();
  //! Steps through every row, calling `row` at each (it reads the columns);
  //! the first error, from a step or from `row`, ends it.
  Status ForEachRow(const std::function<Status()>& row);
  //! Steps once and returns column 0 of the row: the id of an
  //! `INSERT ... RETURNING id`. Internal when there is no row.
  StatusOr<int64_t> RunReturningId();

  bool IsNull(int column) const { return cursor_->IsNull(column); }
  int64_t Int(int column) const { return cursor_->Int(column); }
  double Double(int column) const { return cursor_->Double(column); }
  std::string Text(int column) const { return cursor_->Text(column); }
  std::string Blob(int column) const { return cursor_->Blob(column); }
  std::optional<int64_t> OptionalInt(int column) const;
  std::optional<double> OptionalDouble(int column) const;
  //! The column as float32 values (little-endian bytes); DataLoss when its
  //! size is not `dim` floats (dim < 0: any multiple of 4 bytes).
  StatusOr<std::vector<float>> Floats(int column, int64_t dim = -1) const;

 private:
  std::unique_ptr<SqlCursor> cursor_;
};

//! One connection inside the transaction its store opened. Not thread-safe.
class SqlConnection {
 public:
  virtual ~SqlConnection() = default;
  //! Runs one or more statements without parameters.
  virtual Status Exec(std::string_view sql) = 0;
  virtual StatusOr<SqlQuery> Prepare(std::string_view sql) = 0;
  //! Prepare for fixed SQL text run many times (the backend may keep it).
  virtual StatusOr<SqlQuery> PrepareCached(std::string_view sql) { return Prepare(sql); }
  //! Rows the last INSERT, UPDATE or DELETE changed.
  virtual int64_t Changes() const = 0;
  //! Called after rows were inserted into `table` with ids given by the
  //! caller (imports), so that ids the database picks later do not collide.
  virtual Status IdsWereGiven(std::string_view table) = 0;
  //! The first column of the first row as an integer (NotFound when no row).
  StatusOr<int64_t> QueryInt(std::string_view sql);
};

}  // namespace kenning::ontology

#endif  // KENNING_ONTOLOGY_SQL_CONNECTION_H_
