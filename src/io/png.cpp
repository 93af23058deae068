// stb_image_write's PNG encoder, private to this unit (STB_IMAGE_WRITE_STATIC),
// writing into a string through its callback.
#include "io/png.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

#include "core/base/error.h"

namespace solidkit::io {

std::string encodePng(int width, int height, std::span<const uint8_t> rgba) {
    if (width < 1 || height < 1 || rgba.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 4)
        throw Error(Errc::Usage, "a PNG of " + std::to_string(width) + "x" + std::to_string(height) +
                                     " pixels needs that many RGBA pixels; got " + std::to_string(rgba.size()) + " bytes");
    std::string out;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &out, width, height, 4, rgba.data(), width * 4))
        throw Error(Errc::Internal, "the PNG encoder failed on a " + std::to_string(width) + "x" + std::to_string(height) +
                                        " picture");
    return out;
}

}  // namespace solidkit::io
