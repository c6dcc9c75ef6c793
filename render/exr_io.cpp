#include "render/exr_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/openexr.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace sssval::render {
namespace {

constexpr const char* kChannelSuffix[] = {".R", ".G", ".B"};
constexpr std::string_view kStdErrorSuffix = "_stderr";
// The unprefixed channels R, G, B of an ordinary RGB image are read as this layer.
constexpr const char* kUnprefixedLayer = "rgb";

// Attributes OpenEXR defines itself: required header attributes, and those of multi-part,
// deep and tiled files ("version" is the deep-data version, an int): OpenEXRCore 3.1 reports
// "(EXR_ERR_ATTR_TYPE_MISMATCH) attribute 'version': Invalid type 'string'" on reading a file
// with a string of that name, so provenance uses other names (e.g. "sssval_version").
constexpr std::string_view kReservedAttributes[] = {"channels",
                                                    "compression",
                                                    "dataWindow",
                                                    "displayWindow",
                                                    "lineOrder",
                                                    "pixelAspectRatio",
                                                    "screenWindowCenter",
                                                    "screenWindowWidth",
                                                    "tiles",
                                                    "name",
                                                    "type",
                                                    "version",
                                                    "chunkCount",
                                                    "view"};

// An in-memory Imf::OStream: the file is assembled in memory, then written atomically.
class MemoryOStream : public Imf::OStream {
  public:
    MemoryOStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        const std::size_t end = position_ + static_cast<std::size_t>(n);
        if (end > bytes_.size()) bytes_.resize(end);
        std::memcpy(bytes_.data() + position_, c, static_cast<std::size_t>(n));
        position_ = end;
    }
    uint64_t tellp() override { return position_; }
    void seekp(uint64_t pos) override { position_ = static_cast<std::size_t>(pos); }
    const std::string& Bytes() const { return bytes_; }

  private:
    std::string bytes_;
    std::size_t position_ = 0;
};

// Reads only the header with OpenEXR's core C library, which allocates nothing per pixel:
// the dimension limit is checked before Imf::InputFile sizes any table by the image height.
thread_local std::string last_core_error;

void RecordCoreError(exr_const_context_t, exr_result_t, const char* message) {
    last_core_error = message ? message : "";
}

// Closes a core-library context on every path out of CheckHeader.
struct CoreContext {
    exr_context_t context = nullptr;
    ~CoreContext() { exr_finish(&context); }
};

// Every chunk of level 0 that Imf::InputFile reads must lie inside the file. The C++ library
// allocates a declared size before reading it (so a 3 kB file declaring a 1.9 GB attribute
// made it allocate 1.9 GB: the `make fuzz` finding, refused in CheckHeader); the core library
// bounds a chunk leader's size by the chunk's unpacked size, and this bounds it by the file.
// Reads only the offset table and each chunk's leader: linear in the chunk count, no pixel
// is decoded.
void CheckChunks(exr_const_context_t context, const std::string& path, exr_storage_t storage,
                 const exr_attr_box2i_t& window) {
    std::error_code error;
    const std::uintmax_t file_size = std::filesystem::file_size(path, error);
    if (error) throw BadInput(path + ": cannot read: " + error.message());
    auto check = [&](exr_result_t got, const exr_chunk_info_t& info, const std::string& which) {
        if (got != EXR_ERR_SUCCESS)
            throw BadInput(path + ": corrupt or unreadable OpenEXR file: " + which + ": " +
                           last_core_error);
        if (info.data_offset > file_size || info.packed_size > file_size - info.data_offset)
            throw BadInput(path + ": corrupt or unreadable OpenEXR file: " + which + " declares " +
                           std::to_string(info.packed_size) + " bytes at offset " +
                           std::to_string(info.data_offset) + ", beyond the end of the " +
                           std::to_string(file_size) + "-byte file");
    };
    exr_chunk_info_t info{};
    if (storage == EXR_STORAGE_TILED) {
        int32_t tile_w = 0, tile_h = 0, level_w = 0, level_h = 0;
        if (exr_get_tile_sizes(context, 0, 0, 0, &tile_w, &tile_h) != EXR_ERR_SUCCESS ||
            exr_get_level_sizes(context, 0, 0, 0, &level_w, &level_h) != EXR_ERR_SUCCESS ||
            tile_w < 1 || tile_h < 1)
            throw BadInput(path + ": corrupt OpenEXR file: no tile description (" +
                           last_core_error + ")");
        const int32_t tiles_x = (level_w + tile_w - 1) / tile_w;
        const int32_t tiles_y = (level_h + tile_h - 1) / tile_h;
        for (int32_t ty = 0; ty < tiles_y; ++ty)
            for (int32_t tx = 0; tx < tiles_x; ++tx)
                check(exr_read_tile_chunk_info(context, 0, tx, ty, 0, 0, &info), info,
                      "tile (" + std::to_string(tx) + ", " + std::to_string(ty) + ")");
        return;
    }
    int32_t lines = 0;
    if (exr_get_scanlines_per_chunk(context, 0, &lines) != EXR_ERR_SUCCESS || lines < 1)
        throw BadInput(path + ": corrupt OpenEXR file: no scanline chunk size (" + last_core_error +
                       ")");
    for (std::int64_t y = window.min.y; y <= window.max.y; y += lines)
        check(exr_read_scanline_chunk_info(context, 0, static_cast<int>(y), &info), info,
              "the chunk of scanline " + std::to_string(y));
}

