// Decodes serialized samples (XCDR1, little-endian, as Cyclone writes lfh's final types)
// straight into lfh's C++ types: one copy from the receive buffer, where Cyclone's own
// deserializer followed by a C -> C++ copy would make two (docs/PERFORMANCE.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/messages.hpp"

namespace lfh::cdr {

// True when `data` starts with an encapsulation this decoder reads (CDR_LE, XCDR1).
bool decodable(const uint8_t* data, size_t size);

// The schema_version member (first in every topic type, in XCDR1 and XCDR2 alike); 0 when too short.
uint32_t schema_version(const uint8_t* data, size_t size);

// Each returns false (leaving `out` unspecified) when the bytes are not a valid sample. The
// layout is the sample's own schema_version's: a sample of an older version reads with the
// fields it did not have left at their defaults (lfh-upgrade's input).
bool decode(const uint8_t* data, size_t size, TrajectoryGroup& out);
bool decode(const uint8_t* data, size_t size, HindsightGroup& out);
bool decode(const uint8_t* data, size_t size, PolicyWeights& out);
bool decode(const uint8_t* data, size_t size, Status& out);
bool decode(const uint8_t* data, size_t size, WorkOrder& out);

}  // namespace lfh::cdr
