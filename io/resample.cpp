// Trilinear resampling, separable and streaming: for each output z slice a
// worker blends two input slices row by row (only the input rows the slice's
// output rows need, two cached at a time), blends those two rows in y, then
// samples the row in x. The tensor-product order gives the trilinear value of
// core/volume.h's reconstruction; doubles carry every input type exactly.
#include "io/resample.h"

#include "core/octree.h"
#include "core/parallel.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <vector>

namespace oct {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& why) { throw InputError(name + ": " + why); }

std::string dimsText(const Dims3& d) {
    return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

// Where output voxel j of m samples an axis of n voxels: between input voxels
// i0 and i1 at fraction f. Integer arithmetic, so a lattice coordinate has
// f == 0 and i1 == i0 exactly (corners, the identity, integer factors).
struct AxisMap {
    std::vector<int64_t> i0, i1;
    std::vector<double> f;

    AxisMap(int64_t n, int64_t m) : i0(std::size_t(m)), i1(std::size_t(m)), f(std::size_t(m)) {
        for (int64_t j = 0; j < m; ++j) {
            const int64_t q = j * (n - 1);  // < 2^32: both factors <= 65536
            const int64_t i = q / (m - 1), r = q % (m - 1);
            i0[std::size_t(j)] = i;
            i1[std::size_t(j)] = r ? i + 1 : i;
            f[std::size_t(j)] = r ? double(r) / double(m - 1) : 0.0;
        }
    }
};

// a + f (b - a), exactly a where f == 0: for finite a and b that needs no
// test (integer data); float data may hold inf, where 0 * inf is NaN.
template <typename V>
inline double lerp(double a, double b, double f) {
    if constexpr (std::is_integral_v<V>) return a + f * (b - a);
    else return f == 0.0 ? a : a + f * (b - a);
}

template <typename V>
void resampleTyped(const HostVolume& in, HostVolume& out, int threads) {
    const int64_t nx = in.dims[0], ny = in.dims[1];
    const int64_t mx = out.dims[0], my = out.dims[1], mz = out.dims[2];
    const AxisMap ax(nx, mx), ay(ny, my), az(in.dims[2], mz);
    const V* src = reinterpret_cast<const V*>(in.data.data());
    V* dst = reinterpret_cast<V*>(out.data.data());

    // Per thread: two z-blended input rows (tags: input row index, -1
    // empty) and the y-blended row, 3 * nx doubles.
    std::vector<std::vector<double>> scratch(std::size_t(std::max(threads, 1)));
    parallelChunks(threads, mz, 1, [&](int t, int64_t z, int64_t) {
        std::vector<double>& rows = scratch[std::size_t(t)];
        rows.resize(std::size_t(3 * nx));
        double* const slot[2] = {rows.data(), rows.data() + nx};
        double* const yrow = rows.data() + 2 * nx;
        const std::size_t zs = std::size_t(z);
        const V* s0 = src + std::size_t(az.i0[zs]) * std::size_t(ny * nx);
        const V* s1 = src + std::size_t(az.i1[zs]) * std::size_t(ny * nx);
        const double fz = az.f[zs];
        int64_t tag[2] = {-1, -1};
        // The z-blended input row y, evicting the slot not holding `keep`.
        auto zrow = [&](int64_t y, int64_t keep) -> const double* {
            for (int s = 0; s < 2; ++s)
                if (tag[s] == y) return slot[s];
            const int s = tag[0] == keep ? 1 : 0;
            const V* a = s0 + std::size_t(y * nx);
            const V* b = s1 + std::size_t(y * nx);
            double* r = slot[s];
            if (fz == 0.0)
                for (int64_t x = 0; x < nx; ++x) r[x] = double(a[x]);
            else
                for (int64_t x = 0; x < nx; ++x) r[x] = lerp<V>(double(a[x]), double(b[x]), fz);
            tag[s] = y;
            return r;
        };
        V* outSlice = dst + zs * std::size_t(my * mx);
        for (int64_t y = 0; y < my; ++y) {
            const std::size_t ys = std::size_t(y);
            const double fy = ay.f[ys];
            const double* r0 = zrow(ay.i0[ys], ay.i1[ys]);
            const double* row = r0;
            if (fy != 0.0) {
                const double* r1 = zrow(ay.i1[ys], ay.i0[ys]);
                for (int64_t x = 0; x < nx; ++x) yrow[x] = lerp<V>(r0[x], r1[x], fy);
                row = yrow;
            }
            V* o = outSlice + ys * std::size_t(mx);
            for (int64_t x = 0; x < mx; ++x) {
                const std::size_t xs = std::size_t(x);
                o[x] = toVoxel<V>(lerp<V>(row[ax.i0[xs]], row[ax.i1[xs]], ax.f[xs]));
            }
        }
    });
}

}  // namespace

