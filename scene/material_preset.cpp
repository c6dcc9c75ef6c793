#include "scene/material_preset.h"

#include <stdexcept>

namespace sssval::scene {

const MeasuredMaterial& PresetAt(const JsonDocument& doc, const JsonPointer& key) {
    const std::string name = doc.String(key);  // its own JsonInputError names the key
    try {
        return FindMaterial(name);
    } catch (const std::invalid_argument& e) {
        doc.Fail(key, e.what());
    }
}

}  // namespace sssval::scene
