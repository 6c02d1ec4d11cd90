// The stability suite's device path over harness/session.h (stability_session.h).
#include "harness/check/stability_session.h"

#include "gpu/error.h"

#include <exception>

namespace oct::stability {

DeviceImage SessionRenderer::render(RendererKind kind, const Job& job, bool masks) {
    DeviceImage img;
    try {
        Session& s = session(job.volume);
        RunSpec run;
        run.renderer = kind;
        run.macroLevels = mPrepared->layout().macroLevels;
        run.params.iso = job.iso;
        run.params.cellMasks = masks;
        run.width = job.camera.width;
        run.height = job.camera.height;
        run.camera = job.orbitParams;
        // Orbit jobs framed by the device's own recipe (core/scene.h), ray jobs through their camera.
        Frame f = job.orbit ? s.frame(run) : s.frame(run, job.camera);
        img.rgba = std::move(f.rgba);
        img.capHits = f.counters.capHits();
    } catch (const std::exception& e) {
        img.error = e.what();
    }
    return img;
}

Session& SessionRenderer::session(const std::shared_ptr<const AnyVolume>& vp) {
    if (mVolume != vp) {
        endCase();
        mVolume = vp;
        try {
            mPrepared = PreparedVolume::create(hostVolume(*vp), macroLevels(*vp));
            mOpen = Session::open(mDevice, *mPrepared, RunSpec{}, mCpu);
            if (mName.empty()) mName = mOpen->deviceLabel();
        } catch (const std::exception& e) {
            mOpenError = e.what();
        }
    }
    if (!mOpenError.empty()) throw GpuError(mOpenError);
    return *mOpen;
}

}  // namespace oct::stability