void CheckHeader(const std::string& path) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = &RecordCoreError;
    CoreContext core;
    last_core_error.clear();
    // The core library reports some header damage and still succeeds: an attribute declaring
    // 1.9 GB in a 3 kB file (found by `make fuzz`) is skipped here, but Imf::InputFile then
    // allocates its declared size. Any error reported while reading the header refuses the file.
    if (exr_start_read(&core.context, path.c_str(), &init) != EXR_ERR_SUCCESS ||
        !last_core_error.empty())
        throw BadInput(path + ": not a readable OpenEXR file (" + last_core_error + ")");
    int parts = 0;
    exr_get_count(core.context, &parts);
    exr_storage_t storage = EXR_STORAGE_SCANLINE;
    exr_get_storage(core.context, 0, &storage);
    exr_attr_box2i_t window{};
    const exr_result_t got_window = exr_get_data_window(core.context, 0, &window);
    if (parts != 1)
        throw BadInput(path + ": has " + std::to_string(parts) +
                       " parts; only single-part EXR files are read");
    if (storage == EXR_STORAGE_DEEP_SCANLINE || storage == EXR_STORAGE_DEEP_TILED)
        throw BadInput(path + ": deep EXR files are not read");
    if (got_window != EXR_ERR_SUCCESS) throw BadInput(path + ": EXR header has no data window");
    const std::int64_t width = std::int64_t{window.max.x} - window.min.x + 1;
    const std::int64_t height = std::int64_t{window.max.y} - window.min.y + 1;
    if (width < 1 || height < 1 || width > kMaxImageDimension || height > kMaxImageDimension)
        throw BadInput(path + ": image " + std::to_string(width) + " x " + std::to_string(height) +
                       " outside [1, " + std::to_string(kMaxImageDimension) +
                       "] per side (kMaxImageDimension)");
    CheckChunks(core.context, path, storage, window);
}

bool EndsWith(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

void WriteExr(const std::string& path, const AovImage& image, const ExrAttributes& attributes) {
    if (image.Layers().empty())
        throw BadInput("cannot write " + path + ": the image has no layers");
    const int width = image.Width();
    Imf::Header header(width, image.Height());
    header.compression() = Imf::ZIP_COMPRESSION;  // lossless
    for (const auto& [name, value] : attributes) {
        const bool reserved =
            std::find(std::begin(kReservedAttributes), std::end(kReservedAttributes), name) !=
            std::end(kReservedAttributes);
        if (name.empty() || reserved)
            throw BadInput("cannot write " + path + ": attribute name '" + name +
                           "' is reserved by OpenEXR");
        header.insert(name, Imf::StringAttribute(value));
    }
    Imf::FrameBuffer frame;
    const std::size_t x_stride = 3 * sizeof(float);
    const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
    auto add = [&](const std::string& prefix, const std::vector<float>& values) {
        for (int c = 0; c < 3; ++c) {
            const std::string channel = prefix + kChannelSuffix[c];
            header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
            // OpenEXR only reads from the buffer while writing; the cast does not write.
            char* base = reinterpret_cast<char*>(const_cast<float*>(values.data() + c));
            frame.insert(channel, Imf::Slice(Imf::FLOAT, base, x_stride, y_stride));
        }
    };
    for (const AovLayer& layer : image.Layers()) {
        add(layer.name, layer.mean);
        if (layer.HasStdError()) add(layer.name + std::string(kStdErrorSuffix), layer.std_error);
    }
    MemoryOStream stream;
    try {
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frame);
        file.writePixels(image.Height());
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot write " + path + ": OpenEXR: " + e.what());
    }
    WriteFileAtomically(path, stream.Bytes());
}

