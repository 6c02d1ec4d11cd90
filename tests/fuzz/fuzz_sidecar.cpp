// libFuzzer target for the raw + JSON sidecar reader: the input is the JSON
// text; "file" may name the small raw files of fuzz_common.h. Any input must
// load or end in one oct::InputError. Build and run: scripts/fuzz.sh.
#include "io/volume_io.h"
#include "tests/fuzz/fuzz_common.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    try {
        oct::HostVolume v = oct::parseRawSidecar(std::string(reinterpret_cast<const char*>(data), size),
                                                 fuzz::dataDir(), "fuzz.json");
        if (v.data.size() != v.byteSize()) __builtin_trap();
    } catch (const oct::InputError&) {
    }
    return 0;
}
