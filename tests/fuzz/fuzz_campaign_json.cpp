// libFuzzer target: remora::fuzz::campaign_json (see fuzz_inputs.h). Built with REMORA_FUZZ=ON (clang).
#include <cstddef>
#include <cstdint>

#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  remora::fuzz::campaign_json(remora::fuzz::as_text(data, size));
  return 0;
}
