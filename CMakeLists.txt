cmake_minimum_required(VERSION 3.20)
project(solidkit VERSION 0.1.0 LANGUAGES CXX)

# ---- options (docs/conventions.md, "Build options") -------------------------
option(SOLIDKIT_WERROR "Treat warnings in solidkit's own targets as errors" OFF)
option(SOLIDKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOLIDKIT_TESTS "Build the test suite" ON)
option(SOLIDKIT_BENCH "Build the benchmark helpers in bench/" OFF)
option(SOLIDKIT_TETGEN "Build the TetGen cross-check (massprops --verify tetgen; TetGen is AGPL-3.0)" ON)
option(SOLIDKIT_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(SOLIDKIT_PYTHON "Build the Python module solidkit._solidkit (python/, nanobind)" OFF)
# `pip install .` (pyproject.toml) sets this: the core and the Python module
# alone, so that the wheel needs none of the readers' and the CLI's packages.
option(SOLIDKIT_PYTHON_ONLY "Build only the core and the Python module" OFF)
if(SOLIDKIT_PYTHON_ONLY)
  set(SOLIDKIT_PYTHON ON)
  set(SOLIDKIT_TESTS OFF)
  set(SOLIDKIT_TETGEN OFF)
endif()
if(SOLIDKIT_SANITIZE OR SOLIDKIT_FUZZ)
  set(_static_runtime_default OFF)
else()
  set(_static_runtime_default ON)
endif()
option(SOLIDKIT_STATIC_RUNTIME "Link the C++ runtime into the solidkit executable (start-up)" ${_static_runtime_default})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies, all from Debian packages installed by scripts/setup ------
find_package(nlohmann_json 3 REQUIRED)   # nlohmann-json3-dev (header-only; the reports, src/ops and src/io)
if(NOT SOLIDKIT_PYTHON_ONLY)
find_package(OpenMesh REQUIRED)          # libopenmesh-dev: target OpenMeshCore
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)  # libtinygltf-dev: compiled in (src/io/tinygltf_impl.cpp)
find_package(CLI11 REQUIRED)             # libcli11-dev
endif()
find_package(Threads REQUIRED)
# A Python module is a shared library: everything it links is position-independent.
if(SOLIDKIT_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Warnings and sanitizers apply to solidkit's own targets only.
add_library(solidkit_flags INTERFACE)
target_compile_options(solidkit_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Products rounded one at a time, whatever the compiler and target: GCC contracts
# a*b - c*d into a fused multiply-add by default for C++ where the target has FMA
# (arm64, -march=native), and the ray-triangle test is watertight only because
# neighbouring triangles' edge functions are exact negations of each other
# (src/core/query/watertight.h; tests/core/base/fp_contract_test.cpp fails when they contract).
target_compile_options(solidkit_flags INTERFACE -ffp-contract=off)
# GCC 12's SLP vectorizer miscompiles a double -> float -> double round trip of
# neighbouring values at -O2: in Vec3{toF(v.x), toF(v.y), toF(v.z)} only z comes
# back rounded (seen in Debian's GCC 12.2; tests/core/base/float_rounding_test.cpp
# fails with it). solidkit rounds to float32 exactly where a format stores
# float32 (binary STL, glTF) and where the ray tracer keeps float corners, so it
# builds without that pass.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(solidkit_flags INTERFACE -fno-tree-slp-vectorize)
endif()
if(SOLIDKIT_WERROR)
  target_compile_options(solidkit_flags INTERFACE -Werror)
endif()
if(SOLIDKIT_FUZZ)
  # Every solidkit target gets coverage instrumentation and the sanitizers;
  # the fuzz executables add libFuzzer's main (tests/fuzz/CMakeLists.txt).
  target_compile_options(solidkit_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  target_link_options(solidkit_flags INTERFACE -fsanitize=address,undefined)
elseif(SOLIDKIT_SANITIZE)
  target_compile_options(solidkit_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(solidkit_flags INTERFACE -fsanitize=address,undefined)
  # Executables link at fixed addresses here: UBSan's check data holds a
  # million pointers, which a position-independent executable relocates at
  # every start (half of the 90 ms each test process and each CLI run took).
  target_link_options(solidkit_flags INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
# The libraries (src/core, src/sim, src/io, src/verify) link solidkit_library_flags.
# Under the sanitizers in a Debug build they compile at -O1, ASan's advice for
# usable speed: the tests spend their time there, and -O0 made the sanitizer
# pass of the suite ten times slower than the release pass. The tests and the
# CLI stay at -O0 (at -O1 their templates of GoogleTest, nlohmann::json and
# CLI11 take twice as long to compile, for no run time to speak of).
add_library(solidkit_library_flags INTERFACE)
target_link_libraries(solidkit_library_flags INTERFACE solidkit_flags)
if(SOLIDKIT_SANITIZE AND NOT SOLIDKIT_FUZZ)
  target_compile_options(solidkit_library_flags INTERFACE $<$<CONFIG:Debug>:-O1>)
endif()

# ---- src/core: the geometry; C++20 and the standard library only -------------
# One static library per folder, each linking only the folders before it
# (src/core/CMakeLists.txt; tests/check_layering.cmake enforces the order on
# every include). solidkit_core is all of them, for src/verify, src/sim and cli.
add_subdirectory(src/core)

# ---- src/sim: rigid and soft integrators, a library over the core -------------
# It includes the core and nothing above it; the core never includes it
# (tests/check_layering.cmake).
add_library(solidkit_sim STATIC src/sim/rigid_spin.cpp src/sim/soft_body.cpp src/sim/spring_body.cpp src/sim/spring_system.cpp)
target_include_directories(solidkit_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(solidkit_sim PUBLIC solidkit_core PRIVATE solidkit_library_flags)

# ---- src/render: ray-traced pictures, a library over the core ---------------
# Like src/sim: the core and nothing above it (tests/check_layering.cmake); the
# picture's PNG encoding is src/io's (png.cpp).
add_library(solidkit_render STATIC src/render/render.cpp)
target_include_directories(solidkit_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(solidkit_render PUBLIC solidkit_core PRIVATE solidkit_library_flags)

# ---- JSON: io::Json and its shortest round-trip output (src/io/json.h) --------
# A library of its own, so that src/ops has the reports' JSON without the
# readers and writers (and the Python module builds without them).
add_library(solidkit_json STATIC src/io/json.cpp)
target_include_directories(solidkit_json PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(solidkit_json PUBLIC solidkit_core_base nlohmann_json::nlohmann_json PRIVATE solidkit_library_flags)

# ---- src/ops: each command's work on meshes in memory and its report --------
# The computation, the verification of what it returns and the report's
# fields, once, for the CLI (which reads, calls one, writes and prints) and
# the Python module (which converts arrays, calls the same one and returns
# the report as a dict). It includes the core and io/json.h only
# (tests/check_layering.cmake).
add_library(solidkit_ops STATIC src/ops/common.cpp src/ops/check.cpp src/ops/massprops.cpp src/ops/hull.cpp
                                src/ops/crop.cpp src/ops/decompose.cpp src/ops/solid_input.cpp)
target_include_directories(solidkit_ops PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(solidkit_ops PUBLIC solidkit_core solidkit_json PRIVATE solidkit_library_flags)

if(NOT SOLIDKIT_PYTHON_ONLY)
# ---- src/io: the only code that sees OpenMesh (its module) or tinygltf -------
add_library(solidkit_io STATIC
  src/io/mesh_io.cpp
  src/io/file_guard.cpp
  src/io/polygons.cpp
  src/io/obj_reader.cpp
  src/io/off_reader.cpp
  src/io/ply_reader.cpp
  src/io/stl_reader.cpp
  src/io/xyz_reader.cpp
  src/io/records.cpp
  src/io/openmesh_io.cpp
  src/io/writers.cpp
  src/io/gltf_file.cpp
  src/io/gltf_accessors.cpp
  src/io/gltf_scene.cpp
  src/io/gltf_writer.cpp
  src/io/gltf_json.cpp
  src/io/png.cpp
  src/io/line_log.cpp
  src/io/manifest.cpp
  src/io/tinygltf_impl.cpp
)
# It includes only these core folders, so it links only them (a reader's fuzz
# target builds no more of the core than the readers use).
target_link_libraries(solidkit_io PUBLIC solidkit_core_base solidkit_core_mesh solidkit_core_query solidkit_json
                                  PRIVATE solidkit_library_flags)
target_include_directories(solidkit_io SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR})
# OpenMesh is in a module of its own (libsolidkit-openmesh.so), loaded on the
# first binary STL a run writes (src/core/base/plugin.h): the executable never
# loads OpenMesh at start-up. Built beside the executable, where plugin.cpp
# looks first.
add_library(solidkit-openmesh MODULE src/io/openmesh_plugin.cpp)
target_link_libraries(solidkit-openmesh PRIVATE solidkit_flags OpenMeshCore)
target_include_directories(solidkit-openmesh PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(solidkit-openmesh PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                                   CXX_VISIBILITY_PRESET hidden)
add_dependencies(solidkit_io solidkit-openmesh)
# tinygltf's own implementation, not solidkit's code: no warnings of ours.
# Under the sanitizers it stays at -O0 (a third of its -O1 compile time, the
# longest of the build; the tests read only small glTF files with it).
set_source_files_properties(src/io/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS
                            "-w;$<$<AND:$<BOOL:${SOLIDKIT_SANITIZE}>,$<CONFIG:Debug>>:-O0>")
# OpenMesh's headers warn under -Wconversion/-Wshadow; they are third-party.
get_target_property(_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(solidkit-openmesh SYSTEM PRIVATE ${_om_inc})
# Images are never decoded or encoded (tinygltf_impl.cpp): every unit that
# includes tiny_gltf.h must see the same hooks left out.
target_compile_definitions(solidkit_io PRIVATE _USE_MATH_DEFINES TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)

# ---- src/verify: the TetGen cross-check ----------------------------------------
# TetGen itself is in a module of its own (libsolidkit-tetgen.so, the only code
# that includes tetgen.h), loaded by the cross-check when it runs
# (src/core/base/plugin.h): the executable never loads libtet at start-up.
# Modules are built beside the executable, where plugin.cpp looks first.
if(SOLIDKIT_TETGEN)
  # libtet1.5-dev ships no CMake config: find the header and the library.
  find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
  find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
  add_library(solidkit_verify STATIC src/verify/tetgen_volume.cpp)
  target_link_libraries(solidkit_verify PUBLIC solidkit_core PRIVATE solidkit_library_flags)
  add_library(solidkit-tetgen MODULE src/verify/tetgen_plugin.cpp)
  target_link_libraries(solidkit-tetgen PRIVATE solidkit_flags ${TETGEN_LIBRARY})
  target_include_directories(solidkit-tetgen PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_include_directories(solidkit-tetgen SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
  set_target_properties(solidkit-tetgen PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                                   CXX_VISIBILITY_PRESET hidden)
  add_dependencies(solidkit_verify solidkit-tetgen)
endif()

# ---- cli: the solidkit executable --------------------------------------------
add_executable(solidkit
  cli/main.cpp
  cli/command.cpp
  cli/cmd_info.cpp
  cli/cmd_convert.cpp
  cli/cmd_massprops.cpp
  cli/cmd_hull.cpp
  cli/cmd_raycast.cpp
  cli/cmd_check.cpp
  cli/convex_output.cpp
  cli/cmd_inside.cpp
  cli/cmd_simplify_hull.cpp
  cli/cmd_crop.cpp
  cli/cmd_decompose.cpp
  cli/progress.cpp
  cli/cmd_score.cpp
  cli/cmd_contact.cpp
  cli/cmd_simulate.cpp
  cli/cmd_render.cpp
  cli/cmd_batch.cpp
  cli/job_runner.cpp
  cli/query_output.cpp
)
target_link_libraries(solidkit PRIVATE solidkit_ops solidkit_io solidkit_sim solidkit_render solidkit_core solidkit_flags CLI11::CLI11)
# One translation unit per eight sources: each command's file spends most of
# its compile time on CLI11's and nlohmann::json's headers (CLI11 2.1 is
# header-only, and its validators are objects every unit builds), so the
# executable builds in a third of the time. Names local to a file must
# therefore be unique across cli/ (an anonymous namespace is per unit).
set_target_properties(solidkit PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
if(SOLIDKIT_TETGEN)
  target_link_libraries(solidkit PRIVATE solidkit_verify)
  target_compile_definitions(solidkit PRIVATE SOLIDKIT_HAVE_TETGEN=1)
endif()
target_compile_definitions(solidkit PRIVATE SOLIDKIT_VERSION="${PROJECT_VERSION}")
# The C++ runtime linked into the executable: loading and relocating
# libstdc++.so took 0.75 ms of every start (perf stat, bench/README.md
# "Start-up"), and the executable links no other C++ shared library (OpenMesh
# and TetGen are modules, tinygltf is compiled in). Off in sanitizer and fuzz
# builds, whose runtimes expect the shared one.
if(SOLIDKIT_STATIC_RUNTIME)
  target_link_options(solidkit PRIVATE -static-libstdc++ -static-libgcc)
endif()

include(GNUInstallDirs)
install(TARGETS solidkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The modules go where plugin.cpp looks beside an installed executable.
install(TARGETS solidkit-openmesh LIBRARY DESTINATION lib/solidkit)
if(SOLIDKIT_TETGEN)
  install(TARGETS solidkit-tetgen LIBRARY DESTINATION lib/solidkit)
endif()

endif()  # NOT SOLIDKIT_PYTHON_ONLY

# ---- python/: the solidkit package's extension module (docs/python.md) -------
# nanobind from the Python that builds it (pip, or scripts/test's venv:
# -DPython_EXECUTABLE=...). The module goes to <build>/python/solidkit with the
# package's Python files, so PYTHONPATH=<build>/python imports it uninstalled.
if(SOLIDKIT_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE _nb_found)
  if(NOT _nb_found EQUAL 0)
    message(FATAL_ERROR "nanobind: not installed for ${Python_EXECUTABLE}; pip install nanobind (scripts/test does)")
  endif()
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_solidkit NB_STATIC python/src/bindings.cpp)
  target_link_libraries(_solidkit PRIVATE solidkit_ops solidkit_core)
  target_include_directories(_solidkit PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(_solidkit PRIVATE SOLIDKIT_VERSION="${PROJECT_VERSION}")
  set_target_properties(_solidkit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/solidkit)
  foreach(f __init__.py __init__.pyi _solidkit.pyi distributed.py py.typed)
    configure_file(python/solidkit/${f} ${PROJECT_BINARY_DIR}/python/solidkit/${f} COPYONLY)
  endforeach()
  install(TARGETS _solidkit LIBRARY DESTINATION solidkit)
endif()

if(SOLIDKIT_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOLIDKIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SOLIDKIT_BENCH)
  add_subdirectory(bench)
endif()
