// lodview's images: rectangles, labels (stb_easy_font), tiles and PNG files (stb_image_write).
#include "lodview/image.h"

#include "lodlab/io.h"

#include <stb_easy_font.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstdio>

namespace lodview {

void Image::fill_rect(int x0, int y0, int x1, int y1, unsigned char r, unsigned char g, unsigned char b) {
    for (int y = std::max(0, y0); y < std::min(height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(width, x1); ++x) {
            unsigned char* p = &rgb[(size_t(y) * width + x) * 3];
            p[0] = r;
            p[1] = g;
            p[2] = b;
        }
}

void Image::text(int x, int y, const std::string& s, int scale) {
    // stb_easy_font emits axis-aligned quads; rasterise them (with a dark shadow).
    // About 270 bytes of quads a character (stb_easy_font's own estimate).
    std::vector<char> buffer(270 * s.size() + 270);
    std::vector<char> copy(s.begin(), s.end());
    copy.push_back(0);
    int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(), int(buffer.size()));
    struct V {
        float x, y, z;
        unsigned char c[4];
    };
    const V* v = reinterpret_cast<const V*>(buffer.data());
    for (int pass = 0; pass < 2; ++pass)
        for (int q = 0; q < quads; ++q) {
            const float fs = float(scale);
            int ax = x + int(v[4 * q].x * fs) + (pass == 0 ? 1 : 0),
                ay = y + int(v[4 * q].y * fs) + (pass == 0 ? 1 : 0);
            int bx = x + int(v[4 * q + 2].x * fs) + (pass == 0 ? 1 : 0),
                by = y + int(v[4 * q + 2].y * fs) + (pass == 0 ? 1 : 0);
            if (pass == 0)
                fill_rect(ax, ay, bx, by, 0, 0, 0);
            else
                fill_rect(ax, ay, bx, by, 255, 255, 255);
        }
}

void Image::blit(const Image& tile, int at_x, int at_y) {
    for (int y = 0; y < tile.height && at_y + y < height; ++y)
        std::copy(&tile.rgb[size_t(y) * tile.width * 3], &tile.rgb[size_t(y) * tile.width * 3] + tile.width * 3,
                  &rgb[(size_t(at_y + y) * width + at_x) * 3]);
}

Image box_filter(const Image& big, int ss) {
    if (ss <= 1) return big;
    Image out;
    out.width = big.width / ss;
    out.height = big.height / ss;
    out.rgb.resize(size_t(out.width) * size_t(out.height) * 3);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 3; ++c) {
                int sum = 0;
                for (int dy = 0; dy < ss; ++dy)
                    for (int dx = 0; dx < ss; ++dx)
                        sum += big.rgb[(size_t(y * ss + dy) * size_t(big.width) + size_t(x * ss + dx)) * 3 + size_t(c)];
                out.rgb[(size_t(y) * size_t(out.width) + size_t(x)) * 3 + size_t(c)] =
                    (unsigned char)((sum + ss * ss / 2) / (ss * ss));
            }
    return out;
}

std::vector<unsigned char> box_any(const std::vector<unsigned char>& mask, int width, int height, int ss) {
    const int w = width / ss, h = height / ss;
    std::vector<unsigned char> out(size_t(w) * size_t(h), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            unsigned char any = 0;
            for (int dy = 0; dy < ss && !any; ++dy)
                for (int dx = 0; dx < ss && !any; ++dx)
                    any = mask[size_t(y * ss + dy) * size_t(width) + size_t(x * ss + dx)];
            out[size_t(y) * size_t(w) + size_t(x)] = any;
        }
    return out;
}

void write_png(const std::string& path, const Image& image) {
    std::string bytes;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
        },
        &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3);
    if (bytes.empty()) throw lod::InputError(path, "PNG encoding failed");
    lod::write_file_atomic(path, bytes);
}

} // namespace lodview
