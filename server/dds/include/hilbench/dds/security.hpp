#pragma once
// DDS Security for a DdsParticipant (docs/dds-security.md): the builtin plugins of Fast DDS 2.9
// (Debian's libfastrtps is built with them: it links libssl / libcrypto), selected with
// DomainParticipantQos properties:
//   dds.sec.auth.plugin   = builtin.PKI-DH          (authentication: X.509 identities of one CA)
//   dds.sec.access.plugin = builtin.Access-Permissions (governance + per-identity permissions)
//   dds.sec.crypto.plugin = builtin.AES-GCM-GMAC    (encryption / signing as governance says)
// and the file properties (values "file://" + absolute path)
//   dds.sec.auth.builtin.PKI-DH.identity_ca, .identity_certificate, .private_key
//   dds.sec.access.builtin.Access-Permissions.permissions_ca, .governance, .permissions
// Security off (the default) adds no property: the participant is exactly as before.
#include <string>
#include <utility>
#include <vector>

namespace hilbench::dds {

struct DdsSecurityOptions {
  bool enabled = false;
  // Paths of PEM / S/MIME files; relative ones are taken against the working directory.
  std::string identity_ca;           ///< X.509 certificate of the identity CA
  std::string identity_certificate;  ///< this participant's certificate, signed by identity_ca
  std::string private_key;           ///< its private key (unencrypted PEM)
  std::string permissions_ca;        ///< certificate of the CA that signed the two documents
  std::string governance;            ///< signed governance document (S/MIME)
  std::string permissions;           ///< signed permissions document of this identity (S/MIME)
};

/// What a DdsParticipant is made with besides domain, profiles file and profile.
struct DdsParticipantOptions {
  DdsSecurityOptions security;
};

/// The participant properties the options stand for, in order (empty when security is off).
/// Throws std::runtime_error naming the option and the file when security is on and a file is
/// not given, does not exist or cannot be read.
std::vector<std::pair<std::string, std::string>> security_properties(
    const DdsSecurityOptions& options);

}  // namespace hilbench::dds
