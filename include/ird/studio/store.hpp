// The studio's embedded store: one SQLite database in WAL mode. Every acknowledged write is one
// transaction committed before the reply, so an event the server acknowledged survives a killed
// server (WAL with synchronous=NORMAL: a commit is in the log file when COMMIT returns; only a
// power loss can drop the last commits, which FULL would also cover at one fsync per commit).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace ird::studio {

/// A prepared statement owned by its Store (cached by SQL text). Valid only inside
/// Store::transaction or Store::read, which hold the store's lock.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds parameter `index` (1-based).
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, const std::string& value);
  Statement& bind(int index, const char* value) { return bind(index, std::string(value)); }
  Statement& bind_null(int index);
  /// Binds `bytes` as a BLOB (binary data, not text).
  Statement& bind_blob(int index, const std::string& bytes);
  /// Binds every argument in order, from parameter 1.
  template <typename... A>
  Statement& bind_all(const A&... args) {
    int i = 0;
    (bind(++i, args), ...);
    return *this;
  }
  /// Steps once: true when a row is available; throws std::runtime_error on an SQLite error.
  bool step();
  /// Steps to the end (for INSERT/UPDATE/DELETE).
  void run();
  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  /// The bytes of a BLOB (or of a text) column.
  std::string blob(int column) const;
  bool is_null(int column) const;
  bool is_blob(int column) const;
  /// Rewinds and clears bindings (done by Store::query, and for every statement used when
  /// the outermost Store::read or Store::transaction ends).
  void reset();

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// The database. Thread-safe: every access goes through transaction() or read(), which take
/// one lock (SQLite writes are serialised anyway; a commit in WAL mode takes microseconds).
class Store {
 public:
  /// Opens (creating if missing) the database at `path` (":memory:" for tests), sets WAL and
  /// synchronous=NORMAL, and runs every schema statement (each must be idempotent:
  /// CREATE TABLE IF NOT EXISTS ...). Throws InputError naming the file if it cannot be opened.
  Store(const std::string& path, const std::vector<std::string>& schema);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  /// Runs `f(store)` inside BEGIN IMMEDIATE ... COMMIT under the lock; rolls back and rethrows
  /// if f throws. Returns f's result. When this returns, the write is durable (see above).
  template <typename F>
  auto transaction(F&& f) -> decltype(f(*this)) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    Scope scope(*this);
    begin();
    try {
      if constexpr (std::is_void_v<decltype(f(*this))>) {
        f(*this);
        commit();
      } else {
        auto result = f(*this);
        commit();
        return result;
      }
    } catch (...) {
      rollback();
      throw;
    }
  }
  /// Runs `f(store)` under the lock without a write transaction (reads only).
  template <typename F>
  auto read(F&& f) -> decltype(f(*this)) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    Scope scope(*this);
    return f(*this);
  }
  /// The cached prepared statement for `sql`, reset with cleared bindings. Call only inside
  /// transaction() or read().
  Statement& query(const std::string& sql);
  /// Runs SQL text without results (schema, pragmas). Call inside transaction()/read() or
  /// before the store is shared.
  void exec(const std::string& sql);
  /// Rowid of the last INSERT on this connection.
  std::int64_t last_insert_rowid() const;
  /// Rows changed by the last statement.
  int changes() const;
  const std::string& path() const { return path_; }
  /// Copies every committed write of the log into the database and truncates the log
  /// (PRAGMA wal_checkpoint(TRUNCATE)); done on shutdown. Returns false when a reader of
  /// another connection kept part of the log from being copied.
  bool checkpoint();
  /// Writes a consistent copy of the database to `path` while the store is in use (SQLite's
  /// online backup). Throws InputError naming `path` when it cannot be written.
  void backup(const std::string& path);

 private:
  // Resets every statement used inside the outermost read() or transaction() when it ends:
  // a SELECT stepped to a row and left there holds its read snapshot open, and in WAL mode no
  // checkpoint can then move the log's later frames into the database (the log grows forever).
  class Scope {
   public:
    explicit Scope(Store& s) : s_(s) { ++s_.scope_depth_; }
    ~Scope() {
      if (--s_.scope_depth_ == 0) s_.reset_used();
    }

   private:
    Store& s_;
  };
  void reset_used();
  void begin();
  void commit();
  void rollback();
  std::string path_;
  sqlite3* db_ = nullptr;
  std::recursive_mutex mutex_;
  int depth_ = 0;  ///< nesting of transaction() calls
  std::map<std::string, std::unique_ptr<Statement>> statements_;
  int scope_depth_ = 0;           ///< nesting of read()/transaction() scopes
  std::vector<Statement*> used_;  ///< statements handed out in the current scope
};

}  // namespace ird::studio
