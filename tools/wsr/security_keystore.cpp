#include "security_keystore.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include "wsr/core/error.hpp"
#include "wsr/core/names.hpp"
#include "wsr/dds/openssl.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli::security {
namespace fs = std::filesystem;

namespace {

using dds::ssl::BioPtr;
using dds::ssl::CertPtr;
using dds::ssl::KeyPtr;
using dds::ssl::Pkcs7Ptr;

[[noreturn]] void Fail(const std::string& what) { throw InputError(what + ": " + dds::ssl::LastError()); }

struct Paths {
  fs::path root;
  fs::path identity_ca_cert() const { return root / "public" / "identity_ca.cert.pem"; }
  fs::path permissions_ca_cert() const { return root / "public" / "permissions_ca.cert.pem"; }
  fs::path identity_ca_key() const { return root / "private" / "identity_ca.key.pem"; }
  fs::path permissions_ca_key() const { return root / "private" / "permissions_ca.key.pem"; }
  fs::path governance_xml() const { return root / "enclaves" / "governance.xml"; }
  fs::path governance_p7s() const { return root / "enclaves" / "governance.p7s"; }
  fs::path enclave(const std::string& name) const { return root / "enclaves" / name; }
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path.string() + "': " + std::strerror(errno));
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Written whole or not at all (a temporary file renamed over the old one), with 'mode'.
void WriteFile(const fs::path& path, const std::string& text, mode_t mode) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError("cannot write '" + tmp.string() + "': " + std::strerror(errno));
    out << text;
    if (!out.flush()) throw InputError("cannot write '" + tmp.string() + "': " + std::strerror(errno));
  }
  if (::chmod(tmp.c_str(), mode) != 0) throw InputError("cannot chmod '" + tmp.string() + "': " + std::strerror(errno));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError("cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
}

void MakeDir(const fs::path& dir, mode_t mode) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("cannot create directory '" + dir.string() + "': " + ec.message());
  ::chmod(dir.c_str(), mode);
}

std::string BioText(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

KeyPtr NewKey() {
  KeyPtr key(EVP_EC_gen("P-256"));
  if (!key) Fail("cannot generate an ECDSA P-256 key");
  return key;
}

std::string KeyPem(EVP_PKEY* key) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr)) Fail("cannot write a key");
  return BioText(bio.get());
}

std::string CertPem(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (!PEM_write_bio_X509(bio.get(), cert)) Fail("cannot write a certificate");
  return BioText(bio.get());
}

KeyPtr LoadKey(const fs::path& path) {
  KeyPtr key = dds::ssl::ReadKeyPem(ReadFile(path));
  if (!key) Fail("cannot read the private key '" + path.string() + "'");
  return key;
}

CertPtr LoadCert(const fs::path& path) {
  CertPtr cert = dds::ssl::ReadCertPem(ReadFile(path));
  if (!cert) Fail("cannot read the certificate '" + path.string() + "'");
  return cert;
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext || !X509_add_ext(cert, ext, -1)) Fail(std::string("cannot add the certificate extension ") + value);
  X509_EXTENSION_free(ext);
}

// Subject O=team, CN=name: openssl order; its RFC 2253 form (what the permissions name) is "CN=name,O=team".
X509_NAME* NewName(const std::string& team, const std::string& common_name) {
  X509_NAME* name = X509_NAME_new();
  const auto add = [&](const char* field, const std::string& value) {
    if (!X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(value.c_str()),
                                    -1, -1, 0)) {
      X509_NAME_free(name);
      Fail("cannot build the certificate subject " + common_name);
    }
  };
  add("O", team);
  add("CN", common_name);
  return name;
}

std::string Rfc2253(const X509_NAME* name) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253) < 0) Fail("cannot print a certificate subject");
  return BioText(bio.get());
}

