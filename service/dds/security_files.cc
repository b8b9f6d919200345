#include "dds/security_files.hh"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "model/errors.hh"

namespace granflow::dds {

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

/// A file of the [dds.security] table, for messages: "dds.security.<key> '<path>'".
struct File {
  const char* key;
  const std::string& path;
  [[noreturn]] void fail(const std::string& problem) const {
    throw ConfigError(fmt::format("dds.security.{} '{}': {}", key, path, problem));
  }
};

/// OpenSSL's queued errors, as one line (and the queue emptied).
std::string openssl_errors() {
  std::string out;
  while (const unsigned long code = ERR_get_error()) {
    char text[256];
    ERR_error_string_n(code, text, sizeof text);
    out += (out.empty() ? "" : "; ") + std::string(text);
  }
  return out.empty() ? "no detail from OpenSSL" : out;
}

/// The whole file, or a ConfigError saying why it cannot be read.
std::string read_all(const File& file) {
  if (file.path.empty()) file.fail("missing (empty path)");
  if (std::filesystem::is_directory(file.path)) file.fail("cannot read it (Is a directory)");
  std::ifstream in(file.path, std::ios::binary);
  if (!in) file.fail(fmt::format("cannot read it ({})", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) file.fail(fmt::format("cannot read it ({})", std::strerror(errno)));
  return text.str();
}

Bio memory_bio(const std::string& text) { return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size()))); }

std::string asn1_time(const ASN1_TIME* time) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), time);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

/// A PEM certificate that is valid now.
Cert load_certificate(const File& file) {
  const std::string text = read_all(file);
  ERR_clear_error();
  Cert cert(PEM_read_bio_X509(memory_bio(text).get(), nullptr, nullptr, nullptr));
  if (!cert) file.fail(fmt::format("not a readable PEM X.509 certificate (damaged or tampered?): {}", openssl_errors()));
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) > 0)
    file.fail(fmt::format("certificate not valid before {}", asn1_time(X509_get0_notBefore(cert.get()))));
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) < 0)
    file.fail(fmt::format("certificate expired on {}", asn1_time(X509_get0_notAfter(cert.get()))));
  return cert;
}

Store store_of(const Cert& ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  return store;
}

/// `cert` is signed by `ca` (the only trusted certificate).
void verify_against(const File& file, const Cert& cert, const Cert& ca, const File& ca_file) {
  const Store store = store_of(ca);
  StoreContext context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(context.get()) != 1)
    file.fail(fmt::format("certificate does not verify against the identity CA '{}': {}", ca_file.path,
                          X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get()))));
}

