# A core tree for tests/check_layering.cmake to reject: base/uses_hull.h
# includes a folder that comes after base.
set(SOLIDKIT_CORE_FOLDERS base exact mesh spatial query mass check convex)  # layer order
