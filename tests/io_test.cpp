// Tests for io/: the NRRD and raw+JSON loaders (real data, hand-made valid
// files, and a malformed corpus written by the tests themselves, so every case
// is readable here) and the PNG/EXR writers.
#include "harness/data_dir.h"
#include "io/image_io.h"
#include "io/volume_io.h"

#include <gtest/gtest.h>
#include <zlib.h>

#if OCTBENCH_WITH_OIIO
#include <OpenImageIO/imageio.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace oct;

namespace {

const fs::path kTestData = fs::path(oct::repositoryRoot()) / "tests" / "data";
const fs::path kSharedData = oct::dataDirectory();

std::string gzip(const std::string& raw) {
    z_stream zs{};
    EXPECT_EQ(deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);  // +16: gzip wrapper
    std::string out(deflateBound(&zs, uLong(raw.size())) + 32, '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    zs.avail_in = uInt(raw.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

std::string int16Bytes(const std::vector<int16_t>& v, bool big) {
    std::string out;
    for (int16_t x : v) {
        uint16_t u = uint16_t(x);
        char lo = char(u & 0xff), hi = char(u >> 8);
        out += big ? std::string{hi, lo} : std::string{lo, hi};
    }
    return out;
}

// The ramp of tests/data/README.md: v = x + 10y + 100z - 150 on 5x4x3.
int16_t rampValue(int x, int y, int z) { return int16_t(x + 10 * y + 100 * z - 150); }
std::vector<int16_t> rampValues() {
    std::vector<int16_t> v;
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x) v.push_back(rampValue(x, y, z));
    return v;
}

template <typename T>
T voxel(const HostVolume& v, int64_t x, int64_t y, int64_t z) {
    T out;
    std::memcpy(&out, v.data.data() + ((z * v.dims[1] + y) * v.dims[0] + x) * sizeof(T), sizeof(T));
    return out;
}

void expectRamp(const HostVolume& v) {
    ASSERT_EQ(v.type, VoxelType::I16);
    ASSERT_EQ(v.dims[0], 5);
    ASSERT_EQ(v.dims[1], 4);
    ASSERT_EQ(v.dims[2], 3);
    EXPECT_EQ(v.spacing[0], 0.5);
    EXPECT_EQ(v.spacing[1], 0.75);
    EXPECT_EQ(v.spacing[2], 2.0);
    ASSERT_EQ(v.data.size(), v.byteSize());
    ASSERT_EQ(v.byteSize(), 120u);
    for (int z = 0; z < 3; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x) ASSERT_EQ(voxel<int16_t>(v, x, y, z), rampValue(x, y, z)) << x << " " << y << " " << z;
}

// The load must throw InputError naming the file first, with the reason, on
// one line; anything else (no throw, another type) fails.
void expectInputError(const std::function<void()>& load, const std::string& file, const std::string& reason) {
    try {
        load();
        ADD_FAILURE() << "no exception; expected \"" << reason << "\"";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(file + ": ", 0), 0u) << "message does not start with the file name: " << m;
        EXPECT_NE(m.find(reason), std::string::npos) << "expected \"" << reason << "\" in: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line message: " << m;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "wrong exception type, expected InputError: " << e.what();
    } catch (...) {
        ADD_FAILURE() << "non-std exception";
    }
}

HostVolume parseString(const std::string& bytes, const std::string& dir = "", const std::string& name = "mem.nrrd") {
    return parseNrrd(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), dir, name);
}

class IoTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("octbench_io_test_" + std::to_string(getpid()) + "_" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string put(const std::string& name, const std::string& bytes) {
        writeFile(dir / name, bytes);
        return (dir / name).string();
    }
    fs::path dir;
};

// A 2x2x2 uint8 header; cases replace or drop single fields.
const std::string kU8 = "type: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
const std::string kEight = "ABCDEFGH";
std::string nrrd(const std::string& fields, const std::string& data) { return "NRRD0004\n" + fields + "\n" + data; }
std::string withField(std::string fields, const std::string& key, const std::string& line) {
    std::size_t at = fields.find(key + ":");
    std::size_t end = fields.find('\n', at);
    return fields.replace(at, end - at + 1, line.empty() ? "" : line + "\n");
}

// ---------------------------------------------------------------- real data

