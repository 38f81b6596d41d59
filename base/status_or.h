#ifndef KENNING_BASE_STATUS_OR_H_
#define KENNING_BASE_STATUS_OR_H_

#include <cassert>
#include <optional>
#include <utility>

#include "base/status.h"

namespace kenning {

//! Either a value of T or a non-ok Status. Accessing the value of an error is
//! a bug (asserted in debug builds). Thread-compatible.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  //! An error; `status` must not be ok (an ok status becomes kInternal).
  StatusOr(Status status)  // NOLINT(google-explicit-constructor)
      : status_(status.ok() ? InternalError("StatusOr built from an ok Status without a value")
                            : std::move(status)) {}
  StatusOr(const T& value) : value_(value) {}        // NOLINT(google-explicit-constructor)
  StatusOr(T&& value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  const T& value() const& {
    assert(ok());
    return *value_;
  }
  T& value() & {
    assert(ok());
    return *value_;
  }
  T&& value() && {
    assert(ok());
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::move(*this).value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace kenning

#define KENNING_STATUS_CONCAT_INNER_(a, b) a##b
#define KENNING_STATUS_CONCAT_(a, b) KENNING_STATUS_CONCAT_INNER_(a, b)

//! `KENNING_ASSIGN_OR_RETURN(auto x, Foo());` binds the value or returns the error.
#define KENNING_ASSIGN_OR_RETURN(lhs, expr) \
  KENNING_ASSIGN_OR_RETURN_IMPL_(KENNING_STATUS_CONCAT_(kenning_or_, __LINE__), lhs, expr)
#define KENNING_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                   \
  if (!tmp.ok()) return tmp.status();                  \
  lhs = std::move(tmp).value()

#endif  // KENNING_BASE_STATUS_OR_H_
