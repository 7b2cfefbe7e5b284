#include "laz_vlr.h"

#include "las_format.h"

namespace volchange::laz {

namespace {
constexpr std::size_t kFixedSize = 34;
constexpr std::size_t kItemSize = 6;
}  // namespace

bool decodeLaszipVlr(const std::vector<std::uint8_t>& data, LaszipVlr& vlr, std::string& error) {
  if (data.size() < kFixedSize) {
    error = "the laszip VLR is " + std::to_string(data.size()) + " bytes, shorter than its 34-byte fixed part";
    return false;
  }
  const std::uint8_t* b = data.data();
  vlr.compressor = las::loadLE<std::uint16_t>(b);
  vlr.coder = las::loadLE<std::uint16_t>(b + 2);
  vlr.version_major = b[4];
  vlr.version_minor = b[5];
  vlr.version_revision = las::loadLE<std::uint16_t>(b + 6);
  vlr.options = las::loadLE<std::uint32_t>(b + 8);
  vlr.chunk_size = las::loadLE<std::uint32_t>(b + 12);
  const std::uint16_t n = las::loadLE<std::uint16_t>(b + 32);
  if (data.size() < kFixedSize + kItemSize * n) {
    error = "the laszip VLR announces " + std::to_string(n) + " items but holds only " +
            std::to_string((data.size() - kFixedSize) / kItemSize);
    return false;
  }
  vlr.items.clear();
  for (std::uint16_t i = 0; i < n; ++i) {
    const std::uint8_t* p = b + kFixedSize + kItemSize * i;
    vlr.items.push_back({las::loadLE<std::uint16_t>(p), las::loadLE<std::uint16_t>(p + 2), las::loadLE<std::uint16_t>(p + 4)});
  }
  return true;
}

std::vector<std::uint8_t> encodeLaszipVlr(const LaszipVlr& vlr) {
  std::vector<std::uint8_t> d(kFixedSize + kItemSize * vlr.items.size());
  std::uint8_t* b = d.data();
  las::storeLE(b, vlr.compressor);
  las::storeLE(b + 2, vlr.coder);
  b[4] = vlr.version_major;
  b[5] = vlr.version_minor;
  las::storeLE(b + 6, vlr.version_revision);
  las::storeLE(b + 8, vlr.options);
  las::storeLE(b + 12, vlr.chunk_size);
  las::storeLE(b + 16, std::int64_t{-1});  // no special EVLRs
  las::storeLE(b + 24, std::int64_t{-1});
  las::storeLE(b + 32, static_cast<std::uint16_t>(vlr.items.size()));
  for (std::size_t i = 0; i < vlr.items.size(); ++i) {
    std::uint8_t* p = b + kFixedSize + kItemSize * i;
    las::storeLE(p, vlr.items[i].type);
    las::storeLE(p + 2, vlr.items[i].size);
    las::storeLE(p + 4, vlr.items[i].version);
  }
  return d;
}

LaszipVlr laszipVlrFor(int format, std::size_t extra_bytes) {
  LaszipVlr vlr;
  const auto extra = static_cast<std::uint16_t>(extra_bytes);
  if (format >= 0 && format <= 3) {
    vlr.compressor = 2;
    vlr.items.push_back({kPoint10, 20, 2});
    if (las::hasGpsTime(format)) vlr.items.push_back({kGpsTime11, 8, 2});
    if (las::hasRgb(format)) vlr.items.push_back({kRgb12, 6, 2});
    if (extra) vlr.items.push_back({kByte, extra, 2});
  } else if (format >= 6 && format <= 8) {
    vlr.compressor = 3;
    vlr.items.push_back({kPoint14, 30, 3});
    if (format == 7) vlr.items.push_back({kRgb14, 6, 3});
    if (format == 8) vlr.items.push_back({kRgbNir14, 8, 3});
    if (extra) vlr.items.push_back({kByte14, extra, 3});
  }
  return vlr;
}

std::string itemName(const Item& item) {
  static const char* const kNames[] = {"BYTE",      "SHORT",    "INT",      "LONG",         "FLOAT",
                                       "DOUBLE",    "POINT10",  "GPSTIME11", "RGB12",       "WAVEPACKET13",
                                       "POINT14",   "RGB14",    "RGBNIR14", "WAVEPACKET14", "BYTE14"};
  const std::string name = item.type < 15 ? kNames[item.type] : "item type " + std::to_string(item.type);
  return name + " v" + std::to_string(item.version) + " (" + std::to_string(item.size) + " bytes)";
}

std::string unsupported(const LaszipVlr& vlr, int format, std::size_t record_length) {
  if (vlr.coder != 0) return "the laszip VLR names coder " + std::to_string(vlr.coder) + " (only 0, arithmetic, exists)";
  if (vlr.compressor == 1)
    return "LASzip compressor 1 (point-wise, not chunked, written by LASzip 1.x) is not supported: "
           "recompress the file with a current LASzip (compressor 2 or 3)";
  if (vlr.compressor != 2 && vlr.compressor != 3)
    return "the laszip VLR names compressor " + std::to_string(vlr.compressor) + " (known: 1, 2, 3)";
  if (vlr.chunk_size == 0) return "the laszip VLR gives a chunk size of 0 points";
  // What each compressor's items must be, in order, for this point format.
  const LaszipVlr expected = laszipVlrFor(format, 0);
  const bool layered = vlr.compressor == 3;
  if (layered != (format >= 6))
    return "compressor " + std::to_string(vlr.compressor) + " cannot hold point format " + std::to_string(format);
  if (expected.items.empty())
    return "point format " + std::to_string(format) + " (waveform packets) is not supported in LAZ yet";
  std::size_t total = 0;
  for (std::size_t i = 0; i < vlr.items.size(); ++i) {
    const Item& it = vlr.items[i];
    total += it.size;
    const bool bytes = it.type == (layered ? kByte14 : kByte);
    const bool known = i < expected.items.size() ? it.type == expected.items[i].type && it.size == expected.items[i].size
                                                 : bytes && i == vlr.items.size() - 1;
    if (!known)
      return "item " + std::to_string(i) + " of the laszip VLR, " + itemName(it) + ", does not fit point format " +
             std::to_string(format);
    const int wanted = layered ? 3 : 2;
    if (it.version != wanted)
      return "item " + itemName(it) + " is not supported (this reader decodes version " + std::to_string(wanted) + ")";
  }
  if (vlr.items.size() < expected.items.size())
    return "the laszip VLR lists " + std::to_string(vlr.items.size()) + " items, too few for point format " +
           std::to_string(format);
  if (total != record_length)
    return "the laszip VLR's items make " + std::to_string(total) + "-byte points, the header says " +
           std::to_string(record_length);
  return {};
}

}  // namespace volchange::laz
