#include "las_vlr.h"

#include "las_format.h"

#include <algorithm>

namespace volchange::las {

namespace {

std::string describe(std::uint32_t index, const LasVlr& vlr) {
  return "VLR " + std::to_string(index) + " (" + vlr.user_id + " " + std::to_string(vlr.record_id) + ")";
}

}  // namespace

bool isRecord(const LasVlr& vlr, const char* user_id, std::uint16_t record_id) {
  return vlr.user_id == user_id && vlr.record_id == record_id;
}

LasVlr decodeRecordHeader(const std::uint8_t* b, bool extended, std::uint64_t& data_length) {
  LasVlr vlr;
  vlr.extended = extended;
  vlr.user_id = loadText(b + 2, 16);
  vlr.record_id = loadLE<std::uint16_t>(b + 18);
  data_length = extended ? loadLE<std::uint64_t>(b + 20) : loadLE<std::uint16_t>(b + 20);
  vlr.description = loadText(b + (extended ? 28 : 22), 32);
  return vlr;
}

std::vector<LasVlr> decodeVlrs(const std::uint8_t* region, std::size_t size, std::uint32_t count,
                               std::vector<std::string>& warnings) {
  std::vector<LasVlr> vlrs;
  std::size_t at = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    if (size - at < kVlrHeaderSize) {
      warnings.push_back("the header announces " + std::to_string(count) + " VLRs but only " + std::to_string(i) +
                         " fit before the point data; the count was ignored past them");
      break;
    }
    std::uint64_t length = 0;
    LasVlr vlr = decodeRecordHeader(region + at, false, length);
    at += kVlrHeaderSize;
    if (length > size - at) {
      warnings.push_back(describe(i, vlr) + " announces " + std::to_string(length) +
                         " bytes, which run past the point data: it and any later VLR were skipped");
      break;
    }
    vlr.data.assign(region + at, region + at + length);
    at += length;
    vlrs.push_back(std::move(vlr));
  }
  return vlrs;
}

std::size_t recordSize(const LasVlr& vlr) {
  return (vlr.extended ? kEvlrHeaderSize : kVlrHeaderSize) + vlr.data.size();
}

void appendRecord(const LasVlr& vlr, std::vector<std::uint8_t>& out) {
  const std::size_t at = out.size();
  out.resize(at + recordSize(vlr), 0);
  std::uint8_t* b = out.data() + at;
  storeText(b + 2, 16, vlr.user_id);
  storeLE(b + 18, vlr.record_id);
  if (vlr.extended) {
    storeLE(b + 20, static_cast<std::uint64_t>(vlr.data.size()));
    storeText(b + 28, 32, vlr.description);
  } else {
    storeLE(b + 20, static_cast<std::uint16_t>(vlr.data.size()));
    storeText(b + 22, 32, vlr.description);
  }
  std::copy(vlr.data.begin(), vlr.data.end(), b + (vlr.extended ? kEvlrHeaderSize : kVlrHeaderSize));
}

}  // namespace volchange::las
