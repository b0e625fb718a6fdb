#include "skein/security/pki.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <memory>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <tuple>

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace skein::security {

namespace fs = std::filesystem;

namespace {

// ---- OpenSSL handles -------------------------------------------------------------------------

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Name = std::unique_ptr<X509_NAME, Deleter<X509_NAME, X509_NAME_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Ext = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION, X509_EXTENSION_free>>;

// OpenSSL's queued errors as text (and the queue emptied).
std::string openssl_errors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out += out.empty() ? "" : "; ";
    out += buf;
  }
  return out.empty() ? "no OpenSSL error" : out;
}

[[noreturn]] void fail(const std::string& what) {
  throw SecurityError(what + " (" + openssl_errors() + ")");
}

template <class T>
T* must(T* p, const std::string& what) {
  if (p == nullptr) {
    fail(what);
  }
  return p;
}
void must(int rc, const std::string& what) {
  if (rc <= 0) {
    fail(what);
  }
}

std::string bio_text(BIO* b) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(b, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

// ---- names -----------------------------------------------------------------------------------

constexpr std::string_view kOrganization = "Skein";
constexpr std::string_view kCaName = "Skein swarm CA";
constexpr std::int64_t kClockSkewS = 3600;  // validity starts this long before now

// O first, CN last in the DER (X.500 order, most general first), so that RFC 2253, which prints
// the most specific first, says "CN=<name>,O=Skein". Every name is built here, so that the
// certificate, its permissions grant and the gate's identity check cannot disagree.
Name make_name(std::string_view common_name) {
  Name n(must(X509_NAME_new(), "X509_NAME_new"));
  const std::string o(kOrganization), cn(common_name);
  must(X509_NAME_add_entry_by_txt(n.get(), "O", MBSTRING_UTF8,
                                  reinterpret_cast<const unsigned char*>(o.c_str()), -1, -1, 0),
       "subject O");
  must(X509_NAME_add_entry_by_txt(n.get(), "CN", MBSTRING_UTF8,
                                  reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0),
       "subject CN");
  return n;
}

// As Fast DDS prints a certificate's subject for the permissions check (PKIDH.cpp,
// XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB).
std::string rfc2253(const X509_NAME* n) {
  Bio b(must(BIO_new(BIO_s_mem()), "BIO_new"));
  must(X509_NAME_print_ex(b.get(), n, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB), "print name");
  return bio_text(b.get());
}

PrefixBits prefix_bits(const X509_NAME* n) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  must(X509_NAME_digest(n, EVP_sha256(), md, &len), "SHA-256 of a subject name");
  // PKIDH.cpp adjust_participant_key: the first 47 bits of the digest, after one set bit.
  return {static_cast<std::uint8_t>(0x80U | (md[0] >> 1U)),
          static_cast<std::uint8_t>((md[0] << 7U) | (md[1] >> 1U)),
          static_cast<std::uint8_t>((md[1] << 7U) | (md[2] >> 1U)),
          static_cast<std::uint8_t>((md[2] << 7U) | (md[3] >> 1U)),
          static_cast<std::uint8_t>((md[3] << 7U) | (md[4] >> 1U)),
          static_cast<std::uint8_t>((md[4] << 7U) | (md[5] >> 1U))};
}

// ---- files -----------------------------------------------------------------------------------

void write_file(const fs::path& p, const std::string& content, bool secret) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, secret ? 0600 : 0644);
  if (fd < 0) {
    throw SecurityError(p.string() + ": cannot create: " + std::strerror(errno));
  }
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw SecurityError(p.string() + ": cannot write: " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw SecurityError(p.string() + ": cannot write: " + std::strerror(errno));
  }
}

std::string read_file(const fs::path& p, const std::string& what) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    throw SecurityError(p.string() + ": cannot read the " + what + ": " +
                        (fs::exists(p) ? "permission denied" : "no such file"));
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string pem_of_key(EVP_PKEY* k) {
  Bio b(must(BIO_new(BIO_s_mem()), "BIO_new"));
  must(PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr), "write key");
  return bio_text(b.get());
}

std::string pem_of_cert(X509* c) {
  Bio b(must(BIO_new(BIO_s_mem()), "BIO_new"));
  must(PEM_write_bio_X509(b.get(), c), "write certificate");
  return bio_text(b.get());
}

Cert load_cert(const fs::path& p, const std::string& what) {
  const std::string pem = read_file(p, what);
  Bio b(must(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), "BIO_new_mem_buf"));
  X509* c = PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr);
  if (c == nullptr) {
    ERR_clear_error();
    throw SecurityError(p.string() + ": the " + what + " is not a PEM certificate");
  }
  return Cert(c);
}

