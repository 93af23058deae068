find_package(GTest REQUIRED)

# One executable per layer; each test file is one GoogleTest suite.
add_executable(solidkit_core_tests
  core/mesh/triangulate_test.cpp
  core/base/float_rounding_test.cpp
  core/exact/intersect_test.cpp
  core/check/repair_test.cpp
  core/convex/simplify_hull_test.cpp
  core/check/solid_check_test.cpp
  core/mesh/topology_test.cpp
  core/mesh/edge_index_test.cpp
  core/base/union_find_test.cpp
  core/base/csr_test.cpp
  core/base/hash_test.cpp
  core/base/summation_test.cpp
  core/base/small_stack_test.cpp
  core/base/tolerance_test.cpp
  core/mesh/mesh_test.cpp
  core/mass/mass_test.cpp
  core/mass/symmetric_eigen_test.cpp
  core/exact/predicates_test.cpp
  core/exact/predicates_exact_test.cpp
  core/exact/plane_side_test.cpp
  core/exact/plane_meet_test.cpp
  core/convex/halfspace_test.cpp
  core/convex/hull_test.cpp
  core/convex/convex_test.cpp
  core/query/raycast_test.cpp
  core/query/winding_test.cpp
  core/query/batch_test.cpp
  core/check/solid_surface_test.cpp
  core/base/parallel_test.cpp
  core/base/fp_contract_test.cpp
  core/spatial/bvh_test.cpp
  core/spatial/triangle_tree_test.cpp
  core/spatial/distance_test.cpp
  core/check/self_intersections_test.cpp
  core/cut/plane_cut_test.cpp
  core/decompose/concavity_test.cpp
  core/decompose/decompose_test.cpp
  core/decompose/remesh_test.cpp
  core/decompose/score_test.cpp
  core/decompose/bones_test.cpp
  core/contact/contact_test.cpp
  core/contact/all_pairs_test.cpp
)
target_link_libraries(solidkit_core_tests PRIVATE solidkit_core solidkit_flags GTest::gtest_main)
# GMP rationals: the exact reference of predicates_exact_test (libgmp-dev, from scripts/setup).
find_path(GMPXX_INCLUDE_DIR gmpxx.h)
find_library(GMP_LIBRARY gmp)
find_library(GMPXX_LIBRARY gmpxx)
if(NOT GMPXX_INCLUDE_DIR OR NOT GMP_LIBRARY OR NOT GMPXX_LIBRARY)
  message(FATAL_ERROR "GMP: gmpxx.h, libgmp or libgmpxx not found; run scripts/setup (it installs libgmp-dev)")
endif()
target_include_directories(solidkit_core_tests SYSTEM PRIVATE ${GMPXX_INCLUDE_DIR})
target_link_libraries(solidkit_core_tests PRIVATE ${GMPXX_LIBRARY} ${GMP_LIBRARY})
# Qhull, the reference volumes of hull_test (libqhull-dev, from scripts/setup):
# the reentrant C library, called in the test's process.
find_path(QHULL_R_INCLUDE_DIR libqhull_r/libqhull_r.h)
find_library(QHULL_R_LIBRARY qhull_r)
if(NOT QHULL_R_INCLUDE_DIR OR NOT QHULL_R_LIBRARY)
  message(FATAL_ERROR "Qhull: libqhull_r/libqhull_r.h or libqhull_r not found; run scripts/setup (it installs libqhull-dev)")
