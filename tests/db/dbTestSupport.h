#pragma once
// Helpers shared by the db tests: a temporary directory and raw SQLite access to inspect files
// independently of RunDatabase.

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <sqlite3.h>
#include <stdlib.h>

namespace rigbench::db::test {

/// A fresh directory under /tmp, removed with its content at destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "rigbench-db-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// A raw connection (no RunDatabase logic), closed at destruction.
class RawDb {
 public:
  explicit RawDb(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("open " + path);
    sqlite3_busy_timeout(db_, 5000);
  }
  ~RawDb() { sqlite3_close(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string text = error ? error : "?";
      sqlite3_free(error);
      throw std::runtime_error("exec: " + text);
    }
  }
  /// Every row of the query, each row's values as quoted text joined with '|'.
  std::vector<std::string> rows(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("prepare: ") + sqlite3_errmsg(db_));
    }
    std::vector<std::string> out;
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const unsigned char* v = sqlite3_column_text(s, c);
        row += (c ? "|" : "") + (v ? std::string(reinterpret_cast<const char*>(v)) : "NULL");
      }
      out.push_back(row);
    }
    sqlite3_finalize(s);
    return out;
  }
  std::string scalar(const std::string& sql) {
    const auto r = rows(sql);
    return r.empty() ? std::string() : r[0];
  }
  /// The whole content: schema and every row of every table (blobs as hex), in a stable order.
  std::string dump() {
    std::string out;
    for (const std::string& table :
         rows("SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name")) {
      out += "table " + table + "\n";
      // Table and column names come from the schema itself, not from user input.
      std::string columns;
      for (const std::string& c : rows("SELECT name FROM pragma_table_info('" + table + "')")) {
        columns += (columns.empty() ? "quote(\"" : ", quote(\"") + c + "\")";
      }
      auto content = rows("SELECT " + columns + " FROM \"" + table + "\"");
      std::sort(content.begin(), content.end());
      for (const std::string& row : content) out += row + "\n";
    }
    for (const std::string& row : rows("SELECT sql FROM sqlite_schema ORDER BY name")) {
      out += row + "\n";
    }
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace rigbench::db::test
