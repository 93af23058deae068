# The layering of src/ (ctest: layering.*), from the includes themselves:
#  - src/core includes no third-party header (OpenMesh, tinygltf, CLI11, TetGen,
#    JSON) and nothing from src/sim, src/io, src/verify or cli/;
#  - every file of src/core sits in one of its folders, and includes only its own
#    folder and the folders above it in the layer order that src/core/CMakeLists.txt
#    declares (SOLIDKIT_CORE_FOLDERS);
#  - OpenMP appears in base/parallel.cpp only, never in a header;
#  - src/io and src/verify include nothing from cli/;
#  - src/sim and src/render include only the core and themselves;
#  - src/ops includes the core, itself and io/json.h, nothing else of src/io,
#    and nothing of cli/, src/sim, src/render or src/verify; src/io and
#    src/verify include nothing of src/ops.
# Run: cmake -DROOT=<repository> -P tests/check_layering.cmake
file(STRINGS "${ROOT}/src/core/CMakeLists.txt" order_line REGEX "^set\\(SOLIDKIT_CORE_FOLDERS ")
string(REGEX REPLACE "^set\\(SOLIDKIT_CORE_FOLDERS ([a-z_ ]+)\\).*$" "\\1" order "${order_line}")
separate_arguments(order)
string(JOIN " " order_text ${order})
list(LENGTH order n_folders)
if(n_folders LESS 2)
  message(FATAL_ERROR "could not read SOLIDKIT_CORE_FOLDERS from src/core/CMakeLists.txt")
endif()

set(offenders "")
file(GLOB_RECURSE core_files RELATIVE "${ROOT}/src/core" "${ROOT}/src/core/*.h" "${ROOT}/src/core/*.cpp")
foreach(rel IN LISTS core_files)
  set(f "${ROOT}/src/core/${rel}")
  string(REGEX MATCH "^[a-z_]+/" folder "${rel}")
  string(REGEX REPLACE "/$" "" folder "${folder}")
  list(FIND order "${folder}" own)
  if(folder STREQUAL "" OR own EQUAL -1)
    list(APPEND offenders "src/core/${rel}: not in a core folder (${order_text})")
    continue()
  endif()
  file(STRINGS "${f}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
  foreach(line IN LISTS includes)
    if(line MATCHES "[<\"](OpenMesh/|tiny_gltf|CLI/|tetgen|nlohmann/)")
      list(APPEND offenders "src/core/${rel}: third-party header: ${line}")
    elseif(line MATCHES "[<\"](io|verify|cli|sim|render|ops)/")
      list(APPEND offenders "src/core/${rel}: includes a layer above the core: ${line}")
    elseif(line MATCHES "[<\"](omp\\.h|tbb/)" AND NOT rel STREQUAL "base/parallel.cpp")
      list(APPEND offenders "src/core/${rel}: ${line} (threads belong in src/core/base/parallel.cpp)")
    elseif(line MATCHES "\"core/([a-z_]+)/")
      set(target "${CMAKE_MATCH_1}")
      list(FIND order "${target}" other)
      if(other EQUAL -1)
        list(APPEND offenders "src/core/${rel}: includes an unknown core folder: ${line}")
      elseif(other GREATER own)
        list(APPEND offenders "src/core/${rel}: ${folder} includes ${target}, which comes after it (order: ${order_text}): ${line}")
      endif()
    elseif(line MATCHES "\"core/[^/\"]+\"")
      list(APPEND offenders "src/core/${rel}: includes a core header outside the folders: ${line}")
    endif()
  endforeach()
endforeach()

# The layers above the core: the folders each may not include, per file.
#   refuse_includes(FOLDERS_REGEX WHAT DIR...)
macro(refuse_includes folders what)
  set(upper_files "")
  foreach(dir ${ARGN})
    file(GLOB_RECURSE found "${ROOT}/${dir}/*")
    list(APPEND upper_files ${found})
  endforeach()
  foreach(f IN LISTS upper_files)
    file(STRINGS "${f}" hits REGEX "^[ \t]*#[ \t]*include[ \t]*\"${folders}/")
    if(hits)
      file(RELATIVE_PATH rel "${ROOT}" "${f}")
      list(APPEND offenders "${rel}: ${what}: ${hits}")
    endif()
  endforeach()
endmacro()
refuse_includes("(io|verify|cli|render|ops)" "src/sim includes a layer above it" src/sim)
refuse_includes("(io|verify|cli|sim|ops)" "src/render includes a layer above it" src/render)
refuse_includes("(cli|render|ops)" "includes cli/, src/render or src/ops" src/io src/verify)
refuse_includes("(cli|render|sim|verify)" "src/ops includes a layer it may not" src/ops)
# src/ops: of src/io, the JSON alone.
file(GLOB_RECURSE ops_files "${ROOT}/src/ops/*")
foreach(f IN LISTS ops_files)
  file(STRINGS "${f}" hits REGEX "^[ \t]*#[ \t]*include[ \t]*\"io/")
  foreach(hit IN LISTS hits)
    if(NOT hit MATCHES "\"io/json\\.h\"")
      file(RELATIVE_PATH rel "${ROOT}" "${f}")
      list(APPEND offenders "${rel}: src/ops includes src/io beyond io/json.h: ${hit}")
    endif()
  endforeach()
endforeach()

if(offenders)
  string(REPLACE ";" "\n" offenders "${offenders}")
  message(FATAL_ERROR "layering broken:\n${offenders}")
endif()
list(LENGTH core_files n)
message(STATUS "checked ${n} files under src/core against the folder order ${order_text}: no backward include")
