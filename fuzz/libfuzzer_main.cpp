// The libFuzzer entry point of one target; MOGRA_FUZZ_TARGET names its function in
// fuzz_targets.h (fuzz/CMakeLists.txt builds one executable per target).
#include "fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mogra::fuzz::MOGRA_FUZZ_TARGET(data, size);
}
