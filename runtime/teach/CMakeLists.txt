# teach: the recorder behind ffi-teach.
add_library(ffi_teach src/teach_recorder.cpp)
add_library(ffi::teach ALIAS ffi_teach)
set_target_properties(ffi_teach PROPERTIES EXPORT_NAME teach)
target_include_directories(ffi_teach PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffi_teach PUBLIC ffi::drivers ffi::vision ffi::mapformat PRIVATE opencv_imgcodecs opencv_imgproc ffi_warnings)
install(TARGETS ffi_teach EXPORT ffi_vtrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(ffi-teach app/ffi_teach_main.cpp)
target_link_libraries(ffi-teach PRIVATE ffi::teach ffi::sim ffi::drivers CLI11::CLI11 ffi_warnings)
install(TARGETS ffi-teach RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
