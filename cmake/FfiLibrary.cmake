# ffi_library(<name> SOURCES ...): the static library ffi_<name> with its alias ffi::<name>, public headers
# in include/ (installed), exported in the ffi_vtr CMake package, warnings on for its own sources.
function(ffi_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set(target ffi_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(ffi::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE ffi_warnings)
  target_compile_features(${target} PUBLIC cxx_std_20)
  install(TARGETS ${target} EXPORT ffi_vtrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
                                                   LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# ffi_precompile_headers(<target> <header>...): precompiles the heavy third-party headers the target's
# sources share (CLI11 alone costs about 6 s per translation unit, nlohmann-json 3 s, OpenCV and
# GoogleTest 2 s each). Only for targets with several sources: the precompiled header is built once per
# target. Sources compiled with their own flags must set SKIP_PRECOMPILE_HEADERS. Off with
# -DFFI_PRECOMPILE_HEADERS=OFF (the code does not rely on it: each file includes what it uses).
option(FFI_PRECOMPILE_HEADERS "Precompile the heavy third-party headers of the larger targets (faster builds)" ON)
function(ffi_precompile_headers target)
  if(FFI_PRECOMPILE_HEADERS)
    list(TRANSFORM ARGN PREPEND "<")
    list(TRANSFORM ARGN APPEND ">")
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
