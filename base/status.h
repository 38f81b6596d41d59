#ifndef KENNING_BASE_STATUS_H_
#define KENNING_BASE_STATUS_H_

#include <string>
#include <string_view>

namespace kenning {

//! Stable codes for expected failures. The server maps each to one HTTP
//! status and one problem `type` (server/problem.h); the CLI maps each to an
//! exit code. Never renumber: codes are persisted in the audit trail.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument = 1,     //!< the input is wrong; the message says how to fix it
  kNotFound = 2,            //!< a named thing (file, word, id) does not exist
  kFailedPrecondition = 3,  //!< the system is not in a state that allows this
  kConflict = 4,            //!< stale version or duplicate; re-read and retry
  kResourceExhausted = 5,   //!< a configured limit was hit
  kDataLoss = 6,            //!< stored or supplied data is corrupt or truncated
  kInternal = 7,            //!< a bug or an unexpected environment failure
  kUnauthenticated = 8,     //!< no or bad credentials
  kPermissionDenied = 9,    //!< credentials fine, role not allowed
  kUnavailable = 10,        //!< transient: retry later
};

//! The lower-case snake name of a code ("invalid_argument"); stable.
std::string_view StatusCodeName(StatusCode code);

//! An error value: a code and a message a user can act on ("what was wrong
//! and what to do"). Cheap to copy when ok. Thread-compatible.
class [[nodiscard]] Status {
 public:
  Status() = default;  //!< ok
  Status(StatusCode code, std::string message);

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  //! "invalid_argument: <message>", or "ok".
  std::string ToString() const;

  //! Returns a copy whose message is "<context>: <message>"; ok stays ok.
  Status WithContext(std::string_view context) const;

  friend bool operator==(const Status& a, const Status& b) {
    return a.code_ == b.code_ && a.message_ == b.message_;
  }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

Status InvalidArgumentError(std::string message);
Status NotFoundError(std::string message);
Status FailedPreconditionError(std::string message);
Status ConflictError(std::string message);
Status ResourceExhaustedError(std::string message);
Status DataLossError(std::string message);
Status InternalError(std::string message);
Status UnauthenticatedError(std::string message);
Status PermissionDeniedError(std::string message);
Status UnavailableError(std::string message);

}  // namespace kenning

//! Evaluates `expr` (a Status); returns it from the enclosing function if not ok.
#define KENNING_RETURN_IF_ERROR(expr)                  \
  do {                                                 \
    ::kenning::Status kenning_status_ = (expr);        \
    if (!kenning_status_.ok()) return kenning_status_; \
  } while (0)

#endif  // KENNING_BASE_STATUS_H_
