// EXR files: bitwise round trip of every layer and attribute, atomic writes, and one clear
// "FILE: ..." error for missing, corrupt, truncated and oversized files.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "render/exr_io.h"
#include "tests/render/render_test_files.h"

using Catch::Contains;
using Catch::StartsWith;
using namespace sssval::render;
namespace fs = std::filesystem;
using namespace sssval::render::test;

namespace {

// Values that a lossy or half-float path would change: denormals, -0, huge, tiny, irrational.
float Value(std::size_t k, int salt) {
    const float special[] = {0.0f,  -0.0f,       1e-45f, 1.17549435e-38f, 3.4e38f,
                             -2.5f, 3.14159274f, 1e-30f, 65504.5f,        0.1f};
    if (k % 7 == 0) return special[(k / 7 + salt) % 10];
    return static_cast<float>(std::sin(0.37 * k + salt) * std::exp(0.01 * k));
}

AovImage TestImage() {
    AovImage image(7, 5);
    image.AddLayer("beauty");
    image.AddLayer("sss_front");
    image.AddLayer("mask", false);
    int salt = 0;
    for (const AovLayer& l : image.Layers()) {
        AovLayer& layer = image.Layer(l.name);
        for (std::size_t k = 0; k < layer.mean.size(); ++k) layer.mean[k] = Value(k, salt);
        for (std::size_t k = 0; k < layer.std_error.size(); ++k)
            layer.std_error[k] = std::abs(Value(k, salt + 3));
        ++salt;
    }
    return image;
}

bool BitwiseEqual(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

std::string ErrorOf(const std::string& path) {
    try {
        ReadExr(path);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    FAIL("the file was accepted");
    return "";
}

// Replaces the value of the header attribute (name, type) in an EXR file's bytes, fixing its
// size field. The header's total length must stay the same (the scanline offset table after
// it holds absolute file offsets), so callers pair a shorter value with a longer one.
void ReplaceAttribute(std::string& bytes, const std::string& name, const std::string& type,
                      const std::string& value) {
    const std::string key = name + '\0' + type + '\0';
    const std::size_t at = bytes.find(key);
    REQUIRE(at != std::string::npos);
    std::int32_t size = 0;
    std::memcpy(&size, bytes.data() + at + key.size(), 4);
    const auto new_size = static_cast<std::int32_t>(value.size());
    std::memcpy(bytes.data() + at + key.size(), &new_size, 4);
    bytes.replace(at + key.size() + 4, static_cast<std::size_t>(size), value);
}

// One chlist entry: name, pixel type FLOAT (2), pLinear 0, 3 reserved bytes, sampling 1, 1.
std::string ChannelEntry(const std::string& name) {
    std::string entry = name + '\0';
    const std::int32_t fields[] = {2, 0, 1, 1};
    entry.append(reinterpret_cast<const char*>(&fields[0]), 4);
    entry.append(reinterpret_cast<const char*>(&fields[1]), 4);  // pLinear + reserved
    entry.append(reinterpret_cast<const char*>(&fields[2]), 8);
    return entry;
}

}  // namespace

TEST_CASE("EXR reading: plain R, G, B channels are layer 'rgb'; data windows may be offset",
          "[exr]") {
    const fs::path dir = Scratch("plain");
    AovImage image(7, 5);
    image.AddLayer("q", false);  // channels q.B, q.G, q.R (OpenEXR sorts them)
    for (std::size_t k = 0; k < image.Layer("q").mean.size(); ++k)
        image.Layer("q").mean[k] = Value(k, 1);
    const std::string path = (dir / "q.exr").string();
    WriteExr(path, image, {{"pad", "0123456789"}});
    std::string bytes = ReadBytes(path);
    // Rename the channels to B, G, R (2 bytes shorter each) and lengthen "pad" by 6.
    ReplaceAttribute(bytes, "channels", "chlist",
                     ChannelEntry("B") + ChannelEntry("G") + ChannelEntry("R") + '\0');
    ReplaceAttribute(bytes, "pad", "string", "0123456789abcdef");
    const std::string plain = (dir / "plain.exr").string();
    WriteBytes(plain, bytes);
    const ExrFile back = ReadExr(plain);
    REQUIRE(back.image.Layers().size() == 1);
    CHECK(back.image.Layers()[0].name == "rgb");
    CHECK_FALSE(back.image.Layers()[0].HasStdError());
    CHECK(BitwiseEqual(back.image.Layer("rgb").mean, image.Layer("q").mean));
    CHECK(back.attributes.at("pad") == "0123456789abcdef");

    // The same pixels with the data window moved to x = 3..9 (each chunk records its y, so
    // only x can move by patching): read from the window's origin.
    std::string shifted = ReadBytes(path);
    const std::int32_t window[] = {3, 0, 9, 4};
    ReplaceAttribute(shifted, "dataWindow", "box2i",
                     std::string(reinterpret_cast<const char*>(window), sizeof window));
    const std::string moved = (dir / "moved.exr").string();
    WriteBytes(moved, shifted);
    const ExrFile offset = ReadExr(moved);
    CHECK(offset.image.Width() == 7);
    CHECK(offset.image.Height() == 5);
    CHECK(BitwiseEqual(offset.image.Layer("q").mean, image.Layer("q").mean));
}

TEST_CASE("EXR round trip: every layer bitwise, every attribute", "[exr]") {
    const fs::path dir = Scratch("round_trip");
    const std::string path = (dir / "image.exr").string();
    const AovImage image = TestImage();
    const ExrAttributes attributes{{"program", "sssval"}, {"sssval_version", "0.1.0"},
                                   {"git", "abc123"},     {"scene_hash", "0123456789abcdef"},
                                   {"method", "mc"},      {"seed", "7"},
                                   {"spp", "1024"},       {"scene", "{\"camera\": {}}"}};
    WriteExr(path, image, attributes);
    const ExrFile back = ReadExr(path);
    CHECK(back.image.Width() == 7);
    CHECK(back.image.Height() == 5);
    CHECK(back.attributes == attributes);
    REQUIRE(back.image.Layers().size() == 3);
    for (const AovLayer& layer : image.Layers()) {
        INFO(layer.name);
        REQUIRE(back.image.HasLayer(layer.name));
        const AovLayer& read = back.image.Layer(layer.name);
        CHECK(read.HasStdError() == layer.HasStdError());
        CHECK(BitwiseEqual(read.mean, layer.mean));
        CHECK(BitwiseEqual(read.std_error, layer.std_error));
    }
    // The channel names are the flat lowercase convention of docs/rendering.md#4-error-maps.
    const std::string bytes = ReadBytes(path);
    for (const char* channel :
         {"beauty.R", "beauty.G", "beauty.B", "beauty_stderr.R", "sss_front_stderr.B", "mask.G"})
        CHECK(bytes.find(std::string(channel) + '\0') != std::string::npos);
    CHECK(bytes.find(std::string("mask_stderr.R") + '\0') == std::string::npos);
}

TEST_CASE("EXR writes are atomic: no temporary left, a failed write leaves nothing", "[exr]") {
    const fs::path dir = Scratch("atomic");
    const std::string path = (dir / "image.exr").string();
    WriteExr(path, TestImage(), {});
    AovImage small(2, 2);
    small.AddLayer("beauty");
    WriteExr(path, small, {{"program", "sssval"}});  // replaces the file
    CHECK(ReadExr(path).image.Width() == 2);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);

    CHECK_THROWS_WITH(WriteExr((dir / "no-dir" / "x.exr").string(), small, {}),
                      StartsWith("cannot write " + (dir / "no-dir" / "x.exr").string()));
    CHECK_THROWS_WITH(WriteExr((dir / "y.exr").string(), small, {{"channels", "x"}}),
                      Contains("attribute name 'channels' is reserved by OpenEXR"));
    CHECK_THROWS_WITH(WriteExr((dir / "y.exr").string(), small, {{"version", "1"}}),
                      Contains("'version' is reserved"));
    CHECK_THROWS_WITH(WriteExr((dir / "y.exr").string(), AovImage(1, 1), {}),
                      Contains("the image has no layers"));
    CHECK_FALSE(fs::exists(dir / "y.exr"));
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("EXR reading: missing, corrupt, truncated and oversized files", "[exr]") {
    const fs::path dir = Scratch("bad");
    const std::string missing = (dir / "missing.exr").string();
    CHECK(ErrorOf(missing) == missing + ": cannot read: no such file");

    const std::string text = (dir / "text.exr").string();
    WriteBytes(text, "this is not an EXR file\n");
    CHECK_THAT(ErrorOf(text), StartsWith(text + ": not a readable OpenEXR file"));

    const std::string good = (dir / "good.exr").string();
    WriteExr(good, TestImage(), {});
    const std::string bytes = ReadBytes(good);

    const std::string truncated = (dir / "truncated.exr").string();
    WriteBytes(truncated, bytes.substr(0, bytes.size() * 2 / 3));
    const std::string truncated_error = ErrorOf(truncated);
    CHECK_THAT(truncated_error, StartsWith(truncated + ": corrupt or unreadable OpenEXR file: "));
    CHECK(truncated_error.find('\n') == std::string::npos);  // one line

    const std::string header_only = (dir / "header_only.exr").string();
    WriteBytes(header_only, bytes.substr(0, 40));
    CHECK_THAT(ErrorOf(header_only), StartsWith(header_only + ": "));

    // A header claiming 20000 x 5 pixels: the dataWindow attribute is "dataWindow\0box2i\0",
    // a 4-byte size (16), then xmin, ymin, xmax, ymax as little-endian int32.
    const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
    const std::size_t at = bytes.find(key);
    REQUIRE(at != std::string::npos);
    std::string huge = bytes;
    const std::int32_t xmax = 19999;
    std::memcpy(huge.data() + at + key.size() + 4 + 8, &xmax, 4);
    const std::string oversized = (dir / "oversized.exr").string();
    WriteBytes(oversized, huge);
    CHECK(ErrorOf(oversized) ==
          oversized + ": image 20000 x 5 outside [1, 16384] per side (kMaxImageDimension)");

    // A chunk declaring more bytes than the file holds (found by `make fuzz`: OpenEXR
    // allocated the declared 1.9 GB before finding the file short). The 7 x 5 ZIP image has
    // one chunk (16 lines each), so the offset table right after the header is one uint64
    // holding its own end: the chunk's leader, int32 y, then int32 packed size.
    std::uint64_t first_chunk = 0;
    for (std::size_t offset = 8; offset + 8 <= bytes.size(); ++offset) {
        std::uint64_t value = 0;
        std::memcpy(&value, bytes.data() + offset, 8);
        if (value == offset + 8) {
            first_chunk = value;
            break;
        }
    }
    REQUIRE(first_chunk > 0);
    std::string lying = bytes;
    const std::int32_t declared = 0x70000000;
    std::memcpy(lying.data() + first_chunk + 4, &declared, 4);
    const std::string beyond = (dir / "beyond.exr").string();
    WriteBytes(beyond, lying);
    const std::string beyond_error = ErrorOf(beyond);
    CHECK_THAT(beyond_error, StartsWith(beyond + ": corrupt or unreadable OpenEXR file: "));
    CHECK_THAT(beyond_error, Contains("1879048192"));

    // An attribute declaring more bytes than the file holds (the `make fuzz` input itself is
    // in fuzz/corpus/exr/): refused on the header, before OpenEXR allocates its size.
    std::string long_attribute = bytes;
    const std::string size_key = std::string("compression") + '\0' + "compression" + '\0';
    const std::size_t size_at = long_attribute.find(size_key) + size_key.size();
    const std::int32_t claimed = 1936916480;
    std::memcpy(long_attribute.data() + size_at, &claimed, 4);
    const std::string attribute = (dir / "attribute.exr").string();
    WriteBytes(attribute, long_attribute);
    CHECK_THAT(ErrorOf(attribute), StartsWith(attribute + ": not a readable OpenEXR file ("));
}
