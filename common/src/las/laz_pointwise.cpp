#include "laz_pointwise.h"

#include "laz_gps_time.h"
#include "laz_rgb.h"

#include <cstring>

namespace volchange::laz {

namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // LAS is little-endian, as are the hosts volchange builds on
  return v;
}
template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

// The context of a return in its pulse, by [number of returns][return number]: the map groups
// single, first, intermediate and last returns; the level is how far the return is from the last one.
constexpr std::uint8_t kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},   {14, 0, 1, 3, 6, 10, 10, 9},    {13, 1, 2, 4, 7, 11, 11, 10},
    {12, 3, 4, 5, 8, 12, 12, 11},     {11, 6, 7, 8, 9, 13, 13, 12},   {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14},  {8, 9, 10, 11, 12, 13, 14, 15}};
inline std::uint32_t returnLevel(std::uint32_t n, std::uint32_t r) { return n > r ? n - r : r - n; }

/// POINT10 v2: the 20 bytes every legacy format starts with (x, y, z, intensity, return byte,
/// classification, scan angle rank, user data, point source).
class Point10 final : public PointwiseItem {
 public:
  explicit Point10(bool decoding)
      : changed_(64, decoding),
        scan_angle_{SymbolModel(256, decoding), SymbolModel(256, decoding)},
        intensity_(16, 4, decoding),
        source_(16, 1, decoding),
        dx_(32, 2, decoding),
        dy_(32, 22, decoding),
        z_(32, 20, decoding),
        decoding_(decoding) {}
  std::size_t size() const override { return 20; }

  void init(const std::uint8_t* first) override {
    std::memcpy(last_, first, 20);
    for (int i = 0; i < 16; ++i) {
      x_median_[i] = Median5();
      y_median_[i] = Median5();
      last_intensity_[i] = 0;
    }
    for (auto& z : last_z_) z = 0;  // the format predicts a level's first height from 0, not the first point's
  }

  void decode(Decoder& dec, std::uint8_t* item) override {
    const std::uint32_t changed = dec.decodeSymbol(changed_);
    std::uint32_t r, n, m, l;
    if (changed) {
      if (changed & 32) last_[14] = static_cast<std::uint8_t>(dec.decodeSymbol(model(bit_byte_, last_[14])));
      returns(r, n, m, l);
      if (changed & 16) {
        last_intensity_[m] = static_cast<std::uint16_t>(intensity_.decompress(dec, last_intensity_[m], m < 3 ? m : 3));
      }
      if (changed & 8) last_[15] = static_cast<std::uint8_t>(dec.decodeSymbol(model(class_, last_[15])));
      if (changed & 4) {
        const std::uint32_t d = dec.decodeSymbol(scan_angle_[(last_[14] >> 6) & 1]);
        last_[16] = fold8(static_cast<int>(d) + last_[16]);
      }
      if (changed & 2) last_[17] = static_cast<std::uint8_t>(dec.decodeSymbol(model(user_, last_[17])));
      if (changed & 1)
        store<std::uint16_t>(last_ + 18, static_cast<std::uint16_t>(source_.decompress(dec, load<std::uint16_t>(last_ + 18), 0)));
    } else {
      returns(r, n, m, l);
    }
    store<std::uint16_t>(last_ + 12, last_intensity_[m]);

    std::int32_t diff = dx_.decompress(dec, x_median_[m].get(), n == 1);
    store<std::int32_t>(last_, load<std::int32_t>(last_) + diff);
    x_median_[m].add(diff);
    std::uint32_t k = dx_.k();
    diff = dy_.decompress(dec, y_median_[m].get(), (n == 1) + (k < 20 ? (k & ~1u) : 20));
    store<std::int32_t>(last_ + 4, load<std::int32_t>(last_ + 4) + diff);
    y_median_[m].add(diff);
    k = (dx_.k() + dy_.k()) / 2;
    const std::int32_t z = z_.decompress(dec, last_z_[l], (n == 1) + (k < 18 ? (k & ~1u) : 18));
    store<std::int32_t>(last_ + 8, z);
    last_z_[l] = z;
    std::memcpy(item, last_, 20);
  }

  void encode(Encoder& enc, const std::uint8_t* item) override {
    const std::uint32_t r = item[14] & 7, n = (item[14] >> 3) & 7;
    const std::uint32_t m = kReturnMap[n][r], l = returnLevel(n, r);
    const std::uint16_t intensity = load<std::uint16_t>(item + 12);
    const std::uint32_t changed = (std::uint32_t{last_[14] != item[14]} << 5) |
                                  (std::uint32_t{last_intensity_[m] != intensity} << 4) |
                                  (std::uint32_t{last_[15] != item[15]} << 3) |
                                  (std::uint32_t{last_[16] != item[16]} << 2) |
                                  (std::uint32_t{last_[17] != item[17]} << 1) |
                                  std::uint32_t{std::memcmp(last_ + 18, item + 18, 2) != 0};
    enc.encodeSymbol(changed_, changed);
    if (changed & 32) enc.encodeSymbol(model(bit_byte_, last_[14]), item[14]);
    if (changed & 16) {
      intensity_.compress(enc, last_intensity_[m], intensity, m < 3 ? m : 3);
      last_intensity_[m] = intensity;
    }
    if (changed & 8) enc.encodeSymbol(model(class_, last_[15]), item[15]);
    if (changed & 4) enc.encodeSymbol(scan_angle_[(item[14] >> 6) & 1], fold8(item[16] - last_[16]));
    if (changed & 2) enc.encodeSymbol(model(user_, last_[17]), item[17]);
    if (changed & 1) source_.compress(enc, load<std::uint16_t>(last_ + 18), load<std::uint16_t>(item + 18), 0);

    std::int32_t diff = static_cast<std::int32_t>(static_cast<std::uint32_t>(load<std::int32_t>(item)) -
                                                  static_cast<std::uint32_t>(load<std::int32_t>(last_)));
    dx_.compress(enc, x_median_[m].get(), diff, n == 1);
    x_median_[m].add(diff);
    std::uint32_t k = dx_.k();
    diff = static_cast<std::int32_t>(static_cast<std::uint32_t>(load<std::int32_t>(item + 4)) -
                                     static_cast<std::uint32_t>(load<std::int32_t>(last_ + 4)));
    dy_.compress(enc, y_median_[m].get(), diff, (n == 1) + (k < 20 ? (k & ~1u) : 20));
    y_median_[m].add(diff);
    k = (dx_.k() + dy_.k()) / 2;
    const std::int32_t z = load<std::int32_t>(item + 8);
    z_.compress(enc, last_z_[l], z, (n == 1) + (k < 18 ? (k & ~1u) : 18));
    last_z_[l] = z;
    std::memcpy(last_, item, 20);
  }

