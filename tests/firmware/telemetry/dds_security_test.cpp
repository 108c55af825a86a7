// DDS Security's start-up checks on files that toolchain/security.sh makes (real openssl, real
// certificates): a good site passes, and each bad file stops with an error naming that file and
// what is wrong: missing, expired, from another CA, the wrong private key, a tampered or foreign
// signed document, permissions for another subject. And a participant with good files is created
// with the plugins Debian's libddsc0 ships.
#include "bimanual/firmware/telemetry/dds_security.hpp"

#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include "bimanual/firmware/telemetry/telemetry_dds.hpp"
#include "process_helpers.hpp"
#include "temp_dir.hpp"
#include "test_paths.hpp"

namespace bimanual::firmware {
namespace {

namespace fs = std::filesystem;
using bimanual::test::readText;
using bimanual::test::runCommand;

// Makes a site in `dir` with the project's script; `extra` are its options.
void makeSite(const std::string& dir, const std::string& extra = "") {
  std::string out;
  const std::string cmd =
      bimanual::test::sourcePath("toolchain/security.sh") + " " + dir + " " + extra + " 2>&1";
  ASSERT_EQ(runCommand(cmd, out), 0) << cmd << "\n" << out;
}

// The message checkSecurity throws ("" when it accepts).
std::string refusal(const DdsSecurity& s) {
  try {
    (void)checkSecurity(s, std::time(nullptr));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

class DdsSecurityFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new bimanual::test::TempDir("dds_security");
    makeSite(dir_->file("site"), "--site lab");
    makeSite(dir_->file("other"), "--site elsewhere");
    makeSite(dir_->file("expired"),
             "--site lab --not-before 20200101000000Z --not-after 20210101000000Z");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // A copy of the good site to spoil.
  DdsSecurity copy(const std::string& name) {
    const std::string to = dir_->file(name);
    fs::remove_all(to);
    fs::copy(dir_->file("site"), to, fs::copy_options::recursive);
    return DdsSecurity{to, "station"};
  }
  static bimanual::test::TempDir* dir_;
};
bimanual::test::TempDir* DdsSecurityFiles::dir_ = nullptr;

TEST_F(DdsSecurityFiles, AGoodIdentityPassesAndNamesItsSubject) {
  const DdsSecurity s{dir_->file("site"), "station"};
  EXPECT_EQ(refusal(s), "");
  const SecurityIdentity id = checkSecurity(s, std::time(nullptr));
  EXPECT_EQ(id.subject, "CN=station,O=lab,C=DE");
  EXPECT_FALSE(id.not_after.empty());
  const SecurityFiles f = securityFiles(s);
  EXPECT_EQ(f.certificate, dir_->file("site") + "/station/identity.pem");
  EXPECT_EQ(f.governance, dir_->file("site") + "/governance.p7s");
}

TEST_F(DdsSecurityFiles, AMissingFileIsNamed) {
  const DdsSecurity s = copy("missing");
  fs::remove(s.directory + "/station/identity_key.pem");
  const std::string e = refusal(s);
  EXPECT_NE(e.find(s.directory + "/station/identity_key.pem: cannot read it"), std::string::npos)
      << e;
  EXPECT_NE(refusal(DdsSecurity{s.directory, "nobody"}).find("/nobody/identity.pem: cannot read"),
            std::string::npos);
}

TEST_F(DdsSecurityFiles, AnExpiredCertificateStopsWithItsDate) {
  const std::string e = refusal(DdsSecurity{dir_->file("expired"), "controller"});
  EXPECT_NE(e.find("/expired/controller/identity.pem: the certificate expired on Jan  1 00:00:00 "
                   "2021 GMT"),
            std::string::npos)
      << e;
}

TEST_F(DdsSecurityFiles, ACertificateOfAnotherCaIsRefused) {
  const DdsSecurity s = copy("foreign_cert");
  fs::copy_file(dir_->file("other") + "/station/identity.pem",
                s.directory + "/station/identity.pem", fs::copy_options::overwrite_existing);
  const std::string e = refusal(s);
  EXPECT_NE(e.find("/station/identity.pem: not issued by the identity CA " + s.directory +
                   "/identity_ca.pem"),
            std::string::npos)
      << e;
}

TEST_F(DdsSecurityFiles, TheWrongPrivateKeyIsRefused) {
  const DdsSecurity s = copy("wrong_key");
  fs::copy_file(s.directory + "/observer/identity_key.pem",
                s.directory + "/station/identity_key.pem", fs::copy_options::overwrite_existing);
  const std::string e = refusal(s);
  EXPECT_NE(e.find("/station/identity_key.pem: this private key does not belong to the "
                   "certificate"),
            std::string::npos)
      << e;
}

TEST_F(DdsSecurityFiles, ATamperedPermissionsDocumentIsRefused) {
  const DdsSecurity s = copy("tampered");
  const std::string path = s.directory + "/station/permissions.p7s";
  std::string text = readText(path);
  // The station grants itself the controller's telemetry topics: one changed word.
  const auto at = text.find("<topic>rt/bimanual/command</topic>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 34, "<topic>rt/bimanual/arm_state</topic>");
  std::ofstream(path, std::ios::trunc) << text;
  const std::string e = refusal(s);
  EXPECT_NE(e.find("/station/permissions.p7s: its signature does not verify against the "
                   "permissions CA"),
            std::string::npos)
      << e;
}

TEST_F(DdsSecurityFiles, DocumentsSignedByAnotherCaAreRefused) {
  const DdsSecurity s = copy("foreign_governance");
  fs::copy_file(dir_->file("other") + "/governance.p7s", s.directory + "/governance.p7s",
                fs::copy_options::overwrite_existing);
  const std::string e = refusal(s);
  EXPECT_NE(e.find("/governance.p7s: its signature does not verify"), std::string::npos) << e;
}

TEST_F(DdsSecurityFiles, PermissionsForAnotherSubjectGrantNothing) {
  const DdsSecurity s = copy("swapped");
  fs::copy_file(s.directory + "/observer/permissions.p7s", s.directory + "/station/permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string e = refusal(s);
  EXPECT_NE(e.find("grants nothing to this identity's subject CN=station,O=lab,C=DE (it names "
                   "CN=observer,O=lab,C=DE)"),
            std::string::npos)
      << e;
}

TEST_F(DdsSecurityFiles, ASecuredParticipantIsCreatedAndAnUnsecuredOneSaysSo) {
  DdsOptions options;
  options.domain_id = 183;
  options.security = DdsSecurity{dir_->file("site"), "controller"};
  DdsParticipant secured(options);
  EXPECT_NE(secured.securitySource().find("DDS Security as CN=controller,O=lab,C=DE"),
            std::string::npos)
      << secured.securitySource();
  DdsOptions plain;
  plain.domain_id = 184;
  DdsParticipant unsecured(plain);
  EXPECT_EQ(unsecured.securitySource(), "unsecured");
  // A bad file stops the participant before Cyclone sees it, with the file's name.
  options.security.identity = "nobody";
  try {
    DdsParticipant refused(options);
    ADD_FAILURE() << "a participant without its identity's files was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nobody/identity.pem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bimanual::firmware
