#include "laz_chunk_codec.h"

#include "laz_arithmetic.h"
#include "laz_layered.h"
#include "laz_pointwise.h"

#include <cstring>

namespace volchange::laz {

namespace {

std::vector<std::unique_ptr<PointwiseItem>> pointwiseItems(const LaszipVlr& vlr, bool decoding) {
  std::vector<std::unique_ptr<PointwiseItem>> items;
  for (const Item& it : vlr.items) items.push_back(makePointwiseItem(it.type, it.version, it.size, decoding));
  return items;
}

}  // namespace

ChunkDecoder::ChunkDecoder(const LaszipVlr& vlr, std::size_t record_length) : vlr_(vlr), record_length_(record_length) {}

ChunkDecoder::~ChunkDecoder() = default;

const std::uint8_t* ChunkDecoder::decode(const std::uint8_t* begin, const std::uint8_t* end, std::size_t count,
                                         std::uint8_t* records) {
  if (count == 0) return begin;
  if (static_cast<std::size_t>(end - begin) < record_length_) throw StreamEnd();
  if (vlr_.compressor == 3) return LayeredCodec(vlr_, true).decode(begin, end, count, record_length_, records);
  // The first point raw, then fresh models for every item, their last values from it.
  auto items = pointwiseItems(vlr_, true);
  std::memcpy(records, begin, record_length_);
  std::size_t at = 0;
  for (auto& item : items) {
    item->init(records + at);
    at += item->size();
  }
  Decoder dec(begin + record_length_, end);
  for (std::size_t i = 1; i < count; ++i) {
    std::uint8_t* record = records + i * record_length_;
    at = 0;
    for (auto& item : items) {
      item->decode(dec, record + at);
      at += item->size();
    }
  }
  return dec.position();
}

ChunkEncoder::ChunkEncoder(const LaszipVlr& vlr, std::size_t record_length) : vlr_(vlr), record_length_(record_length) {}

ChunkEncoder::~ChunkEncoder() = default;

void ChunkEncoder::encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) {
  if (count == 0) return;
  if (vlr_.compressor == 3) {
    LayeredCodec(vlr_, false).encode(records, count, record_length_, out);
    return;
  }
  auto items = pointwiseItems(vlr_, false);  // fresh models for every chunk
  out.insert(out.end(), records, records + record_length_);
  std::size_t at = 0;
  for (auto& item : items) {
    item->init(records + at);
    at += item->size();
  }
  Encoder enc(out);
  for (std::size_t i = 1; i < count; ++i) {
    const std::uint8_t* record = records + i * record_length_;
    at = 0;
    for (auto& item : items) {
      item->encode(enc, record + at);
      at += item->size();
    }
  }
  enc.done();
}

}  // namespace volchange::laz
