// The PKI that skein pki init makes, checked with OpenSSL (no DDS): what it writes, the subject
// order of its grants, and each thing verify() must refuse, with the file named.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include "skein/security/pki.hpp"

namespace skein::security {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::trunc) << s; }

// The message of the SecurityError f throws ("" if none).
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

class PkiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("skein-pki-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PkiTest, GivenThreeAgentsThenEveryIdentityHasACertificateKeyAndSignedPermissions) {
  const auto written = init_pki(dir_, {.agents = 3});
  for (const char* id : {"agent-1", "agent-2", "agent-3", "radar", "supervisor", "watcher"}) {
    const Files f = files_of(dir_, id);
    EXPECT_NO_THROW(verify(f)) << id;
    struct stat st {};
    ASSERT_EQ(::stat(f.key.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600U) << id << ": a private key readable by others";
  }
  EXPECT_EQ(written.size(), 4U + 6U * 4U);
  EXPECT_TRUE(fs::exists(dir_ / kManifest));
  EXPECT_FALSE(fs::exists(dir_ / "agent-4"));
  EXPECT_NE(refusal([&] { files_of(dir_, "agent-4"); }).find("no identity agent-4"),
            std::string::npos);
}

// The trap: X.500 stores the name most general first (O, then CN), RFC 2253 prints it most
// specific first, and Fast DDS compares a grant's subject_name with the RFC 2253 text component
// by component, in order. "O=Skein,CN=agent-1" would deny agent 1 everything.
TEST_F(PkiTest, GivenACertificateThenItsGrantNamesItsSubjectInRfc2253Order) {
  init_pki(dir_, {.agents = 1});
  const Files f = files_of(dir_, "agent-1");
  FILE* fp = std::fopen(f.cert.c_str(), "r");
  ASSERT_NE(fp, nullptr);
  X509* c = PEM_read_X509(fp, nullptr, nullptr, nullptr);
  std::fclose(fp);
  ASSERT_NE(c, nullptr);
  char oneline[256];
  X509_NAME_oneline(X509_get_subject_name(c), oneline, sizeof oneline);
  EXPECT_STREQ(oneline, "/O=Skein/CN=agent-1");  // stored most general first
  EXPECT_EQ(subject_rfc2253("agent-1"), "CN=agent-1,O=Skein");
  EXPECT_NE(slurp(dir_ / "agent-1" / "permissions.xml")
                .find("<subject_name>CN=agent-1,O=Skein</subject_name>"),
            std::string::npos);
  // The GUID prefix PKI-DH derives from this certificate's subject: the gate's identity rule.
  unsigned char md[32];
  unsigned int len = 0;
  ASSERT_EQ(X509_NAME_digest(X509_get_subject_name(c), EVP_sha256(), md, &len), 1);
  const PrefixBits bits = guid_prefix_bits("agent-1");
  EXPECT_EQ(bits[0], 0x80 | (md[0] >> 1));
  EXPECT_EQ(bits[1], static_cast<std::uint8_t>((md[0] << 7) | (md[1] >> 1)));
  EXPECT_NE(guid_prefix_bits("agent-1"), guid_prefix_bits("agent-2"));
  X509_free(c);
}

TEST_F(PkiTest, GivenTheGrantsSubjectReorderedInTheSignedFileThenItsSignatureFails) {
  init_pki(dir_, {.agents = 1});
  // Re-signing is not possible without going around init_pki: the swapped order inside the
  // signed text makes the signature fail first, which is refused too.
  const fs::path p = dir_ / "agent-1" / "permissions.p7s";
  std::string s = slurp(p);
  const std::size_t at = s.find("CN=agent-1,O=Skein");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 18, "O=Skein,CN=agent-1");
  spit(p, s);
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find(p.string()), std::string::npos) << why;
  EXPECT_NE(why.find("signature does not verify"), std::string::npos) << why;
}

TEST_F(PkiTest, GivenTamperedGovernanceThenVerifyNamesTheFile) {
  init_pki(dir_, {.agents = 1});
  const fs::path p = dir_ / "governance.p7s";
  std::string s = slurp(p);
  const std::string from = "<rtps_protection_kind>NONE", to = "<rtps_protection_kind>SIGN";
  ASSERT_NE(s.find(from), std::string::npos);
  s.replace(s.find(from), from.size(), to);
  spit(p, s);
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find("governance.p7s: the governance's signature does not verify against the CA"),
            std::string::npos)
      << why;
}

