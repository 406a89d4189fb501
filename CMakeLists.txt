cmake_minimum_required(VERSION 3.25)
project(ffi_vtr VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Visual teach and repeat after FFI-VTR: map toolkit and on-robot runtime")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FFI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FFI_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(FFI_NATIVE_ARCH "Use AVX2/FMA (-march=x86-64-v3) when this machine has them: about 3x faster descriptor matching; turn off for binaries that must run on older CPUs" ON)
option(FFI_WITH_ROS "Build the ROS 1 bridge and ffi-map import-bag where Debian's ROS 1 packages are installed" ON)
option(FFI_WITH_ONEDNN "Run XFeat on oneDNN (Debian's libdnnl-dev) where it is installed: its convolutions are 2 to 4 times faster than OpenCV's DNN" ON)
option(FFI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
set(FFI_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared models/ and datasets/ (tests find the XFeat model and real data there)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/FfiLibrary.cmake)

# Dependencies: Debian packages only (scripts/install-deps.sh installs them).
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d dnn videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
include(cmake/Ros1.cmake)
set(FFI_HAVE_ONEDNN OFF)
if(FFI_WITH_ONEDNN)
  find_package(dnnl CONFIG QUIET)
  find_package(OpenMP QUIET COMPONENTS CXX)
  if(dnnl_FOUND AND OpenMP_CXX_FOUND)
    set(FFI_HAVE_ONEDNN ON)
    message(STATUS "ffi-vtr: XFeat on oneDNN ${dnnl_VERSION}")
  else()
    message(STATUS "ffi-vtr: oneDNN (libdnnl-dev) not found: XFeat runs on OpenCV's DNN only")
  endif()
endif()

if(FFI_NATIVE_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo FFI_CPUINFO LIMIT 8192)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=x86-64-v3 FFI_HAS_X86_64_V3)
  if(FFI_HAS_X86_64_V3 AND FFI_CPUINFO MATCHES " avx2 " AND FFI_CPUINFO MATCHES " fma ")
    add_compile_options(-march=x86-64-v3)
    message(STATUS "ffi-vtr: compiling for x86-64-v3 (AVX2, FMA)")
  endif()
endif()

# Warnings for our own targets only.
add_library(ffi_warnings INTERFACE)
target_compile_options(ffi_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       $<$<BOOL:${FFI_WARNINGS_AS_ERRORS}>:-Werror>)
install(TARGETS ffi_warnings EXPORT ffi_vtrTargets)

# The software version is recorded in every session and map file.
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/include/ffi/version.hpp @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/generated/include/ffi/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffi)

add_subdirectory(drivers/messages)  # header-only, below everything
add_subdirectory(drivers/cli)       # header-only: command lines of every executable
add_subdirectory(drivers/config)    # parameter tables of every component (read, validate, write, document)
add_subdirectory(mapformat)
add_subdirectory(runtime)
add_subdirectory(drivers)
add_subdirectory(toolkit)
add_subdirectory(samples)

if(FFI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# CMake package: find_package(ffi_vtr) gives ffi::mapformat and friends.
install(EXPORT ffi_vtrTargets NAMESPACE ffi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffi_vtr)
configure_package_config_file(cmake/ffi_vtrConfig.cmake.in
  ${CMAKE_BINARY_DIR}/ffi_vtrConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffi_vtr)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ffi_vtrConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ffi_vtrConfig.cmake ${CMAKE_BINARY_DIR}/ffi_vtrConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffi_vtr)
