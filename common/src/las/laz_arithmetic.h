#pragma once
// The entropy coder of LAZ (LASzip): a 32-bit range coder with adaptive binary and multi-symbol models,
// and the integer corrector coder built on them, as the LAZ format defines them (written from its
// description: models start uniform and are rescaled on a growing update cycle, so encoder and decoder
// must update them identically). Header-only: these are the innermost loops of LAZ reading. Private to
// volchange_common.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace volchange::laz {

/// Thrown when a compressed stream ends before its symbols do; the chunk reader names file and chunk.
struct StreamEnd : std::runtime_error {
  StreamEnd() : std::runtime_error("the compressed data ends early") {}
};

constexpr std::uint32_t kMinLength = 0x01000000u;
constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;
constexpr int kBitLengthShift = 13;
constexpr std::uint32_t kBitMaxCount = 1u << kBitLengthShift;
constexpr int kSymbolLengthShift = 15;
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolLengthShift;

/// An adaptive model of one bit.
class BitModel {
 public:
  BitModel() = default;
  void update() {
    bit_count_ += update_cycle_;
    if (bit_count_ > kBitMaxCount) {
      bit_count_ = (bit_count_ + 1) >> 1;
      bit_0_count_ = (bit_0_count_ + 1) >> 1;
      if (bit_0_count_ == bit_count_) ++bit_count_;
    }
    const std::uint32_t scale = 0x80000000u / bit_count_;
    bit_0_prob_ = (bit_0_count_ * scale) >> (31 - kBitLengthShift);
    update_cycle_ = (5 * update_cycle_) >> 2;
    if (update_cycle_ > 64) update_cycle_ = 64;
    bits_until_update_ = update_cycle_;
  }
  std::uint32_t bit_0_prob_ = 1u << (kBitLengthShift - 1);
  std::uint32_t bit_0_count_ = 1;
  std::uint32_t bit_count_ = 2;
  std::uint32_t update_cycle_ = 4;
  std::uint32_t bits_until_update_ = 4;
};

/// An adaptive model of an alphabet of 2 to 2048 symbols. A decoder's model keeps a lookup table
/// that narrows the search for large alphabets; the distribution is the same either way.
class SymbolModel {
 public:
  SymbolModel(std::uint32_t symbols, bool decoding) : symbols_(symbols), last_symbol_(symbols - 1) {
    if (decoding && symbols > 16) {
      int bits = 3;
      while (symbols > (1u << (bits + 2))) ++bits;
      table_size_ = 1u << bits;
      table_shift_ = kSymbolLengthShift - bits;
      table_.assign(table_size_ + 2, 0);
    }
    distribution_.assign(symbols, 0);
    count_.assign(symbols, 1);
    update_cycle_ = symbols;
    update();
    symbols_until_update_ = update_cycle_ = (symbols + 6) >> 1;
  }

  void update() {
    if ((total_count_ += update_cycle_) > kSymbolMaxCount) {
      total_count_ = 0;
      for (std::uint32_t n = 0; n < symbols_; ++n) total_count_ += (count_[n] = (count_[n] + 1) >> 1);
    }
    std::uint32_t sum = 0;
    const std::uint32_t scale = 0x80000000u / total_count_;
    if (table_size_ == 0) {
      for (std::uint32_t k = 0; k < symbols_; ++k) {
        distribution_[k] = (scale * sum) >> (31 - kSymbolLengthShift);
        sum += count_[k];
      }
    } else {
      std::uint32_t s = 0;
      for (std::uint32_t k = 0; k < symbols_; ++k) {
        distribution_[k] = (scale * sum) >> (31 - kSymbolLengthShift);
        sum += count_[k];
        const std::uint32_t w = distribution_[k] >> table_shift_;
        while (s < w) table_[++s] = k - 1;
      }
      table_[0] = 0;
      while (s <= table_size_) table_[++s] = symbols_ - 1;
    }
    update_cycle_ = (5 * update_cycle_) >> 2;
    const std::uint32_t max_cycle = (symbols_ + 6) << 3;
    if (update_cycle_ > max_cycle) update_cycle_ = max_cycle;
    symbols_until_update_ = update_cycle_;
  }

  std::uint32_t symbols_;
  std::uint32_t last_symbol_;
  std::uint32_t table_size_ = 0;
  std::uint32_t table_shift_ = 0;
  std::vector<std::uint32_t> distribution_;
  std::vector<std::uint32_t> count_;
  std::vector<std::uint32_t> table_;
  std::uint32_t total_count_ = 0;
  std::uint32_t update_cycle_ = 0;
  std::uint32_t symbols_until_update_ = 0;
};

