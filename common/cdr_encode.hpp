// Serializes lfh's C++ types as Cyclone does (XCDR1, little-endian, final types), in the layout
// of a given schema version: what lfh-upgrade writes when a layout changed between versions (a
// sample of an older version decoded by cdr_decode, written again in this build's layout), and
// what the tests use to make samples of an older layout. Byte for byte Cyclone's own output for
// this build's layout (tests/common/test_cdr_decode.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "common/messages.hpp"

namespace lfh::cdr {

// The sample's bytes (the 4-byte encapsulation header first) in the layout of schema version
// `layout`; its schema_version member is written as it is in `m`.
std::vector<uint8_t> encode(const TrajectoryGroup& m, uint32_t layout = kSchemaVersion);
std::vector<uint8_t> encode(const HindsightGroup& m, uint32_t layout = kSchemaVersion);
std::vector<uint8_t> encode(const PolicyWeights& m, uint32_t layout = kSchemaVersion);
std::vector<uint8_t> encode(const Status& m, uint32_t layout = kSchemaVersion);
std::vector<uint8_t> encode(const WorkOrder& m, uint32_t layout = kSchemaVersion);

}  // namespace lfh::cdr