HostVolume resampleTrilinear(const HostVolume& in, const Dims3& dims, int threads) {
    const std::string name = in.source.empty() ? std::string("volume")
                                               : std::filesystem::path(in.source).filename().string();
    const uint64_t inBytes = checkedVolumeBytes(name, in.dims, in.type);
    if (in.data.size() != inBytes)
        fail(name, "volume holds " + std::to_string(in.data.size()) + " bytes, its dims and type need " +
                       std::to_string(inBytes));
    for (int a = 0; a < 3; ++a)
        if (!(std::isfinite(in.spacing[a]) && in.spacing[a] > 0))
            fail(name, "spacing on axis " + std::to_string(a) + " must be finite and > 0");
    const uint64_t outBytes = checkedVolumeBytes(name + ": resample to " + dimsText(dims), dims.data(), in.type);

    HostVolume out;
    out.type = in.type;
    out.source = in.source;
    for (int a = 0; a < 3; ++a) {
        out.dims[a] = dims[std::size_t(a)];
        // The ratio first: exactly 1 for an unchanged axis, so its spacing is kept bit for bit.
        out.spacing[a] = in.spacing[a] * (double(in.dims[a] - 1) / double(out.dims[a] - 1));
    }
    try {
        out.data.resize(std::size_t(outBytes));
    } catch (const std::bad_alloc&) {
        fail(name, "resample to " + dimsText(dims) + ": cannot allocate " + std::to_string(outBytes) + " bytes");
    }
    threads = threadCount(threads);
    switch (in.type) {
        case VoxelType::U8: resampleTyped<uint8_t>(in, out, threads); break;
        case VoxelType::I16: resampleTyped<int16_t>(in, out, threads); break;
        case VoxelType::U16: resampleTyped<uint16_t>(in, out, threads); break;
        case VoxelType::F32: resampleTyped<float>(in, out, threads); break;
    }
    return out;
}