Key load_key(const fs::path& p) {
  const std::string pem = read_file(p, "private key");
  Bio b(must(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), "BIO_new_mem_buf"));
  EVP_PKEY* k = PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr);
  if (k == nullptr) {
    ERR_clear_error();
    throw SecurityError(p.string() + ": not a PEM private key (or one with a passphrase)");
  }
  return Key(k);
}

// ---- making ----------------------------------------------------------------------------------

Key new_key() {
  // ECDSA P-256: one of the two signature algorithms PKI-DH accepts (the other is RSA-2048).
  return Key(must(EVP_EC_gen("P-256"), "P-256 key generation"));
}

void add_ext(X509* c, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, c, nullptr, nullptr, 0);
  Ext e(must(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), std::string("extension ") + value));
  must(X509_add_ext(c, e.get(), -1), "X509_add_ext");
}

struct Validity {
  std::int64_t from_s = 0;  // offsets from now
  std::int64_t to_s = 0;
};

Cert make_cert(EVP_PKEY* key, const X509_NAME* subject, X509* issuer_cert, EVP_PKEY* issuer_key,
               const Validity& v, bool ca) {
  Cert c(must(X509_new(), "X509_new"));
  must(X509_set_version(c.get(), 2), "X509 version 3");
  unsigned char serial[16];
  must(RAND_bytes(serial, sizeof serial), "serial number");
  serial[0] &= 0x7FU;  // positive
  std::unique_ptr<BIGNUM, Deleter<BIGNUM, BN_free>> bn(
      must(BN_bin2bn(serial, sizeof serial, nullptr), "serial"));
  must(BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(c.get())) != nullptr ? 1 : 0, "serial");
  std::time_t now = std::time(nullptr);
  must(X509_time_adj_ex(X509_getm_notBefore(c.get()), 0, static_cast<long>(v.from_s), &now) !=
               nullptr
           ? 1
           : 0,
       "notBefore");
  must(X509_time_adj_ex(X509_getm_notAfter(c.get()), 0, static_cast<long>(v.to_s), &now) != nullptr
           ? 1
           : 0,
       "notAfter");
  must(X509_set_subject_name(c.get(), subject), "subject");
  must(X509_set_issuer_name(c.get(),
                            issuer_cert != nullptr ? X509_get_subject_name(issuer_cert) : subject),
       "issuer");
  must(X509_set_pubkey(c.get(), key), "public key");
  X509* issuer = issuer_cert != nullptr ? issuer_cert : c.get();
  add_ext(c.get(), issuer, NID_subject_key_identifier, "hash");
  add_ext(c.get(), issuer, NID_authority_key_identifier, "keyid:always");
  if (ca) {
    add_ext(c.get(), issuer, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature too: the CA also signs the governance and permissions documents (S/MIME).
    add_ext(c.get(), issuer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(c.get(), issuer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(c.get(), issuer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  must(X509_sign(c.get(), issuer_key, EVP_sha256()), "signing a certificate");
  return c;
}

// S/MIME, detached, text: what `openssl smime -sign -text` writes and Fast DDS reads
// (Permissions.cpp: SMIME_read_PKCS7, PKCS7_verify with PKCS7_TEXT).
std::string smime_sign(const std::string& doc, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  Bio in(must(BIO_new_mem_buf(doc.data(), static_cast<int>(doc.size())), "BIO_new_mem_buf"));
  Pkcs7 p7(must(PKCS7_sign(cert, key, nullptr, in.get(), flags), "S/MIME signing"));
  Bio again(must(BIO_new_mem_buf(doc.data(), static_cast<int>(doc.size())), "BIO_new_mem_buf"));
  Bio out(must(BIO_new(BIO_s_mem()), "BIO_new"));
  must(SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags), "S/MIME writing");
  return bio_text(out.get());
}

// "2026-12-23T22:45:00" (UTC; Fast DDS reads the grant's validity with mktime, as local time).
std::string xml_time(std::int64_t offset_s) {
  const std::time_t t = std::time(nullptr) + static_cast<std::time_t>(offset_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// The files of the manifest of dir (relative names), or nullopt when it has none.
std::optional<std::set<std::string>> manifest_of(const fs::path& dir) {
  std::ifstream in(dir / kManifest);
  if (!in) {
    return std::nullopt;
  }
  std::set<std::string> files;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (!line.empty()) {
      files.insert(line);
    }
  }
  return files;
}

// Refuses to replace dir unless it is empty, absent, or (with force) exactly a PKI of ours.
void check_replaceable(const fs::path& dir, bool force) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    return;
  }
  if (!fs::is_directory(dir, ec)) {
    throw SecurityError(dir.string() + ": exists and is not a directory");
  }
  if (fs::is_empty(dir, ec)) {
    return;
  }
  const auto manifest = manifest_of(dir);
  if (!force) {
    throw SecurityError(dir.string() + ": not empty" +
                        (manifest ? " (a Skein PKI: --force replaces it)"
                                  : " (and not a PKI skein pki init wrote: nothing replaced)"));
  }
  if (!manifest) {
    throw SecurityError(dir.string() + ": not a PKI skein pki init wrote (no " +
                        std::string(kManifest) + "): --force replaces only those");
  }
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory() || rel == kManifest) {
      continue;
    }
    if (manifest->count(rel) == 0) {
      throw SecurityError(dir.string() + ": has " + rel +
                          ", which skein pki init did not write: nothing replaced");
    }
  }
}

}  // namespace

