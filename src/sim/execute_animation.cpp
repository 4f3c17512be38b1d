#include "robopack/sim/execute_animation.hpp"

#include "robopack/core/error.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <string>

namespace robopack::sim {

namespace {

void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>((v >> s) & 0xFF));
}
void put16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v & 0xFF));
}

/// Append a chunk: length, type, data, CRC of type and data.
void chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + at, static_cast<uInt>(out.size() - at));
  put32(out, static_cast<std::uint32_t>(crc));
}

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
};

/// The zlib stream of the rectangle's scanlines, each with the PNG filter (None, Sub or Up)
/// of the smallest sum of absolute residuals.
std::vector<std::uint8_t> compressed_rows(const Image& im, const Rect& r) {
  const std::size_t row = static_cast<std::size_t>(r.w) * 3;
  std::vector<std::uint8_t> raw;
  raw.reserve((row + 1) * static_cast<std::size_t>(r.h));
  std::vector<std::uint8_t> best(row), cand(row);
  for (int y = 0; y < r.h; ++y) {
    const std::uint8_t* p = im.rgb.data() + (static_cast<std::size_t>(r.y + y) * static_cast<std::size_t>(im.width) +
                                             static_cast<std::size_t>(r.x)) * 3;
    const std::uint8_t* up = y > 0 ? p - static_cast<std::size_t>(im.width) * 3 : nullptr;
    long best_cost = -1;
    std::uint8_t best_type = 0;
    for (std::uint8_t type = 0; type < 3; ++type) {
      if (type == 2 && up == nullptr) continue;
      long cost = 0;
      for (std::size_t i = 0; i < row; ++i) {
        const int pred = type == 0 ? 0 : type == 1 ? (i >= 3 ? p[i - 3] : 0) : up[i];
        cand[i] = static_cast<std::uint8_t>((p[i] - pred) & 0xFF);
        cost += std::abs(static_cast<int>(static_cast<std::int8_t>(cand[i])));
      }
      if (best_cost < 0 || cost < best_cost) best_cost = cost, best_type = type, best.swap(cand);
    }
    raw.push_back(best_type);
    raw.insert(raw.end(), best.begin(), best.end());
  }
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> z(size);
  if (compress2(z.data(), &size, raw.data(), static_cast<uLong>(raw.size()), 9) != Z_OK)
    throw Error("encode_apng: zlib compression failed");
  z.resize(size);
  return z;
}

/// The smallest rectangle holding every pixel that differs between a and b (1 x 1 if none).
Rect changed(const Image& a, const Image& b) {
  int x0 = a.width, y0 = a.height, x1 = -1, y1 = -1;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + static_cast<std::size_t>(x)) * 3;
      if (a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2]) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  if (x1 < 0) return {0, 0, 1, 1};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace

std::vector<std::uint8_t> encode_apng(const std::vector<const Image*>& frames, int frame_delay_ms) {
  if (frames.empty()) throw Error("encode_apng: no frames");
  if (frame_delay_ms < 1 || frame_delay_ms > 65535)
    throw Error("encode_apng: frame_delay_ms = " + std::to_string(frame_delay_ms) + ", must be in [1, 65535]");
  const int w = frames[0]->width, h = frames[0]->height;
  for (const Image* f : frames)
    if (f == nullptr || f->width != w || f->height != h || w <= 0 || h <= 0 ||
        f->rgb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)
      throw Error("encode_apng: frames must be non-empty RGB images of one size");
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> d;
  put32(d, static_cast<std::uint32_t>(w));
  put32(d, static_cast<std::uint32_t>(h));
  d.insert(d.end(), {8, 2, 0, 0, 0});  // 8 bit, RGB, deflate, adaptive filters, no interlace
  chunk(out, "IHDR", d);
  d.clear();
  put32(d, static_cast<std::uint32_t>(frames.size()));
  put32(d, 0);  // loop forever
  chunk(out, "acTL", d);
  std::uint32_t seq = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Rect r = k == 0 ? Rect{0, 0, w, h} : changed(*frames[k - 1], *frames[k]);
    d.clear();
    put32(d, seq++);
    put32(d, static_cast<std::uint32_t>(r.w));
    put32(d, static_cast<std::uint32_t>(r.h));
    put32(d, static_cast<std::uint32_t>(r.x));
    put32(d, static_cast<std::uint32_t>(r.y));
    put16(d, static_cast<std::uint16_t>(frame_delay_ms));
    put16(d, 1000);
    d.push_back(0);  // dispose: none
    d.push_back(0);  // blend: source
    chunk(out, "fcTL", d);
    const std::vector<std::uint8_t> z = compressed_rows(*frames[k], r);
    if (k == 0) {
      chunk(out, "IDAT", z);
    } else {
      d.clear();
      put32(d, seq++);
      d.insert(d.end(), z.begin(), z.end());
      chunk(out, "fdAT", d);
    }
  }
  chunk(out, "IEND", {});
  return out;
}

}  // namespace robopack::sim
