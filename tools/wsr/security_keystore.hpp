#pragma once
// A DDS Security keystore for one team (docs/security.md): an identity CA that signs every member's
// certificate, a permissions CA that signs the governance and each member's permissions, and one
// enclave directory per member in the layout ROS 2's sros2 uses, so a ROS 2 node can use an operator
// enclave as it is (ROS_SECURITY_KEYSTORE=DIR, ROS_SECURITY_ENCLAVE=/NAME).
//
//   DIR/public/{identity_ca,permissions_ca}.cert.pem   DIR/private/{identity_ca,permissions_ca}.key.pem
//   DIR/enclaves/governance.{xml,p7s}
//   DIR/enclaves/NAME/{cert,key,identity_ca.cert,permissions_ca.cert}.pem, governance.p7s, permissions.{xml,p7s}
//
// Keys are ECDSA P-256 and every signature ECDSA-SHA256 (what Fast DDS 2.9's builtin plugins accept).

#include <string>

#include "wsr/dds/security.hpp"

namespace wsr::cli::security {

// What a member may do. A robot publishes only its own per-robot topics (and the shared status and
// requester-token topics); an operator (a person's tool, `wsr request`, a ROS 2 node) may request
// bearings and read everything.
enum class Role { kRobot, kOperator };

struct DomainRange {
  int min = 0;
  int max = 0;
};

// The governance document (unsigned XML): unauthenticated participants are refused, discovery,
// liveliness and every topic's data and metadata encrypted, read and write access controlled.
std::string GovernanceXml(const DomainRange& domains);

// The permissions document (unsigned XML) of one member. 'subject' is the certificate's subject in
// RFC 2253 order ("CN=rx,O=wsr"); validity in UTC as "YYYY-MM-DDThh:mm:ss".
std::string PermissionsXml(const std::string& name, Role role, const std::string& subject, const DomainRange& domains,
                           const std::string& not_before_utc, const std::string& not_after_utc);

struct InitOptions {
  std::string team = "wsr";  // the O= of every certificate
  DomainRange domains{0, 101};
  int days = 3650;  // CA validity
};
// Creates the two CAs and the signed governance in 'dir' (created if missing). Throws InputError when
// 'dir' already holds a keystore (never overwrites a CA) or anything cannot be written.
void InitKeystore(const std::string& dir, const InitOptions& options);

struct MemberOptions {
  Role role = Role::kRobot;
  int days = 365;  // certificate and permissions validity
};
// Issues (or, when it exists, re-issues with a new key: key rotation) the enclave of member 'name':
// a key, a certificate from the identity CA, its signed permissions, copies of both CA certificates
// and of the signed governance. Returns the enclave directory. Throws InputError naming what failed.
std::string AddMember(const std::string& dir, const std::string& name, const MemberOptions& options);

}  // namespace wsr::cli::security
