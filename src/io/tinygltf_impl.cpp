// tinygltf's implementation, compiled into solidkit from Debian's
// libtinygltf-dev header (the same release as its libtinygltf.so) instead of
// linked from that shared library: a shared library is loaded and relocated
// at every start of the executable, glTF or not, and start-up is paid on
// every call of a CI content check (bench/README.md, "Start-up").
//
// Images are never decoded or encoded (gltf_file.cpp skips them on reading,
// gltf_json.cpp drops them on writing), so tinygltf's stb_image hooks are
// left out: TINYGLTF_NO_STB_IMAGE and TINYGLTF_NO_STB_IMAGE_WRITE are set for
// every unit of solidkit_io (CMakeLists.txt), which must agree on them.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