// ---- names -----------------------------------------------------------------------------------

std::string agent_identity(std::uint32_t agent) { return "agent-" + std::to_string(agent); }

std::vector<std::string> swarm_identities(const std::vector<std::uint32_t>& agents) {
  std::vector<std::string> out{std::string(kRadar), std::string(kSupervisor),
                               std::string(kWatcher)};
  for (std::uint32_t a : agents) {
    out.push_back(agent_identity(a));
  }
  return out;
}

void check_identity_name(std::string_view name) {
  if (name == kRadar || name == kSupervisor || name == kWatcher) {
    return;
  }
  if (name.substr(0, 6) == "agent-" && name.size() > 6 && name[6] != '0') {
    std::uint32_t id = 0;
    const auto [p, ec] = std::from_chars(name.data() + 6, name.data() + name.size(), id);
    if (ec == std::errc{} && p == name.data() + name.size() && id >= 1 && id <= kMaxAgents) {
      return;
    }
  }
  throw SecurityError("identity '" + std::string(name) + "': must be agent-<1.." +
                      std::to_string(kMaxAgents) + ">, radar, supervisor or watcher");
}

std::string subject_rfc2253(std::string_view name) {
  check_identity_name(name);
  return rfc2253(make_name(name).get());
}

PrefixBits guid_prefix_bits(std::string_view name) {
  check_identity_name(name);
  return prefix_bits(make_name(name).get());
}

// ---- init ------------------------------------------------------------------------------------

std::vector<std::string> init_pki(const fs::path& dir, const InitOptions& o) {
  if (o.agents < 1 || o.agents > kMaxAgents) {
    throw SecurityError("--agents " + std::to_string(o.agents) + ": must be in 1.." +
                        std::to_string(kMaxAgents));
  }
  if (o.days < 1 || o.days > 36500) {
    throw SecurityError("--days " + std::to_string(o.days) + ": must be in 1..36500");
  }
  check_replaceable(dir, o.force);
  // From an hour ago: a host whose clock is a little behind must not refuse a fresh PKI.
  const std::int64_t from = o.start_offset_s - kClockSkewS;
  const Validity v{.from_s = from, .to_s = from + static_cast<std::int64_t>(o.days) * 86400};

  // Made beside dir, then moved into place: a failure leaves dir as it was.
  fs::path abs = fs::absolute(dir).lexically_normal();
  if (!abs.has_filename()) {
    abs = abs.parent_path();  // "pki/" is "pki"
  }
  const fs::path parent = abs.parent_path();
  const std::string base = abs.filename().string();
  std::error_code ec;
  fs::create_directories(parent, ec);
  const fs::path fresh = parent / ("." + base + ".new-" + std::to_string(::getpid()));
  fs::remove_all(fresh, ec);
  std::vector<std::string> written;
  try {
    fs::create_directory(fresh);
    ::chmod(fresh.c_str(), 0700);
    const auto put = [&](const std::string& rel, const std::string& content, bool secret) {
      write_file(fresh / rel, content, secret);
      written.push_back(rel);
    };
    Key ca_key = new_key();
    const Name ca_name = make_name(kCaName);
    Cert ca = make_cert(ca_key.get(), ca_name.get(), nullptr, ca_key.get(), v, true);
    put("ca.pem", pem_of_cert(ca.get()), false);
    put("ca.key", pem_of_key(ca_key.get()), true);
    const std::string gov = governance_xml();
    put("governance.xml", gov, false);
    put("governance.p7s", smime_sign(gov, ca.get(), ca_key.get()), false);
    const std::string not_before = xml_time(v.from_s), not_after = xml_time(v.to_s);
    std::vector<std::uint32_t> agents(o.agents);
    std::iota(agents.begin(), agents.end(), 1U);
    for (const std::string& id : swarm_identities(agents)) {
      fs::create_directory(fresh / id);
      Key k = new_key();
      const Name n = make_name(id);
      Cert c = make_cert(k.get(), n.get(), ca.get(), ca_key.get(), v, false);
      put(id + "/cert.pem", pem_of_cert(c.get()), false);
      put(id + "/key.pem", pem_of_key(k.get()), true);
      const std::string perm = permissions_xml(id, not_before, not_after);
      put(id + "/permissions.xml", perm, false);
      put(id + "/permissions.p7s", smime_sign(perm, ca.get(), ca_key.get()), false);
    }
    std::string manifest = "# written by skein pki init: " + std::to_string(o.agents) +
                           " agents, valid " + not_before + " .. " + not_after + " UTC\n";
    for (const std::string& f : written) {
      manifest += f + "\n";
    }
    write_file(fresh / kManifest, manifest, false);
    // Swap: the old PKI (checked above to be all ours) goes only once the new one is complete.
    if (fs::exists(abs)) {
      const fs::path old = parent / ("." + base + ".old-" + std::to_string(::getpid()));
      fs::rename(abs, old);
      try {
        fs::rename(fresh, abs);
      } catch (...) {
        fs::rename(old, abs, ec);  // put the old PKI back
        throw;
      }
      fs::remove_all(old, ec);
    } else {
      fs::rename(fresh, abs);
    }
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(fresh, ec);
    throw SecurityError(dir.string() + ": " + e.what());
  } catch (...) {
    fs::remove_all(fresh, ec);
    throw;
  }
  return written;
}