ExrFile ReadExr(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
        throw BadInput(path + ": cannot read: no such file");
    CheckHeader(path);
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        const int width = window.max.x - window.min.x + 1;
        const int height = window.max.y - window.min.y + 1;
        ExrFile result{AovImage(width, height), {}};
        for (auto it = file.header().begin(); it != file.header().end(); ++it)
            if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                result.attributes[it.name()] = s->value();

        // Group the channels into layers: "<aov>.R" -> "<aov>", "R" -> "rgb".
        std::map<std::string, std::array<bool, 3>> means, errors;
        const Imf::ChannelList& channels = file.header().channels();
        for (auto it = channels.begin(); it != channels.end(); ++it) {
            const std::string name = it.name();
            for (int c = 0; c < 3; ++c) {
                const std::string suffix = kChannelSuffix[c];
                std::string layer;
                if (name == suffix.substr(1)) {
                    layer = kUnprefixedLayer;
                } else if (EndsWith(name, suffix)) {
                    layer = name.substr(0, name.size() - suffix.size());
                } else {
                    continue;
                }
                const bool is_error = EndsWith(layer, kStdErrorSuffix) && layer != kUnprefixedLayer;
                if (is_error) layer.resize(layer.size() - kStdErrorSuffix.size());
                if (!IsValidLayerName(layer)) continue;  // e.g. "Combined.R": not ours
                (is_error ? errors : means)[layer][c] = true;
            }
        }
        auto check_complete = [&](const std::string& layer, const std::array<bool, 3>& has,
                                  const char* what) {
            for (int c = 0; c < 3; ++c)
                if (!has[c])
                    throw BadInput(path + ": " + what + " of layer '" + layer +
                                   "' has no channel " + (kChannelSuffix[c] + 1));
        };
        for (const auto& [layer, has] : means) check_complete(layer, has, "the mean");
        for (const auto& [layer, has] : errors) {
            if (!means.count(layer))
                throw BadInput(path + ": layer '" + layer + "_stderr' has no layer '" + layer +
                               "'");
            check_complete(layer, has, "the standard error");
        }
        if (means.empty())
            throw BadInput(path + ": no RGB layer (channels <aov>.R/.G/.B or R/G/B)");

        // The frame buffer addresses pixel (window.min.x, window.min.y) at the start of each
        // vector (OpenEXR's base pointer convention: base + x * xStride + y * yStride).
        Imf::FrameBuffer frame;
        const std::size_t x_stride = 3 * sizeof(float);
        const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
        auto insert = [&](const std::string& prefix, std::vector<float>& values) {
            for (int c = 0; c < 3; ++c) {
                const std::string channel = prefix == kUnprefixedLayer
                                                ? std::string(kChannelSuffix[c] + 1)
                                                : prefix + kChannelSuffix[c];
                char* base = reinterpret_cast<char*>(values.data() + c) -
                             static_cast<std::ptrdiff_t>(window.min.x) * x_stride -
                             static_cast<std::ptrdiff_t>(window.min.y) * y_stride;
                frame.insert(channel, Imf::Slice(Imf::FLOAT, base, x_stride, y_stride));
            }
        };
        for (const auto& [layer, has] : means)
            result.image.AddLayer(layer, errors.count(layer) > 0);
        // All layers exist before any buffer address is taken.
        for (const auto& [layer, has] : means) insert(layer, result.image.Layer(layer).mean);
        for (const auto& [layer, has] : errors)
            insert(layer + std::string(kStdErrorSuffix), result.image.Layer(layer).std_error);
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
        return result;
    } catch (const BadInput&) {
        throw;
    } catch (const std::exception& e) {
        std::string what = e.what();  // one line, whatever the library says
        std::replace(what.begin(), what.end(), '\n', ' ');
        throw BadInput(path + ": corrupt or unreadable OpenEXR file: " + what);
    }
}

}  // namespace sssval::render
