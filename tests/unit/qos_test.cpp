#include "reloc/node/qos.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace reloc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

TEST(Qos, EverySampleIsWrittenInTheCallingThreadUnlessTheEnvironmentSaysAsync) {
  unsetenv("RELOC_DDS_PUBLISH_MODE");
  const fdds::DataWriterQos base;
  for (const auto preset : {QosPreset::kStream, QosPreset::kLatched}) {
    EXPECT_EQ(MakeWriterQos(preset, base).publish_mode().kind, fdds::SYNCHRONOUS_PUBLISH_MODE);
  }
  setenv("RELOC_DDS_PUBLISH_MODE", "async", 1);
  EXPECT_EQ(MakeWriterQos(QosPreset::kStream, base).publish_mode().kind,
            fdds::ASYNCHRONOUS_PUBLISH_MODE);
  setenv("RELOC_DDS_PUBLISH_MODE", "sync", 1);
  EXPECT_EQ(MakeWriterQos(QosPreset::kLatched, base).publish_mode().kind,
            fdds::SYNCHRONOUS_PUBLISH_MODE);
  unsetenv("RELOC_DDS_PUBLISH_MODE");
}

TEST(Qos, AStreamWriterOffersTheWatchdogsDeadlineAndNothingElseAsksForOne) {
  // An idle stream writer's missed deadline is the event thread's sign of life
  // (event_watchdog.h); readers request none, so an offered deadline matches them all.
  const auto stream = MakeWriterQos(QosPreset::kStream, fdds::DataWriterQos());
  EXPECT_EQ(stream.deadline().period, eprosima::fastrtps::Duration_t(1, 0));
  EXPECT_EQ(MakeWriterQos(QosPreset::kLatched, fdds::DataWriterQos()).deadline().period,
            eprosima::fastrtps::c_TimeInfinite);
  for (const auto preset : {QosPreset::kStream, QosPreset::kLatched}) {
    EXPECT_EQ(MakeReaderQos(preset, fdds::DataReaderQos()).deadline().period,
              eprosima::fastrtps::c_TimeInfinite);
  }
}

TEST(Qos, BothPresetsAreReliableAndTransientLocal) {
  for (const auto preset : {QosPreset::kStream, QosPreset::kLatched}) {
    const auto w = MakeWriterQos(preset, fdds::DataWriterQos());
    const auto r = MakeReaderQos(preset, fdds::DataReaderQos());
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  }
  EXPECT_EQ(MakeWriterQos(QosPreset::kStream, fdds::DataWriterQos()).history().kind,
            fdds::KEEP_ALL_HISTORY_QOS);
}

}  // namespace
}  // namespace reloc::dds
