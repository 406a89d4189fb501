# cli: how every executable reads its command line (bad usage is exit 2, numbers are finite and within
# their range), header-only on CLI11, below everything so that drivers' tools (ffi-sim, ffi-sim-ros) use it
# as ffi-repeat, ffi-teach and ffi-map do. Executables link it privately; it is not installed.
add_library(ffi_cli INTERFACE)
add_library(ffi::cli ALIAS ffi_cli)
target_include_directories(ffi_cli INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ffi_cli INTERFACE CLI11::CLI11)
target_compile_features(ffi_cli INTERFACE cxx_std_17)
