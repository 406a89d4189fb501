# Fuzz targets (issue 14): one per file format the system reads. With -DFFI_FUZZ=ON and clang
# (scripts/fuzz.sh) each links libFuzzer and fuzzes; in every other build each links replay_main.cpp and
# CTest replays its seed corpus (tests Fuzz.<target>CorpusReplays), so what the fuzzer once found stays
# fixed. Seeds: corpus/<target>/ plus files the project already has (sample worlds, the schema 1 map).
option(FFI_FUZZ "Build the fuzz targets with clang's libFuzzer (scripts/fuzz.sh) instead of corpus replays" OFF)

function(ffi_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;SEEDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${name}_fuzz.cpp ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} ffi_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE FFI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(FFI_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
    add_test(NAME Fuzz.${name}CorpusReplays COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${ARG_SEEDS})
    set_tests_properties(Fuzz.${name}CorpusReplays PROPERTIES TIMEOUT 120)
  endif()
endfunction()

ffi_fuzz_target(world_file LIBS ffi::sim SEEDS ${CMAKE_SOURCE_DIR}/samples/worlds)
ffi_fuzz_target(config_yaml LIBS ffi::toolkit ffi::repeat yaml-cpp)
ffi_fuzz_target(store_file LIBS ffi::mapformat SEEDS ${CMAKE_SOURCE_DIR}/tests/data/schema1_orb.ffimap)
ffi_fuzz_target(map_rows LIBS ffi::mapformat SQLite::SQLite3)
ffi_fuzz_target(telemetry_jsonl LIBS ffi::toolkit)
ffi_fuzz_target(carmen_log LIBS ffi::drivers)
ffi_fuzz_target(pairs_file SOURCES ${CMAKE_SOURCE_DIR}/toolkit/src/pairs_file.cpp)
target_include_directories(fuzz_pairs_file PRIVATE ${CMAKE_SOURCE_DIR}/toolkit/src)
if(FFI_HAVE_ROS)
  ffi_fuzz_target(bag_import LIBS ffi_bag_import)
endif()