TEST_F(PkiTest, GivenPermissionsSignedByAnotherCaThenVerifyRefusesThem) {
  init_pki(dir_, {.agents = 1});
  const fs::path other = dir_.string() + "-other";
  fs::remove_all(other);
  init_pki(other, {.agents = 1});
  fs::copy_file(other / "agent-1" / "permissions.p7s", dir_ / "agent-1" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find("permissions.p7s: the permissions's signature does not verify"),
            std::string::npos)
      << why;
  // Another CA's certificate too (with its own, matching key).
  fs::copy_file(other / "agent-1" / "cert.pem", dir_ / "agent-1" / "cert.pem",
                fs::copy_options::overwrite_existing);
  fs::copy_file(other / "agent-1" / "key.pem", dir_ / "agent-1" / "key.pem",
                fs::copy_options::overwrite_existing);
  const std::string why2 = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why2.find("cert.pem: the identity certificate is not the CA's"), std::string::npos)
      << why2;
  fs::remove_all(other);
}

TEST_F(PkiTest, GivenAKeyOfAnotherIdentityThenVerifyRefusesIt) {
  init_pki(dir_, {.agents = 2});
  fs::copy_file(dir_ / "agent-2" / "key.pem", dir_ / "agent-1" / "key.pem",
                fs::copy_options::overwrite_existing);
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find("agent-1/key.pem: this private key is not the one of"), std::string::npos)
      << why;
}

TEST_F(PkiTest, GivenAnIdentityFolderRenamedThenVerifyRefusesTheForeignCertificate) {
  init_pki(dir_, {.agents = 2});
  // agent-2's folder posing as agent-1's: every file is valid, the subject is not agent-1's.
  fs::remove_all(dir_ / "agent-1");
  fs::rename(dir_ / "agent-2", dir_ / "agent-1");
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find("the certificate is for \"CN=agent-2,O=Skein\""), std::string::npos) << why;
}

TEST_F(PkiTest, GivenAnExpiredOrNotYetValidPkiThenVerifySaysWhen) {
  init_pki(dir_, {.agents = 1, .days = 1, .start_offset_s = -3 * 86400});
  const std::string why = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why.find("ca.pem: the CA certificate expired on"), std::string::npos) << why;
  fs::remove_all(dir_);
  init_pki(dir_, {.agents = 1, .days = 1, .start_offset_s = 2 * 86400});
  const std::string why2 = refusal([&] { verify(files_of(dir_, "agent-1")); });
  EXPECT_NE(why2.find("is not valid before"), std::string::npos) << why2;
}

TEST_F(PkiTest, GivenAFolderThatIsNotAPkiThenInitRefusesEvenWithForceAndKeepsIt) {
  fs::create_directories(dir_);
  spit(dir_ / "notes.txt", "mine");
  EXPECT_NE(refusal([&] { init_pki(dir_, {.agents = 1}); }).find("not empty"), std::string::npos);
  EXPECT_NE(refusal([&] {
              init_pki(dir_, {.agents = 1, .force = true});
            }).find("not a PKI skein pki init wrote"),
            std::string::npos);
  EXPECT_EQ(slurp(dir_ / "notes.txt"), "mine");
}

TEST_F(PkiTest, GivenItsOwnPkiThenForceReplacesItButNotAFileSomeoneAdded) {
  init_pki(dir_, {.agents = 1});
  const std::string ca = slurp(dir_ / "ca.pem");
  EXPECT_NE(refusal([&] { init_pki(dir_, {.agents = 2}); }).find("--force replaces it"),
            std::string::npos);
  init_pki(dir_, {.agents = 2, .force = true});
  EXPECT_NE(slurp(dir_ / "ca.pem"), ca);
  EXPECT_NO_THROW(verify(files_of(dir_, "agent-2")));
  spit(dir_ / "agent-1" / "mine.txt", "mine");
  EXPECT_NE(refusal([&] {
              init_pki(dir_, {.agents = 2, .force = true});
            }).find("has agent-1/mine.txt, which skein pki init did not write"),
            std::string::npos);
  EXPECT_EQ(slurp(dir_ / "agent-1" / "mine.txt"), "mine");
  EXPECT_NO_THROW(verify(files_of(dir_, "agent-2")));  // the old PKI untouched
}

TEST_F(PkiTest, GivenBadOptionsOrNamesThenTheyAreRefused) {
  EXPECT_NE(refusal([&] { init_pki(dir_, {.agents = 0}); }).find("--agents 0"), std::string::npos);
  EXPECT_NE(refusal([&] { init_pki(dir_, {.agents = 1, .days = 0}); }).find("--days 0"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_));
  for (const char* bad : {"agent-0", "agent-", "agent-x", "agent-01", "root", ""}) {
    EXPECT_FALSE(refusal([&] { check_identity_name(bad); }).empty()) << bad;
  }
  EXPECT_NE(refusal([&] { files_of(dir_, "agent-1"); }).find("no such PKI folder"),
            std::string::npos);
}

}  // namespace
}  // namespace skein::security