/// Decodes from [begin, end). Reading past the end throws StreamEnd, so a truncated chunk is an error,
/// never an overrun.
class Decoder {
 public:
  Decoder() = default;
  Decoder(const std::uint8_t* begin, const std::uint8_t* end) { init(begin, end); }
  void init(const std::uint8_t* begin, const std::uint8_t* end) {
    at_ = begin;
    end_ = end;
    length_ = kMaxLength;
    value_ = 0;
    for (int i = 0; i < 4; ++i) value_ = (value_ << 8) | byte();
  }
  /// Where the next unread byte is: after a chunk's last symbol, the start of what follows it.
  const std::uint8_t* position() const { return at_; }

  std::uint32_t decodeBit(BitModel& m) {
    const std::uint32_t x = m.bit_0_prob_ * (length_ >> kBitLengthShift);
    std::uint32_t sym;
    if (value_ < x) {
      sym = 0;
      length_ = x;
      ++m.bit_0_count_;
    } else {
      sym = 1;
      value_ -= x;
      length_ -= x;
    }
    if (length_ < kMinLength) renormalise();
    if (--m.bits_until_update_ == 0) m.update();
    return sym;
  }

  std::uint32_t decodeSymbol(SymbolModel& m) {
    std::uint32_t n, sym, x, y = length_;
    if (m.table_size_ != 0) {
      const std::uint32_t dv = value_ / (length_ >>= kSymbolLengthShift);
      const std::uint32_t t = dv >> m.table_shift_;
      sym = m.table_[t];
      n = m.table_[t + 1] + 1;
      while (n > sym + 1) {
        const std::uint32_t k = (sym + n) >> 1;
        if (m.distribution_[k] > dv) n = k; else sym = k;
      }
      x = m.distribution_[sym] * length_;
      if (sym != m.last_symbol_) y = m.distribution_[sym + 1] * length_;
    } else {
      x = sym = 0;
      length_ >>= kSymbolLengthShift;
      n = m.symbols_;
      std::uint32_t k = n >> 1;
      do {
        const std::uint32_t z = length_ * m.distribution_[k];
        if (z > value_) {
          n = k;
          y = z;
        } else {
          sym = k;
          x = z;
        }
      } while ((k = (sym + n) >> 1) != sym);
    }
    value_ -= x;
    length_ = y - x;
    if (length_ < kMinLength) renormalise();
    ++m.count_[sym];
    if (--m.symbols_until_update_ == 0) m.update();
    return sym;
  }

  std::uint32_t readBits(int bits) {
    if (bits > 19) {
      const std::uint32_t low = readShort();
      return (readBits(bits - 16) << 16) | low;
    }
    const std::uint32_t sym = value_ / (length_ >>= bits);
    value_ -= length_ * sym;
    if (length_ < kMinLength) renormalise();
    return sym;
  }
  std::uint32_t readShort() {
    const std::uint32_t sym = value_ / (length_ >>= 16);
    value_ -= length_ * sym;
    if (length_ < kMinLength) renormalise();
    return sym;
  }
  std::uint32_t readInt() {
    const std::uint32_t low = readShort();
    return (readShort() << 16) | low;
  }

 private:
  std::uint32_t byte() {
    if (at_ == end_) throw StreamEnd();
    return *at_++;
  }
  void renormalise() {
    do {
      value_ = (value_ << 8) | byte();
    } while ((length_ <<= 8) < kMinLength);
  }
  const std::uint8_t* at_ = nullptr;
  const std::uint8_t* end_ = nullptr;
  std::uint32_t value_ = 0;
  std::uint32_t length_ = kMaxLength;
};

