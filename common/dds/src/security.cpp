#include "wsr/dds/security.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include <openssl/err.h>
#include <openssl/pem.h>

#include "wsr/dds/openssl.hpp"

namespace wsr::dds {
namespace ssl {

std::string LastError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "no reason given by OpenSSL";
  char buffer[256];
  ERR_error_string_n(code, buffer, sizeof buffer);
  return buffer;
}

BioPtr MemoryBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

CertPtr ReadCertPem(const std::string& pem) {
  return CertPtr(PEM_read_bio_X509(MemoryBio(pem).get(), nullptr, nullptr, nullptr));
}

KeyPtr ReadKeyPem(const std::string& pem) {
  return KeyPtr(PEM_read_bio_PrivateKey(MemoryBio(pem).get(), nullptr, nullptr, nullptr));
}

}  // namespace ssl

namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace

EnclaveFiles EnclaveFilesIn(const std::string& enclave_dir) {
  const std::string d = enclave_dir.empty() || enclave_dir.back() == '/' ? enclave_dir : enclave_dir + "/";
  return {d + "identity_ca.cert.pem",    d + "cert.pem",       d + "key.pem",
          d + "permissions_ca.cert.pem", d + "governance.p7s", d + "permissions.p7s"};
}

std::string MissingEnclaveFile(const std::string& enclave_dir) {
  const EnclaveFiles f = EnclaveFilesIn(enclave_dir);
  for (const std::string* path :
       {&f.identity_ca, &f.certificate, &f.private_key, &f.permissions_ca, &f.governance, &f.permissions}) {
    std::ifstream probe(*path);
    if (!probe) return "security enclave file '" + *path + "' cannot be read: " + std::strerror(errno);
  }
  return "";
}

void ApplySecurity(const std::string& enclave_dir, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const EnclaveFiles f = EnclaveFilesIn(enclave_dir);
  auto& p = qos.properties().properties();
  const auto add = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace wsr::dds

namespace wsr::dds {

std::string CheckEnclave(const std::string& enclave_dir) {
  const std::string missing = MissingEnclaveFile(enclave_dir);
  if (!missing.empty()) return missing;
  const EnclaveFiles f = EnclaveFilesIn(enclave_dir);
  using namespace ssl;
  const auto cert_of = [](const std::string& path) { return ReadCertPem(ReadAll(path)); };
  CertPtr identity_ca = cert_of(f.identity_ca);
  if (!identity_ca) return "'" + f.identity_ca + "' is not a PEM certificate: " + LastError();
  CertPtr cert = cert_of(f.certificate);
  if (!cert) return "'" + f.certificate + "' is not a PEM certificate: " + LastError();
  CertPtr permissions_ca = cert_of(f.permissions_ca);
  if (!permissions_ca) return "'" + f.permissions_ca + "' is not a PEM certificate: " + LastError();
  KeyPtr key = ReadKeyPem(ReadAll(f.private_key));
  if (!key) return "'" + f.private_key + "' is not an unencrypted PEM private key: " + LastError();
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    return "'" + f.private_key + "' is not the key of '" + f.certificate + "'";
  }
  StorePtr identity_store(X509_STORE_new());
  X509_STORE_add_cert(identity_store.get(), identity_ca.get());
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), identity_store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    return "'" + f.certificate + "' does not verify against '" + f.identity_ca +
           "': " + X509_verify_cert_error_string(error);
  }
  StorePtr permissions_store(X509_STORE_new());
  X509_STORE_add_cert(permissions_store.get(), permissions_ca.get());
  for (const std::string* doc : {&f.governance, &f.permissions}) {
    const std::string text = ReadAll(*doc);
    BIO* content = nullptr;
    Pkcs7Ptr p7(SMIME_read_PKCS7(MemoryBio(text).get(), &content));
    BioPtr content_owner(content);
    if (!p7) return "'" + *doc + "' is not an S/MIME signed document: " + LastError();
    // The same call as the Access-Permissions plugin's.
    if (PKCS7_verify(p7.get(), nullptr, permissions_store.get(), content, nullptr, PKCS7_TEXT) != 1) {
      return "'" + *doc + "' is not signed by '" + f.permissions_ca + "': " + LastError();
    }
  }
  return "";
}

}  // namespace wsr::dds
