#pragma once
// Content checksums for comparing payloads across processes and runs (tests, probes, diffs).

#include <cstddef>
#include <cstdint>
#include <span>

namespace argus {

/// 64-bit FNV-1a of a byte range. Not cryptographic; stable across machines and runs.
[[nodiscard]] uint64_t fnv1a64(std::span<const uint8_t> bytes);

}  // namespace argus
