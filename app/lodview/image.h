// lodview's pictures in memory: an RGB image, labels drawn into it, PNG output.
#pragma once

#include <string>
#include <vector>

namespace lodview {

struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb; ///< top row first
    void fill_rect(int x0, int y0, int x1, int y1, unsigned char r, unsigned char g, unsigned char b);
    void text(int x, int y, const std::string& s, int scale);
    void blit(const Image& tile, int x, int y);
};

/// `big` box-filtered: each ss x ss block of pixels averaged into one (ss = 1: a copy).
Image box_filter(const Image& big, int ss);

/// A width x height mask (one byte per pixel) reduced by ss x ss blocks: a block is 1 when any
/// of its pixels is (a partial block at the right or bottom edge is left out).
std::vector<unsigned char> box_any(const std::vector<unsigned char>& mask, int width, int height, int ss);

/// Writes an 8-bit RGB PNG (stb_image_write), atomically. Throws lod::InputError.
void write_png(const std::string& path, const Image& image);
} // namespace lodview
