#pragma once
// Joining forward (neighbour → me, in my log) and reverse (me → neighbour, in its log) records of the
// same packet, and the CFO-free channel value of each pair.

#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wsr/csi/csi_record.hpp"

namespace wsr::channel {

struct PacketPair {
  uint32_t packet_id = 0;
  double t_s = 0.0;         // forward record's host time (the moving robot's clock)
  std::size_t forward = 0;  // index into the forward list
  std::size_t reverse = 0;  // index into the reverse list
};

struct PairingStats {
  std::size_t forward_in = 0;
  std::size_t reverse_in = 0;
  std::size_t pairs = 0;
  std::size_t duplicate_forward = 0;  // repeated packet id (the later copy is dropped)
  std::size_t duplicate_reverse = 0;
  std::size_t unmatched_forward = 0;
  std::size_t unmatched_reverse = 0;
  std::size_t restarts = 0;  // id sequence fell back (a restarted requester)
};

struct PairingResult {
  std::vector<PacketPair> pairs;  // in forward time order
  PairingStats stats;
};

// Records whose MAC equals 'mac', in file order.
std::vector<csi::CsiRecord> FilterByMac(const std::vector<csi::CsiRecord>& records, const csi::MacAddress& mac);

// Pairs by packet id. Tolerates unsorted input, duplicates (first copy kept), gaps, and restarts of
// the id counter: the logs are cut into epochs where the id falls back, and epoch e of the forward
// log is matched with the reverse epoch that overlaps it in id and order.
PairingResult PairByPacketId(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse);

// Fallback for logs without ids on synchronized clocks: pairs when
// |t_forward − t_reverse − offset_s| ≤ threshold_s (two-pointer merge, like the reference).
PairingResult PairByTimestamp(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse,
                              double offset_s = 10e-6, double threshold_s = 600e-6);

// Per-subcarrier product F[s]·R[s] of receive antenna 0 (CFO cancels; propagation phase doubles).
std::array<std::complex<double>, 30> ChannelProduct(const csi::CsiRecord& forward, const csi::CsiRecord& reverse,
                                                    int antenna = 0);

enum class CentreValueRule {
  kFix,     // unwrap over the true subcarrier frequencies, evaluate the line at the band centre
  kCompat,  // the reference: fit over indices 0..29, evaluate at 15.5, |P14|,|P15| magnitudes
};
// One channel value per packet from the 30 products: magnitude·e^{jψ}, ψ from a straight-line fit
// of the unwrapped phase.
std::complex<double> CentreValue(const std::array<std::complex<double>, 30>& product, CentreValueRule rule);

// Removes each packet's linear phase slope across subcarriers (its detection delay), leaving every
// subcarrier at the centre-frequency phase with its own magnitude.
std::array<std::complex<double>, 30> RemoveDelaySlope(const std::array<std::complex<double>, 30>& product);

}  // namespace wsr::channel
