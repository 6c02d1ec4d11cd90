// The command-line vocabulary shared by octbench and octbench-bench (CLI11
// in both): one parser each for sizes, renderer names and lists, shards,
// macro levels, the iso test and the device, and the option groups several
// commands share. Parsers throw CLI::ValidationError naming the flag.
#pragma once

#include "harness/backend.h"
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"

#include <CLI/CLI.hpp>

#include <map>
#include <string>
#include <vector>

namespace oct {

// "a,b,,c" -> {a, b, c}.
std::vector<std::string> splitList(const std::string& s);

// A finite number that fills the whole of s -> v; false otherwise.
bool fullNumber(const std::string& s, double& v);
// "WxH" -> w, h (both >= 1); false on anything else. The one WxH parser.
bool parseWxH(const std::string& s, int& w, int& h);
// An image size: WxH with 1..16384 each.
void parseSize(const std::string& flag, const std::string& s, int& w, int& h);
// A block shape: WxH with W*H <= 1024 -> blockX, blockY; false otherwise.
bool parseBlockShape(const std::string& s, LaunchConfig& c);
// One renderer name, or "all".
std::vector<RendererKind> parseRenderers(const std::string& flag, const std::string& s);
// A comma-separated list of renderer names or "all" items.
std::vector<RendererKind> parseRendererList(const std::string& flag, const std::string& s);
// "all" or comma-separated levels, each 2..5.
std::vector<int> parseMacroLevels(const std::string& flag, const std::string& s);
// "i/N" with 0 <= i < N; throws std::invalid_argument (a run-time error, exit 1).
void parseShard(const std::string& flag, const std::string& s, int& index, int& count);
IsoTest parseIsoTest(const std::string& flag, const std::string& s);
// float | double (CPU only: the GPU kernels are float).
Precision parsePrecision(const std::string& flag, const std::string& s);
// lit | flat: ShadingParams::lit (core/shading.h).
bool parseShading(const std::string& flag, const std::string& s);
const char* precisionName(Precision p);

// --device cpu|gpu|auto; resolveDevice gives cpu or gpu: "gpu" needs a usable
// GPU and is refused otherwise; "auto" takes the GPU when there is one and
// says why not when not.
// The option is a string checked by CLI11 (cpu, gpu or auto, default auto).
void addDeviceOption(CLI::App* c, std::string& d);
Device parseDevice(const std::string& s);
Device resolveDevice(Device d);

// GPU options of render/run: the placement, and the launch axes'
// (harness/launch_axes.h) texts by key, as their options give them
// (addGpuOptions enters each one's default; an absent key is
// LaunchConfig's). Ignored on the CPU but the axes the CPU loop reads.
struct GpuOptions {
    std::string placement = "tex3d-tex2d";
    std::map<std::string, std::string> launch;
};
void addGpuOptions(CLI::App* c, GpuOptions& g);
Placement parsePlacementOption(const std::string& flag, const std::string& s);
// Every launch axis' text onto a LaunchConfig, then the launch's rules (launchProblem), each reported on its option.
LaunchConfig parseLaunchOption(const GpuOptions& g);

// --kernel auto|generic (core/spec.h): the scene's specialised kernel when
// the curated set has one, or the generic one. Default auto.
void addKernelOption(CLI::App* c, std::string& k);
KernelRequest parseKernelRequest(const std::string& flag, const std::string& s);
const char* kernelRequestName(KernelRequest r);

// Every renderer's declared knobs (variants/params.h) as options writing
// into `knobs`: --march-step, --stackless-threshold, ... with each
// renderer's name before its help; applyRendererParams (variants.h) then
// copies them into the RenderParams a render uses.
void addRendererParamOptions(CLI::App* c, RenderParams& knobs);

// VOLUME (a file or builtin:marschner-lobb[:N]) and --iso V, both required:
// the scene of render, error, steps, probe and verify.
void addSceneOptions(CLI::App* c, std::string& volume, float& iso);

// --size WxH, --angle DEG, --elevation DEG (-89..89): the image and orbit
// camera of render, run, steps and probe.
void addViewOptions(CLI::App* c, std::string& size, float& angle, float& elevation);

// --cell-masks off|on (core/cell_mask.h, issue 31): RenderParams::cellMasks.
// Default off: the thesis' variants as the thesis had them.
void addCellMaskOption(CLI::App* c, std::string& m);
bool parseCellMasks(const std::string& flag, const std::string& s);
const char* cellMasksName(bool on);

// --data DIR (default: harness/data_dir.h's resolution).
void addDataOption(CLI::App* c, std::string& dir);

}  // namespace oct