TEST(VolumeIo, BuckyFromTestData) {
    HostVolume v = loadVolume((kTestData / "bucky.nrrd").string());
    ASSERT_EQ(v.type, VoxelType::U8);
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(v.dims[a], 32);
        EXPECT_EQ(v.spacing[a], 1.0);
    }
    ASSERT_EQ(v.data.size(), 32768u);
    uint64_t sum = 0, high = 0;
    for (uint8_t b : v.data) sum += b, high += b >= 128;
    EXPECT_EQ(sum, 1174726u);
    EXPECT_EQ(high, 2941u);
    EXPECT_EQ(*std::max_element(v.data.begin(), v.data.end()), 255);
    EXPECT_EQ(*std::min_element(v.data.begin(), v.data.end()), 0);
    EXPECT_EQ(voxel<uint8_t>(v, 16, 5, 16), 168);
    EXPECT_EQ(voxel<uint8_t>(v, 10, 20, 5), 16);
    EXPECT_EQ(voxel<uint8_t>(v, 0, 0, 0), 1);
    EXPECT_EQ(v.source, (kTestData / "bucky.nrrd").string());
}

TEST(VolumeIo, RampSidecarsAndDetachedHeader) {
    for (const char* f : {"ramp_i16.json", "ramp_i16_be.json", "ramp_i16_be.nhdr", "ramp_i16.raw", "ramp_i16_be.raw"}) {
        SCOPED_TRACE(f);
        expectRamp(loadVolume((kTestData / f).string()));
    }
}

// Every volume in ../shared/data loads with the dims, type and spacing its
// README table lists (spacing there is rounded, hence the tolerance); a value
// range "lo..hi" in the type column is checked too.
TEST(VolumeIo, SharedDataMatchesReadme) {
    if (!fs::is_directory(kSharedData)) GTEST_SKIP() << "../shared/data not found: skipping real-volume tests";
    std::ifstream readme(kSharedData / "README.md");
    ASSERT_TRUE(readme) << "no README.md in " << kSharedData;
    struct Row { std::string dims, type, spacing; };
    std::map<std::string, Row> rows;
    for (std::string line; std::getline(readme, line);) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, '|');) cols.push_back(std::regex_replace(c, std::regex("^ +| +$"), ""));
        if (cols.size() > 4 && cols[1].size() > 5 && cols[1].substr(cols[1].size() - 5) == ".nrrd")
            rows[cols[1]] = {cols[2], cols[3], cols[4]};
    }
    ASSERT_FALSE(rows.empty());
    std::size_t seen = 0;
    for (const auto& entry : fs::directory_iterator(kSharedData)) {
        const std::string file = entry.path().filename().string();
        if (file == "README.md") continue;
        SCOPED_TRACE(file);
        auto row = rows.find(file);
        ASSERT_NE(row, rows.end()) << "not listed in the README table";
        ++seen;
        HostVolume v = loadVolume(entry.path().string());
        std::istringstream dims(row->second.dims), spacing(row->second.spacing);
        for (int a = 0; a < 3; ++a) {
            int64_t d = 0;
            double s = 0;
            dims >> d;
            spacing >> s;
            EXPECT_EQ(v.dims[a], d) << "axis " << a;
            EXPECT_NEAR(v.spacing[a], s, 0.01 * s) << "axis " << a;
        }
        EXPECT_EQ(voxelTypeName(v.type), row->second.type.substr(0, row->second.type.find(' ')));
        EXPECT_EQ(v.data.size(), v.byteSize());
        std::smatch range;
        if (std::regex_search(row->second.type, range, std::regex(R"((-?\d+)\.\.(-?\d+))"))) {
            ASSERT_EQ(v.type, VoxelType::I16);
            int lo = 32767, hi = -32768;
            for (std::size_t i = 0; i < v.voxelCount(); ++i) {
                int16_t x;
                std::memcpy(&x, v.data.data() + 2 * i, 2);
                lo = std::min<int>(lo, x), hi = std::max<int>(hi, x);
            }
            EXPECT_EQ(lo, std::stoi(range[1]));
            EXPECT_EQ(hi, std::stoi(range[2]));
        }
    }
    EXPECT_EQ(seen, rows.size()) << "README lists files that are missing";
}

// ---------------------------------------------------------------- valid variants

TEST_F(IoTest, SaveRawWithSidecarRoundTrip) {
    HostVolume f;
    f.dims[0] = 3, f.dims[1] = 2, f.dims[2] = 2;
    f.type = VoxelType::F32;
    f.spacing[0] = 0.1, f.spacing[1] = 0.2, f.spacing[2] = 1.0 / 3.0;
    for (int i = 0; i < 12; ++i) {
        float x = i * -1.25f + 1e-7f;
        f.data.resize(f.data.size() + 4);
        std::memcpy(f.data.data() + 4 * i, &x, 4);
    }
    const std::string json = (dir / "vol.json").string();
    saveRawWithSidecar(f, json);
    ASSERT_TRUE(fs::exists(dir / "vol.raw"));
    for (const std::string& path : {json, (dir / "vol.raw").string()}) {
        HostVolume g = loadVolume(path);
        EXPECT_EQ(g.type, f.type);
        for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(g.dims[a], f.dims[a]);
            EXPECT_EQ(g.spacing[a], f.spacing[a]);  // exact: JSON keeps round-trip digits
        }
        EXPECT_EQ(g.data, f.data);
        EXPECT_EQ(g.source, path);
    }
    f.data.pop_back();
    expectInputError([&] { saveRawWithSidecar(f, json); }, "vol.json", "volume holds 47 bytes");
}