 private:
  void returns(std::uint32_t& r, std::uint32_t& n, std::uint32_t& m, std::uint32_t& l) const {
    r = last_[14] & 7;
    n = (last_[14] >> 3) & 7;
    m = kReturnMap[n][r];
    l = returnLevel(n, r);
  }
  /// The models conditioned on a previous byte, made when first needed (most contexts never occur).
  SymbolModel& model(std::unique_ptr<SymbolModel> (&models)[256], std::uint8_t context) {
    if (!models[context]) models[context] = std::make_unique<SymbolModel>(256, decoding_);
    return *models[context];
  }

  SymbolModel changed_;
  SymbolModel scan_angle_[2];
  std::unique_ptr<SymbolModel> bit_byte_[256];
  std::unique_ptr<SymbolModel> class_[256];
  std::unique_ptr<SymbolModel> user_[256];
  IntegerCoder intensity_;
  IntegerCoder source_;
  IntegerCoder dx_, dy_, z_;
  bool decoding_;
  std::uint8_t last_[20] = {};
  std::uint16_t last_intensity_[16] = {};
  Median5 x_median_[16], y_median_[16];
  std::int32_t last_z_[8] = {};
};

class GpsTime11 final : public PointwiseItem {
 public:
  explicit GpsTime11(bool decoding) : coder_(true, decoding) {}
  std::size_t size() const override { return 8; }
  void init(const std::uint8_t* first) override { coder_.init(load<std::int64_t>(first)); }
  void decode(Decoder& dec, std::uint8_t* item) override { store<std::int64_t>(item, coder_.decode(dec)); }
  void encode(Encoder& enc, const std::uint8_t* item) override { coder_.encode(enc, load<std::int64_t>(item)); }

 private:
  GpsTimeCoder coder_;
};

class Rgb12 final : public PointwiseItem {
 public:
  explicit Rgb12(bool decoding) : coder_(decoding) {}
  std::size_t size() const override { return 6; }
  void init(const std::uint8_t* first) override { std::memcpy(last_, first, 6); }
  void decode(Decoder& dec, std::uint8_t* item) override {
    std::uint16_t rgb[3];
    coder_.decode(dec, last_, rgb);
    std::memcpy(last_, rgb, 6);
    std::memcpy(item, rgb, 6);
  }
  void encode(Encoder& enc, const std::uint8_t* item) override {
    std::uint16_t rgb[3];
    std::memcpy(rgb, item, 6);
    coder_.encode(enc, last_, rgb);
    std::memcpy(last_, rgb, 6);
  }

 private:
  RgbCoder coder_;
  std::uint16_t last_[3] = {};
};

/// BYTE v2: each byte as its difference to the previous point's, one model per byte.
class Bytes final : public PointwiseItem {
 public:
  Bytes(std::size_t n, bool decoding) : last_(n) {
    models_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) models_.emplace_back(256, decoding);
  }
  std::size_t size() const override { return last_.size(); }
  void init(const std::uint8_t* first) override { std::memcpy(last_.data(), first, last_.size()); }
  void decode(Decoder& dec, std::uint8_t* item) override {
    for (std::size_t i = 0; i < last_.size(); ++i)
      item[i] = last_[i] = fold8(last_[i] + static_cast<int>(dec.decodeSymbol(models_[i])));
  }
  void encode(Encoder& enc, const std::uint8_t* item) override {
    for (std::size_t i = 0; i < last_.size(); ++i) {
      enc.encodeSymbol(models_[i], fold8(item[i] - last_[i]));
      last_[i] = item[i];
    }
  }

 private:
  std::vector<std::uint8_t> last_;
  std::vector<SymbolModel> models_;
};

}  // namespace

std::unique_ptr<PointwiseItem> makePointwiseItem(int type, int version, std::size_t size, bool decoding) {
  if (version != 2) return nullptr;
  if (type == 6 && size == 20) return std::make_unique<Point10>(decoding);
  if (type == 7 && size == 8) return std::make_unique<GpsTime11>(decoding);
  if (type == 8 && size == 6) return std::make_unique<Rgb12>(decoding);
  if (type == 0 && size > 0) return std::make_unique<Bytes>(size, decoding);
  return nullptr;
}

}  // namespace volchange::laz
