find_package(GTest REQUIRED)

# One executable per layer; each test file is one GoogleTest suite.
add_executable(solidkit_core_tests
  core/triangulate_test.cpp
  core/topology_test.cpp
  core/mesh_test.cpp
)
target_link_libraries(solidkit_core_tests PRIVATE solidkit_core solidkit_flags GTest::gtest_main)

add_executable(solidkit_io_tests
  io/io_test_util.cpp
  io/obj_test.cpp
  io/formats_test.cpp
  io/files_test.cpp
  io/roundtrip_test.cpp
  io/corpus_test.cpp
)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/gltf_test.cpp)  # TEMPORARY while it is written
  target_sources(solidkit_io_tests PRIVATE io/gltf_test.cpp)
endif()
target_link_libraries(solidkit_io_tests PRIVATE solidkit_io solidkit_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(solidkit_io_tests PRIVATE SOLIDKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(GoogleTest)
gtest_discover_tests(solidkit_core_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(solidkit_io_tests DISCOVERY_TIMEOUT 60)