// ---- using -----------------------------------------------------------------------------------

Files files_of(const fs::path& dir, std::string_view identity) {
  check_identity_name(identity);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw SecurityError(dir.string() + ": no such PKI folder (make one: skein pki init " +
                        dir.string() + " --agents N)");
  }
  const fs::path abs = fs::absolute(dir).lexically_normal();
  const std::string id(identity);
  if (!fs::is_directory(abs / id, ec)) {
    std::string have;
    if (const auto m = manifest_of(abs)) {
      std::uint32_t agents = 0;
      for (const std::string& f : *m) {
        agents += f.rfind("agent-", 0) == 0 && f.ends_with("/cert.pem") ? 1U : 0U;
      }
      have = " (it has " + std::to_string(agents) + " agents: skein pki init " + dir.string() +
             " --agents N --force makes more)";
    }
    throw SecurityError(dir.string() + ": no identity " + id + have);
  }
  return Files{.identity = id,
               .ca = abs / "ca.pem",
               .cert = abs / id / "cert.pem",
               .key = abs / id / "key.pem",
               .governance = abs / "governance.p7s",
               .permissions = abs / id / "permissions.p7s"};
}

namespace {

// The signed document's content, verified against the CA; SecurityError naming the file if not.
std::string verified_content(const fs::path& p, const std::string& what, X509_STORE* store) {
  const std::string text = read_file(p, what);
  Bio in(must(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
  BIO* data = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &data));
  Bio data_owner(data);
  if (!p7) {
    ERR_clear_error();
    throw SecurityError(p.string() + ": the " + what + " is not an S/MIME signed document");
  }
  Bio out(must(BIO_new(BIO_s_mem()), "BIO_new"));
  if (PKCS7_verify(p7.get(), nullptr, store, data, out.get(), PKCS7_TEXT) != 1) {
    const std::string why = openssl_errors();
    throw SecurityError(p.string() + ": the " + what +
                        "'s signature does not verify against the CA: it was changed after "
                        "signing, or signed by another CA (" +
                        why + ")");
  }
  return bio_text(out.get());
}

std::time_t parse_xml_time(const char* text) {
  std::tm tm{};
  std::istringstream s(text == nullptr ? "" : text);
  s >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (s.fail()) {
    return static_cast<std::time_t>(-1);
  }
  return std::mktime(&tm);  // as Fast DDS does (PermissionsParser.cpp)
}

void check_grant(const fs::path& p, const std::string& content, const std::string& subject) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(content.data(), content.size()) != tinyxml2::XML_SUCCESS) {
    throw SecurityError(p.string() + ": the permissions are not XML: " + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* perms =
      doc.FirstChildElement("dds") != nullptr
          ? doc.FirstChildElement("dds")->FirstChildElement("permissions")
          : nullptr;
  if (perms == nullptr) {
    throw SecurityError(p.string() + ": no <dds><permissions> element");
  }
  std::vector<std::string> subjects;
  for (const tinyxml2::XMLElement* g = perms->FirstChildElement("grant"); g != nullptr;
       g = g->NextSiblingElement("grant")) {
    const tinyxml2::XMLElement* sn = g->FirstChildElement("subject_name");
    const std::string s = sn != nullptr && sn->GetText() != nullptr ? sn->GetText() : "";
    subjects.push_back(s);
    if (s != subject) {
      continue;
    }
    const tinyxml2::XMLElement* val = g->FirstChildElement("validity");
    const auto field = [&](const char* name) -> const char* {
      const tinyxml2::XMLElement* e = val != nullptr ? val->FirstChildElement(name) : nullptr;
      return e != nullptr ? e->GetText() : nullptr;
    };
    const std::time_t from = parse_xml_time(field("not_before"));
    const std::time_t to = parse_xml_time(field("not_after"));
    const std::time_t now = std::time(nullptr);
    if (from == static_cast<std::time_t>(-1) || to == static_cast<std::time_t>(-1)) {
      throw SecurityError(p.string() + ": the grant for " + subject + " has no valid <validity>");
    }
    if (now < from || now > to) {
      throw SecurityError(p.string() + ": the grant for " + subject + " is valid from " +
                          field("not_before") + " to " + field("not_after") +
                          (now < from ? ": not yet" : ": it has expired"));
    }
    return;
  }
  std::string listed;
  for (const std::string& s : subjects) {
    listed += (listed.empty() ? "" : "; ") + ("\"" + s + "\"");
  }
  throw SecurityError(p.string() + ": no grant for the certificate's subject \"" + subject +
                      "\" (RFC 2253 order, most specific first); it grants " +
                      (listed.empty() ? std::string("nobody") : listed));
}

std::string asn1_time_text(const ASN1_TIME* t) {
  Bio b(must(BIO_new(BIO_s_mem()), "BIO_new"));
  ASN1_TIME_print(b.get(), t);
  return bio_text(b.get());
}

}  // namespace

