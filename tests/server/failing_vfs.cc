#include "tests/server/failing_vfs.h"

#include <sqlite3.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

namespace kenning::testing {
namespace {

// Our file handle; the default VFS's handle follows it in the same block
// (szOsFile covers both).
struct WrappedFile {
  sqlite3_file base;   // pMethods = &g_methods while open
  sqlite3_file* real;  // the default VFS's file, at this + 1
};

std::atomic<bool> g_armed{false};
std::atomic<int64_t> g_remaining{0};
std::atomic<int> g_code{SQLITE_OK};
std::atomic<int64_t> g_failures{0};
sqlite3_vfs* g_real = nullptr;
sqlite3_vfs g_vfs;
sqlite3_io_methods g_methods;

sqlite3_file* Real(sqlite3_file* file) { return reinterpret_cast<WrappedFile*>(file)->real; }
const sqlite3_io_methods& RealMethods(sqlite3_file* file) { return *Real(file)->pMethods; }

// The error to answer instead of making the call (`ioerr` is the call's own
// extended I/O code), or SQLITE_OK to make it.
int Injected(int ioerr) {
  if (!g_armed.load() || g_remaining.fetch_sub(1) > 0) return SQLITE_OK;
  g_failures.fetch_add(1);
  return g_code.load() == SQLITE_FULL ? SQLITE_FULL : ioerr;
}

int Close(sqlite3_file* f) { return RealMethods(f).xClose(Real(f)); }
int Read(sqlite3_file* f, void* buffer, int amount, sqlite3_int64 offset) {
  return RealMethods(f).xRead(Real(f), buffer, amount, offset);
}
int Write(sqlite3_file* f, const void* buffer, int amount, sqlite3_int64 offset) {
  if (int rc = Injected(SQLITE_IOERR_WRITE); rc != SQLITE_OK) return rc;
  return RealMethods(f).xWrite(Real(f), buffer, amount, offset);
}
int Truncate(sqlite3_file* f, sqlite3_int64 size) {
  if (int rc = Injected(SQLITE_IOERR_TRUNCATE); rc != SQLITE_OK) return rc;
  return RealMethods(f).xTruncate(Real(f), size);
}
int Sync(sqlite3_file* f, int flags) {
  if (int rc = Injected(SQLITE_IOERR_FSYNC); rc != SQLITE_OK) return rc;
  return RealMethods(f).xSync(Real(f), flags);
}
int FileSize(sqlite3_file* f, sqlite3_int64* size) {
  return RealMethods(f).xFileSize(Real(f), size);
}
int Lock(sqlite3_file* f, int level) { return RealMethods(f).xLock(Real(f), level); }
int Unlock(sqlite3_file* f, int level) { return RealMethods(f).xUnlock(Real(f), level); }
int CheckReservedLock(sqlite3_file* f, int* out) {
  return RealMethods(f).xCheckReservedLock(Real(f), out);
}
int FileControl(sqlite3_file* f, int op, void* arg) {
  return RealMethods(f).xFileControl(Real(f), op, arg);
}
int SectorSize(sqlite3_file* f) { return RealMethods(f).xSectorSize(Real(f)); }
int DeviceCharacteristics(sqlite3_file* f) {
  return RealMethods(f).xDeviceCharacteristics(Real(f));
}
int ShmMap(sqlite3_file* f, int region, int size, int extend, void volatile** out) {
  return RealMethods(f).xShmMap(Real(f), region, size, extend, out);
}
int ShmLock(sqlite3_file* f, int offset, int n, int flags) {
  return RealMethods(f).xShmLock(Real(f), offset, n, flags);
}
void ShmBarrier(sqlite3_file* f) { RealMethods(f).xShmBarrier(Real(f)); }
int ShmUnmap(sqlite3_file* f, int delete_flag) {
  return RealMethods(f).xShmUnmap(Real(f), delete_flag);
}
int Fetch(sqlite3_file* f, sqlite3_int64 offset, int amount, void** out) {
  return RealMethods(f).xFetch(Real(f), offset, amount, out);
}
int Unfetch(sqlite3_file* f, sqlite3_int64 offset, void* page) {
  return RealMethods(f).xUnfetch(Real(f), offset, page);
}

int Open(sqlite3_vfs*, const char* name, sqlite3_file* file, int flags, int* out_flags) {
  auto* wrapped = reinterpret_cast<WrappedFile*>(file);
  wrapped->real = reinterpret_cast<sqlite3_file*>(wrapped + 1);
  int rc = g_real->xOpen(g_real, name, wrapped->real, flags, out_flags);
  // SQLite calls xClose only when pMethods is set, so set it only when the
  // default VFS opened its file.
  wrapped->base.pMethods = wrapped->real->pMethods != nullptr ? &g_methods : nullptr;
  return rc;
}

void Register() {
  g_real = sqlite3_vfs_find(nullptr);
  if (g_real == nullptr || g_real->iVersion < 2) std::abort();
  g_methods = {3,
               Close,
               Read,
               Write,
               Truncate,
               Sync,
               FileSize,
               Lock,
               Unlock,
               CheckReservedLock,
               FileControl,
               SectorSize,
               DeviceCharacteristics,
               ShmMap,
               ShmLock,
               ShmBarrier,
               ShmUnmap,
               Fetch,
               Unfetch};
  // Everything but xOpen is the default VFS's own (they use the VFS argument
  // only for pAppData and mxPathname, which stay the same).
  g_vfs = *g_real;
  g_vfs.zName = "kenning-failing";
  g_vfs.szOsFile = static_cast<int>(sizeof(WrappedFile)) + g_real->szOsFile;
  g_vfs.pNext = nullptr;
  g_vfs.xOpen = Open;
  if (sqlite3_vfs_register(&g_vfs, 0) != SQLITE_OK) std::abort();
}

}  // namespace

const char* FailingVfs::Name() {
  static std::once_flag once;
  std::call_once(once, Register);
  return g_vfs.zName;
}

void FailingVfs::FailAfter(int64_t ok_calls, int code) {
  g_armed.store(false);
  g_code.store(code);
  g_remaining.store(ok_calls);
  g_failures.store(0);
  g_armed.store(true);
}

void FailingVfs::Heal() { g_armed.store(false); }

int64_t FailingVfs::failures() { return g_failures.load(); }

}  // namespace kenning::testing