TEST_F(IoTest, RawLooksForPathDotJsonFirst) {
    put("v.raw", int16Bytes(rampValues(), true));
    put("v.raw.json", R"({"file": "v.raw", "dims": [5,4,3], "type": "int16", "spacing": [0.5,0.75,2], "endian": "big"})");
    put("v.json", R"({"file": "v.raw", "dims": [5,4,3], "type": "int16"})");  // would give wrong values
    expectRamp(loadVolume((dir / "v.raw").string()));
}

TEST_F(IoTest, DetachedHeaderWithSkipsAndSubdirectory) {
    fs::create_directories(dir / "sub");
    // Three lines of some foreign header, then 4 bytes, then the data.
    writeFile(dir / "sub" / "data.bin", "P5\n# junk\n5 4 3\nxxxx" + int16Bytes(rampValues(), false));
    const std::string hdr = "type: int16\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 0.75 2\nendian: little\n"
                            "encoding: raw\ndata file: sub/data.bin\nline skip: 3\nbyte skip: 4\n";
    expectRamp(loadVolume(put("h.nhdr", "NRRD0005\n" + hdr)));  // no blank line: fine when detached
    expectRamp(parseString("NRRD0005\n" + hdr, dir.string()));  // from memory, dir resolves the data file
    // byte skip -1: the data are the file's last bytes.
    writeFile(dir / "tail.raw", std::string(77, '\x7f') + int16Bytes(rampValues(), false));
    std::string tail = withField(withField(hdr, "data file", "datafile: tail.raw"), "line skip", "");
    expectRamp(loadVolume(put("t.nhdr", "NRRD0004\n" + withField(tail, "byte skip", "byteskip: -1"))));
}

TEST_F(IoTest, GzipAttachedBigEndianWithByteSkip) {
    // byte skip counts decompressed bytes for gzip (Teem's rule).
    const std::string body = gzip("SKIPPED!!" + int16Bytes(rampValues(), true));
    const std::string file = nrrd("type: signed short\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 0.75 2\n"
                                  "endian: big\nencoding: gz\nbyte skip: 9\n", body);
    expectRamp(loadVolume(put("g.nrrd", file)));
    // Concatenated gzip members are one valid gzip stream.
    const std::string raw = int16Bytes(rampValues(), false);
    const std::string two = nrrd("type: int16\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 0.75 2\nendian: little\n"
                                 "encoding: gzip\n", gzip(raw.substr(0, 50)) + gzip(raw.substr(50)));
    expectRamp(parseString(two));
}

TEST_F(IoTest, CrlfAttachedRaw) {
    const std::string file = "NRRD0004\r\n# comment\r\ntype: int16\r\ndimension: 3\r\nsizes: 5 4 3\r\n"
                             "spacings: 0.5 0.75 2\r\nendian: little\r\nencoding: raw\r\n\r\n" +
                             int16Bytes(rampValues(), false);
    expectRamp(loadVolume(put("crlf.nrrd", file)));
}

TEST_F(IoTest, HeaderVariants) {
    // Every spelling of the four supported types.
    const std::map<std::string, VoxelType> spellings = {
        {"uchar", VoxelType::U8}, {"unsigned char", VoxelType::U8}, {"uint8", VoxelType::U8},
        {"uint8_t", VoxelType::U8}, {"short", VoxelType::I16}, {"short int", VoxelType::I16},
        {"signed short", VoxelType::I16}, {"signed short int", VoxelType::I16}, {"int16", VoxelType::I16},
        {"int16_t", VoxelType::I16}, {"ushort", VoxelType::U16}, {"unsigned short", VoxelType::U16},
        {"unsigned short int", VoxelType::U16}, {"uint16", VoxelType::U16}, {"uint16_t", VoxelType::U16},
        {"float", VoxelType::F32}};
    for (const auto& [spelling, type] : spellings) {
        SCOPED_TRACE(spelling);
        std::string fields = withField(kU8, "type", "type: " + spelling) + "endian: little\n";
        HostVolume v = parseString(nrrd(fields, std::string(8 * voxelBytes(type), '\x01')));
        EXPECT_EQ(v.type, type);
    }
    // Dimension 4 with a trivial leading axis; its spacing may be nan.
    HostVolume v4 = parseString(nrrd("type: uint8\ndimension: 4\nsizes: 1 2 3 4\nspacings: nan 1 2 3\nencoding: raw\n"
                                     "kinds: scalar space space space\nkey:=value: with colon\n",
                                     std::string(24, '\x05')));
    EXPECT_EQ(v4.dims[0], 2);
    EXPECT_EQ(v4.dims[2], 4);
    EXPECT_EQ(v4.spacing[2], 3.0);
    // Rotated space directions: spacing is each vector's norm.
    HostVolume rot = parseString(nrrd(kU8 + "space dimension: 3\nspace directions: (0.6,0.8,0) (-0.8, 0.6, 0) (0,0,-2)\n",
                                      kEight));
    EXPECT_DOUBLE_EQ(rot.spacing[0], 1.0);
    EXPECT_DOUBLE_EQ(rot.spacing[1], 1.0);
    EXPECT_DOUBLE_EQ(rot.spacing[2], 2.0);
    EXPECT_EQ(rot.data, std::vector<uint8_t>(kEight.begin(), kEight.end()));
    // uint16 big endian is swapped.
    HostVolume u16 = parseString(nrrd(withField(kU8, "type", "type: ushort") + "endian: big\n",
                                      std::string("\x12\x34") + std::string(14, '\0')));
    EXPECT_EQ(voxel<uint16_t>(u16, 0, 0, 0), 0x1234);
}

