#pragma once
// The bodies of the libFuzzer harnesses (tests/fuzz/*_fuzz.cpp). Each harness file defines
// LLVMFuzzerTestOneInput only when built as a fuzz target (ARGUS_FUZZ_ENTRY); the regression
// test (fuzz_regression_test.cpp) calls the same functions on every corpus and regression file.
// They return 0; a broken invariant aborts (what libFuzzer and the gtest both see as a crash).

#include <cstddef>
#include <cstdint>
#include <string>

namespace argus::fuzz {

/// The bytes as an .mcap file: every read path of common/record (scan, quick scan, early stop,
/// bag info, recovery and a re-scan of the recovered file, IDL schemas and CDR -> JSON).
int mcap_reader(const uint8_t* data, size_t size);
/// First byte: which IDL type; the rest: its CDR bytes, through the generated code
/// (dds::decode_cdr) and the generic IDL decoder (idl::cdr_to_json).
int cdr_decode(const uint8_t* data, size_t size);
/// First byte: which service config; the rest: protobuf text format through the one loader.
int config_loader(const uint8_t* data, size_t size);

/// A path unique to this process for a scratch file ("/dev/shm/argus-fuzz-<pid>-<tag>").
std::string scratch_path(const std::string& tag);
/// Writes `size` bytes to `path` (aborts if it cannot).
void write_file(const std::string& path, const uint8_t* data, size_t size);
/// Prints `what` and aborts: an invariant of the code under test does not hold.
[[noreturn]] void fail(const std::string& what);

}  // namespace argus::fuzz

/// libFuzzer's entry point calling `body`, in the fuzz target build only (ARGUS_FUZZ_ENTRY).
#ifdef ARGUS_FUZZ_ENTRY
#define ARGUS_FUZZ_TARGET(body) \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return body(data, size); }
#else
#define ARGUS_FUZZ_TARGET(body)
#endif
