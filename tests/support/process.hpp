// Test support: lfh binaries as separate processes, a scratch folder per test process.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/subprocess.hpp"

namespace lfh::test {

// Path of a binary in build/bin.
std::string bin(const std::string& name);
// A fresh scratch directory for this test process, made on first use.
std::string scratch_dir();
// At the end of the test process: removes the scratch directory if `passed`, else prints its path.
void end_scratch(bool passed);

// A child process whose output lands in scratch_dir().
class Process : public Subprocess {
 public:
  explicit Process(std::vector<std::string> argv) : Subprocess(std::move(argv), scratch_dir()) {}
};

// A transport config on its own domain: each test case has its own, so ctest -j runs them
// side by side.
TransportConfig on_domain(uint32_t id);

// Runs to completion and returns the exit code (or -1 on timeout).
int run(const std::vector<std::string>& argv, std::string* out = nullptr, std::string* err = nullptr,
        std::chrono::milliseconds timeout = std::chrono::seconds(60));

}  // namespace lfh::test
