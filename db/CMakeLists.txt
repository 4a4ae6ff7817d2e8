# db: the experiment database (SQLite), rig-log CSV import/export and MATLAB export. No Qt.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(Threads REQUIRED)

file(GLOB RIGBENCH_DB_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(rigbench_db STATIC ${RIGBENCH_DB_SOURCES})
rigbench_target(rigbench_db)
# SQLite and matio are public so the tests can inspect files with the libraries' own readers.
target_link_libraries(rigbench_db
  PUBLIC rigbench_core_common nlohmann_json::nlohmann_json Threads::Threads SQLite::SQLite3
         PkgConfig::MATIO)
