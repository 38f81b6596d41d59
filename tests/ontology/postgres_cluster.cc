#include "tests/ontology/postgres_cluster.h"

#include <fcntl.h>
#include <grp.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

namespace kenning::ontology {
namespace {

constexpr int kPort = 5432;  // names the socket only: there is no TCP listener

struct Account {
  uid_t uid = 0;
  gid_t gid = 0;
  std::string name;
};

// The account the server runs as: this process's own, or an unprivileged one
// when this process is root (initdb and postgres refuse root).
StatusOr<std::optional<Account>> ServerAccount() {
  if (geteuid() != 0) return std::optional<Account>();
  for (const char* name : {"postgres", "nobody"}) {
    if (const passwd* pw = getpwnam(name)) {
      return std::optional<Account>(Account{pw->pw_uid, pw->pw_gid, name});
    }
  }
  return FailedPreconditionError(
      "the tests run as root and there is no 'postgres' or 'nobody' user to run PostgreSQL as "
      "(initdb refuses root); install postgresql-15, which creates 'postgres'");
}

std::string Tail(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  std::string all = text.str();
  return all.size() > 2000 ? all.substr(all.size() - 2000) : all;
}

// Runs `argv` (argv[0] a full path) in `dir` as `account` (or this user),
// its output appended to `log`; ok when it exits 0.
Status Run(const std::vector<std::string>& argv, const std::optional<Account>& account,
           const std::filesystem::path& dir, const std::filesystem::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (out < 0) return InternalError("cannot write '" + log.string() + "'");
  const pid_t pid = fork();
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    if (account &&
        (setgroups(0, nullptr) != 0 || setgid(account->gid) != 0 || setuid(account->uid) != 0)) {
      _exit(126);
    }
    if (chdir(dir.c_str()) != 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) _exit(126);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out);
  if (pid < 0) return InternalError("fork failed");
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return Status::Ok();
  return InternalError(argv[0] + " " + (argv.size() > 1 ? argv[1] : "") + " failed (status " +
                       std::to_string(status) + "); its log ends:\n" + Tail(log));
}

}  // namespace

StatusOr<std::filesystem::path> PostgresCluster::FindBinaries() {
  const char* given = std::getenv("KENNING_PG_BIN");
  std::filesystem::path bin = given != nullptr && *given != '\0'
                                  ? std::filesystem::path(given)
                                  : std::filesystem::path("/usr/lib/postgresql/15/bin");
  for (const char* tool : {"initdb", "pg_ctl", "postgres"}) {
    if (access((bin / tool).c_str(), X_OK) != 0) {
      return NotFoundError("no PostgreSQL server binaries in " + bin.string() + " (" + tool +
                           " is missing); install Debian's postgresql-15 (scripts/setup does), "
                           "or set KENNING_PG_BIN to the folder holding initdb and pg_ctl");
    }
  }
  return bin;
}

StatusOr<PostgresCluster> PostgresCluster::Start(const std::filesystem::path& dir) {
  KENNING_ASSIGN_OR_RETURN(std::filesystem::path bin, FindBinaries());
  KENNING_ASSIGN_OR_RETURN(std::optional<Account> account, ServerAccount());
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_empty(dir, error)) {
    return FailedPreconditionError("cannot use '" + dir.string() + "' for the test cluster: " +
                                   (error ? error.message() : "it is not empty"));
  }
  if (account && chown(dir.c_str(), account->uid, account->gid) != 0) {
    return InternalError("cannot give '" + dir.string() + "' to user " + account->name);
  }
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all, error);
  PostgresCluster cluster(dir, bin);
  const std::filesystem::path log = dir / "setup.log";
  Status made =
      Run({(bin / "initdb").string(), "--pgdata=" + (dir / "data").string(), "--username=kenning",
           "--auth=trust", "--encoding=UTF8", "--locale=C", "--no-sync", "--no-instructions"},
          account, dir, log);
  if (made.ok()) {
    // fsync off: the tests check the store's semantics, not the disk's.
    const std::string options = "-c listen_addresses='' -k " + dir.string() + " -p " +
                                std::to_string(kPort) +
                                " -c fsync=off -c full_page_writes=off -c max_connections=200";
    made = Run({(bin / "pg_ctl").string(), "start", "--pgdata=" + (dir / "data").string(),
                "--log=" + (dir / "server.log").string(), "--wait", "--timeout=60", "--silent",
                "-o", options},
               account, dir, log);
  }
  if (!made.ok()) {
    std::filesystem::remove_all(dir, error);
    return made.WithContext("starting the test PostgreSQL in " + dir.string());
  }
  return cluster;
}

StatusOr<PostgresCluster> PostgresCluster::Attach(const std::filesystem::path& dir) {
  KENNING_ASSIGN_OR_RETURN(std::filesystem::path bin, FindBinaries());
  if (!std::filesystem::exists(dir / "data" / "postmaster.pid")) {
    return NotFoundError("no running test cluster in " + dir.string());
  }
  PostgresCluster cluster(dir, bin);
  KENNING_RETURN_IF_ERROR(cluster.Admin("SELECT 1"));
  return cluster;
}

Status PostgresCluster::Stop() {
  KENNING_ASSIGN_OR_RETURN(std::optional<Account> account, ServerAccount());
  Status stopped = Run({(bin_ / "pg_ctl").string(), "stop", "--pgdata=" + (dir_ / "data").string(),
                        "--mode=immediate", "--wait", "--silent"},
                       account, dir_, dir_ / "setup.log");
  std::error_code error;
  std::filesystem::remove_all(dir_, error);
  return stopped;
}

std::string PostgresCluster::Uri(const std::string& database) const {
  return "postgresql://kenning@/" + database + "?host=" + dir_.string() +
         "&port=" + std::to_string(kPort);
}

Status PostgresCluster::Admin(const std::string& sql) const {
  PGconn* conn = PQconnectdb(Uri("postgres").c_str());
  Status status;
  if (PQstatus(conn) != CONNECTION_OK) {
    status = UnavailableError("cannot connect to the test cluster in " + dir_.string() + ": " +
                              PQerrorMessage(conn));
  } else {
    PGresult* result = PQexec(conn, sql.c_str());
    const ExecStatusType code = PQresultStatus(result);
    if (code != PGRES_COMMAND_OK && code != PGRES_TUPLES_OK) {
      status = InternalError("'" + sql + "' failed: " + PQresultErrorMessage(result));
    }
    PQclear(result);
  }
  PQfinish(conn);
  return status;
}

Status PostgresCluster::CreateDatabase(const std::string& name) const {
  return Admin("CREATE DATABASE " + name);
}

Status PostgresCluster::DropDatabase(const std::string& name) const {
  return Admin("DROP DATABASE IF EXISTS " + name + " WITH (FORCE)");
}

}  // namespace kenning::ontology
