// The service shell's log setup (services/common log_setup.hpp): Fast DDS's own log lines reach the
// service's spdlog logger with their severity and without the ANSI colours of Fast DDS's console
// output, and the journal is chosen only when $JOURNAL_STREAM names stderr.
#include "wsr/service/log_setup.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <spdlog/sinks/ostream_sink.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>

#include "wsr/dds/participant.hpp"

namespace {

struct Captured {
  std::ostringstream text;
  std::shared_ptr<spdlog::logger> logger;
  explicit Captured(spdlog::level::level_enum level = spdlog::level::info) {
    logger = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(text));
    logger->set_pattern("%l|%v");
    logger->set_level(level);
  }
};

}  // namespace

TEST_CASE("A malformed Fast DDS profiles file is reported through our logger, without colour codes") {
  const std::string path = "/tmp/wsr-log-setup-test-" + std::to_string(::getpid()) + ".xml";
  {
    std::ofstream out(path);
    out << "<?xml version=\"1.0\"?>\n<dds><profiles><participant profile_name=\"p\"><rtps>\n";  // truncated
  }
  Captured c;
  {
    const wsr::service::FastDdsLogRoute route(c.logger);
    CHECK_THROWS_AS(wsr::dds::LoadProfilesFile(path, "wsr_participant"), wsr::dds::ProfilesError);
    wsr::service::FastDdsLogRoute::Flush();
  }
  std::remove(path.c_str());
  const std::string text = c.text.str();
  INFO(text);
  // Fast DDS names its own reason (category XMLPARSER) and the file, as an error.
  CHECK_THAT(text, Catch::Contains("error|fastdds XMLPARSER: ") && Catch::Contains(path));
  CHECK(text.find('\x1b') == std::string::npos);
}

TEST_CASE("Fast DDS warnings reach the logger from level debug on, infos at trace only") {
  using eprosima::fastdds::dds::Log;
  for (const auto level : {spdlog::level::info, spdlog::level::debug}) {
    Captured c(level);
    {
      const wsr::service::FastDdsLogRoute route(c.logger);
      EPROSIMA_LOG_WARNING(WSR_TEST, "a warning " << 42);
      EPROSIMA_LOG_ERROR(WSR_TEST, "an error");
      wsr::service::FastDdsLogRoute::Flush();
    }
    const std::string text = c.text.str();
    INFO(text);
    CHECK_THAT(text, Catch::Contains("error|fastdds WSR_TEST: an error"));
    if (level == spdlog::level::debug) {
      CHECK_THAT(text, Catch::Contains("warning|fastdds WSR_TEST: a warning 42"));
    } else {
      CHECK_THAT(text, !Catch::Contains("a warning"));
    }
  }
}

TEST_CASE("The journal is chosen only when JOURNAL_STREAM names the file stderr is") {
  CHECK(wsr::service::JournalStreamNames("2049:123456", 2049, 123456));
  CHECK_FALSE(wsr::service::JournalStreamNames("2049:123456", 2049, 123457));
  CHECK_FALSE(wsr::service::JournalStreamNames("2049:123456", 2050, 123456));
  CHECK_FALSE(wsr::service::JournalStreamNames("2049:123456x", 2049, 123456));
  CHECK_FALSE(wsr::service::JournalStreamNames("2049", 2049, 0));
  CHECK_FALSE(wsr::service::JournalStreamNames("", 0, 0));
  // The variable as systemd sets it for a unit whose stderr is the journal: this process's stderr.
  struct stat st {};
  REQUIRE(::fstat(STDERR_FILENO, &st) == 0);
  const std::string mine = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  ::setenv("JOURNAL_STREAM", mine.c_str(), 1);
  CHECK(wsr::service::StderrIsJournal());
  // Inherited by a process whose stderr is something else: text stays on stderr.
  ::setenv("JOURNAL_STREAM", (std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino + 1)).c_str(), 1);
  CHECK_FALSE(wsr::service::StderrIsJournal());
  ::unsetenv("JOURNAL_STREAM");
  CHECK_FALSE(wsr::service::StderrIsJournal());
}