// Every prefix of a valid gzip file must fail cleanly; random byte damage must
// either load or throw InputError. A cheap stand-in for the fuzzer.
TEST(VolumeIo, PrefixesAndMutationsNeverCrash) {
    const std::string good = nrrd("type: int16\ndimension: 3\nsizes: 5 4 3\nendian: little\nencoding: gzip\n",
                                  gzip(int16Bytes(rampValues(), false)));
    for (std::size_t n = 0; n < good.size(); ++n)
        expectInputError([&] { parseString(good.substr(0, n)); }, "mem.nrrd", "");
    std::mt19937 rng(20240613);
    int loaded = 0;
    for (int i = 0; i < 3000; ++i) {
        std::string bad = good;
        for (int k = int(rng() % 4); k >= 0; --k) bad[rng() % bad.size()] = char(rng());
        try {
            parseString(bad);
            ++loaded;
        } catch (const InputError& e) {
            ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
    EXPECT_LT(loaded, 3000);
}

// ---------------------------------------------------------------- malformed NRRD

struct BadCase {
    std::string file, bytes, reason;
};

TEST_F(IoTest, MalformedNrrdCorpus) {
    std::mt19937 rng(7);
    std::string noise(4096, '\0');
    for (char& c : noise) c = char(rng());
    const std::string gz16 = gzip(noise);  // a 16^3 uint8 volume that does not compress
    const std::string kU8x16 = withField(kU8, "sizes", "sizes: 16 16 16");
    const std::string gzHdr = withField(kU8x16, "encoding", "encoding: gzip");
    std::string badMethod = gz16, badCrc = gz16;
    badMethod[2] = 7;                                        // compression method other than deflate
    badCrc[badCrc.size() - 6] = char(badCrc[badCrc.size() - 6] ^ 0x55);  // CRC32 trailer
    const std::string gz8 = withField(kU8, "encoding", "encoding: gzip");

    const std::vector<BadCase> cases = {
        {"empty.nrrd", "", "empty file"},
        {"notnrrd.nrrd", "P5\n2 2\n255\n", "not a NRRD file"},
        {"magic.nrrd", "NRRD0009\n" + kU8 + "\n" + kEight, "unsupported NRRD magic 'NRRD0009'"},
        {"magic2.nrrd", "NRRD0004 extra\n" + kU8 + "\n" + kEight, "malformed magic line"},
        // raw lengths
        {"short.nrrd", nrrd(kU8, "ABCDE"), "data truncated: expected 8 bytes, got 5"},
        {"long.nrrd", nrrd(kU8, "ABCDEFGHI"), "too much data: expected 8 bytes, got 9"},
        {"nodata.nrrd", nrrd(kU8, ""), "data truncated: expected 8 bytes, got 0"},
        // gzip lengths and damage
        {"gzcut.nrrd", nrrd(gzHdr, gz16.substr(0, gz16.size() / 2)), "data truncated: expected 4096 bytes, got "},
        {"gztrailer.nrrd", nrrd(gzHdr, gz16.substr(0, gz16.size() - 3)), "gzip stream cut off before its end"},
        {"gzshort.nrrd", nrrd(gz8, gzip("ABCDEFG")), "data truncated: expected 8 bytes, got 7 (stream ends early)"},
        {"gzlong.nrrd", nrrd(gz8, gzip("ABCDEFGHI")), "too much data: gzip stream holds more than 8 bytes"},
        {"gzmethod.nrrd", nrrd(gzHdr, badMethod), "corrupt gzip stream"},
        {"gzcrc.nrrd", nrrd(gzHdr, badCrc), "corrupt gzip stream: incorrect data check"},
        {"gznotgz.nrrd", nrrd(gz8, "this is not gzip at all"), "corrupt gzip stream: incorrect header check"},
        {"gztrail.nrrd", nrrd(gz8, gzip(kEight) + "junk"), "trailing bytes after the gzip stream"},
        {"gzbomb.nrrd", nrrd(withField(gz8, "sizes", "sizes: 4096 4096 64"), gzip(kEight)), "data truncated: "},
        // dims
        {"zero.nrrd", nrrd(withField(kU8, "sizes", "sizes: 0 2 2"), ""), "size 0 on axis 0 is below 2"},
        {"negative.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2 -3 2"), ""), "size -3 on axis 1 is below 2"},
        {"one.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2 2 1"), "ABCD"), "size 1 on axis 2 is below 2"},
        {"big.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2147483648 2 2"), ""), "size 2147483648 on axis 0 exceeds 65536"},
        {"huge.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2 99999999999999999999 2"), ""), "on axis 1 exceeds 65536"},
        {"product.nrrd", nrrd(withField(kU8, "sizes", "sizes: 65536 65536 4097"), ""), "exceeds the limit of 17179869184 bytes"},
        {"product4.nrrd", nrrd(withField(withField(kU8, "type", "type: float"), "sizes", "sizes: 65536 65536 65536") + "endian: little\n", ""),
         "volume of 1125899906842624 bytes exceeds the limit"},
        {"count.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2 2"), kEight), "sizes has 2 values, dimension is 3"},
        {"sizetext.nrrd", nrrd(withField(kU8, "sizes", "sizes: 2 x 2"), kEight), "malformed sizes value 'x'"},
        {"dim2.nrrd", nrrd(withField(kU8, "dimension", "dimension: 2"), kEight), "unsupported dimension '2'"},
        {"dim4.nrrd", nrrd(withField(withField(kU8, "dimension", "dimension: 4"), "sizes", "sizes: 3 2 2 2"), ""),
         "dimension 4 with a leading axis of size 3 is not supported"},
        // type, encoding, endian
        {"double.nrrd", nrrd(withField(kU8, "type", "type: double"), kEight), "unsupported type 'double'"},
        {"block.nrrd", nrrd(withField(kU8, "type", "type: block"), kEight), "unsupported type 'block'"},
        {"bzip2.nrrd", nrrd(withField(kU8, "encoding", "encoding: bzip2"), kEight), "unsupported encoding 'bzip2'"},
        {"ascii.nrrd", nrrd(withField(kU8, "encoding", "encoding: ascii"), "1 2 3 4 5 6 7 8"), "unsupported encoding 'ascii'"},
        {"endian.nrrd", nrrd(withField(kU8, "type", "type: short") + "endian: middle\n", kEight + kEight), "unknown endian 'middle'"},
        {"noendian.nrrd", nrrd(withField(kU8, "type", "type: short"), kEight + kEight),
         "missing required field 'endian' (needed for int16 data)"},
        // spacing
        {"sp0.nrrd", nrrd(kU8 + "spacings: 0 1 1\n", kEight), "bad spacing '0' on axis 0"},
        {"spnan.nrrd", nrrd(kU8 + "spacings: 1 nan 1\n", kEight), "bad spacing 'nan' on axis 1"},
        {"spneg.nrrd", nrrd(kU8 + "spacings: 1 1 -2\n", kEight), "bad spacing '-2' on axis 2"},
        {"spinf.nrrd", nrrd(kU8 + "spacings: inf 1 1\n", kEight), "bad spacing 'inf' on axis 0"},
        {"sptext.nrrd", nrrd(kU8 + "spacings: 1 1 1.5mm\n", kEight), "bad spacing '1.5mm' on axis 2"},
        {"spcount.nrrd", nrrd(kU8 + "spacings: 1 1\n", kEight), "spacings has 2 values, dimension is 3"},
        {"dirzero.nrrd", nrrd(kU8 + "space directions: (1,0,0) (0,0,0) (0,0,1)\n", kEight), "bad spacing '(0,0,0)' on axis 1"},
        {"dirnone.nrrd", nrrd(kU8 + "space directions: (1,0,0) none (0,0,1)\n", kEight), "axis 1 is 'none', not a vector"},
        {"dirtext.nrrd", nrrd(kU8 + "space directions: (1,0,0) (0,a,0) (0,0,1)\n", kEight), "malformed space directions vector"},
        {"dirparen.nrrd", nrrd(kU8 + "space directions: (1,0,0) (0,1,0) (0,0,1\n", kEight), "malformed space directions"},
        {"both.nrrd", nrrd(kU8 + "spacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n", kEight),
         "both 'spacings' and 'space directions' given"},
        // missing, duplicate and malformed fields
        {"notype.nrrd", nrrd(withField(kU8, "type", ""), kEight), "missing required field 'type'"},
        {"nodim.nrrd", nrrd(withField(kU8, "dimension", ""), kEight), "missing required field 'dimension'"},
        {"nosizes.nrrd", nrrd(withField(kU8, "sizes", ""), kEight), "missing required field 'sizes'"},
        {"noenc.nrrd", nrrd(withField(kU8, "encoding", ""), kEight), "missing required field 'encoding'"},
        {"dup.nrrd", nrrd(kU8 + "sizes: 2 2 2\n", kEight), "duplicate field 'sizes'"},
        {"dupskip.nrrd", nrrd(kU8 + "byte skip: 0\nbyteskip: 0\n", kEight), "duplicate field 'byte skip'"},
        {"nocolon.nrrd", nrrd(kU8 + "spacings 1 1 1\n", kEight), "malformed header line 6 'spacings 1 1 1'"},
        {"noblank.nrrd", "NRRD0004\n" + kU8, "header ends without a blank line"},
        {"binary.nrrd", "NRRD0004\n" + kU8 + std::string("\x01\x02\x03\n\x04\x05", 6), "header line 6 is not text"},
        // skips and data files
        {"skip.nrrd", nrrd(kU8 + "byte skip: 100\n", kEight), "byte skip 100 goes past the end of the data"},
        {"skipbad.nrrd", nrrd(kU8 + "byte skip: -2\n", kEight), "bad byte skip '-2'"},
        {"skipgz.nrrd", nrrd(gz8 + "byte skip: -1\n", gzip(kEight)), "byte skip -1 needs raw encoding"},
        {"skipgz2.nrrd", nrrd(gz8 + "byte skip: 3\n", gzip("AB")), "byte skip 3 goes past the end of the data"},
        {"lines.nrrd", nrrd(kU8 + "line skip: 3\n", "one\ntwo\n"), "line skip 3 goes past the end of the data"},
        {"missing.nhdr", "NRRD0004\n" + kU8 + "data file: nothere.raw\n", "cannot open data file 'nothere.raw': no such file"},
        {"dirdata.nhdr", "NRRD0004\n" + kU8 + "data file: .\n", "cannot open data file '.': not a regular file"},
        {"list.nhdr", "NRRD0004\n" + kU8 + "data file: LIST\na.raw\nb.raw\n", "multi-file 'data file' is not supported"},
        {"fmt.nhdr", "NRRD0004\n" + kU8 + "data file: slice%03d.raw 1 2 1\n", "multi-file 'data file' is not supported"},
    };
    writeFile(dir / "short.raw", "ABC");
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.file);
        const std::string path = put(c.file, c.bytes);
        expectInputError([&] { loadVolume(path); }, c.file, c.reason);
        expectInputError([&] { parseString(c.bytes, dir.string(), c.file); }, c.file, c.reason);
    }
    // A detached data file's errors name the header, then the data file.
    put("det.nhdr", "NRRD0004\n" + kU8 + "data file: short.raw\n");
    expectInputError([&] { loadVolume((dir / "det.nhdr").string()); }, "det.nhdr",
                     "det.nhdr: short.raw: data truncated: expected 8 bytes, got 3");
    expectInputError([&] { loadVolume((dir / "absent.nrrd").string()); }, "absent.nrrd", "cannot open file: no such file");
}

