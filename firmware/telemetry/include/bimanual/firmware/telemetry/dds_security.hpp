// DDS Security (OMG DDS Security 1.1, Cyclone DDS's auth, access-control and crypto plugins) for
// one participant: which files it uses and the checks that name a bad one before Cyclone's plugins
// refuse it with a bare code. docs/security.md has the roles, the threat model and the files.
//
// Init-time code: everything here reads files and throws std::runtime_error with a message that
// names the file and what is wrong with it.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace bimanual::firmware {

// A site's folder as toolchain/security.sh makes it (identity_ca.pem, permissions_ca.pem,
// governance.p7s, and one subfolder per identity), and the identity this process takes.
struct DdsSecurity {
  std::string directory;  // empty: unsecured (the loopback default for laptops and tests)
  std::string identity;   // the subfolder: controller, station, observer, or a site's own name
  bool enabled() const noexcept { return !directory.empty(); }
};

// The six files of one identity, as paths.
struct SecurityFiles {
  std::string identity_ca, certificate, private_key;    // authentication
  std::string permissions_ca, governance, permissions;  // access control
};
SecurityFiles securityFiles(const DdsSecurity& security);

// What checkSecurity found, for the start-up log.
struct SecurityIdentity {
  std::string subject;    // the certificate's subject, RFC 2253 (CN=station,O=site,C=DE)
  std::string not_after;  // the certificate's end of validity, as openssl prints it
};

// Checks, at time now_s (seconds since the epoch), what the plugins check: every file readable and
// well formed; the certificate issued by the identity CA and valid now; the private key the
// certificate's; governance and permissions signed by the permissions CA (not tampered); the
// permissions granting this certificate's subject, valid now. Throws naming the file.
SecurityIdentity checkSecurity(const DdsSecurity& security, std::int64_t now_s);

// Puts the plugins and the files on a participant's QoS (dds.sec.* properties, which win over any
// XML configuration, so a secured participant cannot fall back to an unsecured one).
void setSecurityQos(dds_qos_t* qos, const SecurityFiles& files);

}  // namespace bimanual::firmware