void verify(const Files& f) {
  const Cert ca = load_cert(f.ca, "CA certificate");
  const Cert cert = load_cert(f.cert, "identity certificate");
  const Key key = load_key(f.key);

  for (const auto& [c, path, what] : {std::tuple{ca.get(), f.ca, "CA certificate"},
                                      std::tuple{cert.get(), f.cert, "identity certificate"}}) {
    if (X509_cmp_current_time(X509_get0_notAfter(c)) <= 0) {
      throw SecurityError(path.string() + ": the " + what + " expired on " +
                          asn1_time_text(X509_get0_notAfter(c)) +
                          " (skein pki init makes a new PKI)");
    }
    if (X509_cmp_current_time(X509_get0_notBefore(c)) >= 0) {
      throw SecurityError(path.string() + ": the " + what + " is not valid before " +
                          asn1_time_text(X509_get0_notBefore(c)) +
                          " (is this machine's clock right?)");
    }
  }
  Store store(must(X509_STORE_new(), "X509_STORE_new"));
  must(X509_STORE_add_cert(store.get(), ca.get()), "CA into the store");
  StoreCtx ctx(must(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
  must(X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr), "X509_STORE_CTX_init");
  // The flags PKI-DH verifies an identity certificate with (PKIDH.cpp, verify_certificate).
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    throw SecurityError(f.cert.string() + ": the identity certificate is not the CA's (" +
                        f.ca.string() + "): " + X509_verify_cert_error_string(err));
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw SecurityError(f.key.string() + ": this private key is not the one of " + f.cert.string());
  }
  const std::string subject = rfc2253(X509_get_subject_name(cert.get()));
  const std::string expected = subject_rfc2253(f.identity);
  if (subject != expected) {
    throw SecurityError(f.cert.string() + ": the certificate is for \"" + subject +
                        "\", identity " + f.identity + " must be \"" + expected + "\"");
  }
  (void)verified_content(f.governance, "governance", store.get());
  check_grant(f.permissions, verified_content(f.permissions, "permissions", store.get()), subject);
}

std::vector<std::pair<std::string, std::string>> dds_properties(const Files& f) {
  const auto uri = [](const fs::path& p) { return "file://" + p.string(); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
          {auth + "identity_ca", uri(f.ca)},
          {auth + "identity_certificate", uri(f.cert)},
          {auth + "private_key", uri(f.key)},
          {"dds.sec.access.plugin", "builtin.Access-Permissions"},
          {access + "permissions_ca", uri(f.ca)},
          {access + "governance", uri(f.governance)},
          {access + "permissions", uri(f.permissions)},
          {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
}

}  // namespace skein::security
