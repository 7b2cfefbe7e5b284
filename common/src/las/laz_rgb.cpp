#include "laz_rgb.h"

namespace volchange::laz {

RgbCoder::RgbCoder(bool decoding)
    : used_(128, decoding),
      diff_{SymbolModel(256, decoding), SymbolModel(256, decoding), SymbolModel(256, decoding),
            SymbolModel(256, decoding), SymbolModel(256, decoding), SymbolModel(256, decoding)} {}

void RgbCoder::decode(Decoder& dec, const std::uint16_t* last, std::uint16_t* rgb) {
  const std::uint32_t sym = dec.decodeSymbol(used_);
  auto lo = [](std::uint16_t v) { return static_cast<int>(v & 0xFF); };
  auto hi = [](std::uint16_t v) { return static_cast<int>(v >> 8); };
  int r_lo = sym & 1 ? fold8(static_cast<int>(dec.decodeSymbol(diff_[0])) + lo(last[0])) : lo(last[0]);
  int r_hi = sym & 2 ? fold8(static_cast<int>(dec.decodeSymbol(diff_[1])) + hi(last[0])) : hi(last[0]);
  rgb[0] = static_cast<std::uint16_t>(r_lo | (r_hi << 8));
  if (!(sym & 64)) {
    rgb[1] = rgb[2] = rgb[0];
    return;
  }
  int d = r_lo - lo(last[0]);
  const int g_lo = sym & 4 ? fold8(static_cast<int>(dec.decodeSymbol(diff_[2])) + clamp8(d + lo(last[1]))) : lo(last[1]);
  int b_lo = lo(last[2]);
  if (sym & 16) {
    d = (d + (g_lo - lo(last[1]))) / 2;
    b_lo = fold8(static_cast<int>(dec.decodeSymbol(diff_[4])) + clamp8(d + lo(last[2])));
  }
  d = r_hi - hi(last[0]);
  const int g_hi = sym & 8 ? fold8(static_cast<int>(dec.decodeSymbol(diff_[3])) + clamp8(d + hi(last[1]))) : hi(last[1]);
  int b_hi = hi(last[2]);
  if (sym & 32) {
    d = (d + (g_hi - hi(last[1]))) / 2;
    b_hi = fold8(static_cast<int>(dec.decodeSymbol(diff_[5])) + clamp8(d + hi(last[2])));
  }
  rgb[1] = static_cast<std::uint16_t>(g_lo | (g_hi << 8));
  rgb[2] = static_cast<std::uint16_t>(b_lo | (b_hi << 8));
}

bool RgbCoder::encode(Encoder& enc, const std::uint16_t* last, const std::uint16_t* rgb) {
  auto lo = [](std::uint16_t v) { return static_cast<int>(v & 0xFF); };
  auto hi = [](std::uint16_t v) { return static_cast<int>(v >> 8); };
  std::uint32_t sym = 0;
  for (int c = 0; c < 3; ++c) {
    sym |= std::uint32_t{lo(last[c]) != lo(rgb[c])} << (2 * c);
    sym |= std::uint32_t{hi(last[c]) != hi(rgb[c])} << (2 * c + 1);
  }
  sym |= std::uint32_t{rgb[0] != rgb[1] || rgb[0] != rgb[2]} << 6;
  enc.encodeSymbol(used_, sym);
  int d_lo = 0, d_hi = 0;
  if (sym & 1) {
    d_lo = lo(rgb[0]) - lo(last[0]);
    enc.encodeSymbol(diff_[0], fold8(d_lo));
  }
  if (sym & 2) {
    d_hi = hi(rgb[0]) - hi(last[0]);
    enc.encodeSymbol(diff_[1], fold8(d_hi));
  }
  if (sym & 64) {
    if (sym & 4) enc.encodeSymbol(diff_[2], fold8(lo(rgb[1]) - clamp8(d_lo + lo(last[1]))));
    if (sym & 16) {
      d_lo = (d_lo + lo(rgb[1]) - lo(last[1])) / 2;
      enc.encodeSymbol(diff_[4], fold8(lo(rgb[2]) - clamp8(d_lo + lo(last[2]))));
    }
    if (sym & 8) enc.encodeSymbol(diff_[3], fold8(hi(rgb[1]) - clamp8(d_hi + hi(last[1]))));
    if (sym & 32) {
      d_hi = (d_hi + hi(rgb[1]) - hi(last[1])) / 2;
      enc.encodeSymbol(diff_[5], fold8(hi(rgb[2]) - clamp8(d_hi + hi(last[2]))));
    }
  }
  return (sym & 63) != 0;
}

}  // namespace volchange::laz
