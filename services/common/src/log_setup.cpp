#include "wsr/service/log_setup.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <fastdds/dds/log/Log.hpp>

namespace wsr::service {

namespace fdds = eprosima::fastdds::dds;

bool JournalStreamNames(const std::string& journal_stream, uint64_t dev, uint64_t inode) {
  unsigned long long d = 0, i = 0;
  char tail = 0;
  if (std::sscanf(journal_stream.c_str(), "%llu:%llu%c", &d, &i, &tail) != 2) return false;
  return d == dev && i == inode;
}

bool StderrIsJournal() {
  // $INVOCATION_ID alone is not enough: systemd sets it for every process of a unit, also for a CI
  // runner's tests whose stderr is a pipe, and for units that send stderr to a file on purpose.
  const char* stream = std::getenv("JOURNAL_STREAM");
  if (!stream || !*stream) return false;
  struct stat st {};
  if (::fstat(STDERR_FILENO, &st) != 0) return false;
  return JournalStreamNames(stream, static_cast<uint64_t>(st.st_dev), static_cast<uint64_t>(st.st_ino));
}

std::shared_ptr<spdlog::logger> MakeServiceLogger(const std::string& service, bool to_journal) {
  if (to_journal) {
    auto sink = std::make_shared<spdlog::sinks::systemd_sink_mt>("wsr-" + service, /*enable_formatting=*/false);
    return std::make_shared<spdlog::logger>(service, std::move(sink));
  }
  auto logger = std::make_shared<spdlog::logger>(service, std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n[%P] %l: %v");
  return logger;
}

namespace {

class SpdlogConsumer : public fdds::LogConsumer {
 public:
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}
  void Consume(const fdds::Log::Entry& entry) override {
    const spdlog::level::level_enum level = entry.kind == fdds::Log::Kind::Error     ? spdlog::level::err
                                            : entry.kind == fdds::Log::Kind::Warning ? spdlog::level::warn
                                                                                     : spdlog::level::debug;
    logger_->log(level, "fastdds {}: {}", entry.context.category ? entry.context.category : "?", entry.message);
  }

 private:
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace

FastDdsLogRoute::FastDdsLogRoute(std::shared_ptr<spdlog::logger> logger) {
  const spdlog::level::level_enum level = logger->level();
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>(std::move(logger)));
  fdds::Log::SetVerbosity(level <= spdlog::level::trace   ? fdds::Log::Kind::Info
                          : level <= spdlog::level::debug ? fdds::Log::Kind::Warning
                                                          : fdds::Log::Kind::Error);
}

FastDdsLogRoute::~FastDdsLogRoute() {
  Flush();
  fdds::Log::ClearConsumers();
}

void FastDdsLogRoute::Flush() { fdds::Log::Flush(); }

}  // namespace wsr::service
