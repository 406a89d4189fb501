# samples: programs and files the README's main command runs on.
add_executable(ffi-sample-session sample_session/make_sample_session.cpp)
target_link_libraries(ffi-sample-session PRIVATE ffi::mapformat opencv_imgcodecs opencv_imgproc CLI11::CLI11 ffi_warnings)
install(TARGETS ffi-sample-session RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
