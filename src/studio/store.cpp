#include "ird/studio/store.hpp"

#include <sqlite3.h>

#include <stdexcept>

#include "ird/core/common.hpp"

namespace ird::studio {

namespace {

// An SQLite failure inside the server: an internal error (reported as 500), never user input.
[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw std::runtime_error("store: " + what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

}  // namespace

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    fail(db, "cannot prepare \"" + sql + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail(db_, "bind");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) fail(db_, "bind");
  return *this;
}
Statement& Statement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, "bind");
  return *this;
}
Statement& Statement::bind_blob(int index, const std::string& bytes) {
  if (sqlite3_bind_blob(stmt_, index, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, "bind");
  return *this;
}
Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) fail(db_, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, "step");
}

void Statement::run() {
  while (step()) {
  }
}

std::int64_t Statement::integer(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::real(int column) const { return sqlite3_column_double(stmt_, column); }
std::string Statement::text(int column) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
}
std::string Statement::blob(int column) const {
  const auto* p = static_cast<const char*>(sqlite3_column_blob(stmt_, column));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
}
bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
bool Statement::is_blob(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_BLOB; }

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

Store::Store(const std::string& path, const std::vector<std::string>& schema) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("--db " + path + ": cannot open the database: " + msg);
  }
  // A concurrent writer (another process on the same file) makes us wait, not fail at once.
  sqlite3_busy_timeout(db_, 5000);
  try {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    // After a checkpoint the log file is cut back to 4 MiB, so it does not keep its largest size.
    exec("PRAGMA journal_size_limit=4194304");
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    begin();
    try {
      for (const auto& statement : schema) exec(statement);
      commit();
    } catch (...) {
      rollback();
      throw;
    }
  } catch (const std::runtime_error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError("--db " + path + ": " + e.what());
  }
}

Store::~Store() {
  statements_.clear();  // finalize before closing
  checkpoint();
  sqlite3_close(db_);
}

Statement& Store::query(const std::string& sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) it = statements_.emplace(sql, std::make_unique<Statement>(db_, sql)).first;
  it->second->reset();
  used_.push_back(it->second.get());
  return *it->second;
}

void Store::reset_used() {
  for (Statement* st : used_) st->reset();
  used_.clear();
}

bool Store::checkpoint() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  int log = 0, moved = 0;
  const int rc = sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log, &moved);
  return rc == SQLITE_OK && log == moved;
}

void Store::backup(const std::string& path) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  sqlite3* out = nullptr;
  if (sqlite3_open_v2(path.c_str(), &out, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    std::string msg = out ? sqlite3_errmsg(out) : "out of memory";
    sqlite3_close(out);
    throw InputError(path + ": cannot open the backup file: " + msg);
  }
  sqlite3_backup* b = sqlite3_backup_init(out, "main", db_, "main");
  int rc = b ? sqlite3_backup_step(b, -1) : SQLITE_ERROR;
  if (b) sqlite3_backup_finish(b);
  std::string msg = sqlite3_errmsg(out);
  sqlite3_close(out);
  if (rc != SQLITE_DONE) throw InputError(path + ": backup failed: " + msg);
}

void Store::exec(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    std::string msg = error ? error : "unknown error";
    sqlite3_free(error);
    throw std::runtime_error("store: \"" + sql.substr(0, 80) + "\": " + msg);
  }
}

std::int64_t Store::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Store::changes() const { return sqlite3_changes(db_); }

// Nested transaction() calls join the outermost one.
void Store::begin() {
  if (depth_++ == 0) exec("BEGIN IMMEDIATE");
}
void Store::commit() {
  if (depth_ == 1) exec("COMMIT");  // on failure depth_ stays, and rollback() undoes it all
  --depth_;
}
void Store::rollback() {
  if (--depth_ == 0) {
    char* error = nullptr;
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, &error);
    sqlite3_free(error);
  }
}

}  // namespace ird::studio
