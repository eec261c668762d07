// The browser's input batch (app/web/browser_input): JSON events to the UI's InputEvents.
#include "ceilsim/core/error.h"
#include "web/browser_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const ceilsim::web::InputBatch batch =
        ceilsim::web::ParseInputBatch(std::string_view(reinterpret_cast<const char*>(data), size));
    (void)batch.events.size();
  } catch (const ceilsim::InputError&) {
  }
  return 0;
}
