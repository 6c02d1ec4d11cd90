// Shared by the fuzz targets: a private temporary directory holding two small
// data files that detached headers and sidecars may name, so the file-reading
// paths are exercised too. The loaders only ever read; nothing is written
// after setup, and
// the directory is removed at exit.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace fuzz {

inline void writeFile(const std::string& path, const std::string& bytes) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) std::abort();
    std::fclose(f);
}

// "<tmp>/octbench-fuzz-XXXXXX" with ramp_i16.raw (the 5x4x3 int16 ramp of
// tests/data, little endian), ramp_i16_be.raw (big endian) and d8.raw
// (8 bytes, a 2x2x2 uint8 volume).
inline const std::string& dataDir() {
    static const std::string dir = [] {
        const char* t = std::getenv("TMPDIR");
        std::string templ = std::string(t && *t ? t : "/tmp") + "/octbench-fuzz-XXXXXX";
        if (!mkdtemp(templ.data())) std::abort();
        std::string le, be;
        for (int z = 0; z < 3; ++z)
            for (int y = 0; y < 4; ++y)
                for (int x = 0; x < 5; ++x) {
                    unsigned u = unsigned(x + 10 * y + 100 * z - 150) & 0xffff;
                    le += {char(u & 0xff), char(u >> 8)};
                    be += {char(u >> 8), char(u & 0xff)};
                }
        writeFile(templ + "/ramp_i16.raw", le);
        writeFile(templ + "/ramp_i16_be.raw", be);
        writeFile(templ + "/d8.raw", std::string("\x00\x10\x20\x30\x40\x50\x60\x70", 8));
        return templ;
    }();
    static const bool cleanup = std::atexit([] { std::filesystem::remove_all(dir); }) == 0;
    (void)cleanup;
    return dir;
}

}  // namespace fuzz
