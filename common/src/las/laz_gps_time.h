#pragma once
// LAZ's GPS time coder, shared by GPSTIME11 v2 (point-wise) and POINT14 v3 (layered): the time's 64
// bits as an integer, predicted from up to four interleaved time sequences by a multiple of the last
// difference. v3 flags an unchanged time elsewhere, so its models lack v2's "unchanged" symbols: symbol 0
// of the first model, and symbol 511 of the multiplier model (whose codes from there on are one less).
// Private to volchange_common.

#include "laz_arithmetic.h"

#include <cmath>
#include <cstring>

namespace volchange::laz {

class GpsTimeCoder {
 public:
  /// \p with_unchanged: v2's first model, whose symbol 0 means "same time".
  GpsTimeCoder(bool with_unchanged, bool decoding)
      : shift_(with_unchanged ? 1 : 0),
        code_full_(kMulti - kMultiMinus + 1 + shift_),
        multi_(static_cast<std::uint32_t>(code_full_ + 4), decoding),
        zero_diff_(with_unchanged ? 6 : 5, decoding),
        ic_(32, 9, decoding) {}

  void init(std::int64_t first) {
    last_ = next_ = 0;
    for (int i = 0; i < 4; ++i) {
      time_[i] = 0;
      diff_[i] = 0;
      extreme_[i] = 0;
    }
    time_[0] = first;
  }

  std::int64_t decode(Decoder& dec) {
    for (;;) {
      if (diff_[last_] == 0) {
        const std::int32_t multi = static_cast<std::int32_t>(dec.decodeSymbol(zero_diff_)) - shift_;
        if (multi < 0) return time_[last_];  // v2: unchanged
        if (multi == 0) {
          diff_[last_] = ic_.decompress(dec, 0, 0);
          time_[last_] += diff_[last_];
          extreme_[last_] = 0;
        } else if (multi == 1) {
          readFull(dec);
        } else {
          last_ = (last_ + multi - 1) & 3;
          continue;
        }
        return time_[last_];
      }
      const std::int32_t multi = static_cast<std::int32_t>(dec.decodeSymbol(multi_));
      if (multi == 1) {
        time_[last_] += ic_.decompress(dec, diff_[last_], 1);
        extreme_[last_] = 0;
      } else if (multi < code_full_ - shift_) {
        std::int32_t d;
        if (multi == 0) {
          d = ic_.decompress(dec, 0, 7);
          countExtreme(d);
        } else if (multi < kMulti) {
          d = ic_.decompress(dec, times(multi, diff_[last_]), multi < 10 ? 2 : 3);
        } else if (multi == kMulti) {
          d = ic_.decompress(dec, times(kMulti, diff_[last_]), 4);
          countExtreme(d);
        } else {
          const std::int32_t m = kMulti - multi;
          if (m > kMultiMinus) {
            d = ic_.decompress(dec, times(m, diff_[last_]), 5);
          } else {
            d = ic_.decompress(dec, times(kMultiMinus, diff_[last_]), 6);
            countExtreme(d);
          }
        }
        time_[last_] += d;
      } else if (multi == code_full_) {
        readFull(dec);
      } else if (multi > code_full_) {
        last_ = (last_ + multi - code_full_) & 3;
        continue;
      }
      return time_[last_];
    }
  }

