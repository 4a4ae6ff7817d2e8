// Issue 12: opening a file that is not a run database must not modify it. A foreign SQLite file
// used to be switched to WAL journal mode (its header rewritten, a -wal file left beside it)
// before being refused with a message saying the file was not changed.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "db/dbTestSupport.h"
#include "db/runDatabase.h"

namespace rigbench::db {
namespace {

using ::testing::HasSubstr;

std::vector<char> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string refusal(const std::string& path) {
  try {
    RunDatabase database(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(opened)";
}

TEST(ForeignFile, AForeignSqliteFileIsRefusedAndLeftByteForByteAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("contacts.db");
  {
    test::RawDb raw(path);  // someone else's database, rollback journal (the default)
    raw.exec(
        "CREATE TABLE contacts(name TEXT, phone TEXT);"
        "INSERT INTO contacts VALUES('Ada', '555-0100');");
  }
  const std::vector<char> before = bytesOf(path);
  ASSERT_GT(before.size(), 100u);
  EXPECT_THAT(refusal(path), HasSubstr("not a RigBench run database (tables present"));
  EXPECT_THAT(refusal(path), HasSubstr("the file was not changed"));
  EXPECT_EQ(bytesOf(path), before);  // bytes 18-19 would read 2, 2 after a switch to WAL
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA journal_mode"), "delete");
}

TEST(ForeignFile, AnotherApplicationsIdIsRefusedAndTheFileLeftAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("other.db");
  {
    test::RawDb raw(path);
    raw.exec("PRAGMA application_id = 42; PRAGMA user_version = 3; CREATE TABLE t(x);");
  }
  const std::vector<char> before = bytesOf(path);
  EXPECT_THAT(refusal(path), HasSubstr("not a RigBench run database (application_id 42"));
  EXPECT_EQ(bytesOf(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(ForeignFile, AFileThatIsNotSqliteIsRefusedAndLeftAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("notes.db");
  std::ofstream(path) << std::string("these are my notes, not a database; ").append(200, 'x');
  const std::vector<char> before = bytesOf(path);
  EXPECT_THAT(refusal(path), HasSubstr("run database " + path));
  EXPECT_EQ(bytesOf(path), before);
}

TEST(ForeignFile, ANewFileStillBecomesARunDatabaseInWalMode) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  {
    RunDatabase database(path);
    EXPECT_EQ(database.schemaVersion(), RunDatabase::kSchemaVersion);
  }
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA journal_mode"), "wal");
}

}  // namespace
}  // namespace rigbench::db
