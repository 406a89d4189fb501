# drivers: sensor and base interfaces and their implementations (OpenCV camera, session replay, CARMEN
# replay; the simulator in sim/).
add_library(ffi_drivers
  src/sensor_interfaces.cpp
  src/threaded_camera.cpp
  src/opencv_camera.cpp
  src/session_replay.cpp
  src/carmen_log.cpp)
add_library(ffi::drivers ALIAS ffi_drivers)
set_target_properties(ffi_drivers PROPERTIES EXPORT_NAME drivers)
target_include_directories(ffi_drivers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffi_drivers PUBLIC ffi::mapformat opencv_core opencv_imgcodecs opencv_videoio
                      PRIVATE ffi_warnings)
install(TARGETS ffi_drivers EXPORT ffi_vtrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(sim)
