#include "wsr/csi/csi_record.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace wsr::csi {
namespace {

uint16_t ReadLe16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t ReadLe32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) | (static_cast<uint32_t>(p[2]) << 16) |
         (static_cast<uint32_t>(p[3]) << 24);
}
void WriteLe16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void WriteLe32(uint8_t* p, uint32_t v) {
  for (int b = 0; b < 4; ++b) p[b] = static_cast<uint8_t>(v >> (8 * b));
}

// The payload is an LSB-first bit stream; an 8-bit value may straddle two bytes.
int8_t ReadBits8(const uint8_t* payload, std::size_t size, std::size_t bit) {
  const std::size_t byte = bit >> 3;
  const unsigned shift = bit & 7u;
  unsigned v = payload[byte] >> shift;
  if (shift != 0 && byte + 1 < size) v |= static_cast<unsigned>(payload[byte + 1]) << (8 - shift);
  return static_cast<int8_t>(static_cast<uint8_t>(v & 0xFFu));
}

void WriteBits8(uint8_t* payload, std::size_t size, std::size_t bit, int8_t value) {
  const unsigned v = static_cast<uint8_t>(value);
  const std::size_t byte = bit >> 3;
  const unsigned shift = bit & 7u;
  payload[byte] = static_cast<uint8_t>(payload[byte] | ((v << shift) & 0xFFu));
  if (shift != 0 && byte + 1 < size) {
    payload[byte + 1] = static_cast<uint8_t>(payload[byte + 1] | (v >> (8 - shift)));
  }
}

}  // namespace

std::string FormatMac(const MacAddress& mac) {
  char buf[18];
  std::snprintf(buf, sizeof(buf), "%02X:%02X:%02X:%02X:%02X:%02X", mac[0], mac[1], mac[2], mac[3], mac[4], mac[5]);
  return buf;
}

std::optional<MacAddress> ParseMac(const std::string& text) {
  MacAddress mac{};
  std::size_t pos = 0;
  for (int b = 0; b < 6; ++b) {
    std::size_t digits = 0;
    unsigned value = 0;
    while (pos < text.size() && std::isxdigit(static_cast<unsigned char>(text[pos]))) {
      const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(text[pos])));
      value = value * 16 + static_cast<unsigned>(c <= '9' ? c - '0' : c - 'A' + 10);
      ++digits;
      ++pos;
    }
    // The reference writes the first byte with a forced leading "0" ("01A"), hence up to 3 digits.
    if (digits == 0 || digits > 3 || value > 0xFF) return std::nullopt;
    mac[b] = static_cast<uint8_t>(value);
    if (b < 5) {
      if (pos >= text.size() || text[pos] != ':') return std::nullopt;
      ++pos;
    }
  }
  if (pos != text.size()) return std::nullopt;
  return mac;
}

std::array<int, 3> CsiRecord::Permutation() const {
  return {((antenna_sel >> 0) & 3) + 1, ((antenna_sel >> 2) & 3) + 1, ((antenna_sel >> 4) & 3) + 1};
}

bool CsiRecord::PermutationValid() const {
  const auto perm = Permutation();
  bool seen[4] = {false, false, false, false};
  for (int r = 0; r < nrx; ++r) {
    if (perm[r] > nrx || seen[perm[r]]) return false;
    seen[perm[r]] = true;
  }
  return true;
}

std::complex<double> CsiRecord::AtAntenna(int s, int antenna, int tx) const {
  if (nrx > 1 && PermutationValid()) {
    // Reported chain r is physical antenna perm[r]; find the chain that carries 'antenna'.
    const auto perm = Permutation();
    for (int r = 0; r < nrx; ++r) {
      if (perm[r] - 1 == antenna) return Raw(s, r, tx);
    }
  }
  return Raw(s, antenna, tx);
}

