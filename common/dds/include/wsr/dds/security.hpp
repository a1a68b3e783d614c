#pragma once
// DDS Security for a participant (docs/security.md): the builtin PKI-DH authentication,
// Access-Permissions access control and AES-GCM-GMAC cryptography of Fast DDS, configured from one
// enclave directory (the layout `wsr security add` writes, the same as ROS 2's sros2 enclaves).

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace wsr::dds {

// The six files of an enclave directory.
struct EnclaveFiles {
  std::string identity_ca;     // identity_ca.cert.pem: the CA that signed every member's certificate
  std::string certificate;     // cert.pem: this member's identity
  std::string private_key;     // key.pem
  std::string permissions_ca;  // permissions_ca.cert.pem: the CA that signed the two documents below
  std::string governance;      // governance.p7s: the domain's rules (S/MIME signed XML)
  std::string permissions;     // permissions.p7s: what this member may publish and subscribe
};
EnclaveFiles EnclaveFilesIn(const std::string& enclave_dir);

// "" when every file of the enclave exists and is readable, else the first that is not (one line
// naming it).
std::string MissingEnclaveFile(const std::string& enclave_dir);

// Checks an enclave as Fast DDS will, so that a bad one is a named config error rather than its bare
// "initialization error": the six files readable, the key the certificate's, the certificate signed by
// the identity CA and valid now, governance and permissions signed by the permissions CA. "" when good,
// else one line saying what is wrong and naming the file.
std::string CheckEnclave(const std::string& enclave_dir);

// Adds the security plugins' properties for 'enclave_dir' to 'qos'.
void ApplySecurity(const std::string& enclave_dir, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace wsr::dds
