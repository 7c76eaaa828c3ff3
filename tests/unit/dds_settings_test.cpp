#include "reloc/node/dds_settings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "reloc/common/config_error.h"
#include "reloc/node/participant.h"

namespace reloc::dds {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;

// Sets (or unsets) environment variables for one test and restores them after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_.empty()) {
      unsetenv(name_);
    } else {
      setenv(name_, old_.c_str(), 1);
    }
  }

 private:
  const char* name_;
  std::string old_;
};

// Every test starts with none of the variables set.
class DdsSettingsTest : public ::testing::Test {
 protected:
  ScopedEnv profile_{"RELOC_DDS_PROFILE", nullptr};
  ScopedEnv interface_{"RELOC_DDS_INTERFACE", nullptr};
  ScopedEnv servers_{"RELOC_DDS_DISCOVERY_SERVER", nullptr};
  ScopedEnv peers_{"RELOC_DDS_PEERS", nullptr};
};

// A domain no integration test uses, so that a participant made here meets nobody.
constexpr int kDomain = 229;

TEST_F(DdsSettingsTest, TheDefaultIsTheLocalhostProfile) {
  const DdsSettings s = ResolveDdsSettings("", "", "");
  EXPECT_THAT(s.profile_path, EndsWith("localhost-udp.xml"));
  EXPECT_TRUE(std::filesystem::exists(s.profile_path));
  EXPECT_TRUE(s.interface_address.empty());
  EXPECT_TRUE(s.discovery_servers.empty());
}

TEST_F(DdsSettingsTest, EveryProfileNameIsAShippedFile) {
  for (const auto& name : ProfileNames()) {
    const DdsSettings s = ResolveDdsSettings(name, "", "");
    EXPECT_THAT(s.profile_path, EndsWith("/" + name + ".xml"));
    EXPECT_TRUE(std::filesystem::exists(s.profile_path)) << s.profile_path;
  }
}

TEST_F(DdsSettingsTest, AnyOtherValueIsAFile) {
  EXPECT_EQ(ResolveDdsSettings("/etc/my-profile.xml", "", "").profile_path, "/etc/my-profile.xml");
}

TEST_F(DdsSettingsTest, AFlagWinsOverItsVariableWhichWinsOverTheDefault) {
  ScopedEnv p("RELOC_DDS_PROFILE", "lan");
  ScopedEnv i("RELOC_DDS_INTERFACE", "10.0.0.7");
  ScopedEnv d("RELOC_DDS_DISCOVERY_SERVER", "10.0.0.1:11811");
  DdsSettings s = ResolveDdsSettings("", "", "");
  EXPECT_THAT(s.profile_path, EndsWith("lan.xml"));
  EXPECT_EQ(s.interface_address, "10.0.0.7");
  EXPECT_EQ(s.discovery_servers, "10.0.0.1:11811");
  s = ResolveDdsSettings("discovery-server", "127.0.0.1", "127.0.0.1:12000");
  EXPECT_THAT(s.profile_path, EndsWith("discovery-server.xml"));
  EXPECT_EQ(s.interface_address, "127.0.0.1");
  EXPECT_EQ(s.discovery_servers, "127.0.0.1:12000");
}

std::string ErrorOf(const DdsSettings& settings) {
  try {
    Participant p("dds-settings-test", kDomain, settings);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST_F(DdsSettingsTest, TheLanProfileRefusesToStartWithoutAnInterface) {
  EXPECT_THAT(ErrorOf(ResolveDdsSettings("lan", "", "")), HasSubstr("--dds-interface"));
  EXPECT_EQ(ErrorOf(ResolveDdsSettings("lan", "127.0.0.1", "")), "");
}

TEST_F(DdsSettingsTest, TheDiscoveryServerProfileRefusesToStartWithoutServers) {
  EXPECT_THAT(ErrorOf(ResolveDdsSettings("discovery-server", "", "")),
              HasSubstr("--dds-discovery-server"));
  EXPECT_THAT(ErrorOf(ResolveDdsSettings("discovery-server", "", "no port here")),
              HasSubstr("cannot read the discovery servers"));
  EXPECT_EQ(ErrorOf(ResolveDdsSettings("discovery-server", "127.0.0.1", "127.0.0.1:12001")), "");
}

TEST_F(DdsSettingsTest, ThePeersProfileRefusesToStartWithoutPeers) {
  EXPECT_THAT(ErrorOf(ResolveDdsSettings("peers", "", "")), HasSubstr("--dds-peers"));
  EXPECT_EQ(ErrorOf(ResolveDdsSettings("peers", "127.0.0.1", "", "", "", "127.0.0.1")), "");
  ScopedEnv p("RELOC_DDS_PEERS", "127.0.0.1");
  EXPECT_EQ(ResolveDdsSettings("peers", "", "").peers, "127.0.0.1");
  EXPECT_EQ(ResolveDdsSettings("peers", "", "", "", "", "127.0.0.2").peers, "127.0.0.2");
}

// Names are looked up in /etc/hosts only here (localhost): a test sends no DNS query.
TEST(ResolvePeers, NamesBecomeTheirAddressesEachOnceInOrder) {
  std::vector<std::string> unresolved;
  EXPECT_THAT(ResolvePeers(" 127.0.0.2, localhost,,127.0.0.1 ,127.0.0.2", &unresolved),
              ::testing::ElementsAre("127.0.0.2", "127.0.0.1"));
  EXPECT_TRUE(unresolved.empty());
  EXPECT_TRUE(ResolvePeers("").empty());
}

TEST_F(DdsSettingsTest, AMissingProfileFileIsNamed) {
  EXPECT_THAT(ErrorOf(ResolveDdsSettings("/nonexistent/profile.xml", "", "")),
              HasSubstr("/nonexistent/profile.xml"));
}

}  // namespace
}  // namespace reloc::dds

namespace reloc::dds {
namespace {

TEST(DefaultIdentity, EveryExecutableRunsAsItsKeystoreIdentity) {
  EXPECT_EQ(DefaultIdentity("sensor-simulator"), "source");
  EXPECT_EQ(DefaultIdentity("dataset-player"), "source");
  EXPECT_EQ(DefaultIdentity("player"), "source");
  EXPECT_EQ(DefaultIdentity("plain-ransac-relocator"), "ransac-relocator");
  EXPECT_EQ(DefaultIdentity("ransac-relocator/hybrid"), "ransac-relocator");
  EXPECT_EQ(DefaultIdentity("evaluator/evaluator"), "evaluator");
  EXPECT_EQ(DefaultIdentity("seif"), "seif");
}

}  // namespace
}  // namespace reloc::dds
