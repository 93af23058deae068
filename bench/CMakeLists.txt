# bench/: read-throughput benchmark against OpenMesh (here) and trimesh
# (trimesh_read.py). Built only with -DSOLIDKIT_BENCH=ON; never part of the tests.
# Driver: bench/read_throughput.sh.
add_executable(solidkit_read_bench read_bench.cpp)
target_link_libraries(solidkit_read_bench PRIVATE solidkit_io solidkit_core solidkit_flags OpenMeshCore
                                                  nlohmann_json::nlohmann_json)
# OpenMesh's headers warn under -Wconversion/-Wshadow; they are third-party.
get_target_property(_bench_om_inc OpenMeshCore INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(solidkit_read_bench SYSTEM PRIVATE ${_bench_om_inc})
target_compile_definitions(solidkit_read_bench PRIVATE _USE_MATH_DEFINES)

# Mass properties against trimesh (massprops_trimesh.py); driver: bench/massprops.sh.
add_executable(solidkit_massprops_bench massprops_bench.cpp)
target_link_libraries(solidkit_massprops_bench PRIVATE solidkit_io solidkit_core solidkit_flags
                                                       nlohmann_json::nlohmann_json)

# Convex hull against Qhull, scipy and manifold3d (../shared/bench/peer_hull.py);
# driver: bench/hull.sh.
add_executable(solidkit_hull_bench hull_bench.cpp)
target_link_libraries(solidkit_hull_bench PRIVATE solidkit_io solidkit_core solidkit_flags
                                                  nlohmann_json::nlohmann_json)

# Solid checks against trimesh's is_watertight / is_winding_consistent
# (check_trimesh.py); driver: bench/check.sh.
add_executable(solidkit_check_bench check_bench.cpp)
target_link_libraries(solidkit_check_bench PRIVATE solidkit_io solidkit_core solidkit_flags
                                                   nlohmann_json::nlohmann_json)

# Plane cut and box crop against trimesh and manifold3d (../shared/bench/peer_crop.py);
# driver: bench/crop.sh.
add_executable(solidkit_crop_bench crop_bench.cpp)
target_link_libraries(solidkit_crop_bench PRIVATE solidkit_io solidkit_core solidkit_flags
                                                  nlohmann_json::nlohmann_json)

# Convex-convex distance, collision and contact rates against FCL and Bullet
# (contact_peers.py); driver: bench/contact.sh.
add_executable(solidkit_contact_bench contact_bench.cpp)
target_link_libraries(solidkit_contact_bench PRIVATE solidkit_io solidkit_core solidkit_flags nlohmann_json::nlohmann_json)

# FCL's own C++ rate on the same pairs (Debian's libfcl-dev), when it is
# installed; bench/contact.sh installs it.
find_package(fcl QUIET)
if(fcl_FOUND)
  add_executable(solidkit_contact_fcl contact_fcl.cpp)
  target_link_libraries(solidkit_contact_fcl PRIVATE fcl solidkit_io solidkit_core nlohmann_json::nlohmann_json)
else()
  message(STATUS "FCL not found (libfcl-dev): bench/contact.sh runs without FCL's C++ rate")
endif()

# The soft-body solvers on a cloth, against the same Baraff-Witkin step in
# scipy.sparse (simulate_scipy.py); driver: bench/simulate.sh.
add_executable(solidkit_simulate_bench simulate_bench.cpp)
target_link_libraries(solidkit_simulate_bench PRIVATE solidkit_sim solidkit_core solidkit_flags nlohmann_json::nlohmann_json)

# Process start-up (spawn to exit) of solidkit and of peers; driver: bench/startup.sh.
add_executable(solidkit_startup_bench startup_bench.cpp)
target_link_libraries(solidkit_startup_bench PRIVATE solidkit_flags)

# The ray tree's memory, resident and held (RayTracer::bytes()); driver: bench/memory.sh.
add_executable(solidkit_memory_bench memory_bench.cpp)
target_link_libraries(solidkit_memory_bench PRIVATE solidkit_io solidkit_core solidkit_flags nlohmann_json::nlohmann_json)
