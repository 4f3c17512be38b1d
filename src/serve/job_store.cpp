#include "robopack/serve/job_store.hpp"

#include "robopack/core/error.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <utility>

namespace robopack::serve {

namespace {

/// One prepared statement, bound by position, finalised at scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::filesystem::path& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(stmt_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int k, const std::string& v) {
    if (sqlite3_bind_text(stmt_, k, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK) fail("bind");
    return *this;
  }
  Stmt& bind(int k, double v) {
    if (sqlite3_bind_double(stmt_, k, v) != SQLITE_OK) fail("bind");
    return *this;
  }
  Stmt& bind(int k, long long v) {
    if (sqlite3_bind_int64(stmt_, k, v) != SQLITE_OK) fail("bind");
    return *this;
  }
  /// Next row: true if there is one.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail("step");
    return false;
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
             : std::string();
  }
  double real(int col) const { return sqlite3_column_double(stmt_, col); }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw Error(path_.string() + ": SQLite " + what + ": " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  const std::filesystem::path& path_;
};

void exec(sqlite3* db, const char* sql, const std::filesystem::path& path) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    std::string m = msg ? msg : sqlite3_errmsg(db);
    sqlite3_free(msg);
    throw Error(path.string() + ": SQLite: " + m);
  }
}

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS jobs (
  seq      INTEGER PRIMARY KEY AUTOINCREMENT,
  id       TEXT NOT NULL UNIQUE,
  state    TEXT NOT NULL,
  request  TEXT NOT NULL,
  stage    TEXT NOT NULL DEFAULT '',
  progress REAL NOT NULL DEFAULT 0,
  status   TEXT NOT NULL DEFAULT '',
  summary  TEXT NOT NULL DEFAULT '',
  error    TEXT NOT NULL DEFAULT '',
  note     TEXT NOT NULL DEFAULT '',
  attempts INTEGER NOT NULL DEFAULT 0,
  created  TEXT NOT NULL,
  started  TEXT NOT NULL DEFAULT '',
  finished TEXT NOT NULL DEFAULT ''
);
CREATE INDEX IF NOT EXISTS jobs_state ON jobs(state);
)sql";

constexpr const char* kColumns =
    "id, state, stage, progress, status, summary, error, note, attempts, created, started, finished";

JobRecord row(const Stmt& s) {
  JobRecord r;
  r.id = s.text(0);
  r.state = s.text(1);
  r.stage = s.text(2);
  r.progress = s.real(3);
  r.status = s.text(4);
  r.summary = s.text(5);
  r.error = s.text(6);
  r.note = s.text(7);
  r.attempts = static_cast<int>(s.integer(8));
  r.created = s.text(9);
  r.started = s.text(10);
  r.finished = s.text(11);
  return r;
}

}  // namespace

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

JobStore::JobStore(const std::filesystem::path& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path.string() + ": cannot open the job database: " + m);
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;", path_);
    exec(db_, kSchema, path_);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

bool JobStore::insert(const std::string& id, const std::string& request, int max_queued) {
  const std::lock_guard<std::mutex> lock(mutex_);
  exec(db_, "BEGIN IMMEDIATE", path_);
  try {
    Stmt count(db_, "SELECT COUNT(*) FROM jobs WHERE state = 'queued'", path_);
    count.step();
    if (count.integer(0) >= max_queued) {
      exec(db_, "ROLLBACK", path_);
      return false;
    }
    Stmt ins(db_, "INSERT INTO jobs (id, state, request, created) VALUES (?1, 'queued', ?2, ?3)", path_);
    ins.bind(1, id).bind(2, request).bind(3, utc_now()).step();
    exec(db_, "COMMIT", path_);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return true;
}

std::optional<JobRecord> JobStore::get(const std::string& id) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, (std::string("SELECT ") + kColumns + " FROM jobs WHERE id = ?1").c_str(), path_);
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return row(s);
}

std::string JobStore::request(const std::string& id) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "SELECT request FROM jobs WHERE id = ?1", path_);
  s.bind(1, id);
  if (!s.step()) throw Error("job " + id + ": not in " + path_.string());
  return s.text(0);
}

bool JobStore::start(const std::string& id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_,
         "UPDATE jobs SET state = 'running', attempts = attempts + 1, started = ?2, stage = '', progress = 0 "
         "WHERE id = ?1 AND state = 'queued'",
         path_);
  s.bind(1, id).bind(2, utc_now()).step();
  return sqlite3_changes(db_) == 1;
}

void JobStore::set_progress(const std::string& id, const std::string& stage, double progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "UPDATE jobs SET stage = ?2, progress = ?3 WHERE id = ?1 AND state = 'running'", path_);
  s.bind(1, id).bind(2, stage).bind(3, progress).step();
}

void JobStore::finish(const std::string& id, const std::string& state, const std::string& status,
                      const std::string& summary, const std::string& error) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_,
         "UPDATE jobs SET state = ?2, status = ?3, summary = ?4, error = ?5, finished = ?6, "
         "progress = CASE WHEN ?2 = 'done' THEN 1 ELSE progress END WHERE id = ?1",
         path_);
  s.bind(1, id).bind(2, state).bind(3, status).bind(4, summary).bind(5, error).bind(6, utc_now()).step();
}

bool JobStore::cancel_queued(const std::string& id, const std::string& reason) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "UPDATE jobs SET state = 'cancelled', error = ?2, finished = ?3 WHERE id = ?1 AND state = 'queued'",
         path_);
  s.bind(1, id).bind(2, reason).bind(3, utc_now()).step();
  return sqlite3_changes(db_) == 1;
}

void JobStore::requeue(const std::string& id, const std::string& note) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "UPDATE jobs SET state = 'queued', note = ?2, stage = '', progress = 0 WHERE id = ?1 AND state = 'running'",
         path_);
  s.bind(1, id).bind(2, note).step();
}

std::vector<std::string> JobStore::recover(int max_attempts) {
  const std::lock_guard<std::mutex> lock(mutex_);
  exec(db_, "BEGIN IMMEDIATE", path_);
  std::vector<std::string> queued;
  try {
    const std::string now = utc_now();
    Stmt failed(db_,
                "UPDATE jobs SET state = 'failed', finished = ?2, error = 'the server stopped while the job ran, "
                "' || attempts || ' time(s); not tried again' WHERE state = 'running' AND attempts >= ?1",
                path_);
    failed.bind(1, static_cast<long long>(max_attempts)).bind(2, now).step();
    Stmt again(db_,
               "UPDATE jobs SET state = 'queued', stage = '', progress = 0, note = 're-queued at ' || ?1 || "
               "' after the server stopped while the job ran' WHERE state = 'running'",
               path_);
    again.bind(1, now).step();
    Stmt list(db_, "SELECT id FROM jobs WHERE state = 'queued' ORDER BY seq", path_);
    while (list.step()) queued.push_back(list.text(0));
    exec(db_, "COMMIT", path_);
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return queued;
}

std::map<std::string, long long> JobStore::count_by_state() const {
  std::map<std::string, long long> out{{"queued", 0}, {"running", 0}, {"done", 0}, {"failed", 0}, {"cancelled", 0}};
  const std::lock_guard<std::mutex> lock(mutex_);
  Stmt s(db_, "SELECT state, COUNT(*) FROM jobs GROUP BY state", path_);
  while (s.step()) out[s.text(0)] = s.integer(1);
  return out;
}

}  // namespace robopack::serve
