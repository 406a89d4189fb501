# teach: the recorder behind ffi-teach.
ffi_library(teach SOURCES
  src/teach_recorder.cpp)
target_link_libraries(ffi_teach PUBLIC ffi::drivers ffi::vision ffi::mapformat PRIVATE opencv_imgcodecs opencv_imgproc)

add_executable(ffi-teach app/ffi_teach_main.cpp)
target_link_libraries(ffi-teach PRIVATE ffi::teach ffi::robot ffi::cli CLI11::CLI11 ffi_warnings)
if(FFI_HAVE_ROS)
  target_link_libraries(ffi-teach PRIVATE ffi_ros_robot ffi_ros_drivers)
  target_compile_definitions(ffi-teach PRIVATE FFI_HAVE_ROS)
endif()
install(TARGETS ffi-teach RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
