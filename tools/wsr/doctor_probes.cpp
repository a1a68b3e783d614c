#include "doctor_probes.hpp"

#include <fcntl.h>
#include <linux/genetlink.h>
#include <linux/netlink.h>
#include <linux/nl80211.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "radio/packet_id_state_file.hpp"
#include "sources/capabilities.hpp"
#include "sources/capture_error.hpp"
#include "sources/netlink_connector_source.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::cli::doctor {
namespace fs = std::filesystem;
namespace {

// A generic-netlink request/response over one socket: the attributes of the first reply, or an error.
class GenlSocket {
 public:
  GenlSocket() : fd_(::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_GENERIC)) {
    if (fd_ >= 0) {
      timeval tv{1, 0};  // a bounded wait: the kernel answers at once or not at all
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    }
  }
  ~GenlSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  GenlSocket(const GenlSocket&) = delete;
  GenlSocket& operator=(const GenlSocket&) = delete;
  bool ok() const { return fd_ >= 0; }

  // Sends one request (family, command, attributes) and returns the reply's attribute bytes.
  std::optional<std::vector<uint8_t>> Request(uint16_t family, uint8_t cmd, const std::vector<uint8_t>& attrs,
                                              std::string* error) {
    std::vector<uint8_t> msg(NLMSG_HDRLEN + GENL_HDRLEN);
    msg.insert(msg.end(), attrs.begin(), attrs.end());
    auto* nh = reinterpret_cast<nlmsghdr*>(msg.data());
    nh->nlmsg_len = static_cast<uint32_t>(msg.size());
    nh->nlmsg_type = family;
    nh->nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
    nh->nlmsg_seq = ++seq_;
    auto* gh = reinterpret_cast<genlmsghdr*>(msg.data() + NLMSG_HDRLEN);
    gh->cmd = cmd;
    gh->version = 1;
    sockaddr_nl kernel{};
    kernel.nl_family = AF_NETLINK;
    if (::sendto(fd_, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&kernel), sizeof(kernel)) < 0) {
      *error = std::string("send: ") + std::strerror(errno);
      return std::nullopt;
    }
    std::vector<uint8_t> buf(16384);
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
    if (n < 0) {
      *error = std::string("recv: ") + std::strerror(errno);
      return std::nullopt;
    }
    const auto* rh = reinterpret_cast<const nlmsghdr*>(buf.data());
    if (n < static_cast<ssize_t>(NLMSG_HDRLEN) || rh->nlmsg_len > static_cast<uint32_t>(n)) {
      *error = "short reply";
      return std::nullopt;
    }
    if (rh->nlmsg_type == NLMSG_ERROR) {
      const auto* e = reinterpret_cast<const nlmsgerr*>(buf.data() + NLMSG_HDRLEN);
      *error = std::strerror(-e->error);
      return std::nullopt;
    }
    const std::size_t start = NLMSG_HDRLEN + GENL_HDRLEN;
    if (rh->nlmsg_len < start) {
      *error = "short reply";
      return std::nullopt;
    }
    return std::vector<uint8_t>(buf.begin() + static_cast<long>(start), buf.begin() + static_cast<long>(rh->nlmsg_len));
  }

 private:
  int fd_;
  uint32_t seq_ = 0;
};

void PutAttr(std::vector<uint8_t>& out, uint16_t type, const void* data, std::size_t size) {
  nlattr a{};
  a.nla_len = static_cast<uint16_t>(NLA_HDRLEN + size);
  a.nla_type = type;
  const auto* p = reinterpret_cast<const uint8_t*>(&a);
  out.insert(out.end(), p, p + NLA_HDRLEN);
  const auto* d = static_cast<const uint8_t*>(data);
  out.insert(out.end(), d, d + size);
  out.resize(out.size() + (NLA_ALIGN(a.nla_len) - a.nla_len), 0);
}

// The payload of attribute 'type' (top level), if present.
std::optional<std::vector<uint8_t>> FindAttr(const std::vector<uint8_t>& attrs, uint16_t type) {
  std::size_t off = 0;
  while (off + NLA_HDRLEN <= attrs.size()) {
    nlattr a{};
    std::memcpy(&a, attrs.data() + off, NLA_HDRLEN);
    if (a.nla_len < NLA_HDRLEN || off + a.nla_len > attrs.size()) break;
    if ((a.nla_type & NLA_TYPE_MASK) == type) {
      return std::vector<uint8_t>(attrs.begin() + static_cast<long>(off + NLA_HDRLEN),
                                  attrs.begin() + static_cast<long>(off + a.nla_len));
    }
    off += NLA_ALIGN(a.nla_len);
  }
  return std::nullopt;
}

std::optional<uint32_t> U32(const std::optional<std::vector<uint8_t>>& v) {
  if (!v || v->size() < 4) return std::nullopt;
  uint32_t x = 0;
  std::memcpy(&x, v->data(), 4);
  return x;
}

