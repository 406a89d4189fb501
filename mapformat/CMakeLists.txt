# mapformat: the SQLite session and map stores. Depends on SQLite and nlohmann-json only.
add_library(ffi_mapformat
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
  src/integrity.cpp)
add_library(ffi::mapformat ALIAS ffi_mapformat)
set_target_properties(ffi_mapformat PROPERTIES OUTPUT_NAME ffi_mapformat EXPORT_NAME mapformat)
target_include_directories(ffi_mapformat
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_link_libraries(ffi_mapformat PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json ffi_warnings)
find_package(Threads REQUIRED)
target_link_libraries(ffi_mapformat PUBLIC Threads::Threads)
target_compile_features(ffi_mapformat PUBLIC cxx_std_20)

install(TARGETS ffi_mapformat EXPORT ffi_vtrTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
