#include "laz_layered.h"

#include "laz_arithmetic.h"
#include "laz_gps_time.h"
#include "laz_rgb.h"

#include <cstring>
#include <memory>

namespace volchange::laz {

namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

// The context of a return by [number of returns][return number], six classes for the coordinate
// predictors: 0 single, 1 first of two, 2 last of two, 3 first (and, from 11 returns on, second), 4
// intermediate and 5 last (from 12 returns on, also the one before) of three or more; invalid
// combinations (r = 0, n = 0, r > n) have classes of their own choosing. Every one of the 256 entries
// was checked against laz-perf (LASzip) decoding files volchange wrote with every other context in use.
constexpr std::uint8_t kReturnMap6[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5},
    {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3},
    {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5}};
inline std::uint32_t returnLevel8(std::uint32_t n, std::uint32_t r) {
  const std::uint32_t d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}

/// A LAS 1.4 point record's 30 bytes, unpacked.
struct Point14 {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint32_t r = 0, n = 0;
  std::uint32_t class_flags = 0, channel = 0, scan_dir = 0, edge = 0;
  std::uint32_t classification = 0, user = 0;
  std::int16_t scan_angle = 0;
  std::uint16_t source = 0;
  std::int64_t gps = 0;  // the double's bits
  bool gps_change = false;

  std::uint32_t flags() const { return (edge << 5) | (scan_dir << 4) | class_flags; }
  void setFlags(std::uint32_t f) {
    edge = (f >> 5) & 1;
    scan_dir = (f >> 4) & 1;
    class_flags = f & 15;
  }
  void load(const std::uint8_t* b) {
    x = laz::load<std::int32_t>(b);
    y = laz::load<std::int32_t>(b + 4);
    z = laz::load<std::int32_t>(b + 8);
    intensity = laz::load<std::uint16_t>(b + 12);
    r = b[14] & 15;
    n = b[14] >> 4;
    class_flags = b[15] & 15;
    channel = (b[15] >> 4) & 3;
    scan_dir = (b[15] >> 6) & 1;
    edge = b[15] >> 7;
    classification = b[16];
    user = b[17];
    scan_angle = laz::load<std::int16_t>(b + 18);
    source = laz::load<std::uint16_t>(b + 20);
    gps = laz::load<std::int64_t>(b + 22);
  }
  void save(std::uint8_t* b) const {
    store(b, x);
    store(b + 4, y);
    store(b + 8, z);
    store(b + 12, intensity);
    b[14] = static_cast<std::uint8_t>(r | (n << 4));
    b[15] = static_cast<std::uint8_t>(class_flags | (channel << 4) | (scan_dir << 6) | (edge << 7));
    b[16] = static_cast<std::uint8_t>(classification);
    b[17] = static_cast<std::uint8_t>(user);
    store(b + 18, scan_angle);
    store(b + 20, source);
    store(b + 22, gps);
  }
};

SymbolModel& lazyModel(std::unique_ptr<SymbolModel>& m, std::uint32_t symbols, bool decoding) {
  if (!m) m = std::make_unique<SymbolModel>(symbols, decoding);
  return *m;
}

/// The models and last values of one scanner channel.
struct PointContext {
  explicit PointContext(bool decoding)
      : scanner(3, decoding),
        rn_gps_same(13, decoding),
        dx(32, 2, decoding),
        dy(32, 22, decoding),
        z(32, 20, decoding),
        intensity(16, 4, decoding),
        scan_angle(16, 2, decoding),
        source(16, 1, decoding),
        gps(false, decoding) {
    for (int i = 0; i < 8; ++i) changed.emplace_back(128, decoding);
  }
  void start(const Point14& p) {
    last = p;
    last.gps_change = false;
    for (auto& v : last_intensity) v = p.intensity;
    for (auto& v : last_z) v = p.z;
    gps.init(p.gps);
  }
  Point14 last;
  std::uint16_t last_intensity[8] = {};
  Median5 xm[12], ym[12];
  std::int32_t last_z[8] = {};
  std::vector<SymbolModel> changed;
  SymbolModel scanner;
  std::unique_ptr<SymbolModel> nor[16], rn[16];
  SymbolModel rn_gps_same;
  IntegerCoder dx, dy, z;
  std::unique_ptr<SymbolModel> cls[64], flags[64], user[64];
  IntegerCoder intensity, scan_angle, source;
  GpsTimeCoder gps;
};

