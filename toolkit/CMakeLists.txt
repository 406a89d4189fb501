# ffi-map: the offline map toolkit. Each subcommand lives in its own file under src/.
add_executable(ffi-map
  src/main.cpp
  src/command_support.cpp
  src/match_command.cpp
  src/match_drawing.cpp)
target_link_libraries(ffi-map PRIVATE ffi::vision ffi::mapformat opencv_imgcodecs CLI11::CLI11
                      nlohmann_json::nlohmann_json ffi_warnings)
install(TARGETS ffi-map RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