endif()
target_include_directories(solidkit_core_tests SYSTEM PRIVATE ${QHULL_R_INCLUDE_DIR})
target_link_libraries(solidkit_core_tests PRIVATE ${QHULL_R_LIBRARY})
target_include_directories(solidkit_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# GoogleTest and the standard headers every test file includes, parsed once per
# executable instead of once per file (about 2 s of each file's compile).
target_precompile_headers(solidkit_core_tests PRIVATE <gtest/gtest.h> <algorithm> <array> <cmath> <cstdint>
                          <functional> <random> <string> <vector>)

add_executable(solidkit_io_tests
  io/io_test_util.cpp
  io/obj_test.cpp
  io/formats_test.cpp
  io/files_test.cpp
  io/roundtrip_test.cpp
  io/corpus_test.cpp
  io/gltf_test.cpp
  io/gltf_untrusted_test.cpp
  io/xyz_test.cpp
  io/read_edge_test.cpp
  io/polygon_write_test.cpp
  io/records_test.cpp
  io/raycast_corpus_test.cpp
  io/simplify_hull_corpus_test.cpp
  io/plane_cut_corpus_test.cpp
  io/triangulation_report_test.cpp
  io/skeleton_test.cpp
)
target_link_libraries(solidkit_io_tests PRIVATE solidkit_io solidkit_core solidkit_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(solidkit_io_tests PRIVATE SOLIDKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(SOLIDKIT_TETGEN)
  add_executable(solidkit_verify_tests verify/tetgen_test.cpp io/io_test_util.cpp)
  target_link_libraries(solidkit_verify_tests PRIVATE solidkit_verify solidkit_io solidkit_core solidkit_flags GTest::gtest_main
                                                      nlohmann_json::nlohmann_json)
  target_include_directories(solidkit_verify_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(solidkit_verify_tests PRIVATE SOLIDKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# src/sim: the integrators, against physics.
add_executable(solidkit_sim_tests sim/rigid_spin_test.cpp sim/soft_body_test.cpp sim/spring_body_test.cpp sim/spring_system_test.cpp)
target_link_libraries(solidkit_sim_tests PRIVATE solidkit_sim solidkit_flags GTest::gtest_main)

# src/render: the pictures, against what an orthographic picture must show.
add_executable(solidkit_render_tests render/render_test.cpp)
target_link_libraries(solidkit_render_tests PRIVATE solidkit_render solidkit_flags GTest::gtest_main)
target_include_directories(solidkit_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The io and CLI test files build eight to a translation unit: GoogleTest's
# and nlohmann::json's templates are most of each file's compile time. Names
# local to one of their files must therefore be unique across its executable.
set_target_properties(solidkit_io_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

include(GoogleTest)
# The modules (libsolidkit-openmesh.so, libsolidkit-tetgen.so) are beside the
# solidkit executable, not beside a library's test executable.
set(_modules "SOLIDKIT_PLUGIN_DIR=${PROJECT_BINARY_DIR}")
gtest_discover_tests(solidkit_core_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(solidkit_sim_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(solidkit_render_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(solidkit_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${_modules}")
if(SOLIDKIT_TETGEN)
  gtest_discover_tests(solidkit_verify_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${_modules}")
endif()

add_executable(solidkit_cli_tests
  cli/cli_test.cpp
  cli/hull_cli_test.cpp
  cli/raycast_cli_test.cpp
  cli/check_cli_test.cpp
  cli/simplify_hull_cli_test.cpp
  cli/crop_cli_test.cpp
  cli/decompose_cli_test.cpp
  cli/decompose_preprocess_cli_test.cpp
  cli/score_cli_test.cpp
  cli/contact_cli_test.cpp
  cli/simulate_cli_test.cpp
  cli/decompose_bones_cli_test.cpp
  cli/massprops_cli_test.cpp
  cli/contract_cli_test.cpp
  cli/regressions_cli_test.cpp
  cli/assimp_cli_test.cpp
  cli/docs_cli_test.cpp
  cli/render_cli_test.cpp
  cli/batch_cli_test.cpp
)
target_link_libraries(solidkit_cli_tests PRIVATE solidkit_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(solidkit_cli_tests PRIVATE SOLIDKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      SOLIDKIT_BINARY="$<TARGET_FILE:solidkit>")
add_dependencies(solidkit_cli_tests solidkit)
set_target_properties(solidkit_cli_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# stb_image's implementation (the test's own PNG decoder) stays in a unit of its own.
set_source_files_properties(cli/render_cli_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(SOLIDKIT_TETGEN)
  target_compile_definitions(solidkit_cli_tests PRIVATE SOLIDKIT_HAVE_TETGEN=1)
endif()
gtest_discover_tests(solidkit_cli_tests DISCOVERY_TIMEOUT 60)

# The layering, read from the includes (check_layering.cmake): the core folders
# include only the folders above them, the core includes no third-party header
# and nothing from src/io, src/verify or cli/. The second test runs the same
# check on a tree with one backward include and must see it named.
add_test(NAME layering.core_folders
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
add_test(NAME layering.backward_include_is_caught
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/backward -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering.backward_include_is_caught PROPERTIES
  PASS_REGULAR_EXPRESSION "src/core/base/uses_hull.h: base includes convex, which comes after it")

# Khronos' glTF-Validator on solidkit's glTF/GLB output (fails when scripts/setup
# has not installed it).
add_test(NAME gltf.khronos_validator
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/gltf_validator_test.sh $<TARGET_FILE:solidkit> ${PROJECT_SOURCE_DIR})

# scripts/demo, the tour a new user runs, with the built binary.
if(SOLIDKIT_TETGEN)
  add_test(NAME demo.tour COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo_test.sh $<TARGET_FILE:solidkit> ${PROJECT_SOURCE_DIR})
endif()
# These two judge what the files say (the validator's verdict, the tour's
# steps), which does not depend on the build: `scripts/test --sanitize` leaves
# them out (ctest -LE release_only), where they took a tenth of the pass. The
# code they run is run under the sanitizers by the CLI tests (Assimp converts
# the same files to GLB; the simulate and demo commands have tests of their own).
set_tests_properties(gltf.khronos_validator PROPERTIES LABELS release_only)
if(SOLIDKIT_TETGEN)
  set_tests_properties(demo.tour PROPERTIES LABELS release_only)
endif()

# The Python package (python/tests) against closed forms and independent
# tools, on the module this build made (SOLIDKIT_PYTHON: scripts/test's
# release pass, in its venv).
if(SOLIDKIT_PYTHON)
  add_test(NAME python.bindings COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python.bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SOLIDKIT_BINARY=$<TARGET_FILE:solidkit>" LABELS release_only)
endif()
