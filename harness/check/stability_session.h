// The stability suite's device path (harness/check/stability.h
// DeviceRenderer) over harness/session.h: `octbench stability --device gpu`
// runs it on the GPU, the tests on the CPU (the same plumbing, bit for bit
// the CPU twin). Orbit jobs are frames of their run, ray jobs frames through
// their explicit ray camera; one session per volume, kept for the case's
// jobs. In octbench_app (it needs Session).
#pragma once

#include "harness/check/stability.h"
#include "harness/session.h"

#include <memory>
#include <string>

namespace oct::stability {

class SessionRenderer final : public DeviceRenderer {
public:
    // device: Cpu or Gpu; cpu: the CPU session's threads (its precision is float).
    explicit SessionRenderer(Device device, const CpuOptions& cpu = {}) : mDevice(device), mCpu(cpu) {}

    std::string label() const override { return deviceName(mDevice); }
    const std::string& deviceLabel() const { return mName; }  // the first session's (the GPU's name)

    // A job the device cannot run (an upload or launch error) gives an image
    // with `error` set: that case fails, the others still run.
    DeviceImage render(RendererKind kind, const Job& job, bool masks) override;

    // Drops the case's session and volume.
    void endCase() { mOpen.reset(), mPrepared.reset(), mVolume.reset(), mOpenError.clear(); }

private:
    Session& session(const std::shared_ptr<const AnyVolume>& vp);

    Device mDevice;
    CpuOptions mCpu;
    // The volume the last job used (a case's jobs come grouped by volume),
    // held so that a later one never reuses its address; one that could not
    // be opened is not retried.
    std::shared_ptr<const AnyVolume> mVolume;
    std::string mOpenError;
    std::unique_ptr<PreparedVolume> mPrepared;
    std::unique_ptr<Session> mOpen;
    std::string mName;
};

}  // namespace oct::stability