struct ColourContext {
  explicit ColourContext(bool decoding)
      : rgb(decoding), nir_used(4, decoding), nir_diff{SymbolModel(256, decoding), SymbolModel(256, decoding)} {}
  std::uint16_t last[4] = {};  // red, green, blue, nir
  RgbCoder rgb;
  SymbolModel nir_used;
  SymbolModel nir_diff[2];
};

struct BytesContext {
  BytesContext(std::size_t n, bool decoding, const std::uint8_t* first) : last(first, first + n) {
    for (std::size_t i = 0; i < n; ++i) models.emplace_back(256, decoding);
  }
  std::vector<std::uint8_t> last;
  std::vector<SymbolModel> models;
};

enum Layer { kXY, kZ, kClass, kFlags, kIntensity, kAngle, kUser, kSource, kGps, kPointLayers };

/// Everything a chunk's coding holds: the contexts of the four channels and the layers' streams.
struct ChunkState {
  ChunkState(bool decoding_, bool rgb_, bool nir_, std::size_t extra_)
      : decoding(decoding_), rgb(rgb_), nir(nir_), extra(extra_) {}
  bool decoding, rgb, nir;
  std::size_t extra;
  std::unique_ptr<PointContext> points[4];
  std::unique_ptr<ColourContext> colours[4];
  std::unique_ptr<BytesContext> bytes[4];
  int current = 0;  // the point item's context (scanner channel)
  int colour_current = 0, bytes_current = 0;

  std::size_t layerCount() const { return kPointLayers + (rgb ? 1 : 0) + (nir ? 1 : 0) + extra; }
  std::size_t rgbLayer() const { return kPointLayers; }
  std::size_t nirLayer() const { return kPointLayers + (rgb ? 1 : 0); }
  std::size_t bytesLayer() const { return kPointLayers + (rgb ? 1 : 0) + (nir ? 1 : 0); }

  PointContext& point(int c, const Point14& from) {
    if (!points[c]) {
      points[c] = std::make_unique<PointContext>(decoding);
      points[c]->start(from);
    }
    return *points[c];
  }
  /// The colour and bytes items follow the point item's context; a context new in the chunk starts
  /// from the last values of the one before.
  ColourContext& colour() {
    if (!colours[current]) {
      colours[current] = std::make_unique<ColourContext>(decoding);
      std::memcpy(colours[current]->last, colours[colour_current]->last, sizeof colours[current]->last);
    }
    colour_current = current;
    return *colours[current];
  }
  BytesContext& byteContext() {
    if (!bytes[current]) bytes[current] = std::make_unique<BytesContext>(extra, decoding, bytes[bytes_current]->last.data());
    bytes_current = current;
    return *bytes[current];
  }
  void start(const std::uint8_t* first) {
    Point14 p;
    p.load(first);
    current = colour_current = bytes_current = static_cast<int>(p.channel);
    point(current, p);
    if (rgb || nir) {
      colours[current] = std::make_unique<ColourContext>(decoding);
      std::memcpy(colours[current]->last, first + 30, (rgb ? 6 : 0) + (nir ? 2 : 0));
    }
    if (extra) bytes[current] = std::make_unique<BytesContext>(extra, decoding, first + 30 + (rgb ? 6 : 0) + (nir ? 2 : 0));
  }
};

// ---- decoding ----

struct DecodeLayers {
  std::vector<Decoder> dec;
  std::vector<bool> present;
};

