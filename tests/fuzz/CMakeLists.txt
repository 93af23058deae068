# libFuzzer targets, one per reader. Configure a separate build with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DSOLIDKIT_FUZZ=ON -DSOLIDKIT_TESTS=OFF
# and run e.g. build-fuzz/tests/fuzz/fuzz_obj -max_total_time=60 tests/fuzz/seeds/obj
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SOLIDKIT_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
foreach(format IN ITEMS Obj Off Ply Stl Gltf Glb Xyz)
  string(TOLOWER ${format} name)
  add_executable(fuzz_${name} fuzz_read.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SOLIDKIT_FUZZ_FORMAT=${format})
  target_link_libraries(fuzz_${name} PRIVATE solidkit_io solidkit_flags)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# And one per record kind (io/records.h), each reading its input in every record format.
foreach(kind IN ITEMS Rays Points Poses)
  string(TOLOWER ${kind} name)
  add_executable(fuzz_${name} fuzz_records.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SOLIDKIT_FUZZ_PARSE=parse${kind})
  target_link_libraries(fuzz_${name} PRIVATE solidkit_io solidkit_flags)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# And batch's manifest and results readers (io/manifest.h).
add_executable(fuzz_manifest fuzz_manifest.cpp)
target_link_libraries(fuzz_manifest PRIVATE solidkit_io solidkit_flags)
target_link_options(fuzz_manifest PRIVATE -fsanitize=fuzzer)
