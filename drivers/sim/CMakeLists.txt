# sim: the simulator, a driver like any other (drivers/sim), and the ffi-sim tool.
ffi_library(sim SOURCES
  src/world_loader.cpp
  src/geometry.cpp
  src/texture_bank.cpp
  src/scene.cpp
  src/camera_renderer.cpp
  src/lidar_simulator.cpp
  src/base_simulator.cpp
  src/agent_motion.cpp
  src/scripted_operator.cpp
  src/simulation.cpp
  src/world_drawing.cpp
  src/world_generator.cpp)
target_link_libraries(ffi_sim PUBLIC ffi::drivers opencv_core opencv_imgproc PRIVATE ffi::config yaml-cpp opencv_imgcodecs)
# World files may take textures from the shared data folder ("shared:datasets/..."): $FFI_SHARED_DIR, else this.
target_compile_definitions(ffi_sim PRIVATE FFI_DEFAULT_SHARED_DIR="${FFI_SHARED_DIR}")

add_executable(ffi-sim app/ffi_sim_main.cpp)
target_link_libraries(ffi-sim PRIVATE ffi::sim ffi::cli opencv_imgcodecs CLI11::CLI11 nlohmann_json::nlohmann_json ffi_warnings)
install(TARGETS ffi-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_source_files_properties(src/world_generator.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")  # the same world file on every machine
