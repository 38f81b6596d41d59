#ifndef KENNING_TESTS_SERVER_FAILING_VFS_H_
#define KENNING_TESTS_SERVER_FAILING_VFS_H_

#include <cstdint>

namespace kenning::testing {

//! A real sqlite3_vfs that wraps the process's default one and, once armed,
//! makes writes fail the way a full or failing disk does: after `ok_calls`
//! more successful xWrite/xSync/xTruncate calls, every such call on every
//! file opened through it returns the chosen error until Heal. Reads, locks
//! and the shared-memory index are untouched. Open a store through it with
//! SqliteStoreOptions::vfs = FailingVfs::Name(). One switch per process;
//! thread-safe (the switch is atomic, the calls are the default VFS's).
class FailingVfs {
 public:
  //! Registers the VFS (not as the default) on first call; its name.
  static const char* Name();
  //! Arms the fault: `code` is SQLITE_FULL (a full disk) or SQLITE_IOERR (a
  //! failing one; each call answers its own extended code: IOERR_WRITE,
  //! IOERR_FSYNC, IOERR_TRUNCATE).
  static void FailAfter(int64_t ok_calls, int code);
  //! Writes succeed again.
  static void Heal();
  //! Calls refused since the last FailAfter.
  static int64_t failures();
};

}  // namespace kenning::testing

#endif  // KENNING_TESTS_SERVER_FAILING_VFS_H_