const char* ToString(RecordError e) {
  switch (e) {
    case RecordError::kTooShort:
      return "too short";
    case RecordError::kZeroStreams:
      return "zero streams";
    case RecordError::kTooManyStreams:
      return "too many streams";
    case RecordError::kLenMismatch:
      return "len disagrees with Nrx/Ntx";
    case RecordError::kSizeMismatch:
      return "body size mismatch";
  }
  return "unknown";
}

DecodeResult DecodeRecordBody(const uint8_t* body, std::size_t size) {
  DecodeResult out;
  auto fail = [&](RecordError e, std::string detail) {
    out.error = e;
    out.detail = std::move(detail);
    return out;
  };
  if (size < kStockHeaderBytes) {
    return fail(RecordError::kTooShort, "body of " + std::to_string(size) + " bytes, header needs 20");
  }
  CsiRecord r;
  r.timestamp_low_us = ReadLe32(body + 0);
  r.bfee_count = ReadLe16(body + 4);
  r.reserved = ReadLe16(body + 6);
  r.nrx = body[8];
  r.ntx = body[9];
  r.rssi_a_db = body[10];
  r.rssi_b_db = body[11];
  r.rssi_c_db = body[12];
  r.noise_dbm = static_cast<int8_t>(body[13]);
  r.agc_db = body[14];
  r.antenna_sel = body[15];
  const uint16_t len = ReadLe16(body + 16);
  r.rate_flags = ReadLe16(body + 18);
  if (r.nrx == 0 || r.ntx == 0) {
    return fail(RecordError::kZeroStreams, "Nrx=" + std::to_string(r.nrx) + " Ntx=" + std::to_string(r.ntx));
  }
  if (r.nrx > 3 || r.ntx > 3) {
    return fail(RecordError::kTooManyStreams,
                "Nrx=" + std::to_string(r.nrx) + " Ntx=" + std::to_string(r.ntx) + " (max 3×3)");
  }
  const std::size_t expected_len = CsiPayloadBytes(r.Streams());
  if (len != expected_len) {
    return fail(RecordError::kLenMismatch, "len=" + std::to_string(len) + " but Nrx×Ntx=" + std::to_string(r.nrx) +
                                               "×" + std::to_string(r.ntx) + " needs " + std::to_string(expected_len));
  }
  std::size_t payload_offset = 0;
  if (size == kStockHeaderBytes + len) {
    r.format = RecordFormat::kStock;
    payload_offset = kStockHeaderBytes;
  } else if (size == kWsrHeaderBytes + len) {
    r.format = RecordFormat::kWsr;
    payload_offset = kWsrHeaderBytes;
    r.host_time_sec = ReadLe32(body + 20);
    r.host_time_usec = ReadLe32(body + 24);
    std::memcpy(r.mac.data(), body + 28, 6);
    r.packet_id = ReadLe32(body + 34);
  } else {
    return fail(RecordError::kSizeMismatch, "body of " + std::to_string(size) +
                                                " bytes with len=" + std::to_string(len) + " is neither stock (" +
                                                std::to_string(kStockHeaderBytes + len) + ") nor WSR (" +
                                                std::to_string(kWsrHeaderBytes + len) + ")");
  }
  const uint8_t* payload = body + payload_offset;
  const int streams = r.Streams();
  r.iq.resize(static_cast<std::size_t>(2 * 30 * streams));
  std::size_t bit = 0;
  std::size_t m = 0;
  for (int s = 0; s < 30; ++s) {
    bit += 3;
    for (int k = 0; k < streams; ++k) {
      r.iq[m++] = ReadBits8(payload, len, bit);
      r.iq[m++] = ReadBits8(payload, len, bit + 8);
      bit += 16;
    }
  }
  out.record = std::move(r);
  return out;
}

