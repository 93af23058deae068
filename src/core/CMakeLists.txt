# src/core: one static library per folder, in layer order. A folder may include
# and link the folders above it, never one below it; tests/check_layering.cmake
# checks every #include against this order (ctest: layering.core_folders).
#
#   base     math types and the one lexicographic order, errors, tolerances,
#            compensated sums, the parallel loop, hash, CSR, union-find, loading
#            the modules of one command (plugin.h)
#   exact    exact predicates (orient2d/3d, plane meets), triangle-triangle intersection
#   mesh     Mesh, the weld, the one edge index, topology facts, polygon triangulation
#   spatial  the one triangle tree (binned SAH or SBVH, its 8-wide form for rays)
#            and its queries (rays, boxes, pairs, nearest point); point-triangle distance
#   query    the watertight ray-triangle test, RayTracer, the winding number,
#            batched ray and point queries
#   mass     mass properties, the symmetric eigensolver
#   check    the solid check, the solid surface that massprops and inside require,
#            self-intersections, repair
#   convex   hull and its seed, ConvexPolyhedron, simplify-hull and engine budgets
#   contact  convex-convex contact: shapes with edges and corner graphs, GJK,
#            the separating axis test, contact manifolds
#   cut      cutting meshes by planes with closed caps, crops by several planes
#
# The order is declared once, on the line below; tests/check_layering.cmake
# reads it from there.
set(SOLIDKIT_CORE_FOLDERS base exact mesh spatial query mass check convex contact cut decompose)  # layer order

# solidkit_core_folder(NAME SOURCES... [DEPENDS folder...])
function(solidkit_core_folder name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;DEPENDS")
  add_library(solidkit_core_${name} STATIC ${arg_SOURCES})
  target_include_directories(solidkit_core_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(solidkit_core_${name} PRIVATE solidkit_library_flags)
  foreach(dep IN LISTS arg_DEPENDS)
    target_link_libraries(solidkit_core_${name} PUBLIC solidkit_core_${dep})
  endforeach()
endfunction()

solidkit_core_folder(base    SOURCES base/parallel.cpp base/plugin.cpp)
solidkit_core_folder(exact   SOURCES exact/predicates.cpp exact/intersect.cpp
                             DEPENDS base)
solidkit_core_folder(mesh    SOURCES mesh/mesh.cpp mesh/edge_index.cpp mesh/topology.cpp mesh/triangulate.cpp
                             DEPENDS base exact)
solidkit_core_folder(spatial SOURCES spatial/bvh.cpp spatial/distance.cpp spatial/triangle_tree.cpp spatial/wide_tree.cpp
                             DEPENDS base)
solidkit_core_folder(query   SOURCES query/raycast.cpp query/winding.cpp query/batch.cpp
                             DEPENDS base mesh spatial)
solidkit_core_folder(mass    SOURCES mass/mass.cpp mass/symmetric_eigen.cpp
                             DEPENDS base mesh)
solidkit_core_folder(check   SOURCES check/solid_check.cpp check/self_intersections.cpp check/repair.cpp check/solid_surface.cpp
                             DEPENDS base exact mesh spatial query mass)
solidkit_core_folder(convex  SOURCES convex/hull.cpp convex/convex.cpp convex/simplify_hull.cpp convex/halfspace.cpp
                             DEPENDS base exact mesh spatial check)
solidkit_core_folder(contact SOURCES contact/convex_shape.cpp contact/gjk.cpp contact/sat.cpp contact/contact.cpp
                             contact/all_pairs.cpp
                             DEPENDS base exact mesh spatial convex)
solidkit_core_folder(cut     SOURCES cut/plane_cut.cpp
                             DEPENDS base exact mesh mass convex)
solidkit_core_folder(decompose SOURCES decompose/concavity.cpp decompose/decompose.cpp decompose/remesh.cpp decompose/score.cpp
                             decompose/bones.cpp
                             DEPENDS base mesh spatial query mass convex cut)

# Threads: OpenMP (GCC's libgomp; clang needs libomp-dev, which scripts/setup
# installs), used only inside base/parallel.cpp, so it links PRIVATE there (a
# static library still passes the link on). Without it the same code runs on one
# thread.
find_package(OpenMP)
target_link_libraries(solidkit_core_base PUBLIC ${CMAKE_DL_LIBS})  # dlopen (plugin.cpp)
if(OpenMP_CXX_FOUND)
  target_link_libraries(solidkit_core_base PRIVATE OpenMP::OpenMP_CXX)
else()
  message(WARNING "OpenMP not found: solidkit will run its parallel loops on one thread")
endif()

add_library(solidkit_core INTERFACE)
foreach(folder IN LISTS SOLIDKIT_CORE_FOLDERS)
  target_link_libraries(solidkit_core INTERFACE solidkit_core_${folder})
endforeach()