  void encode(Encoder& enc, std::int64_t t) {
    for (;;) {
      if (diff_[last_] == 0) {
        if (shift_ && t == time_[last_]) {
          enc.encodeSymbol(zero_diff_, 0);
          return;
        }
        const std::int64_t d64 = t - time_[last_];
        if (fits32(d64)) {
          enc.encodeSymbol(zero_diff_, 0 + shift_);
          ic_.compress(enc, 0, static_cast<std::int32_t>(d64), 0);
          diff_[last_] = static_cast<std::int32_t>(d64);
          extreme_[last_] = 0;
          time_[last_] = t;
          return;
        }
        if (const int i = otherSequence(t)) {
          enc.encodeSymbol(zero_diff_, static_cast<std::uint32_t>(i + 1 + shift_));
          last_ = (last_ + i) & 3;
          continue;
        }
        enc.encodeSymbol(zero_diff_, 1 + shift_);
        writeFull(enc, t);
        return;
      }
      if (shift_ && t == time_[last_]) {  // v2's "unchanged" (v3, which has no such code, codes a zero difference)
        enc.encodeSymbol(multi_, kUnchanged);
        return;
      }
      const std::int64_t d64 = t - time_[last_];
      if (fits32(d64)) {
        const std::int32_t d = static_cast<std::int32_t>(d64);
        const float f = static_cast<float>(d) / static_cast<float>(diff_[last_]);
        const std::int32_t multi = f >= 0 ? static_cast<std::int32_t>(f + 0.5f) : static_cast<std::int32_t>(f - 0.5f);
        if (multi == 1) {
          enc.encodeSymbol(multi_, 1);
          ic_.compress(enc, diff_[last_], d, 1);
          extreme_[last_] = 0;
        } else if (multi > 0) {
          if (multi < kMulti) {
            enc.encodeSymbol(multi_, static_cast<std::uint32_t>(multi));
            ic_.compress(enc, times(multi, diff_[last_]), d, multi < 10 ? 2 : 3);
          } else {
            enc.encodeSymbol(multi_, kMulti);
            ic_.compress(enc, times(kMulti, diff_[last_]), d, 4);
            countExtreme(d);
          }
        } else if (multi < 0) {
          if (multi > kMultiMinus) {
            enc.encodeSymbol(multi_, static_cast<std::uint32_t>(kMulti - multi));
            ic_.compress(enc, times(multi, diff_[last_]), d, 5);
          } else {
            enc.encodeSymbol(multi_, kMulti - kMultiMinus);
            ic_.compress(enc, times(kMultiMinus, diff_[last_]), d, 6);
            countExtreme(d);
          }
        } else {
          enc.encodeSymbol(multi_, 0);
          ic_.compress(enc, 0, d, 7);
          countExtreme(d);
        }
        time_[last_] = t;
        return;
      }
      if (const int i = otherSequence(t)) {
        enc.encodeSymbol(multi_, static_cast<std::uint32_t>(code_full_ + i));
        last_ = (last_ + i) & 3;
        continue;
      }
      enc.encodeSymbol(multi_, code_full_);
      writeFull(enc, t);
      return;
    }
  }

 private:
  static constexpr std::int32_t kMulti = 500;
  static constexpr std::int32_t kMultiMinus = -10;
  static constexpr std::int32_t kUnchanged = kMulti - kMultiMinus + 1;

  static bool fits32(std::int64_t d) { return d >= INT32_MIN && d <= INT32_MAX; }
  static std::int32_t times(std::int32_t m, std::int32_t d) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(m) * static_cast<std::uint32_t>(d));
  }
  void countExtreme(std::int32_t d) {
    if (++extreme_[last_] > 3) {
      diff_[last_] = d;
      extreme_[last_] = 0;
    }
  }
  int otherSequence(std::int64_t t) const {
    for (int i = 1; i < 4; ++i)
      if (fits32(t - time_[(last_ + i) & 3])) return i;
    return 0;
  }
  void readFull(Decoder& dec) {
    next_ = (next_ + 1) & 3;
    const std::uint32_t high = static_cast<std::uint32_t>(
        ic_.decompress(dec, static_cast<std::int32_t>(static_cast<std::uint64_t>(time_[last_]) >> 32), 8));
    const std::uint64_t bits = (static_cast<std::uint64_t>(high) << 32) | dec.readInt();
    time_[next_] = static_cast<std::int64_t>(bits);
    last_ = next_;
    diff_[last_] = 0;
    extreme_[last_] = 0;
  }
  void writeFull(Encoder& enc, std::int64_t t) {
    const std::uint64_t bits = static_cast<std::uint64_t>(t);
    ic_.compress(enc, static_cast<std::int32_t>(static_cast<std::uint64_t>(time_[last_]) >> 32),
                 static_cast<std::int32_t>(bits >> 32), 8);
    enc.writeInt(static_cast<std::uint32_t>(bits));
    next_ = (next_ + 1) & 3;
    time_[next_] = t;
    last_ = next_;
    diff_[last_] = 0;
    extreme_[last_] = 0;
  }

  std::int32_t shift_;
  std::int32_t code_full_;  // a new sequence; the next three codes switch to another one
  SymbolModel multi_;
  SymbolModel zero_diff_;
  IntegerCoder ic_;
  int last_ = 0;
  int next_ = 0;
  std::int64_t time_[4] = {0, 0, 0, 0};
  std::int32_t diff_[4] = {0, 0, 0, 0};
  std::int32_t extreme_[4] = {0, 0, 0, 0};
};

}  // namespace volchange::laz