// ---------------------------------------------------------------- malformed sidecars

TEST_F(IoTest, MalformedSidecarCorpus) {
    put("v.raw", int16Bytes(rampValues(), false));
    put("short.raw", std::string(100, '\0'));
    put("long.raw", std::string(121, '\0'));
    const std::string ok = R"("file": "v.raw", "dims": [5, 4, 3], "type": "int16")";
    const std::vector<BadCase> cases = {
        {"syntax.json", "{" + ok + ",}", "invalid JSON: "},
        {"empty.json", "", "invalid JSON: "},
        {"array.json", "[1, 2, 3]", "JSON sidecar is not an object"},
        {"nofile.json", R"({"dims": [5, 4, 3], "type": "int16"})", "missing key 'file'"},
        {"nodims.json", R"({"file": "v.raw", "type": "int16"})", "missing key 'dims'"},
        {"notype.json", R"({"file": "v.raw", "dims": [5, 4, 3]})", "missing key 'type'"},
        {"filetype.json", R"({"file": 3, "dims": [5, 4, 3], "type": "int16"})", "'file' must be a non-empty string"},
        {"dims2.json", R"({"file": "v.raw", "dims": [5, 4], "type": "int16"})", "'dims' must be an array of 3 integers"},
        {"dimsfloat.json", R"({"file": "v.raw", "dims": [5, 4.5, 3], "type": "int16"})", "'dims' must be an array of 3 integers"},
        {"dimstext.json", R"({"file": "v.raw", "dims": "5x4x3", "type": "int16"})", "'dims' must be an array of 3 integers"},
        {"dims0.json", R"({"file": "v.raw", "dims": [5, 0, 3], "type": "int16"})", "size 0 on axis 1 is below 2"},
        {"dimsbig.json", R"({"file": "v.raw", "dims": [2147483648, 4, 3], "type": "int16"})", "size 2147483648 on axis 0 exceeds 65536"},
        {"dimshuge.json", R"({"file": "v.raw", "dims": [5, 4, 18446744073709551615], "type": "int16"})",
         "size 18446744073709551615 on axis 2 exceeds 65536"},
        {"sphuge.json", "{" + ok + R"(, "spacing": [1e999, 1, 1]})", "sphuge.json: "},
        {"dimsprod.json", R"({"file": "v.raw", "dims": [65536, 65536, 65536], "type": "float32"})", "exceeds the limit"},
        {"type.json", "{" + std::string(R"("file": "v.raw", "dims": [5, 4, 3], "type": "float64")") + "}", "unsupported type 'float64'"},
        {"typenum.json", R"({"file": "v.raw", "dims": [5, 4, 3], "type": 16})", "unsupported type '16'"},
        {"endian.json", "{" + ok + R"(, "endian": "middle"})", "unknown endian 'middle'"},
        {"endiannum.json", "{" + ok + R"(, "endian": 1})", "unknown endian '1'"},
        {"sp0.json", "{" + ok + R"(, "spacing": [1, 0, 1]})", "bad spacing '0' on axis 1"},
        {"spneg.json", "{" + ok + R"(, "spacing": [1, 1, -0.5]})", "bad spacing '-0.5' on axis 2"},
        {"sptext.json", "{" + ok + R"(, "spacing": [1, "a", 1]})", "'spacing' must be an array of 3 numbers"},
        {"sp2.json", "{" + ok + R"(, "spacing": [1, 1]})", "'spacing' must be an array of 3 numbers"},
        {"nofile2.json", R"({"file": "gone.raw", "dims": [5, 4, 3], "type": "int16"})", "cannot open data file 'gone.raw': no such file"},
        {"short.json", R"({"file": "short.raw", "dims": [5, 4, 3], "type": "int16"})",
         "short.json: short.raw: data truncated: expected 120 bytes, got 100"},
        {"long.json", R"({"file": "long.raw", "dims": [5, 4, 3], "type": "int16"})",
         "long.json: long.raw: too much data: expected 120 bytes, got 121"},
    };
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.file);
        const std::string path = put(c.file, c.bytes);
        expectInputError([&] { loadVolume(path); }, c.file, c.reason);
    }
    put("lonely.raw", "x");
    expectInputError([&] { loadVolume((dir / "lonely.raw").string()); }, "lonely.raw",
                     "no JSON sidecar (looked for lonely.raw.json and lonely.json)");
    expectInputError([&] { loadVolume((dir / "scan.dcm").string()); }, "scan.dcm", "unknown volume format '.dcm'");
    expectInputError([&] { loadVolume((dir / "absent.json").string()); }, "absent.json", "cannot open file: no such file");
}

