// Limits a test process to FLUMEN_TEST_THREADS TBB threads, so that ctest can run tests
// side by side with one thread each (tools/run_tests.sh runs ctest -j<cores>).
#include <tbb/global_control.h>

#include <cstdlib>
#include <memory>

namespace {

const std::unique_ptr<tbb::global_control> kThreadLimit = [] {
  const char* value = std::getenv("FLUMEN_TEST_THREADS");
  const int threads = value ? std::atoi(value) : 0;
  return threads > 0 ? std::make_unique<tbb::global_control>(
                           tbb::global_control::max_allowed_parallelism, threads)
                     : nullptr;
}();

}  // namespace
