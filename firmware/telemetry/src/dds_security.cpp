#include "bimanual/firmware/telemetry/dds_security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace bimanual::firmware {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  ERR_clear_error();
  throw std::runtime_error("DDS Security: " + file + ": " + what);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot read it (") + std::strerror(errno) + ")");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Bio memoryBio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

X509Ptr loadCertificate(const std::string& path) {
  const std::string text = readFile(path);
  X509Ptr c(PEM_read_bio_X509(memoryBio(text).get(), nullptr, nullptr, nullptr));
  if (!c) fail(path, "not a PEM certificate");
  return c;
}

// What was written into a memory BIO.
std::string textOf(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string timeText(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  return textOf(b.get());
}

std::string subjectOf(X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  return textOf(b.get());
}

void checkValidNow(X509* c, const std::string& path, std::time_t now) {
  if (X509_cmp_time(X509_get0_notBefore(c), &now) > 0) {
    fail(path, "the certificate is not valid before " + timeText(X509_get0_notBefore(c)));
  }
  if (X509_cmp_time(X509_get0_notAfter(c), &now) < 0) {
    fail(path, "the certificate expired on " + timeText(X509_get0_notAfter(c)));
  }
}

StorePtr storeOf(X509* ca) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

// Validity is checked on its own (with a date in the message); here only the issuer.
void checkIssuedBy(X509* c, X509* ca, const std::string& path, const std::string& ca_path) {
  const StorePtr store = storeOf(ca);
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), c, nullptr);
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_NO_CHECK_TIME);
  if (X509_verify_cert(ctx.get()) != 1) {
    fail(path, std::string("not issued by the identity CA ") + ca_path + " (" +
                   X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
}

void checkPrivateKey(X509* c, const std::string& key_path, const std::string& cert_path) {
  const std::string text = readFile(key_path);
  KeyPtr key(PEM_read_bio_PrivateKey(memoryBio(text).get(), nullptr, nullptr, nullptr));
  if (!key) fail(key_path, "not a PEM private key (or one protected by a password)");
  if (X509_check_private_key(c, key.get()) != 1) {
    fail(key_path, "this private key does not belong to the certificate " + cert_path);
  }
}

// An S/MIME document signed by the permissions CA: returns its content (the XML).
std::string verifiedDocument(const std::string& path, X509* permissions_ca,
                             const std::string& ca_path) {
  const std::string text = readFile(path);
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(memoryBio(text).get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(path, "not an S/MIME signed document (make it with toolchain/security.sh)");
  const StorePtr store = storeOf(permissions_ca);
  Bio out(BIO_new(BIO_s_mem()));
  // No time check on the signer here: the documents carry their own validity.
  X509_STORE_set_flags(store.get(), X509_V_FLAG_NO_CHECK_TIME);
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "its signature does not verify against the permissions CA " + ca_path +
                   " (the document was changed after signing, or another CA signed it)");
  }
  return textOf(out.get());
}

std::string between(const std::string& s, const std::string& open, const std::string& close,
                    std::size_t from, std::size_t* end = nullptr) {
  const std::size_t a = s.find(open, from);
  if (a == std::string::npos) return {};
  const std::size_t b = s.find(close, a + open.size());
  if (b == std::string::npos) return {};
  if (end != nullptr) *end = b + close.size();
  return s.substr(a + open.size(), b - a - open.size());
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// xs:dateTime without zone, as the documents use: "2026-12-18T18:41:53" (UTC).
std::time_t parseDateTime(const std::string& text, const std::string& path) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) fail(path, "a grant's validity '" + text + "' is not YYYY-MM-DDThh:mm:ss");
  return timegm(&tm);
}

void checkGrant(const std::string& xml, const std::string& subject, const std::string& path,
                std::time_t now) {
  std::vector<std::string> named;
  std::size_t at = 0;
  for (;;) {
    std::size_t end = 0;
    const std::string grant = between(xml, "<grant", "</grant>", at, &end);
    if (grant.empty()) break;
    at = end;
    const std::string name = trimmed(between(grant, "<subject_name>", "</subject_name>", 0));
    named.push_back(name);
    if (name != subject) continue;
    const std::string from = trimmed(between(grant, "<not_before>", "</not_before>", 0));
    const std::string to = trimmed(between(grant, "<not_after>", "</not_after>", 0));
    if (now < parseDateTime(from, path) || now > parseDateTime(to, path)) {
      fail(path,
           "the grant for " + subject + " is valid from " + from + " to " + to + " (UTC), not now");
    }
    return;
  }
  std::string list;
  for (const std::string& n : named) list += (list.empty() ? "" : "; ") + n;
  fail(path, "grants nothing to this identity's subject " + subject +
                 (list.empty() ? std::string(" (it has no grant)") : " (it names " + list + ")"));
}

}  // namespace

SecurityFiles securityFiles(const DdsSecurity& s) {
  const std::string d = s.directory + "/";
  const std::string id = d + s.identity + "/";
  return SecurityFiles{d + "identity_ca.pem",    id + "identity.pem",  id + "identity_key.pem",
                       d + "permissions_ca.pem", d + "governance.p7s", id + "permissions.p7s"};
}

SecurityIdentity checkSecurity(const DdsSecurity& security, std::int64_t now_s) {
  if (security.identity.empty()) {
    throw std::runtime_error("DDS Security: " + security.directory + ": no identity named");
  }
  const SecurityFiles f = securityFiles(security);
  const auto now = static_cast<std::time_t>(now_s);
  const X509Ptr identity_ca = loadCertificate(f.identity_ca);
  checkValidNow(identity_ca.get(), f.identity_ca, now);
  const X509Ptr cert = loadCertificate(f.certificate);
  checkValidNow(cert.get(), f.certificate, now);
  checkIssuedBy(cert.get(), identity_ca.get(), f.certificate, f.identity_ca);
  checkPrivateKey(cert.get(), f.private_key, f.certificate);
  const X509Ptr permissions_ca = loadCertificate(f.permissions_ca);
  checkValidNow(permissions_ca.get(), f.permissions_ca, now);
  const std::string governance =
      verifiedDocument(f.governance, permissions_ca.get(), f.permissions_ca);
  if (governance.find("<domain_access_rules>") == std::string::npos) {
    fail(f.governance, "not a governance document (no <domain_access_rules>)");
  }
  const std::string permissions =
      verifiedDocument(f.permissions, permissions_ca.get(), f.permissions_ca);
  const std::string subject = subjectOf(cert.get());
  checkGrant(permissions, subject, f.permissions, now);
  return SecurityIdentity{subject, timeText(X509_get0_notAfter(cert.get()))};
}

void setSecurityQos(dds_qos_t* qos, const SecurityFiles& f) {
  const auto file = [](const std::string& p) { return "file:" + p; };
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", "dds_security_auth"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.auth.identity_ca", file(f.identity_ca)},
      {"dds.sec.auth.identity_certificate", file(f.certificate)},
      {"dds.sec.auth.private_key", file(f.private_key)},
      {"dds.sec.access.library.path", "dds_security_ac"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.access.permissions_ca", file(f.permissions_ca)},
      {"dds.sec.access.governance", file(f.governance)},
      {"dds.sec.access.permissions", file(f.permissions)},
      {"dds.sec.crypto.library.path", "dds_security_crypto"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
  for (const auto& [name, value] : props) dds_qset_prop(qos, name, value.c_str());
}

}  // namespace bimanual::firmware
