# Installs the project into a scratch prefix and builds a tiny consumer with find_package(ffi_vtr).
add_test(NAME InstallConsumer.FindPackageAndLink
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(InstallConsumer.FindPackageAndLink PROPERTIES TIMEOUT 600)
