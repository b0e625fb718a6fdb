// The swarm's public-key infrastructure for DDS Security (Fast DDS 2.9's builtin plugins PKI-DH,
// Access-Permissions and AES-GCM-GMAC), made and checked with OpenSSL's API: no DDS here.
//
//   skein::security::init_pki("pki", {.agents = 5});           // skein pki init pki --agents 5
//   const auto f = skein::security::files_of("pki", "agent-3");
//   skein::security::verify(f);                                  // what Fast DDS would refuse
//   for (auto& [k, v] : skein::security::dds_properties(f)) ...  // dds.sec.* of the participant
//
// One CA signs every identity certificate, the governance and each permissions document
// (docs/security.md#the-pki). Identities are named "agent-<id>" (ids 1..N), "radar",
// "supervisor" and "watcher" (the launcher's participant); their certificates' subjects are
// "CN=<name>,O=Skein" in RFC 2253 order.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace skein::security {

// Every refusal of this library: the message names the file and what is wrong with it.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kRadar = "radar";
inline constexpr std::string_view kSupervisor = "supervisor";
inline constexpr std::string_view kWatcher = "watcher";  // the launcher's participant
std::string agent_identity(std::uint32_t agent);         // "agent-3"
// Every identity of a swarm with these agent ids: radar, supervisor, watcher, agent-<id>...
std::vector<std::string> swarm_identities(const std::vector<std::uint32_t>& agents);
// Throws SecurityError unless name is agent-<1..> or one of the three above.
void check_identity_name(std::string_view name);

// The certificate subject of an identity as RFC 2253 prints it (the most specific name first,
// the order in which Fast DDS compares a permissions grant's subject_name): "CN=agent-3,O=Skein".
std::string subject_rfc2253(std::string_view name);

// The first 6 bytes PKI-DH gives the GUID prefix of a participant with this identity's
// certificate: 1 bit set, then the first 47 bits of SHA-256 over the subject name's DER. Fast
// DDS refuses to authenticate a participant whose prefix disagrees with its certificate in those
// 47 bits (PKIDH.cpp, "Bad participant_key's 47bits"), so they name the writer's identity.
// (The receive gate compares them: transport::GateConfig::agent_identity.)
using PrefixBits = std::array<std::uint8_t, 6>;
PrefixBits guid_prefix_bits(std::string_view name);

struct InitOptions {
  std::uint32_t agents = 0;  // identities agent-1 .. agent-<agents> (1..kMaxAgents)
  int days = 365;            // validity of every certificate and grant from now (1..36500)
  bool force = false;        // replace a PKI this command wrote before (and nothing else)
  // Tests: the validity starts this many seconds from now (negative: in the past), so that a
  // PKI can be expired or not valid yet.
  std::int64_t start_offset_s = 0;
};
inline constexpr std::uint32_t kMaxAgents = 4096;
inline constexpr std::string_view kManifest = "skein-pki.txt";  // what init_pki wrote

// Writes a PKI to dir: ca.pem, ca.key, governance.xml/.p7s, and per identity
// <name>/{cert.pem,key.pem,permissions.xml,permissions.p7s}, then the manifest. The keys are
// 0600. A dir that exists and is not empty is refused, unless force is set and it is a PKI that
// init_pki wrote (its manifest lists every file in it); the new PKI is made beside it first, so a
// failure leaves the old one as it was. Returns the files written, relative to dir.
std::vector<std::string> init_pki(const std::filesystem::path& dir, const InitOptions& o);

// The files of one identity in a PKI folder.
struct Files {
  std::string identity;
  std::filesystem::path ca, cert, key, governance, permissions;
};
// Throws SecurityError when dir has no identity of that name (naming what it has).
Files files_of(const std::filesystem::path& dir, std::string_view identity);

// What Fast DDS would refuse, said clearly: a missing or unreadable file; a certificate that is
// not the CA's, has expired or is not valid yet; a key that is not the certificate's; a
// governance or permissions document whose signature does not verify against the CA (changed
// after signing, or signed by another CA); a permissions document without a grant for the
// certificate's subject, or whose grant is out of its validity. Throws SecurityError.
void verify(const Files& f);

// The participant properties (name, value) that turn DDS Security on with these files.
std::vector<std::pair<std::string, std::string>> dds_properties(const Files& f);

// The governance and permissions documents init_pki signs (for the tests and the docs).
std::string governance_xml();
std::string permissions_xml(std::string_view identity, const std::string& not_before,
                            const std::string& not_after);

}  // namespace skein::security