void decodePoint(ChunkState& s, DecodeLayers& L, std::uint8_t* record) {
  PointContext* c = s.points[s.current].get();
  Decoder& xy = L.dec[kXY];
  {
    const Point14& old = c->last;
    const std::uint32_t lpr = (old.r == 1 ? 1u : 0u) + (old.r >= old.n ? 2u : 0u) + (old.gps_change ? 4u : 0u);
    const std::uint32_t changed_values = xy.decodeSymbol(c->changed[lpr]);
    if (changed_values & 64) {
      const std::uint32_t diff = xy.decodeSymbol(c->scanner);
      const int channel = static_cast<int>((s.current + diff + 1) % 4);
      c = &s.point(channel, c->last);
      c->last.channel = static_cast<std::uint32_t>(channel);
      s.current = channel;
    }
    Point14& p = c->last;
    const bool source_change = changed_values & 32;
    const bool gps_change = changed_values & 16;
    const bool angle_change = changed_values & 8;
    if (changed_values & 4) p.n = xy.decodeSymbol(lazyModel(c->nor[p.n], 16, true));
    switch (changed_values & 3) {
      case 0: break;
      case 1: p.r = (p.r + 1) % 16; break;
      case 2: p.r = (p.r + 15) % 16; break;
      default:
        if (gps_change) p.r = xy.decodeSymbol(lazyModel(c->rn[p.r], 16, true));
        else p.r = (p.r + xy.decodeSymbol(c->rn_gps_same) + 2) % 16;
    }
    const std::uint32_t n = p.n, r = p.r;
    const std::uint32_t m = kReturnMap6[n][r], l = returnLevel8(n, r);
    const std::uint32_t cpr = (r == 1 ? 2u : 0u) + (r >= n ? 1u : 0u);
    const std::uint32_t xi = (m << 1) | (gps_change ? 1u : 0u);

    std::int32_t diff = c->dx.decompress(xy, c->xm[xi].get(), n == 1);
    p.x = static_cast<std::int32_t>(static_cast<std::uint32_t>(p.x) + static_cast<std::uint32_t>(diff));
    c->xm[xi].add(diff);
    std::uint32_t k = c->dx.k();
    diff = c->dy.decompress(xy, c->ym[xi].get(), (n == 1) + (k < 20 ? (k & ~1u) : 20));
    p.y = static_cast<std::int32_t>(static_cast<std::uint32_t>(p.y) + static_cast<std::uint32_t>(diff));
    c->ym[xi].add(diff);

    if (L.present[kZ]) {
      k = (c->dx.k() + c->dy.k()) / 2;
      p.z = c->z.decompress(L.dec[kZ], c->last_z[l], (n == 1) + (k < 18 ? (k & ~1u) : 18));
      c->last_z[l] = p.z;
    }
    if (L.present[kClass]) {
      const std::uint32_t ccc = ((p.classification & 0x1F) << 1) + (cpr == 3 ? 1 : 0);
      p.classification = L.dec[kClass].decodeSymbol(lazyModel(c->cls[ccc], 256, true));
    }
    if (L.present[kFlags]) p.setFlags(L.dec[kFlags].decodeSymbol(lazyModel(c->flags[p.flags()], 64, true)));
    if (L.present[kIntensity]) {
      const std::uint32_t ii = (cpr << 1) | (gps_change ? 1u : 0u);
      p.intensity = static_cast<std::uint16_t>(c->intensity.decompress(L.dec[kIntensity], c->last_intensity[ii], cpr));
      c->last_intensity[ii] = p.intensity;
    }
    if (L.present[kAngle] && angle_change)
      p.scan_angle = static_cast<std::int16_t>(c->scan_angle.decompress(L.dec[kAngle], p.scan_angle, gps_change));
    if (L.present[kUser]) p.user = L.dec[kUser].decodeSymbol(lazyModel(c->user[p.user / 4], 256, true));
    if (L.present[kSource] && source_change)
      p.source = static_cast<std::uint16_t>(c->source.decompress(L.dec[kSource], p.source, 0));
    if (L.present[kGps] && gps_change) p.gps = c->gps.decode(L.dec[kGps]);
    p.save(record);
    p.gps_change = gps_change;
  }

  std::uint8_t* at = record + 30;
  if (s.rgb || s.nir) {
    ColourContext& cc = s.colour();
    if (s.rgb) {
      if (L.present[s.rgbLayer()]) {
        std::uint16_t rgb[3];
        cc.rgb.decode(L.dec[s.rgbLayer()], cc.last, rgb);
        std::memcpy(cc.last, rgb, 6);
      }
      std::memcpy(at, cc.last, 6);
      at += 6;
    }
    if (s.nir) {
      if (L.present[s.nirLayer()]) {
        Decoder& d = L.dec[s.nirLayer()];
        const std::uint32_t sym = d.decodeSymbol(cc.nir_used);
        int lo = cc.last[3] & 0xFF, hi = cc.last[3] >> 8;
        if (sym & 1) lo = fold8(static_cast<int>(d.decodeSymbol(cc.nir_diff[0])) + lo);
        if (sym & 2) hi = fold8(static_cast<int>(d.decodeSymbol(cc.nir_diff[1])) + hi);
        cc.last[3] = static_cast<std::uint16_t>(lo | (hi << 8));
      }
      std::memcpy(at, &cc.last[3], 2);
      at += 2;
    }
  }
  if (s.extra) {
    BytesContext& bc = s.byteContext();
    for (std::size_t i = 0; i < s.extra; ++i) {
      if (L.present[s.bytesLayer() + i])
        bc.last[i] = fold8(bc.last[i] + static_cast<int>(L.dec[s.bytesLayer() + i].decodeSymbol(bc.models[i])));
      at[i] = bc.last[i];
    }
  }
}

