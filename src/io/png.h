// PNG pictures (render's output), encoded by stb_image_write (Debian's
// libstb-dev) into memory, to be written through the one output path
// (writeFileAtomically, mesh_io.h) like every other file.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace solidkit::io {

// The PNG file of a width × height picture, 8-bit RGBA, row-major from the
// top row. The same pixels give the same bytes. Throws Error{Internal} when
// the encoder fails (it only does when it cannot allocate) and Error{Usage}
// when rgba does not hold width × height × 4 bytes.
std::string encodePng(int width, int height, std::span<const uint8_t> rgba);

}  // namespace solidkit::io