// Found by review while writing tests/fuzz/fuzz_sidecar.cpp: the message for a
// non-string "type" or "endian" came from json::dump(), which recurses, so a
// deeply nested array overflowed the stack (SIGSEGV in `octbench info`).
TEST_F(IoTest, DeeplyNestedSidecarValuesAreRejected) {
    put("v.raw", int16Bytes(rampValues(), false));
    const std::string deep = std::string(400000, '[') + std::string(400000, ']');
    const std::string ok = R"("file": "v.raw", "dims": [5, 4, 3])";
    expectInputError([&] { loadVolume(put("deeptype.json", "{" + ok + R"(, "type": )" + deep + "}")); },
                     "deeptype.json", "unsupported type 'array'");
    expectInputError([&] { loadVolume(put("deepend.json", "{" + ok + R"(, "type": "int16", "endian": )" + deep + "}")); },
                     "deepend.json", "unknown endian 'array'");
    expectInputError([&] { loadVolume(put("deepobj.json", "{" + ok + R"(, "type": {"a": )" + deep + "}}")); },
                     "deepobj.json", "unsupported type 'object'");
    expectInputError([&] { loadVolume(put("deep.json", deep)); }, "deep.json", "JSON sidecar is not an object");
}

// parseRawSidecar is loadRawWithSidecar without the JSON file (the fuzzer's entry).
TEST_F(IoTest, ParseRawSidecarFromMemory) {
    put("v.raw", int16Bytes(rampValues(), true));
    HostVolume v = parseRawSidecar(R"({"file": "v.raw", "dims": [5, 4, 3], "type": "int16", "endian": "big"})",
                                   dir.string(), "mem.json");
    EXPECT_EQ(v.source, "mem.json");
    EXPECT_EQ(voxel<int16_t>(v, 4, 3, 2), rampValue(4, 3, 2));
    expectInputError([&] { parseRawSidecar(R"({"file": "v.raw", "dims": [5, 4, 4], "type": "int16"})", dir.string(),
                                           "mem.json"); },
                     "mem.json", "mem.json: v.raw: data truncated");
}

