// The one translation unit of the lodview tests that compiles stb_image.
#include "viewer_test_util.h"

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

namespace viewertest {

unsigned char* load_rgb(const char* path, int* w, int* h) {
    int n;
    return stbi_load(path, w, h, &n, 3);
}

void free_rgb(unsigned char* data) { stbi_image_free(data); }

} // namespace viewertest
