// The bench's device scenes: volumes (and their resampled name@N copies)
// loaded once, the prepared volume and GPU Session (harness/session.h) of
// the last (dataset, levels, placement) kept, which is what consecutive
// benchmarks share.
#pragma once

#include "harness/cpu/cpu_render.h"
#include "harness/data_dir.h"
#include "harness/session.h"
#include "io/resample.h"
#include "io/volume_io.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace oct {

inline std::string fileStem(const std::string& file) {
    std::string s = file.substr(file.find_last_of('/') + 1);
    return s.substr(0, s.find('.'));
}

// Volumes stay loaded (the shared data is small); the prepared volume and
// the session are kept for the last (dataset, levels, placement) only,
// which is what consecutive benchmarks share, so device memory holds one
// scene at a time.
class SceneCache {
public:
    // `name` is a file stem of harness/datasets.h, or stem@N / stem@XxYxZ:
    // that volume resampled (io/resample.h) on first use and kept; the GPU
    // session of run's macro levels and placement (its prepare() sets each
    // run's launch).
    Session& get(const std::string& dir, const std::string& name, const std::string& file, const RunSpec& run) {
        const int levels = run.macroLevels;
        const std::string prepKey = name + "/L" + std::to_string(levels);
        const std::string devKey = prepKey + "/" + placementLabel(run.placement);
        if (mDeviceKey == devKey) return *mDevice;
        mDevice.reset();
        mDeviceKey.clear();
        if (mPreparedKey != prepKey) {
            mPrepared.reset();
            mPrepared = PreparedVolume::create(volume(dir, name, file), levels);
            mPreparedKey = prepKey;
        }
        mDevice = Session::open(Device::Gpu, *mPrepared, run);
        mDeviceKey = devKey;
        return *mDevice;
    }

    // Frees the device scene (the prepared volume stays), e.g. before the
    // auto calibration uploads its own (harness/auto/auto_select.h).
    void dropDevice() {
        mDevice.reset();
        mDeviceKey.clear();
    }

    // The host volume of `name`, loaded (and resampled) once.
    std::shared_ptr<const HostVolume> volume(const std::string& dir, const std::string& name, const std::string& file) {
        auto& v = mVolumes[name];
        if (v) return v;
        const std::string path = dataDirectory(dir) + "/" + file;
        if (!std::filesystem::exists(path)) throw InputError(path + ": no such file (set --data DIR)");
        auto t0 = std::chrono::steady_clock::now();
        auto since = [&t0] {
            const auto t = std::chrono::steady_clock::now();
            const double ms = std::chrono::duration<double, std::milli>(t - t0).count();
            t0 = t;
            return ms;
        };
        auto source = std::make_shared<HostVolume>(loadVolume(path));
        mTimes[name] = {since(), 0.0};
        if (name.find('@') == std::string::npos) return v = source;
        const Dims3 src{source->dims[0], source->dims[1], source->dims[2]};
        const Dims3 dims = targetDims(parseScaledSpec(name), src);
        const MemoryEstimate m = estimateMemory(dims, source->type, kMaxMacroLevels, source->byteSize());
        std::fprintf(stderr, "octbench-bench: %s: resampling %s to %lldx%lldx%lld (%.0f MiB on the device at most)\n",
                     name.c_str(), file.c_str(), (long long)dims[0], (long long)dims[1], (long long)dims[2],
                     double(m.deviceBytes) / (1 << 20));
        auto scaled = std::make_shared<HostVolume>(resampleTrilinear(*source, dims));
        mTimes[name].resampleMs = since();
        scaled->source = name;
        mVolumes.erase(fileStem(file));  // one large volume in host memory at a time
        return v = scaled;
    }

    // How long `name` took to load and (name@...) to resample, apart from
    // the octree build and the upload (SceneFacts).
    struct VolumeTimes {
        double loadMs = 0, resampleMs = 0;
    };
    VolumeTimes times(const std::string& name) const {
        auto it = mTimes.find(name);
        return it == mTimes.end() ? VolumeTimes{} : it->second;
    }

private:
    std::map<std::string, std::shared_ptr<const HostVolume>> mVolumes;
    std::map<std::string, VolumeTimes> mTimes;
    std::string mPreparedKey, mDeviceKey;
    std::unique_ptr<PreparedVolume> mPrepared;
    std::unique_ptr<Session> mDevice;
};

}  // namespace oct
