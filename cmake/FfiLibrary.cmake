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
