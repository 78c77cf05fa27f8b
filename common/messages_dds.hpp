// Conversions between lfh's C++ message types and the idlc-generated C types.
//
// Writing: to_c() fills a C struct whose pointers point into the C++ value (no copy) and into
// an Arena that owns the arrays of nested C structs; both must outlive the dds_write call.
// Reading: from_c() deep-copies a (loaned) C sample into a fresh C++ value.
#pragma once

#include <cstring>
#include <memory>
#include <vector>

#include "common/messages.hpp"
#include "lfh.h"

namespace lfh {

// Owns the zero-initialised scratch arrays of one to_c() view.
class Arena {
 public:
  template <class T>
  T* alloc(size_t n) {
    if (n == 0) return nullptr;
    blocks_.push_back(std::make_unique<unsigned char[]>(n * sizeof(T)));  // zeroed
    return reinterpret_cast<T*>(blocks_.back().get());
  }

 private:
  std::vector<std::unique_ptr<unsigned char[]>> blocks_;
};

void to_c(const TrajectoryGroup& in, lfh_TrajectoryGroup& out, Arena& arena);
void to_c(const HindsightGroup& in, lfh_HindsightGroup& out, Arena& arena);
void to_c(const PolicyWeights& in, lfh_PolicyWeights& out, Arena& arena);
void to_c(const Status& in, lfh_Status& out, Arena& arena);
void to_c(const WorkOrder& in, lfh_WorkOrder& out, Arena& arena);

void from_c(const lfh_TrajectoryGroup& in, TrajectoryGroup& out);
void from_c(const lfh_HindsightGroup& in, HindsightGroup& out);
void from_c(const lfh_PolicyWeights& in, PolicyWeights& out);
void from_c(const lfh_Status& in, Status& out);
void from_c(const lfh_WorkOrder& in, WorkOrder& out);

// C type and descriptor of each topic's value type.
template <class Msg>
struct CType;
template <>
struct CType<TrajectoryGroup> {
  using type = lfh_TrajectoryGroup;
  static const dds_topic_descriptor_t* desc() { return &lfh_TrajectoryGroup_desc; }
};
template <>
struct CType<HindsightGroup> {
  using type = lfh_HindsightGroup;
  static const dds_topic_descriptor_t* desc() { return &lfh_HindsightGroup_desc; }
};
template <>
struct CType<PolicyWeights> {
  using type = lfh_PolicyWeights;
  static const dds_topic_descriptor_t* desc() { return &lfh_PolicyWeights_desc; }
};
template <>
struct CType<Status> {
  using type = lfh_Status;
  static const dds_topic_descriptor_t* desc() { return &lfh_Status_desc; }
};
template <>
struct CType<WorkOrder> {
  using type = lfh_WorkOrder;
  static const dds_topic_descriptor_t* desc() { return &lfh_WorkOrder_desc; }
};

}  // namespace lfh
