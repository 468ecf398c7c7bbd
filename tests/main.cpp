// main() of every test program: Catch2's, after the thread setting the sanitizer
// builds need (visatec/engine/parallel_for.hpp).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "visatec/engine/parallel_for.hpp"

int main(int argc, char** argv) {
  visatec::configure_threads_for_sanitizer();
  return Catch::Session().run(argc, argv);
}
