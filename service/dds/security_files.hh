// SecurityFiles: the DDS-Security files of one participant (the
// [dds.security] table of a --dds-config file, docs/dds.md), and their
// check before Fast DDS sees them. Fast DDS's built-in plugins (PKI-DH,
// Access-Permissions, AES-GCM-GMAC) answer a bad file with a null
// participant and a log line; check_security_files says which file is wrong
// and how, so a program exits 78 naming it, and never falls back to an
// insecure participant.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace granflow::dds {

/// Absolute paths; all empty = no security (the default).
struct SecurityFiles {
  std::string identity_ca;           ///< PEM certificate of the identity CA
  std::string identity_certificate;  ///< PEM certificate of this participant, signed by identity_ca
  std::string private_key;           ///< PEM private key of identity_certificate (unencrypted)
  std::string permissions_ca;        ///< PEM certificate of the CA that signs governance and permissions
  std::string governance;            ///< S/MIME (signed by permissions_ca): the domain's rules
  std::string permissions;           ///< S/MIME (signed by permissions_ca): what this participant may do

  bool enabled() const { return !identity_ca.empty(); }
};

/// The [dds.security] keys, in the order of the struct.
const std::vector<std::string>& security_file_keys();
/// The member of `files` named by `key` (one of security_file_keys()).
std::string& security_file(SecurityFiles& files, const std::string& key);

/// Checks every file with OpenSSL: readable; certificates PEM, within their
/// validity and (the participant's) verified by the identity CA; the private
/// key matching the certificate; governance and permissions S/MIME signed by
/// the permissions CA; the permissions granting the certificate's subject,
/// within the grant's validity. Throws ConfigError "dds.security.<key>
/// '<path>': <what is wrong>" at the first problem.
void check_security_files(const SecurityFiles& files);

/// The Fast DDS participant properties that enable the built-in plugins with `files`.
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files);

}  // namespace granflow::dds