namespace {

// Printable ASCII only, bounded: the spec is user input quoted in messages.
std::string quoted(const std::string& s) {
    std::string out = "'";
    for (char c : s.substr(0, 64)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out + (s.size() > 64 ? "...'" : "'");
}

// A whole-token integer in [2, 65536]; `what` names the token in messages.
int64_t parseSide(const std::string& name, const std::string& token, const std::string& what) {
    int64_t v = 0;
    const char* end = token.data() + token.size();
    auto [p, ec] = std::from_chars(token.data(), end, v);
    if (token.empty() || ec == std::errc::invalid_argument || p != end)
        fail(name, what + " " + quoted(token) + " is not a positive integer");
    if (ec == std::errc::result_out_of_range || v > kMaxVolumeDim)
        fail(name, what + " " + quoted(token) + " exceeds " + std::to_string(kMaxVolumeDim));
    if (v < kMinVolumeDim) fail(name, what + " " + quoted(token) + " is below 2 (a trilinear cell needs 2 voxels)");
    return v;
}

Dims3 parseDimsWith(const std::string& name, const std::string& text, char sep) {
    const std::size_t count = std::size_t(std::count(text.begin(), text.end(), sep)) + 1;
    if (count != 3)
        fail(name, "expected 3 sizes separated by '" + std::string(1, sep) + "', got " + std::to_string(count));
    Dims3 d{};
    std::size_t start = 0;
    for (int a = 0; a < 3; ++a) {
        const std::size_t stop = a < 2 ? text.find(sep, start) : text.size();
        d[std::size_t(a)] = parseSide(name, text.substr(start, stop - start), "size on axis " + std::to_string(a));
        start = stop + 1;
    }
    return d;
}

}  // namespace

ScaledSpec parseScaledSpec(const std::string& spec) {
    const std::string name = "dataset " + quoted(spec);
    const std::size_t at = spec.rfind('@');
    if (at == std::string::npos) fail(name, "expected NAME@N (longest side) or NAME@XxYxZ");
    ScaledSpec s;
    s.name = spec.substr(0, at);
    const std::string scale = spec.substr(at + 1);
    if (s.name.empty()) fail(name, "no dataset name before '@'");
    if (scale.empty()) fail(name, "no size after '@' (expected N or XxYxZ)");
    if (scale.find('x') != std::string::npos) s.dims = parseDimsWith(name, scale, 'x');
    else s.longest = parseSide(name, scale, "longest side");
    return s;
}

Dims3 targetDims(const ScaledSpec& spec, const Dims3& source) {
    return spec.longest > 0 ? scaledDims(source, spec.longest) : spec.dims;
}

Dims3 parseDims(const std::string& text) {
    const std::string name = "dims " + quoted(text);
    return parseDimsWith(name, text, text.find('x') != std::string::npos ? 'x' : ',');
}

Dims3 scaledDims(const Dims3& dims, int64_t longest) {
    const std::string name = "scale " + dimsText(dims) + " to longest side " + std::to_string(longest);
    for (int a = 0; a < 3; ++a)
        if (dims[std::size_t(a)] < kMinVolumeDim || dims[std::size_t(a)] > kMaxVolumeDim)
            fail(name, "size " + std::to_string(dims[std::size_t(a)]) + " on axis " + std::to_string(a) +
                           " is outside [2, 65536]");
    if (longest < kMinVolumeDim || longest > kMaxVolumeDim) fail(name, "the longest side must be in [2, 65536]");
    const int64_t big = std::max({dims[0], dims[1], dims[2]});
    Dims3 out{};
    for (int a = 0; a < 3; ++a) {
        // round(d * longest / big), halves up, in integers (< 2^33)
        const int64_t d = (2 * dims[std::size_t(a)] * longest + big) / (2 * big);
        out[std::size_t(a)] = std::max<int64_t>(d, kMinVolumeDim);
    }
    return out;
}

MemoryEstimate estimateMemory(const Dims3& dims, VoxelType type, int macroLevels, uint64_t sourceBytes) {
    const std::string name = dimsText(dims) + " " + voxelTypeName(type);
    MemoryEstimate e;
    e.volumeBytes = checkedVolumeBytes(name, dims.data(), type);
    OctreeLayout layout;
    if (macroLevels < kMinMacroLevels || macroLevels > kMaxMacroLevels)
        fail(name, "macro levels " + std::to_string(macroLevels) + " outside [" + std::to_string(kMinMacroLevels) +
                       ", " + std::to_string(kMaxMacroLevels) + "]");
    if (!makeOctreeLayout(Int3{int(dims[0]), int(dims[1]), int(dims[2])}, macroLevels, layout))
        fail(name, "the octree with " + std::to_string(macroLevels) + "-level macro cells would be deeper than " +
                       std::to_string(kMaxTreeDepth) + " levels; use larger macro cells");
    const uint64_t vb = voxelBytes(type);
    e.treeDepth = layout.depth;
    e.treeBytes = octreeFootprintBytes(layout, vb);
    const uint64_t nodes = layout.nodeCount(), rowsOf2D = (nodes + layout.width2D - 1) / layout.width2D;
    e.treeBytes2D = uint64_t(layout.width2D) * rowsOf2D * 2 * vb;
    e.hostBytes = sourceBytes + e.volumeBytes + e.treeBytes;
    e.deviceBytes = e.volumeBytes + std::max(e.treeBytes, e.treeBytes2D);
    return e;
}

}  // namespace oct
