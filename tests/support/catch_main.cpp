// The one Catch2 main object every test executable links. A passing run removes its scratch
// folder; a failing one keeps it (the children's logs) and says where.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "tests/support/process.hpp"

int main(int argc, char** argv) {
  const int failed = Catch::Session().run(argc, argv);
  lfh::test::end_scratch(failed == 0);
  return failed;
}
