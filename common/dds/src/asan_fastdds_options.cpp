// Sanitizer builds only (WSR_SANITIZE; wsr_dds adds this file to every executable that links it): the
// AddressSanitizer defaults of a process that contains Fast DDS. ASAN_OPTIONS from the environment still
// applies on top, flag by flag.
//
// new_delete_type_mismatch=0: Debian's libfastrtps 2.9 deletes every RTPSWriter with a size other than
// the one it was allocated with (RTPSWriter::~RTPSWriter, reached whenever a DataWriter is deleted),
// inside the library, not in our code. ASan's suppression files cannot name this report (they match
// only interceptor reports, ODR violations and, for LeakSanitizer, leaks), so the check is turned off
// here, in the processes that load libfastrtps and nowhere else: the pure core, the CLI without DDS,
// the capture sources and every test that does not link Fast DDS keep it.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
