#include "harness/scenes.h"

#include <cmath>
#include <cstring>

namespace oct {

HostVolume makeMarschnerLobb(int n) {
    if (n < 2 || n > 1024) throw InputError("builtin:marschner-lobb: size must be in 2..1024, got " + std::to_string(n));
    HostVolume v;
    v.dims[0] = v.dims[1] = v.dims[2] = n;
    v.type = VoxelType::F32;
    v.source = "builtin:marschner-lobb:" + std::to_string(n);
    v.data.resize(v.byteSize());
    const double fm = 6.0, alpha = 0.25, pi = 3.14159265358979323846;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                double x = -1.0 + 2.0 * i / (n - 1), y = -1.0 + 2.0 * j / (n - 1), z = -1.0 + 2.0 * k / (n - 1);
                double r = std::sqrt(x * x + z * z);  // y is up, the orbit axis
                double rho = std::cos(2.0 * pi * fm * std::cos(pi * r / 2.0));
                float val = float((1.0 - std::sin(pi * y / 2.0) + alpha * (1.0 + rho)) / (2.0 * (1.0 + alpha)));
                std::memcpy(&v.data[((std::size_t(k) * n + j) * n + i) * 4], &val, 4);
            }
    return v;
}

HostVolume loadVolumeOrBuiltin(const std::string& spec) {
    const std::string ml = std::string(kBuiltinPrefix) + "marschner-lobb";
    if (spec == ml) return makeMarschnerLobb(41);
    if (spec.rfind(ml + ":", 0) == 0) {
        std::string n = spec.substr(ml.size() + 1);
        char* end = nullptr;
        long v = std::strtol(n.c_str(), &end, 10);
        if (n.empty() || *end != '\0') throw InputError(spec + ": size is not a number");
        return makeMarschnerLobb(int(std::max(-1L, std::min(v, 100000L))));
    }
    if (spec.rfind(kBuiltinPrefix, 0) == 0) throw InputError(spec + ": unknown built-in scene (have: " + ml + "[:N])");
    return loadVolume(spec);
}

}  // namespace oct