void ProbeNl80211(const std::string& name, InterfaceFacts* f) {
  GenlSocket s;
  if (!s.ok()) {
    f->channel_error = std::string("generic netlink socket: ") + std::strerror(errno);
    return;
  }
  std::vector<uint8_t> attrs;
  PutAttr(attrs, CTRL_ATTR_FAMILY_NAME, NL80211_GENL_NAME, std::strlen(NL80211_GENL_NAME) + 1);
  std::string error;
  const auto family = s.Request(GENL_ID_CTRL, CTRL_CMD_GETFAMILY, attrs, &error);
  if (!family) {
    f->channel_error =
        error == std::strerror(ENOENT) ? "no nl80211 on this kernel: cfg80211 not loaded" : "nl80211 family: " + error;
    return;
  }
  const auto id = FindAttr(*family, CTRL_ATTR_FAMILY_ID);
  if (!id || id->size() < 2) {
    f->channel_error = "nl80211 family has no id";
    return;
  }
  uint16_t family_id = 0;
  std::memcpy(&family_id, id->data(), 2);
  const uint32_t ifindex = ::if_nametoindex(name.c_str());
  std::vector<uint8_t> q;
  PutAttr(q, NL80211_ATTR_IFINDEX, &ifindex, sizeof(ifindex));
  const auto reply = s.Request(family_id, NL80211_CMD_GET_INTERFACE, q, &error);
  if (!reply) {
    f->channel_error = "NL80211_CMD_GET_INTERFACE: " + error;
    return;
  }
  f->wireless = true;
  f->iftype = U32(FindAttr(*reply, NL80211_ATTR_IFTYPE));
  f->frequency_mhz = U32(FindAttr(*reply, NL80211_ATTR_WIPHY_FREQ));
}

}  // namespace

ConnectorProbe ProbeConnector(uint32_t group, double window_s) {
  ConnectorProbe p;
  csi_capture::NetlinkSourceConfig config;
  config.group = group;
  config.expected_id = capture::ConnectorId{group, capture::kCsiConnectorVal};
  std::unique_ptr<csi_capture::NetlinkConnectorSource> source;
  try {
    source = std::make_unique<csi_capture::NetlinkConnectorSource>(config);
  } catch (const std::exception& e) {
    p.join_error = e.what();
    return p;
  }
  p.records.joined = true;
  const int64_t start_ns = MonotonicNs();
  const int64_t end_ns = start_ns + static_cast<int64_t>(window_s * 1e9);
  while (MonotonicNs() < end_ns) {
    const auto m = source->NextUntil(end_ns);
    if (!m) continue;
    if (m->code == capture::kCodeCsi) {
      ++p.records.csi_records;
    } else if (m->code == capture::kCodeRxMpdu) {
      ++p.records.mpdu_messages;
    } else {
      ++p.records.other_messages;
    }
  }
  p.records.window_s = static_cast<double>(MonotonicNs() - start_ns) * 1e-9;
  p.records.invalid = source->stats().invalid;
  return p;
}

InterfaceFacts ProbeInterface(const std::string& name) {
  InterfaceFacts f;
  f.name = name;
  // Presence and IFF_UP through a socket of this network namespace (sysfs shows the namespace it was
  // mounted in, which need not be ours).
  if (name.empty() || name.size() >= IFNAMSIZ) return f;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return f;
  ifreq req{};
  std::memcpy(req.ifr_name, name.c_str(), name.size());
  f.present = ::ioctl(fd, SIOCGIFFLAGS, &req) == 0;
  if (f.present) f.up = (req.ifr_flags & IFF_UP) != 0;
  ::close(fd);
  if (f.present) ProbeNl80211(name, &f);
  return f;
}

std::string CapabilityNameOf(int cap) { return csi_capture::CapabilityName(cap); }

std::vector<std::string> MissingEffectiveCapabilities(const std::vector<int>& caps) {
  std::vector<std::string> out;
  for (int cap : csi_capture::CheckEffectiveCapabilities(caps, "").missing) out.push_back(CapabilityNameOf(cap));
  return out;
}

std::string FindCsiCaptureUnit(const std::string& given, std::string* text) {
  std::vector<std::string> candidates;
  if (!given.empty()) {
    candidates.push_back(given);
  } else {
    for (const char* d :
         {"/etc/systemd/system", "/usr/local/lib/systemd/system", "/usr/lib/systemd/system", "/lib/systemd/system"}) {
      candidates.push_back(std::string(d) + "/wsr-csi-capture.service");
    }
  }
  for (const auto& c : candidates) {
    std::ifstream in(c);
    if (!in) continue;
    std::stringstream s;
    s << in.rdbuf();
    *text = s.str();
    return c;
  }
  return "";
}

StateFileFacts ProbeStateFile(const std::string& path) {
  StateFileFacts f;
  f.path = path;
  std::error_code ec;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  f.directory_exists = fs::is_directory(dir, ec);
  if (f.directory_exists) {
    f.directory_writable = ::faccessat(AT_FDCWD, dir.c_str(), W_OK | X_OK, AT_EACCESS) == 0;
  } else {
    // csi-capture creates missing directories: the nearest existing ancestor must be writable.
    fs::path up = dir;
    while (!up.empty() && up != up.parent_path() && !fs::exists(up, ec)) up = up.parent_path();
    if (fs::is_directory(up, ec)) {
      f.creatable_from = up.string();
      f.directory_writable = ::faccessat(AT_FDCWD, up.c_str(), W_OK | X_OK, AT_EACCESS) == 0;
    }
  }
  f.file_exists = fs::exists(path, ec);
  if (f.file_exists) {
    try {
      f.next_id = csi_capture::PacketIdStateFile(path).Load();
    } catch (const std::exception& e) {
      f.file_error = e.what();
    }
  }
  return f;
}

ClockFacts ProbeClock(int gap_ms) {
  ClockFacts f;
  f.real0_ns = WallClockNs();
  f.mono0_ns = MonotonicNs();
  std::this_thread::sleep_for(std::chrono::milliseconds(gap_ms));
  f.real1_ns = WallClockNs();
  f.mono1_ns = MonotonicNs();
  return f;
}

}  // namespace wsr::cli::doctor