// ---- encoding ----

struct EncodeLayers {
  explicit EncodeLayers(std::size_t n) : bytes(n), changed(n, false) {
    for (auto& b : bytes) enc.push_back(std::make_unique<Encoder>(b));
  }
  std::vector<std::vector<std::uint8_t>> bytes;
  std::vector<std::unique_ptr<Encoder>> enc;
  std::vector<bool> changed;
};

void encodePoint(ChunkState& s, EncodeLayers& L, const std::uint8_t* record) {
  Point14 q;
  q.load(record);
  PointContext* c = s.points[s.current].get();
  Encoder& xy = *L.enc[kXY];
  {
    const Point14& old = c->last;
    const std::uint32_t lpr = (old.r == 1 ? 1u : 0u) + (old.r >= old.n ? 2u : 0u) + (old.gps_change ? 4u : 0u);
    PointContext* target = c;
    const bool channel_change = q.channel != static_cast<std::uint32_t>(s.current);
    if (channel_change) {
      target = &s.point(static_cast<int>(q.channel), c->last);
      target->last.channel = q.channel;
    }
    const Point14& p = target->last;
    const bool source_change = p.source != q.source;
    const bool gps_change = p.gps != q.gps;
    const bool angle_change = p.scan_angle != q.scan_angle;
    std::uint32_t changed_values = (std::uint32_t{channel_change} << 6) | (std::uint32_t{source_change} << 5) |
                                   (std::uint32_t{gps_change} << 4) | (std::uint32_t{angle_change} << 3) |
                                   (std::uint32_t{q.n != p.n} << 2);
    if (q.r != p.r) changed_values |= q.r == (p.r + 1) % 16 ? 1 : q.r == (p.r + 15) % 16 ? 2 : 3;
    xy.encodeSymbol(c->changed[lpr], changed_values);
    if (channel_change) {
      const int diff = static_cast<int>(q.channel) - s.current;
      xy.encodeSymbol(c->scanner, static_cast<std::uint32_t>(diff > 0 ? diff - 1 : diff + 4 - 1));
      s.current = static_cast<int>(q.channel);
      c = target;
    }
    if (changed_values & 4) xy.encodeSymbol(lazyModel(c->nor[p.n], 16, false), q.n);
    if ((changed_values & 3) == 3) {
      if (gps_change) {
        xy.encodeSymbol(lazyModel(c->rn[p.r], 16, false), q.r);
      } else {
        const int diff = static_cast<int>(q.r) - static_cast<int>(p.r);
        xy.encodeSymbol(c->rn_gps_same, static_cast<std::uint32_t>(diff > 1 ? diff - 2 : diff + 16 - 2));
      }
    }
    const std::uint32_t n = q.n, r = q.r;
    const std::uint32_t m = kReturnMap6[n][r], l = returnLevel8(n, r);
    const std::uint32_t cpr = (r == 1 ? 2u : 0u) + (r >= n ? 1u : 0u);
    const std::uint32_t xi = (m << 1) | (gps_change ? 1u : 0u);

    std::int32_t diff = static_cast<std::int32_t>(static_cast<std::uint32_t>(q.x) - static_cast<std::uint32_t>(p.x));
    c->dx.compress(xy, c->xm[xi].get(), diff, n == 1);
    c->xm[xi].add(diff);
    std::uint32_t k = c->dx.k();
    diff = static_cast<std::int32_t>(static_cast<std::uint32_t>(q.y) - static_cast<std::uint32_t>(p.y));
    c->dy.compress(xy, c->ym[xi].get(), diff, (n == 1) + (k < 20 ? (k & ~1u) : 20));
    c->ym[xi].add(diff);

    k = (c->dx.k() + c->dy.k()) / 2;
    c->z.compress(*L.enc[kZ], c->last_z[l], q.z, (n == 1) + (k < 18 ? (k & ~1u) : 18));
    c->last_z[l] = q.z;
    if (q.z != p.z) L.changed[kZ] = true;

    const std::uint32_t ccc = ((p.classification & 0x1F) << 1) + (cpr == 3 ? 1 : 0);
    L.enc[kClass]->encodeSymbol(lazyModel(c->cls[ccc], 256, false), q.classification);
    if (q.classification != p.classification) L.changed[kClass] = true;

    L.enc[kFlags]->encodeSymbol(lazyModel(c->flags[p.flags()], 64, false), q.flags());
    if (q.flags() != p.flags()) L.changed[kFlags] = true;

    const std::uint32_t ii = (cpr << 1) | (gps_change ? 1u : 0u);
    c->intensity.compress(*L.enc[kIntensity], c->last_intensity[ii], q.intensity, cpr);
    c->last_intensity[ii] = q.intensity;
    if (q.intensity != p.intensity) L.changed[kIntensity] = true;

    if (angle_change) {
      c->scan_angle.compress(*L.enc[kAngle], p.scan_angle, q.scan_angle, gps_change);
      L.changed[kAngle] = true;
    }
    L.enc[kUser]->encodeSymbol(lazyModel(c->user[p.user / 4], 256, false), q.user);
    if (q.user != p.user) L.changed[kUser] = true;
    if (source_change) {
      c->source.compress(*L.enc[kSource], p.source, q.source, 0);
      L.changed[kSource] = true;
    }
    if (gps_change) {
      c->gps.encode(*L.enc[kGps], q.gps);
      L.changed[kGps] = true;
    }
    c->last = q;
    c->last.gps_change = gps_change;
  }

  const std::uint8_t* at = record + 30;
  if (s.rgb || s.nir) {
    ColourContext& cc = s.colour();
    if (s.rgb) {
      std::uint16_t rgb[3];
      std::memcpy(rgb, at, 6);
      if (cc.rgb.encode(*L.enc[s.rgbLayer()], cc.last, rgb)) L.changed[s.rgbLayer()] = true;
      std::memcpy(cc.last, rgb, 6);
      at += 6;
    }
    if (s.nir) {
      const std::uint16_t v = load<std::uint16_t>(at);
      Encoder& e = *L.enc[s.nirLayer()];
      const std::uint32_t sym = std::uint32_t{(v & 0xFF) != (cc.last[3] & 0xFF)} | (std::uint32_t{(v >> 8) != (cc.last[3] >> 8)} << 1);
      e.encodeSymbol(cc.nir_used, sym);
      if (sym & 1) e.encodeSymbol(cc.nir_diff[0], fold8((v & 0xFF) - (cc.last[3] & 0xFF)));
      if (sym & 2) e.encodeSymbol(cc.nir_diff[1], fold8((v >> 8) - (cc.last[3] >> 8)));
      if (sym) L.changed[s.nirLayer()] = true;
      cc.last[3] = v;
      at += 2;
    }
  }
  if (s.extra) {
    BytesContext& bc = s.byteContext();
    for (std::size_t i = 0; i < s.extra; ++i) {
      L.enc[s.bytesLayer() + i]->encodeSymbol(bc.models[i], fold8(at[i] - bc.last[i]));
      if (at[i] != bc.last[i]) L.changed[s.bytesLayer() + i] = true;
      bc.last[i] = at[i];
    }
  }
}

}  // namespace