/// The text of an S/MIME document signed by `ca`.
std::string verified_document(const File& file, const Cert& ca, const File& ca_file) {
  const std::string text = read_all(file);
  ERR_clear_error();
  BIO* content = nullptr;
  Pkcs7 signature(SMIME_read_PKCS7(memory_bio(text).get(), &content));
  const Bio content_owner(content);
  if (!signature)
    file.fail(fmt::format("not an S/MIME signed document (an unsigned XML file? sign it with the permissions CA, "
                          "deploy/pki/make-pki.sh): {}", openssl_errors()));
  const Store store = store_of(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(signature.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    file.fail(fmt::format("signature does not verify against the permissions CA '{}' (tampered, or signed by "
                          "another CA): {}", ca_file.path, openssl_errors()));
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return s.substr(begin, s.find_last_not_of(" \t\r\n") - begin + 1);
}

/// "CN=a, O=b" as a sorted list of "CN=a", "O=b" (attribute types upper case):
/// RFC 2253 names compared regardless of spacing and order.
std::vector<std::string> name_parts(const std::string& name) {
  std::vector<std::string> parts;
  std::string part;
  for (size_t i = 0; i <= name.size(); ++i) {
    if (i == name.size() || (name[i] == ',' && (i == 0 || name[i - 1] != '\\'))) {
      std::string p = trim(part);
      const auto eq = p.find('=');
      if (eq != std::string::npos) {
        std::string type = trim(p.substr(0, eq));
        std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::toupper(c); });
        p = type + "=" + trim(p.substr(eq + 1));
      }
      if (!p.empty()) parts.push_back(p);
      part.clear();
    } else {
      part += name[i];
    }
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::string subject_rfc2253(const Cert& cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert.get()), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

/// The text between <tag> and </tag> in `xml` from `from`; npos-safe.
std::string element(const std::string& xml, const std::string& tag, size_t from, size_t to) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const auto begin = xml.find(open, from);
  if (begin == std::string::npos || begin >= to) return "";
  const auto end = xml.find(close, begin);
  if (end == std::string::npos || end > to) return "";
  return trim(xml.substr(begin + open.size(), end - begin - open.size()));
}

/// A permissions document's time, 2026-12-17T07:43:29 (UTC), as a time_t; nullopt if it is not one.
std::optional<std::time_t> grant_time(const std::string& text) {
  std::tm utc{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &utc);
  if (!end) return std::nullopt;
  return timegm(&utc);
}

/// The permissions document grants `subject` something, and that grant is valid now.
void check_grant(const File& file, const std::string& permissions, const std::string& subject) {
  const auto wanted = name_parts(subject);
  std::vector<std::string> named;
  for (size_t at = permissions.find("<grant"); at != std::string::npos; at = permissions.find("<grant", at + 1)) {
    const auto end = std::min(permissions.find("</grant>", at), permissions.size());
    const std::string name = element(permissions, "subject_name", at, end);
    named.push_back(name);
    if (name_parts(name) != wanted) continue;
    const std::time_t now = std::time(nullptr);
    const std::string not_before = element(permissions, "not_before", at, end);
    const std::string not_after = element(permissions, "not_after", at, end);
    if (const auto t = grant_time(not_before); t && now < *t)
      file.fail(fmt::format("the grant for '{}' is not valid before {}", subject, not_before));
    if (const auto t = grant_time(not_after); t && now > *t)
      file.fail(fmt::format("the grant for '{}' expired on {}", subject, not_after));
    return;
  }
  std::string list;
  for (const auto& n : named) list += (list.empty() ? "" : "; ") + n;
  file.fail(fmt::format("grants nothing to the identity certificate's subject '{}' (a mismatched permissions file? "
                        "it names: {})", subject, list.empty() ? "nobody" : list));
}

}  // namespace

const std::vector<std::string>& security_file_keys() {
  static const std::vector<std::string> keys{"identity_ca",    "identity_certificate", "private_key",
                                             "permissions_ca", "governance",           "permissions"};
  return keys;
}

std::string& security_file(SecurityFiles& files, const std::string& key) {
  if (key == "identity_ca") return files.identity_ca;
  if (key == "identity_certificate") return files.identity_certificate;
  if (key == "private_key") return files.private_key;
  if (key == "permissions_ca") return files.permissions_ca;
  if (key == "governance") return files.governance;
  if (key == "permissions") return files.permissions;
  throw std::logic_error("not a [dds.security] key: " + key);
}

void check_security_files(const SecurityFiles& files) {
  const File identity_ca{"identity_ca", files.identity_ca}, certificate{"identity_certificate", files.identity_certificate},
      private_key{"private_key", files.private_key}, permissions_ca{"permissions_ca", files.permissions_ca},
      governance{"governance", files.governance}, permissions{"permissions", files.permissions};

  const Cert ca = load_certificate(identity_ca);
  const Cert cert = load_certificate(certificate);
  verify_against(certificate, cert, ca, identity_ca);

  const std::string key_text = read_all(private_key);
  ERR_clear_error();
  const Key key(PEM_read_bio_PrivateKey(memory_bio(key_text).get(), nullptr, nullptr, const_cast<char*>("")));
  if (!key) private_key.fail(fmt::format("not an unencrypted PEM private key: {}", openssl_errors()));
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    private_key.fail(fmt::format("does not match the identity certificate '{}'", files.identity_certificate));

  const Cert signer = load_certificate(permissions_ca);
  verified_document(governance, signer, permissions_ca);
  check_grant(permissions, verified_document(permissions, signer, permissions_ca), subject_rfc2253(cert));
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  const auto uri = [](const std::string& path) { return "file://" + path; };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uri(files.identity_ca)},
      {auth + "identity_certificate", uri(files.identity_certificate)},
      {auth + "private_key", uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri(files.permissions_ca)},
      {access + "governance", uri(files.governance)},
      {access + "permissions", uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace granflow::dds