// ---------------------------------------------------------------- images

TEST(ImageIo, FormatFromPath) {
    EXPECT_EQ(imageFormatFromPath("out/frame.png"), ImageFormat::PNG);
    EXPECT_EQ(imageFormatFromPath("FRAME.EXR"), ImageFormat::EXR);
    EXPECT_EQ(imageFormatFromPath("run.Pam"), ImageFormat::PAM);
    expectInputError([] { imageFormatFromPath("out/frame.tif"); }, "frame.tif", "unsupported image format");
    expectInputError([] { imageFormatFromPath("frame"); }, "frame", "unsupported image format");
}

// PAM needs no library: the header, then round(clamp(v, 0, 1) * 255) per channel, NaN as 0.
TEST_F(IoTest, WritesPam) {
    const float px[8] = {0.0f, 0.5f, 1.5f, -1.0f, NAN, 1.0f / 255.0f, 0.25f, 1.0f};
    const std::string path = (dir / "two.pam").string();
    writeImage(path, 2, 1, px);
    std::ifstream f(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::string header = "P7\nWIDTH 2\nHEIGHT 1\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n";
    ASSERT_EQ(bytes.size(), header.size() + 8);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    const unsigned char want[8] = {0, 128, 255, 0, 0, 1, 64, 255};
    for (int i = 0; i < 8; ++i) EXPECT_EQ((unsigned char)bytes[header.size() + std::size_t(i)], want[i]) << i;
    EXPECT_THROW(writeImage((dir / "no-such-dir" / "x.pam").string(), 1, 1, px), std::runtime_error);
}

TEST_F(IoTest, WriteAndReadBackPngAndExr) {
    if (!imageOutputAvailable()) {
        try {
            const float px[4] = {};
            writeImage((dir / "a.png").string(), 1, 1, px);
            FAIL() << "writeImage did not throw";
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("built without OpenImageIO"), std::string::npos);
        }
        GTEST_SKIP() << "built without OpenImageIO";
    }
#if OCTBENCH_WITH_OIIO
    const int w = 7, h = 5;
    std::vector<float> rgba;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)  // out-of-range and NaN values test the PNG clamp
            rgba.insert(rgba.end(), {x / float(w - 1) * 1.5f - 0.25f, y / float(h - 1), x == 3 && y == 2 ? NAN : 0.5f,
                                     1.0f - 0.5f * x / float(w - 1)});
    for (const char* name : {"g.png", "g.exr"}) {
        SCOPED_TRACE(name);
        const std::string path = (dir / name).string();
        writeImage(path, w, h, rgba.data());
        OIIO::ImageSpec config;
        config.attribute("oiio:UnassociatedAlpha", 1);  // read PNG values as stored
        auto in = OIIO::ImageInput::open(path, &config);
        ASSERT_TRUE(in) << OIIO::geterror();
        ASSERT_EQ(in->spec().width, w);
        ASSERT_EQ(in->spec().height, h);
        ASSERT_EQ(in->spec().nchannels, 4);
        std::vector<float> back(rgba.size());
        ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, back.data())) << in->geterror();
        for (std::size_t i = 0; i < rgba.size(); ++i) {
            if (imageFormatFromPath(path) == ImageFormat::EXR) {
                if (std::isnan(rgba[i])) EXPECT_TRUE(std::isnan(back[i])) << i;
                else EXPECT_EQ(back[i], rgba[i]) << i;
            } else {
                float v = rgba[i] > 0 ? std::min(rgba[i], 1.0f) : 0.0f;
                EXPECT_EQ(std::lround(back[i] * 255.0f), std::lround(v * 255.0f)) << i;
            }
        }
    }
    EXPECT_THROW(writeImage((dir / "empty.png").string(), 0, h, rgba.data()), std::runtime_error);
    EXPECT_THROW(writeImage((dir / "null.exr").string(), w, h, nullptr), std::runtime_error);
    // Errors name the path and stay one std::runtime_error.
    try {
        writeImage((dir / "no" / "such" / "dir.png").string(), w, h, rgba.data());
        FAIL() << "writeImage into a missing directory did not throw";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("dir.png"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
#endif
}

}  // namespace
