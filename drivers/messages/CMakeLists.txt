# messages: the robot's message types, header-only, that belong to no one component (time, pose,
# odometry, laser scan, velocity, camera intrinsics, timed image). Drivers, the simulator, teach and
# repeat speak them; mapformat stores its own row types and converts in one place
# (ffi/mapformat/message_rows.hpp). No dependencies, except timed_image.hpp, which needs OpenCV's core
# (whoever includes it links opencv_core, as ffi::drivers does).
add_library(ffi_messages INTERFACE)
add_library(ffi::messages ALIAS ffi_messages)
set_target_properties(ffi_messages PROPERTIES EXPORT_NAME messages)
target_include_directories(ffi_messages INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ffi_messages INTERFACE cxx_std_20)
install(TARGETS ffi_messages EXPORT ffi_vtrTargets)
install(DIRECTORY include/ffi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
