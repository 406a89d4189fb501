# config: YAML loading helpers shared by every configuration struct.
ffi_library(config SOURCES
  src/yaml_section.cpp)
target_link_libraries(ffi_config PUBLIC yaml-cpp)