/// Encodes into a growing byte vector.
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}

  void encodeBit(BitModel& m, std::uint32_t sym) {
    const std::uint32_t x = m.bit_0_prob_ * (length_ >> kBitLengthShift);
    if (sym == 0) {
      length_ = x;
      ++m.bit_0_count_;
    } else {
      const std::uint32_t init = base_;
      base_ += x;
      length_ -= x;
      if (init > base_) carry();
    }
    if (length_ < kMinLength) renormalise();
    if (--m.bits_until_update_ == 0) m.update();
  }

  void encodeSymbol(SymbolModel& m, std::uint32_t sym) {
    const std::uint32_t init = base_;
    if (sym == m.last_symbol_) {  // the last symbol's interval runs to the end of the whole length
      const std::uint32_t x = m.distribution_[sym] * (length_ >> kSymbolLengthShift);
      base_ += x;
      length_ -= x;
    } else {
      const std::uint32_t x = m.distribution_[sym] * (length_ >>= kSymbolLengthShift);
      base_ += x;
      length_ = m.distribution_[sym + 1] * length_ - x;
    }
    if (init > base_) carry();
    if (length_ < kMinLength) renormalise();
    ++m.count_[sym];
    if (--m.symbols_until_update_ == 0) m.update();
  }

  void writeBits(int bits, std::uint32_t sym) {
    if (bits > 19) {
      writeShort(sym & 0xFFFFu);
      sym >>= 16;
      bits -= 16;
    }
    const std::uint32_t init = base_;
    base_ += sym * (length_ >>= bits);
    if (init > base_) carry();
    if (length_ < kMinLength) renormalise();
  }
  void writeShort(std::uint32_t sym) {
    const std::uint32_t init = base_;
    base_ += sym * (length_ >>= 16);
    if (init > base_) carry();
    if (length_ < kMinLength) renormalise();
  }
  void writeInt(std::uint32_t sym) {
    writeShort(sym & 0xFFFFu);
    writeShort(sym >> 16);
  }

  /// Flushes the interval, then pads so that a decoder, which reads four bytes ahead, ends exactly here.
  void done() {
    const std::uint32_t init = base_;
    bool another_byte = true;
    if (length_ > 2 * kMinLength) {
      base_ += kMinLength;
      length_ = kMinLength >> 1;
    } else {
      base_ += kMinLength >> 1;
      length_ = kMinLength >> 9;
      another_byte = false;
    }
    if (init > base_) carry();
    renormalise();
    out_.push_back(0);
    out_.push_back(0);
    if (another_byte) out_.push_back(0);
  }

 private:
  void carry() {
    std::size_t i = out_.size();
    while (i > start_ && out_[i - 1] == 0xFF) out_[--i] = 0;
    if (i > start_) ++out_[i - 1];
  }
  void renormalise() {
    do {
      out_.push_back(static_cast<std::uint8_t>(base_ >> 24));
      base_ <<= 8;
    } while ((length_ <<= 8) < kMinLength);
  }
  std::vector<std::uint8_t>& out_;
  std::size_t start_ = out_.size();
  std::uint32_t base_ = 0;
  std::uint32_t length_ = kMaxLength;
};

/// Integers coded as a correction to a prediction: the correction's bit count k with a per-context
/// model, then its value within that magnitude class (the top bits_high bits modelled, the rest raw).
class IntegerCoder {
 public:
  IntegerCoder(std::uint32_t bits, std::uint32_t contexts, bool decoding, std::uint32_t bits_high = 8)
      : bits_high_(bits_high) {
    if (bits > 0 && bits < 32) {
      corr_bits_ = bits;
      corr_range_ = 1u << bits;
      corr_min_ = -static_cast<std::int32_t>(corr_range_ / 2);
      corr_max_ = static_cast<std::int32_t>(corr_min_ + corr_range_ - 1);
    } else {
      corr_bits_ = 32;
      corr_range_ = 0;
      corr_min_ = INT32_MIN;
      corr_max_ = INT32_MAX;
    }
    bits_.reserve(contexts);
    for (std::uint32_t i = 0; i < contexts; ++i) bits_.emplace_back(corr_bits_ + 1, decoding);
    corrector_.reserve(corr_bits_);
    for (std::uint32_t i = 1; i <= corr_bits_; ++i)
      corrector_.emplace_back(i <= bits_high_ ? (1u << i) : (1u << bits_high_), decoding);
  }

  /// The magnitude class of the last correction (its bit count): a context for the next value.
  std::uint32_t k() const { return k_; }

  std::int32_t decompress(Decoder& dec, std::int32_t pred, std::uint32_t context) {
    std::uint32_t real = static_cast<std::uint32_t>(pred) + static_cast<std::uint32_t>(readCorrector(dec, bits_[context]));
    if (corr_range_ != 0) {
      const std::int32_t r = static_cast<std::int32_t>(real);
      if (r < 0) real += corr_range_;
      else if (real >= corr_range_) real -= corr_range_;
    }
    return static_cast<std::int32_t>(real);
  }