// A certificate for 'key' named 'subject', signed by issuer_key (self-signed when issuer is null).
CertPtr IssueCert(EVP_PKEY* key, X509_NAME* subject, X509* issuer, EVP_PKEY* issuer_key, int days, bool is_ca) {
  CertPtr cert(X509_new());
  if (!cert) Fail("cannot allocate a certificate");
  X509_set_version(cert.get(), 2);  // v3
  unsigned char serial_bytes[16];
  if (RAND_bytes(serial_bytes, sizeof serial_bytes) != 1) Fail("cannot draw a serial number");
  serial_bytes[0] &= 0x7f;  // positive
  BIGNUM* serial = BN_bin2bn(serial_bytes, sizeof serial_bytes, nullptr);
  BN_to_ASN1_INTEGER(serial, X509_get_serialNumber(cert.get()));
  BN_free(serial);
  // Valid from an hour ago: a robot whose clock is a little behind still accepts the certificate.
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(days) * 86400);
  X509_set_subject_name(cert.get(), subject);
  X509_set_issuer_name(cert.get(), issuer ? X509_get_subject_name(issuer) : subject);
  X509_set_pubkey(cert.get(), key);
  X509* issuer_cert = issuer ? issuer : cert.get();
  if (is_ca) {
    AddExtension(cert.get(), issuer_cert, NID_basic_constraints, "critical,CA:TRUE");
    AddExtension(cert.get(), issuer_cert, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    AddExtension(cert.get(), issuer_cert, NID_basic_constraints, "critical,CA:FALSE");
    AddExtension(cert.get(), issuer_cert, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  AddExtension(cert.get(), issuer_cert, NID_subject_key_identifier, "hash");
  if (!X509_sign(cert.get(), issuer_key ? issuer_key : key, EVP_sha256())) Fail("cannot sign a certificate");
  return cert;
}

// Clear-signed S/MIME (multipart/signed, text): what `openssl smime -sign -text` writes and what the
// Access-Permissions plugin verifies against the permissions CA.
std::string SignSmime(const std::string& document, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  BioPtr in = dds::ssl::MemoryBio(document);
  Pkcs7Ptr p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) Fail("cannot sign a document");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags)) Fail("cannot write a signed document");
  return BioText(out.get());
}

std::string UtcStamp(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  return buffer;
}

std::string DomainsXml(const DomainRange& d, const char* indent) {
  std::ostringstream out;
  out << indent << "<domains><id_range><min>" << d.min << "</min><max>" << d.max << "</max></id_range></domains>\n";
  return out.str();
}

std::string TopicsXml(const std::vector<std::string>& topics, const char* indent) {
  std::ostringstream out;
  out << indent << "<topics>\n";
  for (const std::string& t : topics) out << indent << "  <topic>" << t << "</topic>\n";
  out << indent << "</topics>\n";
  return out.str();
}

// ROS 2's own topics, for an enclave that a ROS 2 node uses (rmw_fastrtps publishes its graph
// on ros_discovery_info; every node has rosout and parameter events).
const std::vector<std::string> kRos2GraphTopics = {"ros_discovery_info", "rt/rosout", "rt/parameter_events"};

const char* kXmlHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n";

}  // namespace

std::string GovernanceXml(const DomainRange& domains) {
  std::ostringstream out;
  out << kXmlHeader << "  <domain_access_rules>\n    <domain_rule>\n"
      << DomainsXml(domains, "      ")
      << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return out.str();
}

std::string PermissionsXml(const std::string& name, Role role, const std::string& subject, const DomainRange& domains,
                           const std::string& not_before_utc, const std::string& not_after_utc) {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
  if (role == Role::kRobot) {
    // Its own per-robot topics (CSI, pose, link windows, bearings, profiles, localization, markers),
    // of the other robots only their CSI of its own packets (its links) and their poses,
    // the shared status and requester token, and its own ROS stack's topics (rt/NAME/..., e.g. the
    // odometry its pose-provider reads), so a ROS 2 node on the robot can use the robot's enclave.
    publish = {"rt/wsr/" + name + "/*", "rt/" + name + "/*", dds::kStatusTopic, dds::kRequesterTokenTopic};
    subscribe = {"rt/wsr/" + name + "/*", "rt/" + name + "/*",       dds::LinkCsiTopic("*", name),
                 dds::PoseTopic("*"),     dds::kBearingRequestTopic, dds::kRequesterTokenTopic,
                 dds::kStatusTopic};
  } else {
    publish = {dds::kBearingRequestTopic};
    subscribe = {"rt/wsr/*"};
  }
  publish.insert(publish.end(), kRos2GraphTopics.begin(), kRos2GraphTopics.end());
  subscribe.insert(subscribe.end(), kRos2GraphTopics.begin(), kRos2GraphTopics.end());
  std::ostringstream out;
  out << kXmlHeader << "  <permissions>\n    <grant name=\"" << name << "\">\n"
      << "      <subject_name>" << subject << "</subject_name>\n"
      << "      <validity><not_before>" << not_before_utc << "</not_before><not_after>" << not_after_utc
      << "</not_after></validity>\n"
      << "      <allow_rule>\n"
      << DomainsXml(domains, "        ") << "        <publish>\n"
      << TopicsXml(publish, "          ") << "        </publish>\n        <subscribe>\n"
      << TopicsXml(subscribe, "          ") << "        </subscribe>\n      </allow_rule>\n"
      << "      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return out.str();
}

