// Map images as 8-bit channels: the decoders for the formats map_server maps come in (PGM/PPM,
// PNG, BMP), each with the raw stored values (no gamma or colour-space conversion, as map_server's
// SDL_image and nav2's GraphicsMagick give them) and with the claimed size checked against the
// file's size and kMaxMapPixels before anything is allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rb5::sim {

/// The largest map image accepted [pixels]: 25 M px (5000 x 5000, 250 m x 250 m at 0.05 m/px;
/// the simulator keeps ~40 bytes per cell, so about 1 GB). The largest shared map has 5.8 M px.
inline constexpr std::size_t kMaxMapPixels = 25'000'000;

/// An image as 8-bit channels, row 0 at the top (as stored in the file).
struct MapImage {
  int width = 0;
  int height = 0;
  int channels = 1;  ///< 1 grey, 3 RGB, 4 RGBA (grey with alpha is expanded to RGBA, as SDL does)
  bool has_alpha = false;
  std::vector<std::uint8_t> pixels;  ///< row-major, interleaved channels
};

/// Reads a netpbm PGM (P5/P2) or PPM (P6/P3) (maxval up to 65535, scaled to 0..255), a PNG (any
/// colour type: 16-bit samples keep their high byte, palettes become RGB, tRNS becomes alpha) or
/// an uncompressed BMP (1/4/8/24/32 bits per pixel); throws WorldError naming the file and the
/// problem (unsupported format, truncated data, a claimed size the file cannot hold or above
/// kMaxMapPixels).
MapImage read_map_image(const std::string& image_path);

}  // namespace rb5::sim