LayeredCodec::LayeredCodec(const LaszipVlr& vlr, bool decoding) : decoding_(decoding) {
  for (const Item& it : vlr.items) {
    if (it.type == kRgb14) rgb_ = true;
    if (it.type == kRgbNir14) rgb_ = nir_ = true;
    if (it.type == kByte14) extra_ = it.size;
  }
}

const std::uint8_t* LayeredCodec::decode(const std::uint8_t* begin, const std::uint8_t* end, std::size_t count,
                                         std::size_t record_length, std::uint8_t* records) {
  ChunkState s(true, rgb_, nir_, extra_);
  std::memcpy(records, begin, record_length);
  const std::uint8_t* at = begin + record_length;
  const std::size_t layers = s.layerCount();
  if (static_cast<std::size_t>(end - at) < 4 + 4 * layers) throw StreamEnd();
  at += 4;  // the chunk's own point count: the chunk table's is the one used
  std::vector<std::uint32_t> sizes(layers);
  for (auto& n : sizes) {
    n = load<std::uint32_t>(at);
    at += 4;
  }
  DecodeLayers L;
  L.dec.resize(layers);
  L.present.assign(layers, false);
  for (std::size_t i = 0; i < layers; ++i) {
    if (sizes[i] > static_cast<std::size_t>(end - at)) throw StreamEnd();
    if (sizes[i] > 0 && (i != kXY || count > 1)) {
      L.dec[i].init(at, at + sizes[i]);
      L.present[i] = true;
    }
    at += sizes[i];
  }
  s.start(records);
  for (std::size_t i = 1; i < count; ++i) decodePoint(s, L, records + i * record_length);
  return at;
}

void LayeredCodec::encode(const std::uint8_t* records, std::size_t count, std::size_t record_length,
                          std::vector<std::uint8_t>& out) {
  ChunkState s(false, rgb_, nir_, extra_);
  const std::size_t layers = s.layerCount();
  EncodeLayers L(layers);
  s.start(records);
  for (std::size_t i = 1; i < count; ++i) encodePoint(s, L, records + i * record_length);
  out.insert(out.end(), records, records + record_length);
  const std::size_t head = out.size();
  out.resize(head + 4 + 4 * layers);
  store(out.data() + head, static_cast<std::uint32_t>(count));
  for (std::size_t i = 0; i < layers; ++i) {
    const bool keep = i == kXY || L.changed[i];
    if (keep) L.enc[i]->done();
    const std::uint32_t size = keep ? static_cast<std::uint32_t>(L.bytes[i].size()) : 0;
    store(out.data() + head + 4 + 4 * i, size);
  }
  for (std::size_t i = 0; i < layers; ++i)
    if (i == kXY || L.changed[i]) out.insert(out.end(), L.bytes[i].begin(), L.bytes[i].end());
}

}  // namespace volchange::laz