  void compress(Encoder& enc, std::int32_t pred, std::int32_t real, std::uint32_t context) {
    std::int32_t corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) - static_cast<std::uint32_t>(pred));
    if (corr_range_ != 0) {
      if (corr < corr_min_) corr += static_cast<std::int32_t>(corr_range_);
      else if (corr > corr_max_) corr -= static_cast<std::int32_t>(corr_range_);
    }
    writeCorrector(enc, corr, bits_[context]);
  }

 private:
  std::int32_t readCorrector(Decoder& dec, SymbolModel& bits_model) {
    k_ = dec.decodeSymbol(bits_model);
    if (k_ == 0) return static_cast<std::int32_t>(dec.decodeBit(corrector0_));
    if (k_ >= 32) return corr_min_;
    std::int32_t c;
    if (k_ <= bits_high_) {
      c = static_cast<std::int32_t>(dec.decodeSymbol(corrector_[k_ - 1]));
    } else {
      const int k1 = static_cast<int>(k_ - bits_high_);
      c = static_cast<std::int32_t>(dec.decodeSymbol(corrector_[k_ - 1]));
      c = static_cast<std::int32_t>((static_cast<std::uint32_t>(c) << k1) | dec.readBits(k1));
    }
    // from [0, 2^k) back to [-(2^k - 1), -2^(k-1)] u [2^(k-1) + 1, 2^k]
    if (c >= (1 << (k_ - 1))) return c + 1;
    return static_cast<std::int32_t>(static_cast<std::int64_t>(c) - ((std::int64_t{1} << k_) - 1));
  }

  void writeCorrector(Encoder& enc, std::int32_t c, SymbolModel& bits_model) {
    std::uint32_t c1 = c <= 0 ? static_cast<std::uint32_t>(0) - static_cast<std::uint32_t>(c) : static_cast<std::uint32_t>(c) - 1;
    k_ = 0;
    while (c1) {
      c1 >>= 1;
      ++k_;
    }
    enc.encodeSymbol(bits_model, k_);
    if (k_ == 0) {
      enc.encodeBit(corrector0_, static_cast<std::uint32_t>(c));
      return;
    }
    if (k_ >= 32) return;
    std::uint32_t v = c < 0 ? static_cast<std::uint32_t>(static_cast<std::int64_t>(c) + ((std::int64_t{1} << k_) - 1))
                            : static_cast<std::uint32_t>(c) - 1;
    if (k_ <= bits_high_) {
      enc.encodeSymbol(corrector_[k_ - 1], v);
    } else {
      const int k1 = static_cast<int>(k_ - bits_high_);
      const std::uint32_t low = v & ((1u << k1) - 1);
      enc.encodeSymbol(corrector_[k_ - 1], v >> k1);
      enc.writeBits(k1, low);
    }
  }

  std::uint32_t bits_high_;
  std::uint32_t corr_bits_ = 32;
  std::uint32_t corr_range_ = 0;
  std::int32_t corr_min_ = INT32_MIN;
  std::int32_t corr_max_ = INT32_MAX;
  std::uint32_t k_ = 0;
  std::vector<SymbolModel> bits_;
  BitModel corrector0_;
  std::vector<SymbolModel> corrector_;
};

/// The median of the last five values, kept sorted incrementally (LAZ's coordinate-difference predictor).
class Median5 {
 public:
  std::int32_t get() const { return v_[2]; }
  void add(std::int32_t x) {
    if (high_) {
      if (x < v_[2]) {
        v_[4] = v_[3];
        v_[3] = v_[2];
        if (x < v_[0]) {
          v_[2] = v_[1];
          v_[1] = v_[0];
          v_[0] = x;
        } else if (x < v_[1]) {
          v_[2] = v_[1];
          v_[1] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (x < v_[3]) {
          v_[4] = v_[3];
          v_[3] = x;
        } else {
          v_[4] = x;
        }
        high_ = false;
      }
    } else {
      if (v_[2] < x) {
        v_[0] = v_[1];
        v_[1] = v_[2];
        if (v_[4] < x) {
          v_[2] = v_[3];
          v_[3] = v_[4];
          v_[4] = x;
        } else if (v_[3] < x) {
          v_[2] = v_[3];
          v_[3] = x;
        } else {
          v_[2] = x;
        }
      } else {
        if (v_[1] < x) {
          v_[0] = v_[1];
          v_[1] = x;
        } else {
          v_[0] = x;
        }
        high_ = true;
      }
    }
  }

 private:
  std::int32_t v_[5] = {0, 0, 0, 0, 0};
  bool high_ = true;
};

inline std::uint8_t fold8(int n) { return static_cast<std::uint8_t>(n); }  // n mod 256
inline int clamp8(int n) { return n <= 0 ? 0 : n >= 255 ? 255 : n; }

}  // namespace volchange::laz
