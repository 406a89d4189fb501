# mapformat: the SQLite session and map stores. Depends on SQLite, nlohmann-json and the header-only
# message types only.
ffi_library(mapformat SOURCES
  src/errors.cpp
  src/sqlite_database.cpp
  src/schema.cpp
  src/value_codec.cpp
  src/session_meta.cpp
  src/session_writer.cpp
  src/session_reader.cpp
  src/map_records.cpp
  src/map_meta.cpp
  src/map_store.cpp
  src/integrity.cpp
  src/output_path.cpp)
# ffi/version.hpp is generated into the build tree.
target_include_directories(ffi_mapformat PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated/include> PRIVATE src)
find_package(Threads REQUIRED)
# nlohmann-json is public: ffi/mapformat/json_value.hpp (reading stored JSON numbers) is part of the interface.
target_link_libraries(ffi_mapformat PUBLIC ffi::messages Threads::Threads nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3)

