#pragma once
// One beamforming-feedback (0xBB) record of the Intel 5300 CSI tool, stock (20-byte header) or
// WSR-extended (38-byte header: host time, transmitter MAC, packet id). Decoding and encoding are
// exact inverses, EncodeRecordBody(DecodeRecordBody(b)) == b, for every valid body whose unused payload
// bits are 0 (the 3 bits before each subcarrier and the last byte's padding), as in every real log:
// decoding ignores those bits and encoding writes them as 0.

#include <array>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wsr::csi {

inline constexpr uint8_t kBfeeCode = 0xBB;
inline constexpr std::size_t kStockHeaderBytes = 20;
inline constexpr std::size_t kWsrHeaderBytes = 38;

enum class RecordFormat { kStock, kWsr };

using MacAddress = std::array<uint8_t, 6>;

// "00:21:6A:53:89:D2" (always two upper-case hex digits per byte).
std::string FormatMac(const MacAddress& mac);
// Parses "00:21:6a:53:89:d2" case-insensitively; also accepts the reference's unpadded form
// ("0:21:6A:..."). Returns nullopt when malformed.
std::optional<MacAddress> ParseMac(const std::string& text);

// Payload bytes of the bit-packed CSI for 'streams' = Nrx·Ntx: ⌈30·(16·streams + 3)/8⌉.
constexpr std::size_t CsiPayloadBytes(int streams) {
  return static_cast<std::size_t>((30 * (16 * streams + 3) + 7) / 8);
}

struct CsiRecord {
  RecordFormat format = RecordFormat::kWsr;
  uint32_t timestamp_low_us = 0;  // NIC 1 MHz clock, low 32 bits
  uint16_t bfee_count = 0;
  uint16_t reserved = 0;
  uint8_t nrx = 0;
  uint8_t ntx = 0;
  uint8_t rssi_a_db = 0, rssi_b_db = 0, rssi_c_db = 0;
  int8_t noise_dbm = -127;  // -127 = not available
  uint8_t agc_db = 0;
  uint8_t antenna_sel = 0;
  uint16_t rate_flags = 0;  // fake_rate_n_flags
  // WSR-extended fields (zero for stock records).
  uint32_t host_time_sec = 0;
  uint32_t host_time_usec = 0;
  MacAddress mac{};        // transmitter of the frame (addr3)
  uint32_t packet_id = 0;  // frame counter inserted by the modified driver
  // Signed 8-bit I/Q, raw stream order: iq[2·(s·streams + m)] = real, +1 = imag,
  // s = subcarrier 0..29, m = stream 0..Nrx·Ntx−1 with TX index fastest (m = rx·Ntx + tx).
  std::vector<int8_t> iq;

  int Streams() const { return nrx * ntx; }
  double HostTimeS() const { return host_time_sec + 1e-6 * host_time_usec; }
  // Raw (un-permuted) value of subcarrier 's', reported chain 'rx', transmit stream 'tx'.
  std::complex<double> Raw(int s, int rx, int tx) const {
    const std::size_t m = static_cast<std::size_t>(s * Streams() + rx * ntx + tx);
    return {static_cast<double>(iq[2 * m]), static_cast<double>(iq[2 * m + 1])};
  }
  // perm[k] = ((antenna_sel >> 2k) & 3) + 1: physical antenna number (1-based) of reported chain k.
  std::array<int, 3> Permutation() const;
  // True when Permutation() is a permutation of 1..Nrx (the CSI tool applies it only then).
  bool PermutationValid() const;
  // Value at physical receive antenna 'antenna' (0-based), permutation applied when valid.
  std::complex<double> AtAntenna(int s, int antenna, int tx) const;
};

// Problems a body can have; each is reported with the offending value.
enum class RecordError {
  kTooShort,        // shorter than the stock header
  kZeroStreams,     // Nrx or Ntx is 0
  kTooManyStreams,  // Nrx or Ntx above 3
  kLenMismatch,     // 'len' disagrees with Nrx/Ntx
  kSizeMismatch,    // body size is neither stock nor WSR for this 'len'
};
const char* ToString(RecordError e);

struct DecodeResult {
  std::optional<CsiRecord> record;
  std::optional<RecordError> error;
  std::string detail;  // human-readable, names the field and values
};

// Decodes a 0xBB body (everything after the code byte). The format is detected from the body size:
// size − len is 20 (stock) or 38 (WSR).
DecodeResult DecodeRecordBody(const uint8_t* body, std::size_t size);

// Encodes the body (without code byte and length prefix).
std::vector<uint8_t> EncodeRecordBody(const CsiRecord& record);

// Full .dat framing: BE16 length L = 1 + body size, code 0xBB, body.
std::vector<uint8_t> EncodeDatRecord(const CsiRecord& record);

// Absolute-scale CSI as the CSI tool's get_scaled_csi computes it (units of √SNR).
struct ScaledCsi {
  double total_rss_dbm = 0.0;
  double scale = 0.0;                        // rssi_pwr / (csi_pwr / 30)
  double factor = 0.0;                       // √(scale / total_noise), before the Ntx correction
  std::vector<std::complex<double>> values;  // same layout as CsiRecord::iq (one complex per entry)
};
// Total received power: 10·log10(Σ_{rssi≠0} 10^(rssi/10)) − 44 − agc.
double TotalRssDbm(const CsiRecord& record);
ScaledCsi ScaleCsi(const CsiRecord& record);

}  // namespace wsr::csi
