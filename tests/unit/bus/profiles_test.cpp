// The embedded participant profiles (runtime/bus/profiles/anguilla_profiles.xml), parsed as
// XML: the default profile "anguilla_localhost" keeps every packet on loopback. The packet
// capture of tests/dds/no_leak.sh proves the behaviour; this pins down the configuration.
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "runtime/bus/participant.h"

namespace anguilla::bus {
namespace {

using tinyxml2::XMLElement;

std::string text(const XMLElement* e) { return e && e->GetText() ? e->GetText() : ""; }

// Every descendant of `root` named `name`, depth first.
void collect(const XMLElement* root, const std::string& name, std::vector<const XMLElement*>& out) {
  for (const XMLElement* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
    if (name == c->Name()) out.push_back(c);
    collect(c, name, out);
  }
}
std::vector<const XMLElement*> all(const XMLElement* root, const std::string& name) {
  std::vector<const XMLElement*> out;
  collect(root, name, out);
  return out;
}

// The IPv4 addresses of the <locator><udpv4><address> entries under `list`.
std::vector<std::string> udpv4_addresses(const XMLElement* list) {
  std::vector<std::string> out;
  for (const XMLElement* locator : all(list, "locator")) {
    const XMLElement* first = locator->FirstChildElement();
    EXPECT_TRUE(first && std::string(first->Name()) == "udpv4")
        << "locator of another kind: " << (first ? first->Name() : "(empty)");
    if (first) out.push_back(text(first->FirstChildElement("address")));
  }
  return out;
}

class LocalhostProfile : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string_view xml = embedded_profiles_xml();
    ASSERT_EQ(doc_.Parse(xml.data(), xml.size()), tinyxml2::XML_SUCCESS) << doc_.ErrorStr();
    profiles_ = doc_.RootElement() ? doc_.RootElement()->FirstChildElement("profiles") : nullptr;
    ASSERT_NE(profiles_, nullptr);
    for (const XMLElement* p : all(profiles_, "participant")) {
      if (p->Attribute("profile_name", "anguilla_localhost")) participant_ = p;
    }
    ASSERT_NE(participant_, nullptr) << "no participant profile anguilla_localhost";
    rtps_ = participant_->FirstChildElement("rtps");
    ASSERT_NE(rtps_, nullptr);
  }

  // The transport descriptor with this transport_id.
  const XMLElement* descriptor(const std::string& id) const {
    for (const XMLElement* d : all(profiles_, "transport_descriptor")) {
      if (text(d->FirstChildElement("transport_id")) == id) return d;
    }
    return nullptr;
  }

  tinyxml2::XMLDocument doc_;
  const XMLElement* profiles_ = nullptr;
  const XMLElement* participant_ = nullptr;
  const XMLElement* rtps_ = nullptr;
};

TEST_F(LocalhostProfile, DisablesBuiltinTransports) {
  EXPECT_EQ(text(rtps_->FirstChildElement("useBuiltinTransports")), "false");
}

TEST_F(LocalhostProfile, UsesOnlyShmAndUdpv4WhitelistedToLoopback) {
  const auto ids = all(rtps_->FirstChildElement("userTransports"), "transport_id");
  ASSERT_FALSE(ids.empty());
  std::multiset<std::string> types;
  for (const XMLElement* id : ids) {
    const XMLElement* d = descriptor(text(id));
    ASSERT_NE(d, nullptr) << "undefined transport " << text(id);
    const std::string type = text(d->FirstChildElement("type"));
    types.insert(type);
    if (type != "UDPv4") continue;
    std::vector<std::string> whitelist;
    for (const XMLElement* a : all(d, "address")) whitelist.push_back(text(a));
    EXPECT_EQ(whitelist, std::vector<std::string>{"127.0.0.1"}) << text(id);
    EXPECT_EQ(all(d, "interfaceWhiteList").size(), 1u) << text(id);
  }
  EXPECT_EQ(types, (std::multiset<std::string>{"SHM", "UDPv4"}));
}

TEST_F(LocalhostProfile, HasNoMulticastLocator) {
  for (const char* list :
       {"metatrafficMulticastLocatorList", "multicastLocatorList", "defaultMulticastLocatorList"}) {
    EXPECT_TRUE(all(participant_, list).empty()) << list;
  }
  // Unicast locators all on loopback.
  for (const char* list :
       {"metatrafficUnicastLocatorList", "defaultUnicastLocatorList", "unicastLocatorList"}) {
    for (const XMLElement* l : all(participant_, list)) {
      for (const std::string& address : udpv4_addresses(l)) EXPECT_EQ(address, "127.0.0.1") << list;
    }
  }
  const auto metatraffic = all(participant_, "metatrafficUnicastLocatorList");
  ASSERT_EQ(metatraffic.size(), 1u) << "without it Fast DDS would add multicast metatraffic";
  EXPECT_EQ(udpv4_addresses(metatraffic[0]), std::vector<std::string>{"127.0.0.1"});
}

TEST_F(LocalhostProfile, DiscoversOnlyThroughTheLoopbackInitialPeer) {
  const auto peers = all(participant_, "initialPeersList");
  ASSERT_EQ(peers.size(), 1u);
  EXPECT_EQ(udpv4_addresses(peers[0]), std::vector<std::string>{"127.0.0.1"});
  EXPECT_TRUE(all(participant_, "discoveryServersList").empty());
}

TEST(Profiles, DefinesTheNetworkProfileToo) {
  tinyxml2::XMLDocument doc;
  const std::string_view xml = embedded_profiles_xml();
  ASSERT_EQ(doc.Parse(xml.data(), xml.size()), tinyxml2::XML_SUCCESS);
  std::set<std::string> names;
  for (const XMLElement* p : all(doc.RootElement(), "participant")) {
    names.insert(p->Attribute("profile_name") ? p->Attribute("profile_name") : "");
  }
  EXPECT_EQ(names, (std::set<std::string>{"anguilla_localhost", "anguilla_network"}));
}

}  // namespace
}  // namespace anguilla::bus
