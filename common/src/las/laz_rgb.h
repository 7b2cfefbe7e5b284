#pragma once
// LAZ's RGB coder, shared by RGB12 v2 (point-wise) and RGB14 / RGBNIR14 v3 (layered): each colour's low
// and high bytes as differences to the previous point's, green and blue predicted from red's change.
// Private to volchange_common.

#include "laz_arithmetic.h"

#include <cstdint>

namespace volchange::laz {

class RgbCoder {
 public:
  explicit RgbCoder(bool decoding);
  /// Decodes the colour after \p last into \p rgb.
  void decode(Decoder& dec, const std::uint16_t* last, std::uint16_t* rgb);
  /// Encodes \p rgb after \p last; returns whether it differs from \p last.
  bool encode(Encoder& enc, const std::uint16_t* last, const std::uint16_t* rgb);

 private:
  SymbolModel used_;
  SymbolModel diff_[6];
};

}  // namespace volchange::laz
