#pragma once
// Where a service's log goes: one spdlog logger per service, to the systemd journal (with each
// message's severity) when stderr is the journal, else to stderr as text; and Fast DDS's own log
// routed into that logger instead of Fast DDS's coloured console output.

#include <cstdint>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace wsr::service {

// True when $JOURNAL_STREAM ("DEV:INODE", set by systemd for a unit whose stderr is the journal)
// names the file that stderr is. A child whose stderr is a pipe or file inherits the variable but
// not the stream, so it keeps logging text.
bool StderrIsJournal();
// The test behind it: 'journal_stream' is "DEV:INODE" in decimal and names (dev, inode).
bool JournalStreamNames(const std::string& journal_stream, uint64_t dev, uint64_t inode);

// The service's logger, named 'service': journal (SYSLOG_IDENTIFIER wsr-<service>, no timestamp of
// its own: the journal adds one) or stderr text "DATE TIME service[pid] level: message".
std::shared_ptr<spdlog::logger> MakeServiceLogger(const std::string& service, bool to_journal);

// While alive, Fast DDS log entries go to 'logger' ("fastdds CATEGORY: message"; Fast DDS errors as
// errors, warnings as warnings, infos as debug), and Fast DDS's verbosity follows the logger's level
// (warnings from debug on, infos at trace; else errors only, Fast DDS's default). On destruction it
// flushes what Fast DDS queued and detaches.
class FastDdsLogRoute {
 public:
  explicit FastDdsLogRoute(std::shared_ptr<spdlog::logger> logger);
  ~FastDdsLogRoute();
  FastDdsLogRoute(const FastDdsLogRoute&) = delete;
  FastDdsLogRoute& operator=(const FastDdsLogRoute&) = delete;
  // Waits until Fast DDS's log thread has handed over every queued entry.
  static void Flush();
};

}  // namespace wsr::service
