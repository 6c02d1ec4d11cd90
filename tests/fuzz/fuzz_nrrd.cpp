// libFuzzer target for the NRRD reader: any input must load or end in one
// oct::InputError. Anything else (another exception, a sanitizer report, a
// leak, an allocation past -rss_limit_mb) is a bug. Build and run: scripts/fuzz.sh.
#include "io/volume_io.h"
#include "tests/fuzz/fuzz_common.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    try {
        oct::HostVolume v = oct::parseNrrd(data, size, fuzz::dataDir(), "fuzz.nrrd");
        if (v.data.size() != v.byteSize()) __builtin_trap();  // a loaded volume is consistent
    } catch (const oct::InputError&) {
    }
    return 0;
}