std::vector<uint8_t> EncodeRecordBody(const CsiRecord& r) {
  const int streams = r.Streams();
  const std::size_t len = CsiPayloadBytes(streams);
  const std::size_t header = r.format == RecordFormat::kWsr ? kWsrHeaderBytes : kStockHeaderBytes;
  std::vector<uint8_t> body(header + len, 0);
  uint8_t* p = body.data();
  WriteLe32(p + 0, r.timestamp_low_us);
  WriteLe16(p + 4, r.bfee_count);
  WriteLe16(p + 6, r.reserved);
  p[8] = r.nrx;
  p[9] = r.ntx;
  p[10] = r.rssi_a_db;
  p[11] = r.rssi_b_db;
  p[12] = r.rssi_c_db;
  p[13] = static_cast<uint8_t>(r.noise_dbm);
  p[14] = r.agc_db;
  p[15] = r.antenna_sel;
  WriteLe16(p + 16, static_cast<uint16_t>(len));
  WriteLe16(p + 18, r.rate_flags);
  if (r.format == RecordFormat::kWsr) {
    WriteLe32(p + 20, r.host_time_sec);
    WriteLe32(p + 24, r.host_time_usec);
    std::memcpy(p + 28, r.mac.data(), 6);
    WriteLe32(p + 34, r.packet_id);
  }
  uint8_t* payload = p + header;
  std::size_t bit = 0;
  std::size_t m = 0;
  for (int s = 0; s < 30; ++s) {
    bit += 3;  // the SNR bits are always 0
    for (int k = 0; k < streams; ++k) {
      const int8_t re = m < r.iq.size() ? r.iq[m] : 0;
      const int8_t im = m + 1 < r.iq.size() ? r.iq[m + 1] : 0;
      m += 2;
      WriteBits8(payload, len, bit, re);
      WriteBits8(payload, len, bit + 8, im);
      bit += 16;
    }
  }
  return body;
}

std::vector<uint8_t> EncodeDatRecord(const CsiRecord& record) {
  const std::vector<uint8_t> body = EncodeRecordBody(record);
  const std::size_t l = body.size() + 1;
  std::vector<uint8_t> out;
  out.reserve(l + 2);
  out.push_back(static_cast<uint8_t>(l >> 8));
  out.push_back(static_cast<uint8_t>(l & 0xFF));
  out.push_back(kBfeeCode);
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

double TotalRssDbm(const CsiRecord& r) {
  double mw = 0.0;
  for (uint8_t v : {r.rssi_a_db, r.rssi_b_db, r.rssi_c_db}) {
    if (v != 0) mw += std::pow(10.0, v / 10.0);
  }
  return 10.0 * std::log10(mw) - 44.0 - r.agc_db;
}

ScaledCsi ScaleCsi(const CsiRecord& r) {
  ScaledCsi out;
  const std::size_t n = r.iq.size() / 2;
  double csi_pwr = 0.0;
  for (std::size_t m = 0; m < n; ++m) {
    const double re = r.iq[2 * m], im = r.iq[2 * m + 1];
    csi_pwr += re * re + im * im;
  }
  out.total_rss_dbm = TotalRssDbm(r);
  const double rssi_pwr = std::pow(10.0, out.total_rss_dbm / 10.0);
  out.scale = csi_pwr > 0.0 ? rssi_pwr / (csi_pwr / 30.0) : 0.0;
  const double noise_dbm = r.noise_dbm == -127 ? -92.0 : r.noise_dbm;
  const double thermal = std::pow(10.0, noise_dbm / 10.0);
  const double quant = out.scale * r.nrx * r.ntx;
  out.factor = std::sqrt(out.scale / (thermal + quant));
  double ntx_factor = 1.0;
  if (r.ntx == 2) ntx_factor = std::sqrt(2.0);
  if (r.ntx == 3) ntx_factor = std::sqrt(std::pow(10.0, 4.5 / 10.0));
  out.values.resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    out.values[m] = std::complex<double>(r.iq[2 * m], r.iq[2 * m + 1]) * out.factor * ntx_factor;
  }
  return out;
}

}  // namespace wsr::csi
