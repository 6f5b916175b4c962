// The transport is chosen by configuration (DOMO_TRANSPORT, DOMO_DDS_DOMAIN, DOMO_DDS_CONFIG), not by code.
#include "domo/ports/transport_config.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "domo/slate/local_transport.hpp"
#ifdef DOMO_PORTS_WITH_DDS
#include "domo/ports/dds_transport.hpp"
#endif

namespace domo::ports {
namespace {

class Env : public ::testing::Test {
 protected:
  void SetUp() override { clear(); }
  void TearDown() override { clear(); }
  static void clear() {
    unsetenv("DOMO_TRANSPORT");
    unsetenv("DOMO_DDS_DOMAIN");
    unsetenv("DOMO_DDS_CONFIG");
  }
};

TEST_F(Env, WithoutVariablesTheTransportIsLocal) {
  const TransportConfig c = transportConfigFromEnvironment();
  EXPECT_EQ(c.kind, TransportKind::local);
  EXPECT_EQ(c.domain_id, 0u);
  EXPECT_TRUE(c.dds_config_file.empty());
  auto t = makeTransport(c);
  EXPECT_NE(dynamic_cast<slate::LocalTransport*>(t.get()), nullptr);
}

TEST_F(Env, VariablesAreRead) {
  setenv("DOMO_TRANSPORT", "dds", 1);
  setenv("DOMO_DDS_DOMAIN", "17", 1);
  setenv("DOMO_DDS_CONFIG", "/some/lan.xml", 1);
  const TransportConfig c = transportConfigFromEnvironment();
  EXPECT_EQ(c.kind, TransportKind::dds);
  EXPECT_EQ(c.domain_id, 17u);
  EXPECT_EQ(c.dds_config_file, "/some/lan.xml");
}

TEST_F(Env, BadValuesNameTheVariable) {
  setenv("DOMO_TRANSPORT", "yarp", 1);
  try {
    transportConfigFromEnvironment();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DOMO_TRANSPORT"), std::string::npos);
  }
  unsetenv("DOMO_TRANSPORT");
  for (const char* bad : {"233", "-1", "3x", "x"}) {
    setenv("DOMO_DDS_DOMAIN", bad, 1);
    EXPECT_THROW(transportConfigFromEnvironment(), std::invalid_argument) << bad;
  }
  setenv("DOMO_DDS_DOMAIN", "232", 1);
  EXPECT_EQ(transportConfigFromEnvironment().domain_id, 232u);
}

#ifdef DOMO_PORTS_WITH_DDS
TEST_F(Env, DdsIsMadeFromTheConfiguration) {
  ASSERT_TRUE(ddsAvailable());
  setenv("DOMO_TRANSPORT", "dds", 1);
  setenv("DOMO_DDS_DOMAIN", "41", 1);
  auto t = makeTransport(transportConfigFromEnvironment());
  auto* dds = dynamic_cast<DdsTransport*>(t.get());
  ASSERT_NE(dds, nullptr);
  EXPECT_EQ(dds->domainId(), 41u);
}

TEST_F(Env, TheShippedConfigFilesStartATransport) {
  // data/cyclonedds/loopback.xml is the default as a file; lan.xml picks the machine's first
  // usable interface (Cyclone falls back to loopback when there is none).
  TransportConfig c;
  c.kind = TransportKind::dds;
  c.domain_id = 42;
  c.dds_config_file = std::string(DOMO_SOURCE_DATA_DIR) + "/cyclonedds/loopback.xml";
  auto t = makeTransport(c);
  EXPECT_NE(dynamic_cast<DdsTransport*>(t.get()), nullptr);
  c.domain_id = 43;
  c.dds_config_file = std::string(DOMO_SOURCE_DATA_DIR) + "/cyclonedds/lan.xml";
  auto lan = makeTransport(c);
  EXPECT_NE(dynamic_cast<DdsTransport*>(lan.get()), nullptr);
  c.dds_config_file = "/nonexistent/cyclonedds.xml";
  EXPECT_THROW(makeTransport(c), std::invalid_argument);
}
#else
TEST_F(Env, DdsWithoutCycloneIsAClearError) {
  EXPECT_FALSE(ddsAvailable());
  TransportConfig c;
  c.kind = TransportKind::dds;
  EXPECT_THROW(makeTransport(c), std::invalid_argument);
}
#endif

}  // namespace
}  // namespace domo::ports
