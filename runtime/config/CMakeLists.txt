# config: YAML loading helpers shared by every configuration struct.
add_library(ffi_config src/yaml_section.cpp)
add_library(ffi::config ALIAS ffi_config)
set_target_properties(ffi_config PROPERTIES EXPORT_NAME config)
target_include_directories(ffi_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffi_config PUBLIC yaml-cpp PRIVATE ffi_warnings)
install(TARGETS ffi_config EXPORT ffi_vtrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