void InitKeystore(const std::string& dir, const InitOptions& options) {
  if (!IsValidRobotName(options.team)) {
    throw InputError("team name '" + options.team + "': must be [A-Za-z][A-Za-z0-9_]*");
  }
  if (options.domains.min < 0 || options.domains.max < options.domains.min) {
    throw InputError("domain range " + std::to_string(options.domains.min) + "-" + std::to_string(options.domains.max) +
                     " is empty or negative");
  }
  const Paths p{dir};
  if (fs::exists(p.identity_ca_key()) || fs::exists(p.permissions_ca_key())) {
    throw InputError("'" + dir + "' already holds a keystore (" + p.identity_ca_key().string() +
                     "); a CA is never overwritten");
  }
  MakeDir(p.root / "public", 0755);
  MakeDir(p.root / "private", 0700);
  MakeDir(p.root / "enclaves", 0755);
  for (const auto& [kind, cert_path, key_path] :
       {std::tuple{"identity", p.identity_ca_cert(), p.identity_ca_key()},
        std::tuple{"permissions", p.permissions_ca_cert(), p.permissions_ca_key()}}) {
    KeyPtr key = NewKey();
    X509_NAME* subject = NewName(options.team, options.team + " " + kind + " CA");
    CertPtr cert = IssueCert(key.get(), subject, nullptr, nullptr, options.days, true);
    X509_NAME_free(subject);
    WriteFile(key_path, KeyPem(key.get()), 0600);
    WriteFile(cert_path, CertPem(cert.get()), 0644);
  }
  const std::string governance = GovernanceXml(options.domains);
  WriteFile(p.governance_xml(), governance, 0644);
  KeyPtr ca_key = LoadKey(p.permissions_ca_key());
  CertPtr ca_cert = LoadCert(p.permissions_ca_cert());
  WriteFile(p.governance_p7s(), SignSmime(governance, ca_cert.get(), ca_key.get()), 0644);
  // The domain range every later member's permissions use.
  WriteFile(p.root / "enclaves" / "domains",
            std::to_string(options.domains.min) + "-" + std::to_string(options.domains.max) + "\n", 0644);
}

std::string AddMember(const std::string& dir, const std::string& name, const MemberOptions& options) {
  if (!IsValidRobotName(name)) throw InputError("member name '" + name + "': must be [A-Za-z][A-Za-z0-9_]*");
  const Paths p{dir};
  if (!fs::exists(p.identity_ca_key())) {
    throw InputError("'" + dir + "' is not a keystore (no " + p.identity_ca_key().string() +
                     "; `wsr security init` makes one)");
  }
  DomainRange domains;
  if (std::sscanf(ReadFile(p.root / "enclaves" / "domains").c_str(), "%d-%d", &domains.min, &domains.max) != 2) {
    throw InputError("'" + (p.root / "enclaves" / "domains").string() + "': not a domain range MIN-MAX");
  }
  CertPtr identity_ca = LoadCert(p.identity_ca_cert());
  KeyPtr identity_ca_key = LoadKey(p.identity_ca_key());
  CertPtr permissions_ca = LoadCert(p.permissions_ca_cert());
  KeyPtr permissions_ca_key = LoadKey(p.permissions_ca_key());
  // The team is the CA's O=.
  X509_NAME* ca_name = X509_get_subject_name(identity_ca.get());
  const int o_index = X509_NAME_get_index_by_NID(ca_name, NID_organizationName, -1);
  if (o_index < 0) throw InputError("'" + p.identity_ca_cert().string() + "' has no O= (team) in its subject");
  const ASN1_STRING* o_value = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(ca_name, o_index));
  const std::string team(reinterpret_cast<const char*>(ASN1_STRING_get0_data(o_value)),
                         static_cast<std::size_t>(ASN1_STRING_length(o_value)));

  const fs::path enclave = p.enclave(name);
  MakeDir(enclave, 0755);
  KeyPtr key = NewKey();
  X509_NAME* subject = NewName(team, name);
  CertPtr cert = IssueCert(key.get(), subject, identity_ca.get(), identity_ca_key.get(), options.days, false);
  const std::string subject_text = Rfc2253(subject);
  X509_NAME_free(subject);
  const std::time_t now = std::time(nullptr);
  const std::string permissions = PermissionsXml(name, options.role, subject_text, domains, UtcStamp(now - 3600),
                                                 UtcStamp(now + static_cast<std::time_t>(options.days) * 86400));
  const dds::EnclaveFiles f = dds::EnclaveFilesIn(enclave.string());
  // The key first, readable by its owner only (a service's user: chown it, docs/security.md).
  WriteFile(f.private_key, KeyPem(key.get()), 0600);
  WriteFile(f.certificate, CertPem(cert.get()), 0644);
  WriteFile(f.identity_ca, CertPem(identity_ca.get()), 0644);
  WriteFile(f.permissions_ca, CertPem(permissions_ca.get()), 0644);
  WriteFile(f.governance, ReadFile(p.governance_p7s()), 0644);
  WriteFile(enclave / "permissions.xml", permissions, 0644);
  WriteFile(f.permissions, SignSmime(permissions, permissions_ca.get(), permissions_ca_key.get()), 0644);
  // What a participant will check, checked now.
  const std::string problem = dds::CheckEnclave(enclave.string());
  if (!problem.empty()) throw InputError("the enclave just issued does not check: " + problem);
  return enclave.string();
}

}  // namespace wsr::cli::security
